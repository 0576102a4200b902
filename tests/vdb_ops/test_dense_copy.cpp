#include <catch2/catch.hpp>

#include <random>

#include "test_common.h"
#include "vdb_ops/mesh_to_sdf.h"
#include "vdb_ops/sdf_sampling.h"

using namespace vdbops;

namespace {

/// A search-style grid: a torus resampled at 1.5 mm with its interior filled.
SdfGrid filled_torus() {
  MeshToSdfParams p;
  p.voxel_size = 0.5;
  return resample_filled(mesh_to_sdf(test::torus_mesh(20, 8), p), 1.5);
}

}  // namespace

TEST_CASE("dense copy: samples, runs and occlusion equal the tree's to the bit", "[vdb_ops]") {
  const SdfGrid tree = filled_torus();
  const SdfGrid dense = with_dense_copy(tree, size_t(1) << 24);
  REQUIRE(dense.memory_bytes() > tree.memory_bytes());  // the copy was made
  // Points across the band, deep inside, outside the box, on voxel centres and faces.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> coord(-40, 40);
  std::vector<Vec3> pts;
  for (int k = 0; k < 20000; ++k) pts.emplace_back(coord(rng), coord(rng), 0.3 * coord(rng));
  for (int k = -30; k <= 30; ++k) pts.emplace_back(1.5 * k, 0.75 * k, 0.0);
  const std::vector<double> a = tree.sample(pts), b = dense.sample(pts);
  size_t inside = 0;
  for (size_t k = 0; k < pts.size(); ++k) {
    INFO(k);
    REQUIRE(a[k] == b[k]);
    REQUIRE(tree.sample(pts[k]) == dense.sample(pts[k]));
    inside += a[k] < 0;
  }
  CHECK(inside > 1000);  // the points did reach the solid
  for (size_t k = 0; k < 2000; ++k) {
    const Vec3 dir = normalized(Vec3(coord(rng), coord(rng), coord(rng)));
    REQUIRE(inside_run(tree, pts[k], dir, 30) == inside_run(dense, pts[k], dir, 30));
  }
  const SolidSamples s = sample_solid(tree);
  CHECK(ambient_occlusion(tree, s.surface, 16, 20) == ambient_occlusion(dense, s.surface, 16, 20));
}

TEST_CASE("dense copy: a grid beyond the voxel limit is left as it is", "[vdb_ops]") {
  const SdfGrid tree = filled_torus();
  const SdfGrid same = with_dense_copy(tree, 1000);
  CHECK(same.memory_bytes() == tree.memory_bytes());
  CHECK(with_dense_copy(SdfGrid(), 1000).empty());
}
