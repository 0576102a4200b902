/// @file runner_ups.h
/// @brief The partitions the search ranked after the chosen one (the rest of the final beam and
/// the grid partitions), as a user picks among them: a thumbnail of each — the parts (their light
/// copies) coloured by the runner-up's cells — and the command line that reproduces it with
/// --cut.
#pragma once

#include <string>
#include <vector>

#include "output_folder.h"
#include "preview_render.h"
#include "report.h"

namespace chopper {

/// The page shows this many.
constexpr size_t kRunnerUpsShown = 4;

/// Fills thumbnail and command of the first kRunnerUpsShown runner-ups of @p report and writes
/// their pictures (runner_ups/runner_up_N.png).
/// @param base_command  the run's command line without its output folder
/// @param mm_per_unit   --units × --scale (the --cut offsets are in INPUT's units)
void describe_runner_ups(RunReport& report, const std::vector<vdbops::TriangleMesh>& assembled,
                         const RenderView& view, const std::string& base_command,
                         double mm_per_unit, const std::string& output_dir,
                         const StagingFolder& out);

}  // namespace chopper
