/// @file batch.h
/// @brief `chopper-vdb batch LIST -o OUTROOT [options]`: the same job over many models, one
/// output folder each (OUTROOT/<file stem>), and a summary table. One process, models one after
/// another; to spread a batch over machines use an existing scheduler (README: GNU parallel,
/// Slurm array jobs) on single runs.
#pragma once

#include <string>
#include <vector>

/// The models LIST names: a folder (every .stl/.obj/.ply/.off in it, sorted) or a text file of
/// paths, one per line (blank lines and # comments skipped, relative paths taken from the
/// list's folder). @throws chopper::InputError when LIST is unreadable or names no model.
std::vector<std::string> batch_models(const std::string& list);

/// Runs the batch; @p argv[0] is "batch". @return the exit code: 0 when every model succeeded,
/// else the first failing model's code (each model's outcome is in the summary).
int batch_main(int argc, char** argv);
