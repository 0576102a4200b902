#include "kit_viewer.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>

#include <tbb/parallel_for.h>
#include <nlohmann/json.hpp>

#include "explode.h"
#include "preview_render.h"
#include "src/parts/simplify_mesh.h"

namespace chopper {

extern const char* const kViewerScript;  // viewer.js, embedded by the build (viewer_script.cpp)

namespace {

namespace fs = std::filesystem;
using vdbops::Vec3;

/// The whole kit's viewer copies stay near this many triangles (a 60-part page opens in seconds).
constexpr size_t kViewerTriangles = 120000;

std::string base64(const void* data, size_t bytes) {
  static const char* abc = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const auto* p = static_cast<const unsigned char*>(data);
  std::string out;
  out.reserve((bytes + 2) / 3 * 4);
  for (size_t i = 0; i < bytes; i += 3) {
    const uint32_t n = uint32_t(p[i]) << 16 | (i + 1 < bytes ? uint32_t(p[i + 1]) << 8 : 0) |
                       (i + 2 < bytes ? uint32_t(p[i + 2]) : 0);
    out += abc[n >> 18 & 63];
    out += abc[n >> 12 & 63];
    out += i + 1 < bytes ? abc[n >> 6 & 63] : '=';
    out += i + 2 < bytes ? abc[n & 63] : '=';
  }
  return out;
}

std::string floats_b64(const std::vector<float>& v) {
  return base64(v.data(), v.size() * 4);
}

std::string colour_hex(size_t number) {
  const Vec3 c = part_colour(number);
  char buf[8];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", int(std::lround(255 * c.x)),
                int(std::lround(255 * c.y)), int(std::lround(255 * c.z)));
  return buf;
}

/// Edges of @p mesh between a face on one of @p leaf's cut planes and a face off it: the seam's
/// outline, as segment end points.
std::vector<float> seam_segments(const vdbops::TriangleMesh& mesh, const Part& leaf, double tol) {
  auto on_cut = [&](const std::array<uint32_t, 3>& t) {
    for (const vdbops::HalfSpace& h : leaf.bounds) {
      bool all = true;
      for (uint32_t v : t) all &= std::abs(h.plane.signed_distance(mesh.vertices[v])) < tol;
      if (all) return true;
    }
    return false;
  };
  std::map<std::pair<uint32_t, uint32_t>, int> edges;  // edge → faces on a cut (+1) / off (+2)
  for (const auto& t : mesh.triangles) {
    const int kind = on_cut(t) ? 1 : 2;
    for (int e = 0; e < 3; ++e) {
      const uint32_t a = t[e], b = t[(e + 1) % 3];
      edges[{std::min(a, b), std::max(a, b)}] |= kind;
    }
  }
  std::vector<float> out;
  for (const auto& [e, kinds] : edges)
    if (kinds == 3)
      for (uint32_t v : {e.first, e.second})
        for (int k = 0; k < 3; ++k) out.push_back(float(mesh.vertices[v][k]));
  return out;
}

bool copy_into(const fs::path& from, const fs::path& to) {
  std::error_code ec;
  fs::copy_file(from, to, fs::copy_options::overwrite_existing, ec);
  return !ec;
}

/// Where three.min.js and OrbitControls.js are read from: the build's libjs-three, or
/// $CHOPPER_THREE_JS_DIR.
std::string three_js_dir() {
  if (const char* env = std::getenv("CHOPPER_THREE_JS_DIR")) return env;
  return CHOPPER_THREE_JS_DIR;
}

}  // namespace

