/// @file pipeline.h
/// @brief The whole job, stage by stage: load → grids → level set → search grid → seam penalty
/// → symmetry → structure → search → connectors → labels → parts → kit, into a staged output
/// folder. Each stage is a function of plain values in the folder that owns it; run_pipeline
/// only composes them (and stage_reports.h records what each found).
#pragma once

#include "progress.h"
#include "run_options.h"
#include "src/kit/report.h"

namespace chopper {

/// Runs the job and writes OUTDIR. @throws InputError for bad input, std::exception otherwise;
/// nothing is left at OUTDIR on failure.
RunReport run_pipeline(const RunOptions& options, Progress& progress);

/// Load and diagnose the input only (no level set, nothing written): `--info`.
RunReport inspect_input(const RunOptions& options);

}  // namespace chopper
