#include "report.h"

#include <fstream>
#include <nlohmann/json.hpp>

namespace chopper {
namespace {

nlohmann::json vec(const vdbops::Vec3& v) { return {v.x, v.y, v.z}; }
nlohmann::json box(const vdbops::Box3& b) { return {{"min", vec(b.lo)}, {"max", vec(b.hi)}}; }

nlohmann::json input_json(const RunReport& r) {
  const auto& t = r.topology;
  return {{"file", r.input_path},
                {"format", r.input_format},
                {"triangles", t.triangles},
                {"vertices", t.vertices},
                {"bounding_box_mm", box(r.input_box)},
                {"boundary_edges", t.boundary_edges},
                {"nonmanifold_edges", t.nonmanifold_edges},
                {"inconsistent_orientation_edges", t.inconsistent_edges},
                {"nonmanifold_vertices", t.nonmanifold_vertices},
                {"degenerate_faces", t.degenerate_faces},
                {"duplicate_faces", t.duplicate_faces},
                {"shells", t.shells},
                {"closed", t.closed()},
                {"signed_volume_mm3", r.input_signed_volume},
                {"repaired_face_records", r.repaired_faces}};
}

}  // namespace

std::string input_report_json(const RunReport& report) { return input_json(report).dump(2); }

void write_report(const std::string& path, const RunReport& r) {
  nlohmann::json j;
  j["chopper_vdb_version"] = r.version;
  j["input"] = input_json(r);
  j["settings"] = {{"printer_mm", vec(r.printer)},
                   {"units", r.units},
                   {"scale", r.scale},
                   {"voxel_size_mm", r.voxel_size},
                   {"voxel_size_auto", r.voxel_size_auto},
                   {"exterior_band_mm", r.exterior_band_mm},
                   {"interior_band_mm", r.interior_band_mm},
                   {"threads", r.threads}};
  j["level_set"] = {{"method", r.sdf_method},
                    {"volume_mm3", r.model_volume_mm3},
                    {"area_mm2", r.model_area_mm2},
                    {"active_voxels", r.active_voxels}};
  nlohmann::json timings = nlohmann::json::object();
  double total = 0;
  for (const auto& [stage, secs] : r.timings) {
    timings[stage] = secs;
    total += secs;
  }
  timings["total"] = total;
  j["timings_s"] = timings;
  nlohmann::json parts = nlohmann::json::array();
  for (const auto& p : r.parts)
    parts.push_back({{"file", p.file},
                     {"volume_mm3", p.volume_mm3},
                     {"bounding_box_mm", box(p.box)},
                     {"triangles", p.triangles},
                     {"closed_manifold", p.closed_manifold}});
  j["parts"] = parts;
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot create file");
  out << j.dump(2) << '\n';
  if (!out) throw std::runtime_error(path + ": write failed");
}

}  // namespace chopper