ViewerFiles write_kit_viewer(const RunReport& r, const std::vector<vdbops::TriangleMesh>& assembled,
                             const std::vector<const Part*>& leaves, const Vec3& up,
                             const std::vector<AssemblyStep>& steps, const StagingFolder& out) {
  ViewerFiles files;
  const std::string dir = three_js_dir();
  const fs::path three = fs::path(dir) / "build/three.min.js";
  const fs::path orbit = fs::path(dir) / "examples/js/controls/OrbitControls.js";
  if (!fs::exists(three) || !fs::exists(orbit)) {
    files.problem = "three.js not found in " + dir +
                    " (Debian's libjs-three; tools/install-deps.sh installs it): assembly.html "
                    "shows pictures only";
    return files;
  }
  out.make_dir("viewer");
  if (!copy_into(three, out.path("viewer/three.min.js")) ||
      !copy_into(orbit, out.path("viewer/OrbitControls.js")))
    throw std::runtime_error(out.path("viewer") + ": cannot copy three.js");

  vdbops::Box3 box;
  for (const auto& m : assembled) box.add(vdbops::bounds(m));
  const double diagonal = box.empty() ? 1 : box.diagonal();
  const Vec3 centre = box.empty() ? Vec3() : (box.lo + box.hi) * 0.5;
  std::map<int, size_t> index_of_id;  // part id → index into r.parts
  for (size_t p = 0; p < r.parts.size(); ++p) index_of_id[r.parts[p].id] = p;

  // Cuts: the explode slider opens them as exploded.png shows them (explode.h).
  nlohmann::json cuts = nlohmann::json::array();
  for (const ExplodeCut& c : explode_cuts(r, diagonal))
    cuts.push_back({{"normal", {c.normal.x, c.normal.y, c.normal.z}},
                    {"depth", c.depth},
                    {"distance", c.distance}});
  const auto sides = cut_sides(r);
  SimplifyParams simplify;
  simplify.target_triangles =
      std::clamp<size_t>(kViewerTriangles / std::max<size_t>(1, r.parts.size()), 800, 12000);
  std::vector<vdbops::TriangleMesh> lights(r.parts.size());
  tbb::parallel_for(size_t(0), r.parts.size(),
                    [&](size_t p) { lights[p] = simplify_mesh(assembled[p], simplify); });
  nlohmann::json parts = nlohmann::json::array();
  for (size_t p = 0; p < r.parts.size(); ++p) {
    const PartReport& pr = r.parts[p];
    const vdbops::TriangleMesh& light = lights[p];
    files.triangles += light.triangles.size();
    std::vector<float> positions;
    positions.reserve(3 * light.vertices.size());
    for (const Vec3& v : light.vertices)
      for (int k = 0; k < 3; ++k) positions.push_back(float(v[k]));
    std::vector<uint32_t> index;
    for (const auto& t : light.triangles) index.insert(index.end(), t.begin(), t.end());
    nlohmann::json part_sides = nlohmann::json::array();
    for (size_t k = 0; k < sides.size(); ++k)
      for (int s = 0; s < 2; ++s)
        if (std::find(sides[k][s].begin(), sides[k][s].end(), p) != sides[k][s].end())
          part_sides.push_back({k, s});
    nlohmann::json labels = nlohmann::json::array();
    for (const auto& [text, cut] : pr.labels) labels.push_back(text);
    parts.push_back({{"number", pr.number},
                     {"file", pr.file},
                     {"colour", colour_hex(size_t(pr.number))},
                     {"positions", floats_b64(positions)},
                     {"indices", base64(index.data(), index.size() * 4)},
                     {"seams", floats_b64(seam_segments(light, *leaves[p], 1e-3 * diagonal))},
                     {"sides", part_sides},
                     {"print_size", {pr.print_size.x, pr.print_size.y, pr.print_size.z}},
                     {"grams", pr.grams},
                     {"hours", pr.hours},
                     {"labels", labels},
                     {"triangles", pr.triangles},
                     {"viewer_triangles", light.triangles.size()}});
  }
  nlohmann::json connectors = nlohmann::json::array();
  for (const CutReport& c : r.cuts)
    for (const ConnectorReport& k : c.connectors) {
      const int owner = k.male_part >= 0 ? k.male_part : k.parts[0];
      const auto it = index_of_id.find(owner);
      connectors.push_back({{"type", k.type},
                            {"position", {k.position.x, k.position.y, k.position.z}},
                            {"axis", {k.axis.x, k.axis.y, k.axis.z}},
                            {"radius", k.radius_mm},
                            {"depth", k.depth_mm},
                            {"part", it == index_of_id.end() ? -1 : int(it->second)}});
    }
  nlohmann::json step_list = nlohmann::json::array();
  for (const AssemblyStep& s : steps) {
    const CutReport& c = r.cuts[s.cut];
    vdbops::Box3 b;
    for (const auto& side : sides[s.cut])
      for (size_t p : side) b.add(vdbops::bounds(assembled[p]));
    step_list.push_back({{"title", s.title},
                         {"text", s.html},
                         {"fixed", sides[s.cut][0]},
                         {"moving", sides[s.cut][1]},
                         {"normal", {c.normal.x, c.normal.y, c.normal.z}},
                         {"gap", b.empty() ? 0.0 : 0.25 * b.diagonal()}});
  }
  const nlohmann::json kit = {
      {"up", {up.x, up.y, up.z}}, {"centre", {centre.x, centre.y, centre.z}},
      {"diagonal", diagonal},     {"parts", parts},
      {"connectors", connectors}, {"cuts", cuts},
      {"steps", step_list}};
  {
    std::ofstream js(out.path("viewer/kit.js"));
    js << "window.CHOPPER_KIT = " << kit.dump() << ";\n";
    std::ofstream code(out.path("viewer/viewer.js"));
    code << kViewerScript;
    if (!js || !code) throw std::runtime_error(out.path("viewer") + ": write failed");
  }
  for (const auto& e : fs::directory_iterator(out.path("viewer")))
    files.bytes += size_t(e.file_size());
  files.written = true;
  return files;
}

}  // namespace chopper
