#include <catch2/catch.hpp>

#include "test_common.h"
#include "vdb_ops/mesh_to_sdf.h"
#include "vdb_ops/sdf_from_function.h"
#include "vdb_ops/sdf_to_mesh.h"

using namespace vdbops;

namespace {

SdfGrid to_sdf(const TriangleMesh& m, double h, bool winding) {
  MeshToSdfParams p;
  p.voxel_size = h;
  p.winding_number_sign = winding;
  return mesh_to_sdf(m, p);
}

/// Signed by the winding number, with an interior band of @p band mm.
SdfGrid winding_sdf(const TriangleMesh& m, double h, double band) {
  MeshToSdfParams p;
  p.voxel_size = h;
  p.winding_number_sign = true;
  p.interior_band_mm = band;
  return mesh_to_sdf(m, p);
}

void require_closed_output(const SdfGrid& sdf, const std::string& name) {
  const TriangleMesh out = sdf_to_mesh(sdf);
  test::maybe_export(name, out);
  const MeshTopology t = analyze_topology(out);
  INFO(name << ": boundary " << t.boundary_edges << " non-manifold " << t.nonmanifold_edges
            << " inconsistent " << t.inconsistent_edges << " pinched " << t.nonmanifold_vertices
            << " degenerate " << t.degenerate_faces);
  CHECK(t.closed_manifold_oriented());
  CHECK(t.signed_volume > 0);
  CHECK(t.signed_volume == Approx(sdf.volume()).epsilon(0.01));
}

constexpr double kPi = M_PI;

}  // namespace

TEST_CASE("mesh_to_sdf: analytic shapes, volume and area within 1%", "[vdb_ops]") {
  const bool winding = GENERATE(false, true);
  INFO("winding-number sign: " << winding);
  SECTION("sphere r = 20") {
    const double r = 20;
    const SdfGrid sdf = to_sdf(test::icosphere(r, 5), 0.5, winding);
    CHECK(sdf.volume() == Approx(4.0 / 3.0 * kPi * r * r * r).epsilon(0.01));
    CHECK(sdf.area() == Approx(4 * kPi * r * r).epsilon(0.01));
    CHECK(sdf.sample({0, 0, 20.5}) == Approx(0.5).margin(0.1));
    CHECK(sdf.sample({0, 19, 0}) == Approx(-1.0).margin(0.1));
  }
  SECTION("box 40 x 30 x 20") {
    // Sharp edges: the smeared-delta area measure rounds them off, the remeshed surface keeps
    // them to within a voxel.
    const SdfGrid sdf = to_sdf(test::box_mesh({-20, -15, -10}, {20, 15, 10}), 0.25, winding);
    const double area = 2.0 * (40 * 30 + 40 * 20 + 30 * 20);
    CHECK(sdf.volume() == Approx(40.0 * 30 * 20).epsilon(0.01));
    CHECK(sdf.area() == Approx(area).epsilon(0.03));
    // The winding-number path redistances through one more surface extraction, which rounds
    // the edges once more.
    CHECK(surface_area(sdf_to_mesh(sdf)) == Approx(area).epsilon(winding ? 0.025 : 0.01));
  }
  SECTION("torus R = 20, r = 6") {
    const double R = 20, r = 6;
    const SdfGrid sdf = to_sdf(test::torus_mesh(R, r, 192, 96), 0.4, winding);
    CHECK(sdf.volume() == Approx(2 * kPi * kPi * R * r * r).epsilon(0.01));
    CHECK(sdf.area() == Approx(4 * kPi * kPi * R * r).epsilon(0.01));
  }
}

TEST_CASE("sdf_from_function: analytic sphere", "[vdb_ops]") {
  Box3 b;
  b.add({-12, -12, -12});
  b.add({12, 12, 12});
  const SdfGrid sdf = sdf_from_function([](const Vec3& p) { return norm(p) - 10.0; }, b, 0.25);
  CHECK(sdf.volume() == Approx(4.0 / 3.0 * kPi * 1000).epsilon(0.01));
  CHECK(sdf.area() == Approx(4 * kPi * 100).epsilon(0.01));
}

