#include <catch2/catch.hpp>

#include <cmath>

#include "src/errors.h"
#include "src/input/printer.h"
#include "src/input/resolution.h"

using namespace chopper;

TEST_CASE("printer: parse sizes and reject impossible ones", "[core]") {
  const PrinterBox p = parse_printer("250x210x200");
  CHECK(p.size.x == 250);
  CHECK(p.size.z == 200);
  CHECK_THROWS_AS(parse_printer("0x10x10"), InputError);
  CHECK_THROWS_AS(parse_printer("-5x10x10"), InputError);
  CHECK_THROWS_AS(parse_printer("10x10"), InputError);
  CHECK_THROWS_AS(parse_printer("axbxc"), InputError);
  CHECK_THROWS_AS(parse_printer("nanx1x1"), InputError);
}

TEST_CASE("printer: fit with and without rotation, tiling count", "[core]") {
  const PrinterBox p = parse_printer("100x50x30");
  CHECK(fits_printer({30, 100, 50}, p, true));
  CHECK_FALSE(fits_printer({30, 100, 50}, p, false));
  // A bar longer than the printer lies across the bed's diagonal, as far as it reaches.
  CHECK(fits_printer({101, 10, 10}, p, true));
  CHECK_FALSE(fits_printer({101, 10, 10}, p, false));
  CHECK_FALSE(fits_printer({120, 10, 10}, p, true));
  CHECK(rectangle_fits_rotated(140, 1, 100, 100));  // the diagonal is 141.4
  CHECK_FALSE(rectangle_fits_rotated(142, 1, 100, 100));
  CHECK_FALSE(rectangle_fits_rotated(101, 60, 100, 100));
  CHECK(tiling_count({100, 50, 30}, p, true) == 1);
  CHECK(tiling_count({201, 50, 30}, p, false) == 3);
  CHECK(tiling_count({30, 50, 200}, p, true) == 2);  // 200 along x: two printer lengths
}

TEST_CASE("printer: a turned rectangle's early no agrees with the sweep", "[core]") {
  // Carver's condition rejects before the half-degree sweep: it must never reject a rectangle
  // the sweep fits (the answers stay the sweep's).
  auto sweep = [](double a, double b, double A, double B) {
    for (int step = 0; step <= 180; ++step) {
      const double c = std::cos(step * M_PI / 360.0), s = std::sin(step * M_PI / 360.0);
      if (a * c + b * s <= A && a * s + b * c <= B) return true;
    }
    return false;
  };
  uint32_t seed = 12345;
  auto uniform = [&](double lo, double hi) {
    seed = seed * 1664525u + 1013904223u;
    return lo + (hi - lo) * double(seed >> 8) / double(1u << 24);
  };
  int fits = 0;
  for (int k = 0; k < 20000; ++k) {
    const double A = uniform(50, 300), B = uniform(50, 300);
    const double a = uniform(10, 400), b = uniform(1, 150);
    const bool expected = sweep(a, b, A, B);
    fits += expected;
    if (rectangle_fits_rotated(a, b, A, B) != expected)
      FAIL(a << " x " << b << " in " << A << " x " << B);
  }
  CHECK(fits > 2000);  // both answers were asked often
  CHECK(fits < 18000);
}

TEST_CASE("units and the voxel size rule", "[core]") {
  CHECK(unit_scale("in") == 25.4);
  CHECK_THROWS_AS(unit_scale("furlong"), InputError);
  vdbops::Box3 box;
  box.add({0, 0, 0});
  box.add({400, 100, 100});
  ResolutionParams rp;
  rp.max_memory_bytes = 8e9;
  CHECK(choose_resolution(box, 1e5, rp).voxel_size == Approx(1.0));
  // A 120 mm printer: 150 voxels across it.
  rp.min_printer_side = 120;
  CHECK(choose_resolution(box, 1e5, rp).voxel_size == Approx(0.8));
  rp.min_printer_side = 0;
  box.hi = {40, 10, 10};
  CHECK(choose_resolution(box, 1e3, rp).voxel_size == Approx(0.3));
  // A tight budget enlarges the automatic voxel; a requested voxel that does not fit is refused
  // with the size that would.
  rp.max_memory_bytes = 1e6;
  CHECK(choose_resolution(box, 1e5, rp).estimated_bytes <= 1e6);
  rp.requested_voxel = 0.01;
  CHECK_THROWS_WITH(choose_resolution(box, 1e5, rp), Catch::Contains("would fit"));
}

#include "src/kit/print_estimate.h"

TEST_CASE("print estimate: a 20 mm cube by hand", "[core]") {
  // Volume 8000, area 2400: shells 2880 mm³, infill 15 % of 5120 = 768, deposited 3648 mm³.
  const PrintEstimate e = estimate_print(8000, 2400, 20, 1.24);
  CHECK(e.deposited_cm3 == Approx(3.648));
  CHECK(e.grams == Approx(3.648 * 1.24));
  CHECK(e.filament_m == Approx(3648 / (M_PI * 0.875 * 0.875) / 1000));
  CHECK(e.hours == Approx((3648 / 8.0 + 100 * 2.0) / 3600));
  // A thin part is all shell.
  CHECK(estimate_print(100, 1000, 1, 1).deposited_cm3 == Approx(0.1));
}

#include "src/parts/print_placement.h"
#include "vdb_ops/triangle_mesh.h"

