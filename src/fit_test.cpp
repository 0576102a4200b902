#include "fit_test.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "connectors/connector_shapes.h"
#include "connectors/tongue.h"
#include "errors.h"
#include "labels/label_shape.h"
#include "src/kit/mesh_writer.h"
#include "src/kit/output_folder.h"
#include "src/kit/preview_render.h"
#include "vdb_ops/sdf_from_function.h"
#include "vdb_ops/sdf_to_mesh.h"

namespace chopper {

using vdbops::Vec3;

namespace {

vdbops::TriangleMesh block_with(const Vec3& hi, const std::vector<vdbops::ShapeEdit>& edits,
                                double h) {
  const Vec3 lo(0, 0, 0);
  vdbops::Box3 box;
  box.add(lo);
  box.add(hi + Vec3(0, 0, 20));  // room for a peg on top
  const Vec3 c = (lo + hi) * 0.5, half = (hi - lo) * 0.5;
  const vdbops::SdfGrid block = vdbops::sdf_from_function(
      [&](const Vec3& p) { return vdbops::box_distance(p, c, half); }, box, h);
  vdbops::SdfToMeshParams mp;
  mp.adaptivity = 0.2;  // the coupon is mostly flat: fewer triangles, same shape
  return vdbops::sdf_to_mesh(vdbops::apply_shapes(block, edits), mp);
}

std::string clearance_label(double c) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%.2f", c);
  return std::string(buf).substr(1);  // ".15": the leading zero would only crowd the bar
}

vdbops::TriangleMesh box_with(const vdbops::Box3& solid, const vdbops::Box3& grid,
                              const std::vector<vdbops::ShapeEdit>& edits, double h) {
  const Vec3 c = solid.center(), half = solid.size() * 0.5;
  const vdbops::SdfGrid block = vdbops::sdf_from_function(
      [&](const Vec3& p) { return vdbops::box_distance(p, c, half); }, grid, h);
  return vdbops::sdf_to_mesh(vdbops::apply_shapes(block, edits), {});
}

vdbops::Box3 box_of(const Vec3& lo, const Vec3& hi) {
  vdbops::Box3 b;
  b.add(lo);
  b.add(hi);
  return b;
}

/// The thin-wall joint's coupons: a wall of TongueCoupon::wall mm cut at mid-height, its lower
/// half with the groove (the same for every clearance: the tongue is inset by it) and for each
/// clearance the upper half with its tongue, labelled on its side, turned tongue-up.
struct TongueCoupons {
  static constexpr double wall = 4, length = 30, half = 12;
  vdbops::TriangleMesh groove, tongues;
  double groove_width = 0, tongue_height = 0;
};

TongueCoupons tongue_coupons(const std::vector<double>& clearances, double h) {
  TongueCoupons out;
  const double L = TongueCoupons::length, T = TongueCoupons::wall, Z = TongueCoupons::half;
  const vdbops::TriangleMesh wall = vdbops::box_mesh({0, 0, 0}, {L, T, 2 * Z});
  TongueSite site;
  site.plane = vdbops::Plane{{0, 0, 1}, Z};
  site.u = Vec3(1, 0, 0);
  site.v = Vec3(0, 1, 0);
  site.pixel = 0.5;
  site.origin = Vec3(-1, -1, Z);
  for (int j = 0; (j - 0.5) * site.pixel < T + 2; ++j)
    for (int i = 0; (i - 0.5) * site.pixel < L + 2; ++i) {
      const double x = -1 + i * site.pixel, y = -1 + j * site.pixel;
      if (x > 0 && x < L && y > 0 && y < T) site.pixels.push_back({i, j});
    }
  const Vec3 down(0, 0, -1);  // the male comes from above
  TongueDesign design;
  double cmax = 0;
  for (double c : clearances) cmax = std::max(cmax, c);
  auto shape = [&](double c) { return TongueShape::design(site, down, wall, 1, c, design); };
  const auto deepest = shape(cmax);
  if (!deepest) return out;
  out.groove_width = T - 2 * design.groove_wall;
  out.tongue_height = deepest->height_mm();
  const vdbops::Box3 lower = box_of({0, 0, 0}, {L, T, Z});
  out.groove =
      box_with(lower, box_of({-2, -2, -2}, {L + 2, T + 2, Z + 2}), tongue_edits(deepest, true), h);
  for (size_t i = 0; i < clearances.size(); ++i) {
    const auto t = shape(clearances[i]);
    if (!t) continue;
    std::vector<vdbops::ShapeEdit> edits = tongue_edits(t, false);
    LabelPlacement at;
    at.center = Vec3(0.5 * L, 0, 1.5 * Z);
    at.right = Vec3(-1, 0, 0);  // upside down and backwards here: it reads right once turned
    at.up = Vec3(0, 0, -1);
    at.out = Vec3(0, -1, 0);
    at.height = 5;
    edits.push_back(label_edit(clearance_label(clearances[i]), at));
    vdbops::TriangleMesh m =
        box_with(box_of({0, 0, Z}, {L, T, 2 * Z}),
                 box_of({-2, -2, Z - t->height_mm() - 2}, {L + 2, T + 2, 2 * Z + 2}), edits, h);
    // Half a turn about x puts the tongue up and the cut face's back on the bed; side by side.
    for (Vec3& v : m.vertices) v = Vec3(v.x + double(i) * (L + 4), -v.y, 2 * Z - v.z);
    vdbops::append(out.tongues, m);
  }
  return out;
}

}  // namespace

