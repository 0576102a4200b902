/// @file report.h
/// @brief What a run found and made, and its JSON form (OUTDIR/report.json; schema in README).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "vdb_ops/geometry.h"
#include "vdb_ops/mesh_topology.h"

namespace chopper {

struct PartReport {
  std::string file;            ///< relative to OUTDIR
  double volume_mm3 = 0;
  vdbops::Box3 box;            ///< model coordinates
  size_t triangles = 0;
  bool closed_manifold = false;
};

struct RunReport {
  std::string version;
  // input
  std::string input_path, input_format;
  vdbops::MeshTopology topology;
  vdbops::Box3 input_box;
  double input_signed_volume = 0;
  size_t repaired_faces = 0;
  // settings
  vdbops::Vec3 printer;
  std::string units;
  double scale = 1;
  double voxel_size = 0;
  bool voxel_size_auto = true;
  double exterior_band_mm = 0, interior_band_mm = 0;
  std::string sdf_method;
  int threads = 0;
  // results
  double model_volume_mm3 = 0;
  double model_area_mm2 = 0;
  size_t active_voxels = 0;
  std::vector<std::pair<std::string, double>> timings;  ///< stage, seconds
  std::vector<PartReport> parts;
};

/// @throws std::runtime_error when the file cannot be written.
void write_report(const std::string& path, const RunReport& report);

/// The "input" object of the report alone (what `chopper-vdb --info` prints).
std::string input_report_json(const RunReport& report);

}  // namespace chopper