TEST_CASE("mesh_to_sdf: broken inputs keep the intact volume within 2%", "[vdb_ops]") {
  const double r = 20, h = 0.5;
  const TriangleMesh sphere = test::icosphere(r, 4);
  const double intact = to_sdf(sphere, h, false).volume();
  auto check = [&](const TriangleMesh& broken, const std::string& name, double expected) {
    const MeshTopology t = analyze_topology(broken);
    const SdfGrid sdf = to_sdf(broken, h, !t.closed());
    INFO(name);
    CHECK(sdf.volume() == Approx(expected).epsilon(0.02));
    require_closed_output(sdf, name);
  };
  SECTION("sphere with a missing cap closes to a full ball") {
    check(test::punch_hole(sphere, {0, 0, r}, 10), "missing_cap", intact);
  }
  SECTION("several holes") {
    TriangleMesh m = test::punch_hole(sphere, {r, 0, 0}, 6);
    m = test::punch_hole(m, {0, -r, 0}, 9);
    m = test::punch_hole(m, {0, 0, -r}, 4);
    check(m, "holes", intact);
  }
  SECTION("30% of faces flipped") {
    check(test::flip_random_faces(sphere, 0.3, 5), "flipped", intact);
  }
  SECTION("flipped faces and a hole") {
    check(test::punch_hole(test::flip_random_faces(sphere, 0.2, 9), {0, r, 0}, 8), "flipped_hole",
          intact);
  }
  SECTION("10% of faces duplicated") {
    check(test::duplicate_random_faces(sphere, 0.1, 2), "duplicated", intact);
  }
  SECTION("inverted sphere (all faces inward)") {
    check(test::flip_random_faces(sphere, 1.0, 1), "inverted", intact);
  }
  SECTION("second overlapping shell, one of them open") {
    TriangleMesh m = test::punch_hole(sphere, {-r, 0, 0}, 5);
    const double d = 15;
    append(m, test::icosphere(r, 4, {d, 0, 0}));
    const double single = 4.0 / 3.0 * kPi * r * r * r;
    const double lens = kPi * (4 * r + d) * (2 * r - d) * (2 * r - d) / 12.0;
    check(m, "overlapping", (2 * single - lens) * intact / single);
  }
  SECTION("unwelded soup, through the winding-number path") {
    const SdfGrid sdf = to_sdf(test::unweld(test::punch_hole(sphere, {0, 0, r}, 6)), h, true);
    CHECK(sdf.volume() == Approx(intact).epsilon(0.02));
    require_closed_output(sdf, "soup");
  }
}

TEST_CASE("mesh_to_sdf: overlapping open range scans keep the solid they wrap", "[vdb_ops]") {
  // Like merged range scans: six open patches, each the part of a sphere seen from one axis
  // direction, overlapping at their rims and a little off each other (scanner noise).
  const double r = 20, h = 0.5;
  const TriangleMesh scans = test::overlapping_scans(r, 0.05);
  REQUIRE_FALSE(analyze_topology(scans).closed());
  const SdfGrid sdf = winding_sdf(scans, h, 6);
  const double ball = 4.0 / 3.0 * kPi * std::pow(r + 0.15, 3);
  CHECK(sdf.volume() == Approx(ball).epsilon(0.03));
  CHECK(sdf.sample({0, 0, 0}) < 0);
  CHECK(sdf.sample({0, 0, 15}) == Approx(-5.0).margin(0.4));  // true distance inside
  CHECK(sdf.sample({0, 0, 40}) > 0);
  require_closed_output(sdf, "range_scans");
}