std::vector<double> parse_clearances(const std::string& text, const std::string& option) {
  std::vector<double> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    size_t used = 0;
    double v = -1;
    try {
      v = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != item.size() || !(v >= 0 && v <= 1.5))
      throw InputError(option + " '" + text +
                       "': expected comma-separated clearances in mm (0..1.5)");
    out.push_back(v);
  }
  if (out.empty() || out.size() > 12) throw InputError(option + ": give 1 to 12 clearances");
  return out;
}

FitTestResult write_fit_test(const FitTestOptions& opt, Progress& progress) {
  if (opt.spec.type == ConnectorType::none)
    throw InputError("fit-test: --connector none has nothing to fit");
  StagingFolder out(opt.output_dir, opt.overwrite);
  const ConnectorSpec& spec = opt.spec;
  const double r = spec.radius;
  const double h = opt.voxel_size > 0 ? opt.voxel_size : std::min(0.15, r / 25);
  double cmax = 0;
  for (double c : opt.clearances) cmax = std::max(cmax, c);
  ConnectorSpec widest = spec;
  widest.clearance = cmax;
  const double rp = widest.pocket_radius(r, spec.type);
  const double label_h = std::clamp(0.8 * r, 3.0, 5.0);
  const double pitch = std::max(2 * rp + 2 * spec.wall + 2, text_width(".00", label_h) + 3);
  const double width = 2 * rp + 2 * spec.wall + label_h + 5;
  const double thick = spec.depth(r) + cmax + 2;
  const Vec3 bar(pitch * double(opt.clearances.size()) + 2, width, thick);

  FitTestResult result;
  progress.stage("pocket bar");
  std::vector<vdbops::ShapeEdit> edits;
  for (size_t i = 0; i < opt.clearances.size(); ++i) {
    ConnectorSpec s = spec;
    s.clearance = opt.clearances[i];
    Connector c;
    c.type = spec.type;
    c.radius = r;
    c.position = Vec3(1 + pitch * (double(i) + 0.5), width - rp - spec.wall - 1, thick);
    c.axis = Vec3(0, 0, -1);  // the male comes from above
    c.spin = Vec3(1, 0, 0);
    c.parts[0] = 0;
    c.parts[1] = 1;
    c.male_part = 0;
    c.female_part = 1;
    for (const auto& e : connector_edits({c}, s, 1)) edits.push_back(e);
    LabelPlacement at;
    at.center = Vec3(c.position.x, 1.5 + 0.5 * label_h, thick);
    at.right = Vec3(1, 0, 0);
    at.up = Vec3(0, 1, 0);
    at.out = Vec3(0, 0, 1);
    at.height = label_h;
    edits.push_back(label_edit(clearance_label(opt.clearances[i]), at));
    result.pocket_x_mm.push_back(c.position.x);
  }
  std::vector<vdbops::TriangleMesh> meshes;
  meshes.push_back(block_with(bar, edits, h));
  write_stl(out.path("female.stl"), meshes.back());
  result.files.push_back("female.stl");

  progress.stage("male");
  if (spec.type == ConnectorType::prism) {
    const double side = 2 * r + 10, base = 3;
    Connector c;
    c.type = ConnectorType::prism;
    c.radius = r;
    c.position = Vec3(0.5 * side, 0.5 * side, base);
    c.axis = Vec3(0, 0, 1);
    c.spin = Vec3(1, 0, 0);
    c.parts[0] = c.male_part = 0;
    c.parts[1] = c.female_part = 1;
    vdbops::TriangleMesh male = block_with(Vec3(side, side, base), {peg_edit(c, spec)}, h);
    for (auto& v : male.vertices) v += Vec3(0, width + 5, 0);  // beside the bar in the preview
    meshes.push_back(male);
    write_stl(out.path("male.stl"), male);
    result.files.push_back("male.stl");
  } else {
    vdbops::TriangleMesh pin = pin_mesh(spec, r, h);
    for (auto& v : pin.vertices) v += Vec3(1, width + 5, 0);
    meshes.push_back(pin);
    write_stl(out.path("pin.stl"), pin);
    result.files.push_back("pin.stl");
  }
  progress.stage("tongue and groove");
  const TongueCoupons tg = tongue_coupons(opt.clearances, h);
  for (const auto& [mesh, file] :
       {std::pair{&tg.groove, "groove.stl"}, {&tg.tongues, "tongues.stl"}}) {
    vdbops::TriangleMesh m = *mesh;
    const double beside = file[0] == 't' ? -30 : -12;  // in front of the bar, in the preview
    for (auto& v : m.vertices) v += Vec3(0, beside, 0);
    meshes.push_back(m);
    write_stl(out.path(file), *mesh);
    result.files.push_back(file);
  }
  progress.stage("preview");
  render_preview(meshes, out.path("preview.png"));
  result.files.push_back("preview.png");

  nlohmann::json j;
  j["connector"] = connector_type_name(spec.type);
  j["radius_mm"] = r;
  j["depth_mm"] = spec.depth(r);
  j["voxel_size_mm"] = h;
  nlohmann::json pockets = nlohmann::json::array();
  for (size_t i = 0; i < opt.clearances.size(); ++i)
    pockets.push_back({{"clearance_mm", opt.clearances[i]},
                       {"label", clearance_label(opt.clearances[i])},
                       {"x_mm", result.pocket_x_mm[i]}});
  j["pockets"] = pockets;
  nlohmann::json tongues = nlohmann::json::array();
  for (double c : opt.clearances)
    tongues.push_back({{"clearance_mm", c}, {"label", clearance_label(c)}});
  j["tongue_and_groove"] = {{"wall_mm", TongueCoupons::wall},
                            {"groove_width_mm", tg.groove_width},
                            {"tongue_height_mm", tg.tongue_height},
                            {"tongues", tongues}};
  j["how_to_use"] =
      "Print female.stl and the male (or pin) in the material you will use. Push the peg into each "
      "pocket: the label of the tightest pocket it enters fully by hand is your --clearance. For "
      "thin walls (tongue and groove joints), print groove.stl and tongues.stl: the tightest "
      "tongue that enters the groove by hand is the clearance for those.";
  result.json = j.dump(2);
  std::ofstream(out.path("fit_test.json")) << result.json << '\n';
  result.files.push_back("fit_test.json");
  progress.finish();
  out.commit();
  return result;
}

}  // namespace chopper
