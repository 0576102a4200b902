/// @file plate_files.h
/// @brief `--pack`: the print-ready meshes packed onto build plates, one 3MF per plate.
#pragma once

#include <string>
#include <vector>

#include "output_folder.h"
#include "report.h"
#include "src/input/printer.h"
#include "vdb_ops/triangle_mesh.h"

namespace chopper {

/// Packs @p printables (print poses; @p files name them in the report) onto the printer's bed
/// and writes OUTDIR/plates/plate_NN.3mf. @throws std::runtime_error if a file cannot be written.
std::vector<PlateReport> write_plates(const std::vector<vdbops::TriangleMesh>& printables,
                                      const std::vector<std::string>& files,
                                      const PrinterBox& printer, double spacing,
                                      const StagingFolder& out);

}  // namespace chopper