TEST_CASE("placement: a part the fit test fits tilted is placed tilted", "[core]") {
  // 244 × 244 × 50 on a 250 × 210 × 210 printer: no axis order fits, nor any turn about the
  // vertical, but with 244 along x the 244 × 50 side fits the 210 × 210 y-z square at 45°.
  const PrinterBox p = parse_printer("250x210x210");
  const vdbops::Vec3 extent(244, 244, 50);
  REQUIRE(fits_printer(extent, p, true));
  const vdbops::TriangleMesh box = vdbops::box_mesh({0, 0, 0}, extent);
  const Placement placed = place_for_print(box, {}, {}, p, true);
  CHECK(placed.fits);
  CHECK(placed.print_size.x <= 250);
  CHECK(placed.print_size.y <= 210);
  CHECK(placed.print_size.z <= 210);
}

#include <tbb/task_arena.h>

#include "src/input/grid_plan.h"
#include "test_common.h"
#include "vdb_ops/mesh_topology.h"

TEST_CASE("grid plan: part grids, and the memory guard counts the largest part", "[core]") {
  // A 1 m closed sphere on a 150 mm printer: a coarse model-wide grid and a grid per part.
  LoadedModel closed;
  closed.mesh = test::icosphere(500, 5);
  closed.topology = vdbops::analyze_topology(closed.mesh);
  closed.box = vdbops::bounds(closed.mesh);
  ResolutionParams rp;
  rp.min_printer_side = 150;
  rp.printer_diagonal = std::sqrt(3.0) * 150;
  rp.max_memory_bytes = 8e9;
  GridPlan g = plan_grids(closed, rp, 0, 0);
  CHECK(g.resolution.voxel_size == Approx(1.0));
  CHECK(g.part_grids);
  CHECK(g.model_voxel == Approx(2.5));
  // Its largest part holds a fraction of the surface: a box of the printer's diagonal.
  const double area = vdbops::surface_area(closed.mesh);
  const double part = largest_area_within(closed.mesh, rp.printer_diagonal);
  CHECK(part < 0.35 * area);
  CHECK(part > 0.02 * area);
  CHECK(largest_area_within(closed.mesh, 0) == Approx(area));

  // The same sphere open (a cap cut off): at the automatic voxel, one model-wide grid...
  LoadedModel open = closed;
  open.mesh = test::punch_hole(closed.mesh, {0, 0, 500}, 100);
  open.topology = vdbops::analyze_topology(open.mesh);
  REQUIRE_FALSE(open.topology.closed());
  rp.requested_voxel = 1.0;
  g = plan_grids(open, rp, 0, 0);
  CHECK_FALSE(g.part_grids);
  CHECK(g.model_voxel == Approx(1.0));
  CHECK(g.warning.empty());
  // ...at a finer --voxel-size, a grid per part beside a model grid at the automatic voxel...
  rp.requested_voxel = 0.5;
  g = plan_grids(open, rp, 0, 0);
  CHECK(g.part_grids);
  CHECK(g.resolution.voxel_size == Approx(0.5));
  CHECK(g.model_voxel == Approx(1.0));
  CHECK_THAT(g.warning, Catch::Contains("rebuilt one at a time from the surface of a 1 mm"));
  // ...and under a budget that grid does not fit beside the parts (the coarse grid, one part's
  // grid per worker, two here, and the input's winding number), the finest model grid that does.
  const double open_area = vdbops::surface_area(open.mesh);
  const double model_wide = model_wide_estimate(open_area, rp)(0.5);
  const double parts =
      2 * model_wide_estimate(largest_area_within(open.mesh, rp.printer_diagonal), rp)(0.5) +
      125.0 * double(open.mesh.triangles.size());
  const double parts_at_once = model_wide_estimate(open_area, rp)(2.5) + parts;
  REQUIRE(parts_at_once < 0.8 * model_wide);
  tbb::task_arena two(2);
  rp.max_memory_bytes = model_wide_estimate(open_area, rp)(1.6) + parts;
  two.execute([&] { g = plan_grids(open, rp, 0, 0); });
  CHECK(g.part_grids);
  CHECK(g.resolution.voxel_size == Approx(0.5));
  CHECK(g.model_voxel > 1.0);
  CHECK(g.model_voxel < 2.5);
  CHECK(model_wide_estimate(open_area, rp)(g.model_voxel) + parts <= rp.max_memory_bytes);
  CHECK(model_wide_estimate(open_area, rp)(g.model_voxel / 1.1) + parts > rp.max_memory_bytes);
  CHECK(g.resolution.estimated_bytes <= rp.max_memory_bytes);
  CHECK_THAT(g.warning, Catch::Contains("over the --max-memory budget"));
  // An automatic voxel is enlarged instead (the parts would keep the coarse grid's surface).
  rp.requested_voxel = 0;
  const double budget = rp.max_memory_bytes;
  rp.max_memory_bytes = 0.5 * model_wide_estimate(open_area, rp)(1.0);
  two.execute([&] { g = plan_grids(open, rp, 0, 0); });
  CHECK_FALSE(g.part_grids);
  CHECK(g.resolution.voxel_size > 1.3);
  CHECK(g.warning.empty());
  rp.requested_voxel = 0.5;
  rp.max_memory_bytes = budget;
  // Below what even the parts need the voxel is refused, with the one that would fit.
  rp.max_memory_bytes = 0.9 * parts_at_once;
  two.execute([&] { CHECK_THROWS_WITH(plan_grids(open, rp, 0, 0), Catch::Contains("would fit")); });
}
