/// @file kit_viewer.h
/// @brief The data and scripts of assembly.html's 3D viewer, in OUTDIR/viewer/: three.js and its
/// OrbitControls copied from Debian's libjs-three, viewer.js (built into the executable) and
/// kit.js — every part as a light copy (its light mesh decimated with OpenMesh; the print files
/// are untouched) with its seams, the connectors, the cuts for the explode slider, the steps.
#pragma once

#include <string>
#include <vector>

#include "assembly_guide.h"
#include "output_folder.h"
#include "report.h"
#include "src/search/bsp_tree.h"
#include "vdb_ops/triangle_mesh.h"

namespace chopper {

struct ViewerFiles {
  bool written = false;  ///< false: three.js was not found (the page keeps its pictures)
  std::string problem;   ///< why not
  size_t triangles = 0;  ///< in the viewer's copies, all parts
  size_t bytes = 0;      ///< of viewer/ in all
};

/// @param assembled  one mesh per report.parts entry, model coordinates (the light copies: they
///                   are decimated further to the viewer's budget)
/// @param leaves     the leaf of each (its cut planes mark the seams)
/// @param up         the direction the viewer starts with upwards
ViewerFiles write_kit_viewer(const RunReport& report,
                             const std::vector<vdbops::TriangleMesh>& assembled,
                             const std::vector<const Part*>& leaves, const vdbops::Vec3& up,
                             const std::vector<AssemblyStep>& steps, const StagingFolder& out);

}  // namespace chopper
