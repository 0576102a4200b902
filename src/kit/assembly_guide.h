/// @file assembly_guide.h
/// @brief OUTDIR/assembly.html: one static page (pictures beside it) with the summary, the
/// assembly steps in reverse BSP order with a picture of each, the parts list and the settings.
#pragma once

#include <array>
#include <vector>

#include "output_folder.h"
#include "report.h"
#include "vdb_ops/triangle_mesh.h"

namespace chopper {

/// Part indices (into report.parts) on each side of every cut: the two sub-assemblies that
/// cut's step joins. [cut][0] = negative side, [cut][1] = positive side.
std::vector<std::array<std::vector<size_t>, 2>> cut_sides(const RunReport& report);

/// Writes assembly/step_NN.png for every cut and assembly.html. @p assembled holds the parts
/// in model coordinates, one per report.parts entry; @p up is shown upright in the pictures.
/// @throws std::runtime_error on write errors.
void write_assembly_guide(const RunReport& report,
                          const std::vector<vdbops::TriangleMesh>& assembled,
                          const vdbops::Vec3& up, const StagingFolder& out);

}  // namespace chopper
