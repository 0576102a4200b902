#include <catch2/catch.hpp>

#include <cmath>
#include <map>

#include "vdb_ops/polygon_triangulation.h"

using namespace vdbops;

namespace {

double area2(const std::vector<Point2>& p, const std::array<uint32_t, 3>& t) {
  const Point2 &a = p[t[0]], &b = p[t[1]], &c = p[t[2]];
  return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

/// Appends the loop of @p corners to @p points, counter-clockwise unless @p clockwise.
std::vector<uint32_t> loop(std::vector<Point2>& points, std::vector<Point2> corners,
                           bool clockwise = false) {
  if (clockwise) std::reverse(corners.begin(), corners.end());
  std::vector<uint32_t> ids;
  for (const Point2& c : corners) {
    ids.push_back(uint32_t(points.size()));
    points.push_back(c);
  }
  return ids;
}

/// Every loop edge is used by exactly one triangle, in its direction, and every edge inside
/// by two triangles, one each way: the triangles tile the region with no T-junction.
void check_tiling(const std::vector<std::vector<uint32_t>>& loops,
                  const std::vector<std::array<uint32_t, 3>>& tris) {
  std::map<std::pair<uint32_t, uint32_t>, int> uses;
  for (const auto& t : tris)
    for (int j = 0; j < 3; ++j) ++uses[{t[j], t[(j + 1) % 3]}];
  for (const auto& l : loops)
    for (size_t i = 0; i < l.size(); ++i) {
      const std::pair<uint32_t, uint32_t> e{l[i], l[(i + 1) % l.size()]};
      CHECK(uses[e] == 1);
      CHECK(uses.count({e.second, e.first}) == 0);
      uses.erase(e);
    }
  for (const auto& [e, n] : uses) {
    CHECK(n == 1);
    CHECK(uses.count({e.second, e.first}) == 1);
  }
}

}  // namespace

TEST_CASE("polygon triangulation: a comb, a square with holes and an island tile exactly",
          "[vdb_ops][polygon_triangulation]") {
  std::vector<Point2> p;
  std::vector<std::vector<uint32_t>> loops;
  // A comb of 12 teeth: 24 reflex corners.
  std::vector<Point2> comb{{0, 0}, {25, 0}};
  for (int i = 12; i-- > 0;) {
    comb.push_back({2.0 * i + 1, 10});
    comb.push_back({2.0 * i + 0.5, 2});
    comb.push_back({2.0 * i, 10});
    if (i > 0) comb.push_back({2.0 * i - 0.5, 2});
  }
  loops.push_back(loop(p, comb));
  // A square with two square holes, an island in one of them, the island with a hole.
  loops.push_back(loop(p, {{40, 0}, {60, 0}, {60, 20}, {40, 20}}));
  loops.push_back(loop(p, {{42, 2}, {50, 2}, {50, 10}, {42, 10}}, true));
  loops.push_back(loop(p, {{52, 12}, {58, 12}, {58, 18}, {52, 18}}, true));
  loops.push_back(loop(p, {{43, 3}, {49, 3}, {49, 9}, {43, 9}}));
  loops.push_back(loop(p, {{45, 5}, {47, 5}, {47, 7}, {45, 7}}, true));
  std::vector<std::array<uint32_t, 3>> tris;
  REQUIRE(triangulate_loops(p, loops, tris));
  double area = 0;
  for (const auto& t : tris) {
    CHECK(area2(p, t) > 0);
    area += 0.5 * area2(p, t);
  }
  double comb_area = 0;
  for (size_t i = 0; i < comb.size(); ++i) {
    const Point2 &a = comb[i], &b = comb[(i + 1) % comb.size()];
    comb_area += 0.5 * (a.x * b.y - a.y * b.x);
  }
  CHECK(area == Approx(comb_area + 400 - 64 - 36 + 36 - 4).epsilon(1e-12));
  check_tiling(loops, tris);
  // n corners and h holes make n + 2h − 2 triangles per region.
  CHECK(tris.size() == (comb.size() - 2) + (4 + 4 + 4 + 2 * 2 - 2) + (4 + 4 + 2 - 2));
}

TEST_CASE("polygon triangulation: collinear corners are kept, a hole outside fails",
          "[vdb_ops][polygon_triangulation]") {
  std::vector<Point2> p;
  // A square with three extra corners along each side (a cut face's edge split by the outline).
  std::vector<Point2> sq;
  for (int s = 0; s < 4; ++s)
    for (int i = 0; i < 4; ++i) {
      const double t = i * 2.5;
      const Point2 q = s == 0   ? Point2{t, 0}
                       : s == 1 ? Point2{10, t}
                       : s == 2 ? Point2{10 - t, 10}
                                : Point2{0, 10 - t};
      sq.push_back(q);
    }
  std::vector<std::vector<uint32_t>> loops{loop(p, sq)};
  std::vector<std::array<uint32_t, 3>> tris;
  REQUIRE(triangulate_loops(p, loops, tris));
  double area = 0;
  for (const auto& t : tris) area += 0.5 * area2(p, t);
  CHECK(area == Approx(100));
  check_tiling(loops, tris);

  loops.push_back(loop(p, {{20, 0}, {22, 0}, {22, 2}, {20, 2}}, true));
  tris.clear();
  CHECK_FALSE(triangulate_loops(p, loops, tris));
  CHECK(tris.empty());
}
