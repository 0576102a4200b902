#include "up_guess.h"

#include <algorithm>
#include <array>

#include "src/search/obb.h"

namespace chopper {
namespace {

using P2 = std::array<double, 2>;

double cross(const P2& o, const P2& a, const P2& b) {
  return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
}

double area(const std::vector<P2>& h) {
  double a = 0;
  for (size_t i = 0; i < h.size(); ++i) {
    const P2& p = h[i];
    const P2& q = h[(i + 1) % h.size()];
    a += p[0] * q[1] - q[0] * p[1];
  }
  return 0.5 * a;
}

bool inside(const std::vector<P2>& h, const P2& c) {
  if (h.size() < 3) return false;
  for (size_t i = 0; i < h.size(); ++i)
    if (cross(h[i], h[(i + 1) % h.size()], c) < 0) return false;
  return true;
}

}  // namespace

UpGuess guess_up(const std::vector<vdbops::TriangleMesh>& meshes) {
  UpGuess best;
  vdbops::Box3 box;
  vdbops::Vec3 centre;
  size_t n = 0;
  for (const auto& m : meshes)
    for (const auto& v : m.vertices) {
      box.add(v);
      centre += v;
      ++n;
    }
  if (n == 0) return best;
  centre = centre * (1.0 / double(n));
  // +z first: on a tie the usual convention wins.
  for (int axis : {2, 1, 0})
    for (double sign : {1.0, -1.0}) {
      const int a = (axis + 1) % 3, b = (axis + 2) % 3;
      const double extent = box.hi[axis] - box.lo[axis];
      const double floor = sign > 0 ? box.lo[axis] : box.hi[axis];
      const double tol = std::max(0.5, 0.01 * extent);  // what a print bed's contact is
      std::vector<P2> contact;
      for (const auto& m : meshes)
        for (const auto& v : m.vertices)
          if (std::abs(v[axis] - floor) <= tol) contact.push_back({v[a], v[b]});
      const std::vector<P2> h = convex_hull_2d(std::move(contact));
      const double base = area(h);
      // Stable: the centre of the points stands over the base.
      if (base > 1.05 * best.base_area_mm2 && inside(h, {centre[a], centre[b]})) {
        best.base_area_mm2 = base;
        best.up = vdbops::Vec3(0, 0, 0);
        best.up[axis] = sign;
      }
    }
  return best;
}

}  // namespace chopper
