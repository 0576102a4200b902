/// @file assembly_guide.h
/// @brief OUTDIR/assembly.html: one static page (pictures beside it) with the summary, the
/// assembly steps in reverse BSP order with a picture of each, the parts list and the settings.
#pragma once

#include <array>
#include <vector>

#include <string>

#include "output_folder.h"
#include "report.h"
#include "vdb_ops/triangle_mesh.h"

namespace chopper {

/// Part indices (into report.parts) on each side of every cut: the two sub-assemblies that
/// cut's step joins. [cut][0] = negative side, [cut][1] = positive side.
std::vector<std::array<std::vector<size_t>, 2>> cut_sides(const RunReport& report);

/// One assembly step: the cut it closes (reverse BSP order: the last cut closes first), its
/// title ("join parts 3, 4 and part 5") and what to do, as HTML.
struct AssemblyStep {
  size_t cut = 0;
  std::string title, html;
};
std::vector<AssemblyStep> assembly_steps(const RunReport& report);

/// Writes assembly/step_NN.png for every cut and assembly.html: first the 3D viewer (when
/// @p viewer, its files in viewer/: kit_viewer.h), then the summary, the runner-up partitions,
/// the steps with a picture each, the parts and the settings. @p assembled holds the parts
/// in model coordinates, one per report.parts entry; @p up is shown upright in the pictures.
/// @throws std::runtime_error on write errors.
void write_assembly_guide(const RunReport& report,
                          const std::vector<vdbops::TriangleMesh>& assembled,
                          const std::vector<AssemblyStep>& steps, const vdbops::Vec3& up,
                          bool viewer, const StagingFolder& out);

}  // namespace chopper
