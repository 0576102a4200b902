#include "print_placement.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "src/search/obb.h"

namespace chopper {

using vdbops::Vec3;

std::vector<double> cut_face_areas(const vdbops::TriangleMesh& mesh,
                                   const std::vector<vdbops::HalfSpace>& cuts, double tol) {
  std::vector<double> areas(cuts.size(), 0.0);
  for (const auto& t : mesh.triangles) {
    const Vec3 &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
    for (size_t k = 0; k < cuts.size(); ++k) {
      const auto& pl = cuts[k].plane;
      if (std::abs(pl.signed_distance(a)) < tol && std::abs(pl.signed_distance(b)) < tol &&
          std::abs(pl.signed_distance(c)) < tol) {
        areas[k] += 0.5 * vdbops::norm(vdbops::cross(b - a, c - a));
        break;
      }
    }
  }
  return areas;
}

namespace {

std::vector<vdbops::Vec3f> as_points(const vdbops::TriangleMesh& m) {
  std::vector<vdbops::Vec3f> pts;
  pts.reserve(m.vertices.size());
  for (const auto& v : m.vertices) pts.emplace_back(v);
  return pts;
}

/// Finish a placement from rotation rows: translation to the bed and the fit test.
Placement finish(const std::vector<vdbops::Vec3f>& pts, const std::array<Vec3, 3>& rows,
                 const PrinterBox& printer) {
  Placement p;
  p.rows = rows;
  Vec3 lo(1e300, 1e300, 1e300), hi = -lo;
  for (const auto& q : pts) {
    const Vec3 r = p.apply(q.d());
    lo = vdbops::cwise_min(lo, r);
    hi = vdbops::cwise_max(hi, r);
  }
  p.translation = -lo;
  p.print_size = hi - lo;
  p.fits = p.print_size.x <= printer.size.x && p.print_size.y <= printer.size.y &&
           p.print_size.z <= printer.size.z;
  return p;
}

/// How far the placed part reaches past the printer on its worst axis (mm; ≤ 0 fits).
double overshoot(const Placement& p, const PrinterBox& printer) {
  return std::max({p.print_size.x - printer.size.x, p.print_size.y - printer.size.y,
                   p.print_size.z - printer.size.z});
}

/// Area (mm², projected on the bed) of the triangles lying within the first layers once placed:
/// what holds the part down. A pose that touches the bed at a point prints nothing there.
double bed_contact(const vdbops::TriangleMesh& mesh, const Placement& p) {
  constexpr double kFirstLayers = 0.3;        // mm
  std::vector<Vec3> q(mesh.vertices.size());  // each vertex placed once, not once per triangle
  for (size_t i = 0; i < q.size(); ++i) q[i] = p.apply(mesh.vertices[i]);
  double area = 0;
  for (const auto& t : mesh.triangles) {
    const Vec3 &a = q[t[0]], &b = q[t[1]], &c = q[t[2]];
    if (a.z <= kFirstLayers && b.z <= kFirstLayers && c.z <= kFirstLayers)
      area += 0.5 * std::abs(vdbops::cross(b - a, c - a).z);
  }
  return area;
}

/// The first angle (half-degree steps) at which the points fit the printer with @p stay along
/// printer axis @p ax and the other two turned in the plane of the other printer axes: about
/// the vertical (ax = 2) the part lies across the bed's diagonal, about a bed axis it tilts.
Placement turned_to_fit(const std::vector<vdbops::Vec3f>& pts, const Vec3& x0, const Vec3& y0,
                        const Vec3& stay, int ax, const PrinterBox& printer) {
  Placement p;
  for (int step = 0; step < 360; ++step) {
    const double ang = step * M_PI / 360.0;
    const Vec3 x = x0 * std::cos(ang) + y0 * std::sin(ang);
    std::array<Vec3, 3> rows;
    rows[ax] = stay;
    rows[(ax + 1) % 3] = x;
    rows[(ax + 2) % 3] = vdbops::cross(stay, x);  // a cyclic order of the axes: a rotation
    p = finish(pts, rows, printer);
    if (p.fits) return p;
  }
  return p;
}

}  // namespace

Placement place_for_print(const vdbops::TriangleMesh& mesh,
                          const std::vector<vdbops::HalfSpace>& cuts,
                          const std::vector<double>& face_areas, const PrinterBox& printer,
                          bool rotate, const std::array<Vec3, 3>* hint) {
  const std::vector<vdbops::Vec3f> pts = as_points(mesh);
  std::vector<uint32_t> all(pts.size());
  std::iota(all.begin(), all.end(), 0u);
  if (!rotate) return finish(pts, {Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)}, printer);
  // Cut faces, largest first: the face's outward normal points down (−z).
  std::vector<size_t> order(cuts.size());
  std::iota(order.begin(), order.end(), size_t(0));
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return face_areas[a] > face_areas[b]; });
  for (size_t k : order) {
    if (face_areas[k] <= 0) continue;
    // Something beyond the face's plane (a peg of another face near the edge, say) would hold
    // the face off the bed.
    constexpr double kFlat = 0.02;  // mm
    if (std::any_of(mesh.vertices.begin(), mesh.vertices.end(),
                    [&](const Vec3& v) { return cuts[k].distance(v) > kFlat; }))
      continue;
    const Vec3 down = cuts[k].outward();
    // In-plane axes from the minimum box with its first axis on the face normal.
    const Frame f = frame_on_normal(down);
    OrientedBox box = box_in_frame(pts, all, f);
    // Search the in-plane rotation for the smallest footprint (coarse angular sweep).
    double best_area = 1e300;
    std::array<Vec3, 3> best_rows{};
    for (int step = 0; step < 90; ++step) {
      const double ang = step * M_PI / 180.0;
      const Vec3 x = f.axis[1] * std::cos(ang) + f.axis[2] * std::sin(ang);
      const Vec3 y = vdbops::cross(-down, x);
      const Frame g{{x, y, -down}};
      box = box_in_frame(pts, all, g);
      const Vec3 s = box.size();
      if (s.x * s.y < best_area) {
        best_area = s.x * s.y;
        best_rows = {x, y, -down};
      }
    }
    for (int swap = 0; swap < 2; ++swap) {
      std::array<Vec3, 3> rows = best_rows;
      if (swap) rows = {best_rows[1], -best_rows[0], best_rows[2]};
      Placement p = finish(pts, rows, printer);
      if (p.fits) {
        p.face_down = int(k);
        return p;
      }
    }
    // The smallest footprint does not fit the bed's shape: any angle that does (a long part
    // across the diagonal).
    if (Placement p = turned_to_fit(pts, f.axis[1], f.axis[2], -down, 2, printer); p.fits) {
      p.face_down = int(k);
      return p;
    }
  }
  // No face-down pose fits: a box frame (the search's, then the mesh's own minimum box) in
  // whichever axis order and side up fits with the most area on the bed.
  std::vector<std::array<Vec3, 3>> frames;
  if (hint) frames.push_back(*hint);
  frames.push_back(minimum_obb(pts, all).frame.axis);
  const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  // The fallback when nothing fits: the pose that misses the printer by the least.
  Placement fallback, best;
  double least_miss = 1e300;
  double best_contact = -1;
  for (const auto& axes : frames)
    for (const auto& pm : perms)
      for (double side : {1.0, -1.0}) {
        const Vec3 x = axes[pm[0]], y = axes[pm[1]] * side;
        Placement p = finish(pts, {x, y, vdbops::cross(x, y)}, printer);
        if (p.fits) {
          const double contact = bed_contact(mesh, p);
          if (contact > best_contact) {
            best_contact = contact;
            best = p;
          }
        } else if (const double miss = overshoot(p, printer); miss < least_miss) {
          fallback = p;
          least_miss = miss;
        }
      }
  if (best_contact >= 0) return best;
  // Turned about one of the box's axes (as the search's fit test allows): standing up first,
  // then lying along a bed axis.
  for (const auto& axes : frames)
    for (int ax : {2, 0, 1})
      for (int k = 0; k < 3; ++k)
        if (Placement p =
                turned_to_fit(pts, axes[(k + 1) % 3], axes[(k + 2) % 3], axes[k], ax, printer);
            p.fits)
          return p;
  return fallback;
}

std::vector<vdbops::HalfSpace> trim_to_printer(const Placement& p, const PrinterBox& printer,
                                               double max_trim) {
  std::vector<vdbops::HalfSpace> out;
  if (p.fits || overshoot(p, printer) > max_trim) return out;
  constexpr double kMargin = 0.01;  // mm inside the printer: the float rounding of the files
  for (int a = 0; a < 3; ++a) {
    const double over = p.print_size[a] - printer.size[a];
    if (over <= 0) continue;
    // Printer coordinate a of x is rows[a]·x + translation[a], from 0 to print_size[a].
    const double cut = 0.5 * over + kMargin;
    vdbops::HalfSpace hi, lo;
    hi.plane = {p.rows[a], p.print_size[a] - cut - p.translation[a]};
    hi.side = 1;
    lo.plane = {p.rows[a], cut - p.translation[a]};
    lo.side = -1;
    out.push_back(hi);
    out.push_back(lo);
  }
  return out;
}

vdbops::TriangleMesh transformed(const vdbops::TriangleMesh& mesh, const Placement& p) {
  vdbops::TriangleMesh out = mesh;
  for (auto& v : out.vertices) v = p.apply(v);
  return out;
}

}  // namespace chopper
