#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "test_common.h"
#include "vdb_ops/clip_by_planes.h"
#include "vdb_ops/mesh_to_sdf.h"
#include "vdb_ops/part_level_set.h"
#include "vdb_ops/sdf_to_mesh.h"

using namespace vdbops;

namespace {

SdfGrid level_set(const TriangleMesh& mesh, double h) {
  MeshToSdfParams p;
  p.voxel_size = h;
  return mesh_to_sdf(mesh, p);
}

}  // namespace

TEST_CASE("part level sets: a torus rebuilt at a quarter of the model voxel matches the fine grid",
          "[vdb_ops][part_level_set]") {
  const TriangleMesh torus = test::torus_mesh(30, 8, 192, 96);
  const SdfGrid coarse = level_set(torus, 2.0);
  const SdfGrid fine = level_set(torus, 0.5);
  const auto parts = PartLevelSets::create(torus, coarse);
  REQUIRE(parts);
  const SdfGrid whole = parts->around({}, 0.5, 0);
  CHECK(whole.voxel_size() == Approx(0.5));
  CHECK(whole.volume() == Approx(fine.volume()).epsilon(0.002));
  // Distances near the surface agree with the fine model-wide grid to a fraction of a voxel.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-40, 40), uz(-10, 10);
  int near = 0, agree = 0;
  for (int i = 0; i < 20000; ++i) {
    const Vec3 p(u(rng), u(rng), uz(rng));
    const double f = fine.sample(p);
    if (std::abs(f) > 1.0) continue;
    ++near;
    agree += std::abs(whole.sample(p) - f) < 0.1;
  }
  REQUIRE(near > 1000);
  CHECK(agree > 0.99 * near);
  // Clipped by a plane through the hole, the half torus remeshes closed with half the volume.
  const std::vector<HalfSpace> keep{HalfSpace{Plane{{1, 0, 0}, 0.3}, 1}};
  const SdfGrid near_half = parts->around(keep, 0.5, 0);
  const TriangleMesh half = sdf_to_mesh(clip_by_planes(near_half, keep), {});
  const MeshTopology t = analyze_topology(half);
  CHECK(t.closed_manifold_oriented());
  CHECK(t.shells == 1);
  const double torus_volume = 2 * M_PI * M_PI * 30 * 8 * 8;
  CHECK(t.signed_volume == Approx(0.5 * torus_volume + 0.3 * 2 * M_PI * 64).epsilon(0.01));
  // The cell's box: the model's box cut at x = 0.3.
  const Box3 b = parts->cell_box(keep);
  CHECK(b.lo.x == Approx(bounds(torus).lo.x));
  CHECK(b.hi.x == Approx(0.3));
  CHECK(b.hi.y == Approx(bounds(torus).hi.y));
  // A cell beyond the model has no level set.
  CHECK(parts->around({HalfSpace{Plane{{1, 0, 0}, 50}, -1}}, 0.5, 0).empty());
}

TEST_CASE("part level sets: an interior band for hollowing, open meshes are refused",
          "[vdb_ops][part_level_set]") {
  const TriangleMesh cube = test::box_mesh({0, 0, 0}, {40, 40, 40});
  const auto parts = PartLevelSets::create(cube, level_set(cube, 2.0));
  REQUIRE(parts);
  const SdfGrid deep = parts->around({}, 0.5, 4.0);
  CHECK(deep.interior_band() == Approx(4.0));
  CHECK(deep.sample({3.5, 20, 20}) == Approx(-3.5).margin(0.05));
  CHECK(deep.sample({20, 20, 20}) < 0);  // inside, beyond the band
  CHECK(deep.sample({-1, 20, 20}) == Approx(1).margin(0.05));
  // Inverted faces are fine (the sign flips with the volume); a missing face is not.
  TriangleMesh inverted = cube;
  for (auto& t : inverted.triangles) std::swap(t[1], t[2]);
  const auto flipped = PartLevelSets::create(inverted, level_set(cube, 2.0));
  REQUIRE(flipped);
  // The same remesh as from a fine model-wide grid.
  auto meshed_volume = [](const SdfGrid& g) { return signed_volume(sdf_to_mesh(g, {})); };
  const double fine = meshed_volume(level_set(cube, 0.5));
  CHECK(meshed_volume(parts->around({}, 0.5, 0)) == Approx(fine).epsilon(1e-4));
  CHECK(meshed_volume(flipped->around({}, 0.5, 0)) == Approx(fine).epsilon(1e-4));
  TriangleMesh open = cube;
  open.triangles.pop_back();
  CHECK_FALSE(PartLevelSets::create(open, level_set(cube, 2.0)));
}

