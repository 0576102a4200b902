#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "test_common.h"
#include "vdb_ops/closest_point.h"
#include "vdb_ops/detail/triangle_band.h"

using namespace vdbops;

TEST_CASE(
    "triangle band: every voxel within the band, and only those, with its exact distance "
    "and nearest triangle",
    "[vdb_ops][triangle_band]") {
  // A sphere and, through it, a large sliver triangle (a leaf far from it inside its box must
  // still be left out, and those along it kept).
  TriangleMesh m = test::icosphere(6, 2, Vec3(0.3, -0.2, 0.1));
  const uint32_t n = uint32_t(m.vertices.size());
  m.vertices.push_back(Vec3(-9, -9, -9));
  m.vertices.push_back(Vec3(9, 9, 8));
  m.vertices.push_back(Vec3(9, 8.5, 9));
  m.triangles.push_back({n, n + 1, n + 2});
  const double h = 0.5, band = 3;
  const auto xform = openvdb::math::Transform::createLinearTransform(h);
  std::vector<Vec3> points;
  for (const Vec3& p : m.vertices) points.push_back(p * (1 / h));
  std::vector<openvdb::Vec3I> faces;
  for (const auto& t : m.triangles) faces.emplace_back(t[0], t[1], t[2]);
  const TriangleBand b = triangle_band(points, faces, xform, band);
  REQUIRE(b.distance->activeVoxelCount() > 0);
  CHECK(b.distance->activeVoxelCount() == b.nearest->activeVoxelCount());

  // Brute force over the index box of the whole set grown by the band.
  auto brute = [&](const Vec3& p, uint32_t& nearest) {
    double best = 1e300;
    for (uint32_t t = 0; t < faces.size(); ++t) {
      int feature = 0;
      const double d = norm(closest_on_triangle(p, points[faces[t][0]], points[faces[t][1]],
                                                points[faces[t][2]], feature) -
                            p);
      if (d < best) best = d, nearest = t;
    }
    return best;
  };
  const auto dist = b.distance->getConstAccessor();
  const auto near = b.nearest->getConstAccessor();
  size_t inside_band = 0, wrong_active = 0, wrong_distance = 0, wrong_nearest = 0;
  for (int x = -22; x <= 22; ++x)
    for (int y = -22; y <= 22; ++y)
      for (int z = -22; z <= 22; ++z) {
        uint32_t t = 0;
        const double d = brute(Vec3(x, y, z), t);
        const openvdb::Coord c(x, y, z);
        const bool active = dist.isValueOn(c);
        if (std::abs(d - band) < 1e-9) continue;  // (on the band's edge: either way)
        inside_band += d < band;
        wrong_active += active != (d < band);
        if (!active) continue;
        wrong_distance += std::abs(dist.getValue(c) - d * h) > 1e-5;
        // (The nearest triangle's distance is the least: a tie may name either.)
        const uint32_t named = uint32_t(near.getValue(c));
        int feature = 0;
        const double dn =
            norm(closest_on_triangle(Vec3(x, y, z), points[faces[named][0]],
                                     points[faces[named][1]], points[faces[named][2]], feature) -
                 Vec3(x, y, z));
        wrong_nearest += std::abs(dn - d) > 1e-9;
      }
  // Made in many slabs (a model's size of pairs), the same grids.
  const TriangleBand slabs = triangle_band(points, faces, xform, band, true, 2000);
  size_t differ = 0;
  for (auto it = b.distance->cbeginValueOn(); it; ++it)
    differ += !slabs.distance->tree().isValueOn(it.getCoord()) ||
              slabs.distance->tree().getValue(it.getCoord()) != *it ||
              slabs.nearest->tree().getValue(it.getCoord()) != near.getValue(it.getCoord());
  CHECK(slabs.distance->activeVoxelCount() == b.distance->activeVoxelCount());
  CHECK(differ == 0);
  CHECK(inside_band > 10000);
  CHECK(size_t(b.distance->activeVoxelCount()) == inside_band);
  CHECK(wrong_active == 0);
  CHECK(wrong_distance == 0);
  CHECK(wrong_nearest == 0);
}