TEST_CASE("mesh_to_sdf: a sheet inside an open solid leaves its distances deep", "[vdb_ops]") {
  // A sphere with a hole in it and a loose square sheet through its middle (a scan's stray
  // patch): the sheet is no part of the surface, so the distances beside it are to the sphere
  // (deeper than the band), not to the sheet.
  const double r = 20, h = 0.5;
  TriangleMesh m = test::punch_hole(test::icosphere(r, 4), {0, 0, r}, 6);
  const size_t v = m.vertices.size();
  for (const Vec3& c : {Vec3{-8, -8, 0}, Vec3{8, -8, 0}, Vec3{8, 8, 0}, Vec3{-8, 8, 0}})
    m.vertices.push_back(c);
  m.triangles.push_back({uint32_t(v), uint32_t(v + 1), uint32_t(v + 2)});
  m.triangles.push_back({uint32_t(v), uint32_t(v + 2), uint32_t(v + 3)});
  REQUIRE_FALSE(analyze_topology(m).closed());
  const SdfGrid sdf = winding_sdf(m, h, 6);
  CHECK(sdf.sample({0, 0, 0.3}) < -5.5);
  CHECK(sdf.sample({2, -3, -0.3}) < -5.5);
  CHECK(sdf.volume() == Approx(4.0 / 3.0 * kPi * r * r * r).epsilon(0.03));
  require_closed_output(sdf, "sphere_with_sheet");
}

TEST_CASE("mesh_to_sdf: interior band reaches the requested depth", "[vdb_ops]") {
  MeshToSdfParams p;
  p.voxel_size = 0.5;
  p.interior_band_mm = 6;
  const SdfGrid sdf = mesh_to_sdf(test::icosphere(20, 4), p);
  CHECK(sdf.interior_band() >= 6.0);
  CHECK(sdf.sample({0, 0, 15}) == Approx(-5.0).margin(0.2));
}

TEST_CASE("mesh_to_sdf: rejects bad parameters", "[vdb_ops]") {
  MeshToSdfParams p;
  p.voxel_size = 0;
  CHECK_THROWS_AS(mesh_to_sdf(test::icosphere(1, 1), p), std::invalid_argument);
  p.voxel_size = 1;
  CHECK_THROWS_AS(mesh_to_sdf(TriangleMesh{}, p), std::invalid_argument);
}

TEST_CASE("mesh_to_sdf: an open sheet's crossings left without distances get the local remesh",
          "[vdb_ops]") {
  // A wavy height field, open all round (a terrain, a single range scan): along its rim the
  // triangles leave crossings without distances; the crossing's remesh fills in there only,
  // and the level set still meshes closed, with its surface on the sheet.
  const int n = 60;
  const auto height = [](double x, double y) { return 3 * std::sin(x * 0.3) * std::cos(y * 0.2); };
  TriangleMesh sheet;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j) sheet.vertices.push_back({i - 30.0, j - 30.0, height(i, j)});
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const uint32_t a = uint32_t(i * (n + 1) + j);
      sheet.triangles.push_back({a, a + n + 1, a + 1});
      sheet.triangles.push_back({a + 1, a + n + 1, a + n + 2});
    }
  MeshToSdfParams p;
  p.voxel_size = 0.5;
  p.winding_number_sign = true;
  MeshToSdfStats stats;
  TriangleMesh surface;
  const SdfGrid sdf = mesh_to_sdf(sheet, p, &stats, &surface);
  CHECK(stats.redistanced_to == "triangles + remesh");
  // The surface the distances were taken to: the sheet, the caps and the filled-in quads, each
  // face once (a cap near a filled leaf is among both).
  CHECK(surface.triangles.size() > sheet.triangles.size() / 2);
  CHECK(analyze_topology(surface).duplicate_faces == 0);
  REQUIRE(sdf.volume() > 0);
  for (const Vec3& q : {Vec3{-10, 5, 0}, Vec3{4, -12, 0}, Vec3{12, 12, 0}})
    CHECK(std::abs(sdf.sample({q.x, q.y, height(q.x + 30, q.y + 30)})) < 0.5);
  // (A solid this thin is a few voxels through: its voxel volume is no check on the mesh's.)
  const MeshTopology t = analyze_topology(sdf_to_mesh(sdf));
  CHECK(t.closed_manifold_oriented());
  CHECK(t.signed_volume > 0);
}