TEST_CASE("part level sets: a cell that is all inside at one end still closes",
          "[vdb_ops][part_level_set]") {
  // Only the cube's top face is near this cell: below it the cell is all inside, beyond the
  // band, so its cut faces there cross nothing but inside tiles.
  const TriangleMesh cube = test::box_mesh({0, 0, 0}, {200, 200, 200});
  const auto parts = PartLevelSets::create(cube, level_set(cube, 4.0));
  REQUIRE(parts);
  const std::vector<HalfSpace> keep{
      HalfSpace{Plane{{1, 0, 0}, 50}, -1}, HalfSpace{Plane{{1, 0, 0}, 150}, 1},
      HalfSpace{Plane{{0, 1, 0}, 50}, -1}, HalfSpace{Plane{{0, 1, 0}, 150}, 1},
      HalfSpace{Plane{{0, 0, 1}, 120}, -1}};
  const TriangleMesh m = sdf_to_mesh(clip_by_planes(parts->around(keep, 1.0, 0), keep), {});
  const MeshTopology t = analyze_topology(m);
  CHECK(t.closed_manifold_oriented());
  CHECK(t.signed_volume == Approx(100.0 * 100 * 80).epsilon(0.002));
  // A cell with no surface within its reach at all: nothing but inside tiles until clipped.
  const std::vector<HalfSpace> inner{
      HalfSpace{Plane{{1, 0, 0}, 50}, -1}, HalfSpace{Plane{{1, 0, 0}, 150}, 1},
      HalfSpace{Plane{{0, 1, 0}, 50}, -1}, HalfSpace{Plane{{0, 1, 0}, 150}, 1},
      HalfSpace{Plane{{0, 0, 1}, 50}, -1}, HalfSpace{Plane{{0, 0, 1}, 150}, 1}};
  const SdfGrid solid = parts->around(inner, 1.0, 0);
  CHECK_FALSE(solid.empty());
  const MeshTopology ti = analyze_topology(sdf_to_mesh(clip_by_planes(solid, inner), {}));
  CHECK(ti.closed_manifold_oriented());
  CHECK(ti.signed_volume == Approx(1e6).epsilon(0.002));
}

TEST_CASE("part level sets: exact from the triangles only in the given boxes, resampled elsewhere",
          "[vdb_ops][part_level_set]") {
  // A tongue part is built at the 0.4 mm joint voxel; only around its joint do the distances
  // need the triangles, elsewhere the 1 mm grid resampled is as good once snapped.
  const TriangleMesh torus = test::torus_mesh(30, 8, 192, 96);
  const SdfGrid usual = level_set(torus, 1.0);
  const auto parts = PartLevelSets::create(torus, usual);
  REQUIRE(parts);
  const std::vector<HalfSpace> keep{HalfSpace{Plane{{1, 0, 0}, 0.3}, 1}};
  const Box3 joint{{-45, -6, -12}, {-25, 6, 12}};  // across the ring at x ≈ −30
  const SdfGrid all = parts->around(keep, 0.4, 0);
  const SdfGrid mixed = parts->around(keep, 0.4, 0, {joint}, &usual);
  CHECK(mixed.voxel_size() == Approx(0.4));
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-40, 0.3), uz(-10, 10);
  int in_joint = 0, same = 0, elsewhere = 0, close = 0;
  for (int i = 0; i < 40000; ++i) {
    const Vec3 p(u(rng), 1.4 * u(rng) + 28, uz(rng));
    const double a = all.sample(p);
    if (std::abs(a) > 1.0) continue;
    if (joint.grown(-1.0).contains(p)) {
      ++in_joint;
      same += mixed.sample(p) == a;  // the same voxels, the same triangles
    } else if (!joint.grown(1.0).contains(p)) {
      ++elsewhere;
      close += std::abs(mixed.sample(p) - a) < 0.05;  // the 1 mm grid: smooth ring, close
    }
  }
  REQUIRE(in_joint > 200);
  REQUIRE(elsewhere > 2000);
  CHECK(same == in_joint);
  CHECK(close > 0.99 * elsewhere);
  // It clips and meshes closed, with the volume of the exact grid (within the 1 mm grid's
  // trilinear shrinking of an 8 mm tube: 0.23 %).
  const TriangleMesh half = sdf_to_mesh(clip_by_planes(mixed, keep), {});
  const MeshTopology t = analyze_topology(half);
  CHECK(t.closed_manifold_oriented());
  CHECK(t.shells == 1);
  CHECK(t.signed_volume ==
        Approx(analyze_topology(sdf_to_mesh(clip_by_planes(all, keep), {})).signed_volume)
            .epsilon(0.004));
  // Both cover the same band: about as many active voxels.
  CHECK(mixed.active_voxels() == Approx(all.active_voxels()).epsilon(0.05));
}

namespace {

/// The winding-number level set of an open @p mesh at @p h.
SdfGrid winding_level_set(const TriangleMesh& mesh, double h) {
  MeshToSdfParams p;
  p.voxel_size = h;
  p.winding_number_sign = true;
  return mesh_to_sdf(mesh, p);
}

/// The winding-number level set of an open @p mesh at @p h, and the surface its distances were
/// taken to.
std::unique_ptr<PartLevelSets> open_part_level_sets(const TriangleMesh& mesh, double h) {
  MeshToSdfParams p;
  p.voxel_size = h;
  p.winding_number_sign = true;
  TriangleMesh surface;
  SdfGrid model = mesh_to_sdf(mesh, p, nullptr, &surface);
  return PartLevelSets::create_for_surface(std::move(surface), std::move(model), mesh);
}

}  // namespace

