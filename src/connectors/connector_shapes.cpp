#include "connector_shapes.h"

#include <cmath>

#include "tongue.h"
#include "vdb_ops/sdf_from_function.h"
#include "vdb_ops/sdf_to_mesh.h"

namespace chopper {

using vdbops::Vec3;

namespace {

constexpr double kSqrt2 = 1.4142135623730951;

/// Tip chamfer of pegs and pins: enough to guide the part in, small enough to keep the grip.
double chamfer(double r) {
  return std::min(0.6, 0.15 * r);
}

/// Local cylinder coordinates of a world point about a connector's axis.
struct Local {
  double u, v, t;
};
Local to_local(const Connector& c, const Vec3& p) {
  const Vec3 d = p - c.position;
  const Vec3 w = vdbops::cross(c.axis, c.spin);
  return {vdbops::dot(d, c.spin), vdbops::dot(d, w), vdbops::dot(d, c.axis)};
}

/// Distance-like function of a pentagonal prism t ∈ [t0, t1] with circumradius @p r and the top
/// edges cut at 45° by @p ch. A max of planes: exact on the faces, a lower bound elsewhere.
double pentagon_prism(const Local& q, double r, double t0, double t1, double ch) {
  const double inr = r * std::cos(M_PI / 5);
  double side = -1e300;
  for (int k = 0; k < 5; ++k) {
    // Flats between corners at angles 2πk/5 (corner 0 on the spin axis).
    const double a = 2 * M_PI * k / 5 + M_PI / 5;
    side = std::max(side, q.u * std::cos(a) + q.v * std::sin(a) - inr);
  }
  double f = std::max({side, t0 - q.t, q.t - t1});
  if (ch > 0) f = std::max(f, (side + q.t - (t1 - ch)) / kSqrt2);
  return f;
}

/// Cylinder t ∈ [t0, t1] of radius @p r, both rims chamfered by @p ch.
double cylinder(const Local& q, double r, double t0, double t1, double ch) {
  const double radial = std::hypot(q.u, q.v) - r;
  double f = std::max({radial, t0 - q.t, q.t - t1});
  if (ch > 0) {
    f = std::max(f, (radial + q.t - (t1 - ch)) / kSqrt2);
    f = std::max(f, (radial + (t0 + ch) - q.t) / kSqrt2);
  }
  return f;
}

vdbops::Box3 box_around(const Connector& c, double radius, double t0, double t1) {
  vdbops::Box3 b;
  const Vec3 w = vdbops::cross(c.axis, c.spin);
  for (double t : {t0, t1})
    for (double su : {-radius, radius})
      for (double sv : {-radius, radius}) b.add(c.position + c.axis * t + c.spin * su + w * sv);
  return b;
}

}  // namespace

vdbops::ShapeEdit peg_edit(const Connector& c, const ConnectorSpec& spec) {
  const double r = c.radius, d = spec.depth(r), ch = chamfer(r);
  // The peg starts a little inside its own part so the union has no seam at the cut face.
  const double t0 = -std::max(1.0, 0.5 * r);
  return {[c, r, t0, d, ch](const Vec3& p) { return pentagon_prism(to_local(c, p), r, t0, d, ch); },
          box_around(c, r, t0, d), true};
}

vdbops::ShapeEdit pocket_edit(const Connector& c, const ConnectorSpec& spec) {
  const double r = spec.pocket_radius(c.radius, c.type), d = spec.depth(c.radius) + spec.clearance;
  // Opens a little before the cut face so the pocket's mouth is cleanly cut.
  const double t0 = -1.0;
  return {[c, r, t0, d](const Vec3& p) { return pentagon_prism(to_local(c, p), r, t0, d, 0.0); },
          box_around(c, r, t0, d), false};
}

std::vector<vdbops::ShapeEdit> connector_edits(const std::vector<Connector>& connectors,
                                               const ConnectorSpec& spec, int part_id) {
  std::vector<vdbops::ShapeEdit> edits;
  for (const Connector& c : connectors) {
    if (c.parts[0] != part_id && c.parts[1] != part_id) continue;
    if (c.type == ConnectorType::prism) {
      edits.push_back(c.male_part == part_id ? peg_edit(c, spec) : pocket_edit(c, spec));
    } else if (c.type == ConnectorType::tongue && c.tongue) {
      for (auto& e : tongue_edits(c.tongue, c.male_part != part_id)) edits.push_back(std::move(e));
    } else if (c.type == ConnectorType::dowel) {
      // One hole through both parts: each keeps only its own side of it.
      const double r = spec.pocket_radius(c.radius, c.type),
                   d = spec.depth(c.radius) + spec.clearance;
      edits.push_back({[c, r, d](const Vec3& p) { return cylinder(to_local(c, p), r, -d, d, 0.0); },
                       box_around(c, r, -d, d), false});
    }
  }
  return edits;
}

vdbops::TriangleMesh pin_mesh(const ConnectorSpec& spec, double r, double h) {
  Connector c;
  c.position = Vec3(0, 0, 0);
  c.axis = Vec3(0, 0, 1);
  c.spin = Vec3(1, 0, 0);
  const double len = 2 * spec.depth(r), ch = chamfer(r);
  auto f = [c, r, len, ch](const Vec3& p) { return cylinder(to_local(c, p), r, 0, len, ch); };
  const vdbops::SdfGrid grid =
      vdbops::sdf_from_function(f, box_around(c, r + 2 * h, -2 * h, len + 2 * h), h);
  return vdbops::sdf_to_mesh(grid, {});
}

std::vector<Vec3> peg_tip_points(const Connector& c, const ConnectorSpec& spec) {
  std::vector<Vec3> pts;
  const Vec3 w = vdbops::cross(c.axis, c.spin);
  const Vec3 tip = c.position + c.axis * spec.depth(c.radius);
  for (int k = 0; k < 5; ++k) {
    const double a = 2 * M_PI * k / 5;
    pts.push_back(tip + c.spin * (c.radius * std::cos(a)) + w * (c.radius * std::sin(a)));
  }
  return pts;
}

namespace {
double pentagon_area(double r) {
  return 2.5 * r * r * std::sin(2 * M_PI / 5);
}
}  // namespace

double peg_volume(const ConnectorSpec& spec, double r) {
  // Prism minus the chamfer's frustum-shaped rim: the chamfered top is a pentagon of the inradius
  // shrunk by ch, so the last ch of height is a frustum between the two pentagons.
  const double d = spec.depth(r), ch = chamfer(r);
  const double a0 = pentagon_area(r), k = 1 - ch / (r * std::cos(M_PI / 5)), a1 = a0 * k * k;
  return a0 * (d - ch) + ch * (a0 + a1 + std::sqrt(a0 * a1)) / 3;
}

double pocket_volume(const ConnectorSpec& spec, double r, ConnectorType t) {
  const double d = spec.depth(r) + spec.clearance;
  if (t == ConnectorType::dowel) return 2 * M_PI * std::pow(spec.pocket_radius(r, t), 2) * d;
  return pentagon_area(spec.pocket_radius(r, t)) * d;
}

double pin_volume(const ConnectorSpec& spec, double r) {
  const double len = 2 * spec.depth(r), ch = chamfer(r);
  const double rim = r - ch;  // two chamfered rims: frustums from r to r − ch over ch
  const double frustum = M_PI * ch * (r * r + rim * rim + r * rim) / 3;
  return M_PI * r * r * (len - 2 * ch) + 2 * frustum;
}

}  // namespace chopper