TEST_CASE("part level sets: an open sphere rebuilt finely from its winding-number surface",
          "[vdb_ops][part_level_set]") {
  const double r = 20;
  const TriangleMesh holed = test::punch_hole(test::icosphere(r, 5), {0, 0, r}, 6);
  REQUIRE_FALSE(analyze_topology(holed).closed());
  const auto parts = open_part_level_sets(holed, 2.0);
  REQUIRE(parts);
  const SdfGrid fine = winding_level_set(holed, 0.5);
  const SdfGrid whole = parts->around({}, 0.5, 0);
  CHECK(whole.voxel_size() == Approx(0.5));
  CHECK(whole.volume() == Approx(fine.volume()).epsilon(0.01));
  // Away from the hole the sheet is the surface: distances to it, not the coarse grid's.
  std::mt19937 rng(3);
  std::normal_distribution<double> g;
  int near = 0, exact = 0;
  for (int i = 0; i < 4000; ++i) {
    const Vec3 dir = normalized(Vec3(g(rng), g(rng), g(rng)));
    if (dir.z > 0.5) continue;  // the hole and its cap
    const double d = 0.9 * (std::uniform_real_distribution<double>(-1, 1)(rng));
    ++near;
    exact += std::abs(whole.sample(dir * (r + d)) - d) < 0.06;
  }
  REQUIRE(near > 2000);
  CHECK(exact > 0.97 * near);
  // Half of it remeshes closed, one shell.
  const std::vector<HalfSpace> keep{HalfSpace{Plane{{1, 0, 0}, 1.3}, 1}};
  const MeshTopology t =
      analyze_topology(sdf_to_mesh(clip_by_planes(parts->around(keep, 0.5, 0), keep), {}));
  CHECK(t.closed_manifold_oriented());
  CHECK(t.shells == 1);
}

TEST_CASE("part level sets: overlapping open scans rebuilt finely leave no void between them",
          "[vdb_ops][part_level_set]") {
  // Six open patches of a sphere, overlapping at their rims a little off each other (merged
  // range scans). Signed by the nearest sheet, the gap between two of them would be outside:
  // a void shell inside the part. Where sheets overlap the model grid's values stay.
  const double r = 20;
  const TriangleMesh scans = test::overlapping_scans(r, 0.15);
  const auto parts = open_part_level_sets(scans, 1.0);
  REQUIRE(parts);
  const TriangleMesh m = sdf_to_mesh(parts->around({}, 0.25, 0), {});
  const MeshTopology t = analyze_topology(m);
  CHECK(t.closed_manifold_oriented());
  CHECK(t.shells == 1);
  CHECK(t.signed_volume == Approx(4.0 / 3.0 * M_PI * std::pow(r + 0.4, 3)).epsilon(0.03));
}

TEST_CASE("part level sets: an open sheet's rim rebuilt finely takes the winding number's side",
          "[vdb_ops][part_level_set]") {
  // Beside a hole's rim the sheet has no side to sign by; the coarse grid's side there is
  // rounded to its 2 mm voxel. The rebuilt part should agree with one fine grid of the model.
  const double r = 20;
  const Vec3 pole{0, 0, r};
  const TriangleMesh holed = test::punch_hole(test::icosphere(r, 5), pole, 6);
  const auto parts = open_part_level_sets(holed, 2.0);
  REQUIRE(parts);
  const SdfGrid fine = winding_level_set(holed, 0.5);
  const SdfGrid coarse = winding_level_set(holed, 2.0);
  const SdfGrid rebuilt = parts->around({}, 0.5, 0);
  const double theta = 2 * std::asin(6 / (2 * r));  // the rim's polar angle
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> unit(-1, 1);
  int tested = 0, rebuilt_agrees = 0, coarse_agrees = 0;
  for (int i = 0; i < 6000; ++i) {
    const double phi = M_PI * unit(rng);
    const Vec3 rim(r * std::sin(theta) * std::cos(phi), r * std::sin(theta) * std::sin(phi),
                   r * std::cos(theta));
    const Vec3 p = rim + Vec3(unit(rng), unit(rng), unit(rng)) * 1.5;
    const double truth = fine.sample(p);
    // Near the surface, where the sides are told apart (on it there is no side to compare).
    if (std::abs(truth) < 0.1 || std::abs(truth) > 1.0) continue;
    ++tested;
    rebuilt_agrees += (rebuilt.sample(p) < 0) == (truth < 0);
    coarse_agrees += (coarse.sample(p) < 0) == (truth < 0);
  }
  REQUIRE(tested > 3000);
  INFO(rebuilt_agrees << " (rebuilt) and " << coarse_agrees << " (coarse) of " << tested);
  // (98.0 % with exact band distances in both grids; 98.7 % when meshToVolume's, which run up
  // to 0.3 mm long out in the band, made the fine one, and the model grid's signs 97.1 % then.)
  CHECK(rebuilt_agrees > 0.975 * tested);
  CHECK(rebuilt_agrees > coarse_agrees);
}
