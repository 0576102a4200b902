#include <catch2/catch.hpp>

#include <numeric>

#include "search_fixture.h"
#include "src/search/beam_search.h"
#include "src/search/candidate_normals.h"
#include "src/search/connector_feasibility.h"
#include "src/search/cut_evaluation.h"
#include "src/search/grid_partition.h"
#include "src/search/guillotine_partition.h"
#include "src/search/independent_search.h"
#include "src/search/obb.h"
#include "src/search/symmetry.h"
#include "test_common.h"
#include "vdb_ops/mesh_to_sdf.h"
#include "vdb_ops/sdf_sampling.h"

using namespace chopper;
using test::Fixture;
using vdbops::Vec3;

TEST_CASE("search: 129 candidate normals, one of each opposite pair", "[search]") {
  const auto n = octahedron_normals(3);
  CHECK(n.size() == 129);
  for (size_t i = 0; i < n.size(); ++i)
    for (size_t j = i + 1; j < n.size(); ++j) CHECK(vdbops::dot(n[i], n[j]) > -0.9999);
}

TEST_CASE("search: objectives by hand", "[search]") {
  // A 200 x 50 x 50 box, printer 100^3 after halving: Θ0 = 2, two parts of Θ 1.
  const std::vector<PartSummary> halves{{1, 250000, 0}, {1, 250000, 0}};
  CHECK(objective_part(halves, 2.0) == Approx(1.0));
  CHECK(objective_util(halves, 1e6) == Approx(0.75));
  CHECK(objective_seam({0.2}, halves, 2.0) == Approx(0.1));
  const std::vector<PartSummary> unfinished{{3, 1, 0.5}};
  CHECK(objective_seam({0.5}, unfinished, 2.0) == Approx((0.5 + 2 * 0.5) / 2.0));
  CHECK(objective_connector({0.0, 3.0, kInfeasible}) == kInfeasible);
}

TEST_CASE("search: minimum OBB of a rotated box", "[search]") {
  // Points of a 100 x 40 x 20 box rotated 30 degrees about z.
  std::vector<vdbops::Vec3f> pts;
  const double c = std::cos(M_PI / 6), s = std::sin(M_PI / 6);
  for (int i = 0; i <= 20; ++i)
    for (int j = 0; j <= 8; ++j)
      for (int k = 0; k <= 4; ++k) {
        const double x = i * 5.0, y = j * 5.0, z = k * 5.0;
        pts.emplace_back(float(c * x - s * y), float(s * x + c * y), float(z));
      }
  std::vector<uint32_t> all(pts.size());
  std::iota(all.begin(), all.end(), 0u);
  const OrientedBox b = minimum_obb(pts, all);
  Vec3 size = b.size();
  std::vector<double> e{size.x, size.y, size.z};
  std::sort(e.begin(), e.end());
  CHECK(e[0] == Approx(20).margin(0.5));
  CHECK(e[1] == Approx(40).margin(0.5));
  CHECK(e[2] == Approx(100).margin(0.5));
}

TEST_CASE("search: convex hull of a cloud keeps every hull vertex", "[search]") {
  // 720 points on a circle among 20,000 inside it (the interior filter must drop only the
  // latter): the hull is the regular 720-gon.
  const int n = 720;
  const double r = 50;
  std::vector<std::array<double, 2>> pts;
  for (int k = 0; k < n; ++k)
    pts.push_back({r * std::cos(2 * M_PI * k / n), r * std::sin(2 * M_PI * k / n)});
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  while (pts.size() < 20000 + size_t(n)) {
    const double x = u(rng), y = u(rng);
    if (x * x + y * y < 0.98) pts.push_back({r * x, r * y});
  }
  std::shuffle(pts.begin(), pts.end(), rng);
  double area = 0, perimeter = 0;
  convex_hull_2d(pts, area, perimeter);
  CHECK(area == Approx(0.5 * n * r * r * std::sin(2 * M_PI / n)).epsilon(1e-12));
  CHECK(perimeter == Approx(2 * n * r * std::sin(M_PI / n)).epsilon(1e-12));
  // A raster square with collinear edge points: the hull is the square.
  pts.clear();
  for (int i = 0; i <= 40; ++i)
    for (int j = 0; j <= 40; ++j) pts.push_back({i * 0.5, j * 0.5});
  convex_hull_2d(pts, area, perimeter);
  CHECK(area == Approx(400));
  CHECK(perimeter == Approx(80));
}

TEST_CASE("search: a box twice the printer is cut once, in the middle", "[search]") {
  Fixture f(test::box_mesh({0, 0, 0}, {180, 60, 60}), 2.0, "100x100x100");
  CHECK(f.ctx->theta0 == 2);
  const SearchResult r = beam_search(*f.ctx);
  REQUIRE(r.best.at_goal());
  for (const auto& c : r.best.cuts)
    UNSCOPED_INFO("cut n=(" << c.plane.normal.x << "," << c.plane.normal.y << ","
                            << c.plane.normal.z << ") d=" << c.plane.offset << " conn "
                            << c.connector);
  for (const auto& p : r.best.leaves)
    UNSCOPED_INFO("part " << p->id << " theta " << p->theta << " size " << p->obb.size().x << " "
                          << p->obb.size().y << " " << p->obb.size().z);
  REQUIRE(r.best.cuts.size() == 1);
  const auto& plane = r.best.cuts[0].plane;
  // Across the long axis near the middle (seam and utilization nearly tie between the straight
  // cut and slightly slanted ones).
  CHECK(std::abs(plane.normal.x) > 0.9);
  CHECK(std::abs(plane.signed_distance({90, 30, 30})) < 15);  // through the middle
  CHECK(r.best.terms.part == Approx(1.0));
  // Conservation over the samples.
  double v = 0;
  for (const auto& p : r.best.leaves) v += p->volume;
  CHECK(v == Approx(double(f.samples.interior.size()) * f.samples.voxel_volume));
}

TEST_CASE("search: a part's box ends at its axis cut faces and takes in its wedges' edges",
          "[search]") {
  const double h = 3;
  Fixture f(test::box_mesh({0, 0, 0}, {180, 60, 60}), h, "100x100x100");
  const BspTree root = root_tree(*f.ctx);
  const vdbops::Plane across{Vec3(1, 0, 0), 90.0};
  const BspTree halves =
      apply_cut(*f.ctx, root, *root.leaves[0], plane_candidate(*f.ctx, *root.leaves[0], across));
  const Part& left = *halves.leaves[0];  // n·x − d ≤ 0
  // Across the cut face: the plane itself (and its rounding allowance), not a voxel beyond the
  // last sample; across the model's surface a voxel of reach at most.
  CHECK(left.world_box.hi.x >= 90);
  CHECK(left.world_box.hi.x <= 90.02);
  CHECK(left.world_box.lo.x <= 0);
  CHECK(left.world_box.lo.x >= -h);
  CHECK(left.fits);  // 90 × 60 × 60 and its reach: fits the 100 mm printer
  // A slanted cut of the left half leaves a wedge x ≤ 90, x + z ≥ 120 whose edge (x = 90,
  // z = 30) is the part's lowest point; no sample need lie within a voxel of it.
  const vdbops::Plane slant{vdbops::normalized(Vec3(1, 0, 1)), 120 / std::sqrt(2.0)};
  const BspTree wedge = apply_cut(*f.ctx, halves, left, plane_candidate(*f.ctx, left, slant));
  const Part& top = *wedge.leaves.back();  // n·x − d > 0
  CHECK(top.world_box.lo.z <= 30);
  CHECK(top.world_box.lo.z >= 30 - h);
  CHECK(top.world_box.hi.x <= 90.02);
}

TEST_CASE("search: grid partitions cut a bar into printer-long pieces", "[search]") {
  Fixture f(test::box_mesh({0, 0, 0}, {350, 60, 60}), 2.0, "100x100x100");
  CHECK(f.ctx->theta0 == 4);
  const std::vector<BspTree> grids = grid_partitions(*f.ctx, root_tree(*f.ctx));
  REQUIRE_FALSE(grids.empty());
  for (const BspTree& g : grids) {
    REQUIRE(g.at_goal());
    CHECK(g.leaves.size() == 4);
    double v = 0;
    for (const auto& p : g.leaves) {
      CHECK(p->world_box.size().x <= 100);
      v += p->volume;
    }
    CHECK(v == Approx(double(f.samples.interior.size()) * f.samples.voxel_volume));
  }
  // They compete with the beam: the chosen tree is never worse than the best grid partition.
  const SearchResult r = beam_search(*f.ctx);
  REQUIRE(r.best.at_goal());
  CHECK(r.grid_parts == 4);
  for (const BspTree& g : grids) CHECK(r.best.score <= g.score);
}

TEST_CASE("search: guillotine partitions place every row on its own", "[search]") {
  // Two bars of 180 mm side by side, the second shifted 50 mm along x: slabs across x from
  // either end hold pieces of both bars, so the grid takes five parts; a row per bar takes two
  // cells each.
  vdbops::TriangleMesh m = test::box_mesh({0, 0, 0}, {180, 90, 90});
  vdbops::append(m, test::box_mesh({50, 100, 0}, {230, 190, 90}));
  Fixture f(m, 2.5, "100x100x100");
  const std::vector<BspTree> trees = guillotine_partitions(*f.ctx, root_tree(*f.ctx));
  REQUIRE_FALSE(trees.empty());
  size_t grid_best = SIZE_MAX;
  for (const BspTree& g : grid_partitions(*f.ctx, root_tree(*f.ctx)))
    if (g.at_goal()) grid_best = std::min(grid_best, g.leaves.size());
  for (const BspTree& t : trees) {
    REQUIRE(t.at_goal());
    CHECK(t.guillotine);
    CHECK(t.leaves.size() == 4);
    CHECK(t.leaves.size() < grid_best);
    double v = 0;
    for (const auto& p : t.leaves) {
      CHECK(fits_printer(p->world_box.size(), f.ctx->params.printer, false));
      v += p->volume;
    }
    CHECK(v == Approx(double(f.samples.interior.size()) * f.samples.voxel_volume));
    // Every cut is across a world axis.
    for (const Cut& c : t.cuts)
      CHECK(std::max({std::abs(c.plane.normal.x), std::abs(c.plane.normal.y),
                      std::abs(c.plane.normal.z)}) == 1.0);
  }
  // They join the search's final trees (on a model this small only when asked): the chosen
  // one is never worse.
  f.ctx->params.guillotine_theta = 0;
  const SearchResult r = beam_search(*f.ctx);
  REQUIRE(r.best.at_goal());
  CHECK(r.guillotine_parts == 4);
  CHECK(r.best.score <= trees.front().score);
}

TEST_CASE("search: guillotine cuts share the slack, no cap is left at the end", "[search]") {
  // A bar 205 mm long on a 100 mm printer takes three pieces; cut one printer side from its end
  // it leaves a 5 mm cap that no connector holds. The best of the guillotine trees shares the
  // slack (a row's cells between the greedy from either end).
  Fixture f(test::box_mesh({0, 0, 0}, {205, 60, 60}), 2.5, "100x100x100");
  const std::vector<BspTree> trees = guillotine_partitions(*f.ctx, root_tree(*f.ctx));
  REQUIRE_FALSE(trees.empty());
  const BspTree& t = *std::min_element(trees.begin(), trees.end(), better_tree);
  REQUIRE(t.at_goal());
  REQUIRE(t.leaves.size() == 3);
  for (const auto& p : t.leaves) CHECK(p->world_box.size().x >= 50);
  CHECK(t.terms.connector == 0);
}

TEST_CASE("search: trees that cannot beat the best grid partition are not grown", "[search]") {
  // Two thin boards side by side, each as long as three printers: any tiling in three layers
  // works, the beam wanders through diagonal cuts. Bounding the beam by the best grid tree's
  // score gives here the same best tree as growing every tree to the goal, in fewer steps.
  vdbops::TriangleMesh m = test::box_mesh({0, 0, 0}, {290, 90, 8});
  vdbops::append(m, test::box_mesh({0, 0, 40}, {290, 90, 48}));
  Fixture f(m, 2.0, "100x100x100");
  const SearchResult bounded = beam_search(*f.ctx);
  f.ctx->params.bound_by_grid = false;
  const SearchResult full = beam_search(*f.ctx);
  REQUIRE(full.best.at_goal());
  CHECK(bounded.stats.trees_bounded > 0);
  CHECK(full.stats.trees_bounded == 0);
  CHECK(bounded.stats.steps < full.stats.steps);
  CHECK(bounded.best.score == full.best.score);
  CHECK(bounded.best.leaves.size() == full.best.leaves.size());
  CHECK(bounded.best.grid == full.best.grid);
}

TEST_CASE("search: fragility forbids a cut just under a flat top", "[search]") {
  Fixture f(test::box_mesh({0, 0, 0}, {60, 60, 60}), 1.0, "200x200x200");
  const BspTree root = root_tree(*f.ctx);
  const auto cands = enumerate_cuts(*f.ctx, root, *root.leaves[0]);
  bool saw_fragile = false, saw_sound = false;
  for (const auto& c : cands) {
    if (c.plane.normal.z < 0.999) continue;
    const double gap = std::min(c.plane.offset, 60 - c.plane.offset);  // to the nearer face
    if (gap < 8) {
      CHECK(c.fragile);
      saw_fragile = true;
    }
    if (gap > 10) {
      CHECK_FALSE(c.fragile);
      saw_sound = true;
    }
  }
  CHECK(saw_fragile);
  CHECK(saw_sound);
}

TEST_CASE("search: fragility rays cast once give the candidates cast on demand", "[search]") {
  // A block with a thin fin on top: near-parallel faces, some rays short, some long.
  vdbops::TriangleMesh m = test::box_mesh({0, 0, 0}, {60, 60, 30});
  vdbops::append(m, test::box_mesh({0, 28, 30}, {60, 32, 70}));
  Fixture f(m, 1.0, "200x200x200");
  const BspTree root = root_tree(*f.ctx);
  const Part& part = *root.leaves[0];
  REQUIRE(f.ctx->fragility_rays);
  const std::vector<CutCandidate> cast = part_cuts(*f.ctx, part);
  // Every stored ray is what fragility_run gives, and only normals within T_n have one.
  const std::vector<Vec3> normals = octahedron_normals(3);
  const auto& S = f.samples.surface;
  size_t rays = 0, short_rays = 0;
  for (uint32_t i = 0; i < S.points.size(); i += 7)
    for (size_t k = 0; k < normals.size(); ++k) {
      const double c = vdbops::dot(S.normals[i].d(), normals[k]);
      const auto r = f.ctx->fragility_rays->run(i, int(k));
      REQUIRE(r.has_value() == (std::abs(c) > f.ctx->params.fragility_tn));
      if (!r) continue;
      CHECK(*r == fragility_run(f.grid, S.points[i].d(), normals[k] * (c > 0 ? -1.0 : 1.0),
                                f.ctx->params.fragility_tau));
      ++rays;
      short_rays += *r < 5;  // across the 4 mm fin
    }
  CHECK(rays > 100);
  CHECK(short_rays > 10);
  f.ctx->fragility_rays.reset();
  const std::vector<CutCandidate> on_demand = part_cuts(*f.ctx, part);
  REQUIRE(on_demand.size() == cast.size());
  size_t fragile = 0;
  for (size_t k = 0; k < cast.size(); ++k) {
    CHECK(cast[k].fragile == on_demand[k].fragile);
    fragile += cast[k].fragile;
  }
  CHECK(fragile > 0);
}

TEST_CASE("search: connector feasibility of a cross-section", "[search]") {
  // A dumbbell: two 40 mm blocks joined by a 4 mm rod. A cut through a block is feasible;
  // through the rod no connector fits: a 16 mm² sliver is glued at a price, a larger section
  // without room makes the cut infeasible.
  vdbops::TriangleMesh m = test::box_mesh({0, 0, 0}, {40, 40, 40});
  vdbops::append(m, test::box_mesh({40, 18, 18}, {80, 22, 22}));
  vdbops::append(m, test::box_mesh({80, 0, 0}, {120, 40, 40}));
  Fixture f(m, 1.0, "200x200x200");
  const BspTree root = root_tree(*f.ctx);
  const Part& part = *root.leaves[0];
  const auto block = connector_feasibility(*f.ctx, part, vdbops::Plane{{1, 0, 0}, 20});
  CHECK(block.components == 1);
  CHECK(block.area == Approx(1600).epsilon(0.08));
  CHECK(block.value < kInfeasible);
  const auto rod = connector_feasibility(*f.ctx, part, vdbops::Plane{{1, 0, 0}, 60});
  CHECK(rod.components == 1);
  CHECK(rod.area < f.ctx->params.glue_area);
  CHECK(rod.value == f.ctx->params.glued_penalty);
  f.ctx->params.glue_area = 0.5 * rod.area;
  CHECK(connector_feasibility(*f.ctx, part, vdbops::Plane{{1, 0, 0}, 60}).value == kInfeasible);
}

TEST_CASE("search: a sliver beside a good section costs the glue penalty, not the tree",
          "[search]") {
  // A block with a 3 × 3 mm fin 4 mm beside it, joined to it beyond x = 30: the plane x = 20
  // crosses both apart; the block's section takes connectors, the fin's 9 mm² is glued.
  vdbops::TriangleMesh m = test::box_mesh({0, 0, 0}, {40, 40, 40});
  vdbops::append(m, test::box_mesh({0, 44, 10}, {40, 47, 13}));
  vdbops::append(m, test::box_mesh({30, 40, 10}, {40, 44, 13}));
  Fixture f(m, 1.0, "200x200x200");
  const BspTree root = root_tree(*f.ctx);
  const Part& part = *root.leaves[0];
  const vdbops::Plane plane{{1, 0, 0}, 20};
  const auto both = connector_feasibility(*f.ctx, part, plane);
  CHECK(both.components == 2);
  CHECK(both.value >= f.ctx->params.glued_penalty);
  CHECK(both.value < kInfeasible);
  // The cut scores as its worst: the block's own value or the glue penalty.
  Fixture g(test::box_mesh({0, 0, 0}, {40, 40, 40}), 1.0, "200x200x200");
  const BspTree block = root_tree(*g.ctx);
  const double alone = connector_feasibility(*g.ctx, *block.leaves[0], plane).value;
  CHECK(both.value == Approx(std::max(alone, f.ctx->params.glued_penalty)));
}

TEST_CASE("search: a section that ends only on cut faces is seen whole", "[search]") {
  // A solid 180 mm cube cut into a 3 x 3 column layout: the middle column's section at mid
  // height meets no model surface, only its four cut faces. It is a 60 x 60 mm square with
  // room for connectors, not an empty (infeasible) section.
  Fixture f(test::box_mesh({0, 0, 0}, {180, 180, 180}), 3.0, "100x100x100");
  BspTree t = root_tree(*f.ctx);
  for (const vdbops::Plane& p : {vdbops::Plane{{1, 0, 0}, 60}, vdbops::Plane{{1, 0, 0}, 120},
                                 vdbops::Plane{{0, 1, 0}, 60}, vdbops::Plane{{0, 1, 0}, 120}})
    t = with_fixed_cuts(*f.ctx, t, {p});
  const Part* middle = nullptr;
  for (const auto& leaf : t.leaves) {
    const Vec3 c = (leaf->world_box.lo + leaf->world_box.hi) * 0.5;
    if (std::abs(c.x - 90) < 5 && std::abs(c.y - 90) < 5) middle = leaf.get();
  }
  REQUIRE(middle);
  const vdbops::Plane across{{0, 0, 1}, 90};
  const SectionExtent e = section_extent(*f.ctx, *middle, across);
  REQUIRE_FALSE(e.empty());
  CHECK(e.u1 - e.u0 == Approx(60).margin(1));
  CHECK(e.v1 - e.v0 == Approx(60).margin(1));
  const auto c = connector_feasibility(*f.ctx, *middle, across);
  CHECK(c.components == 1);
  CHECK(c.area == Approx(3600).epsilon(0.1));
  CHECK(c.value < kInfeasible);
}

TEST_CASE("search: an even grid split leaves no sliver slab", "[search]") {
  // A bar 206 mm long on a 100 mm printer: cut a printer side from its end, the third slab is
  // 6 mm thin; split evenly, every slab is about 69 mm. Both variants are candidates.
  Fixture f(test::box_mesh({0, 0, 0}, {206, 60, 60}), 2.0, "100x100x100");
  const std::vector<BspTree> grids = grid_partitions(*f.ctx, root_tree(*f.ctx));
  double thinnest_even = 0, thinnest_any = 1e300;
  for (const BspTree& g : grids) {
    REQUIRE(g.at_goal());
    double thinnest = 1e300;
    for (const auto& p : g.leaves) thinnest = std::min(thinnest, p->world_box.size().x);
    thinnest_even = std::max(thinnest_even, thinnest);
    thinnest_any = std::min(thinnest_any, thinnest);
  }
  CHECK(thinnest_any < 15);   // the end-first grid's sliver
  CHECK(thinnest_even > 60);  // the even grid's slabs
  const SearchResult r = beam_search(*f.ctx);
  REQUIRE(r.best.at_goal());
  for (const auto& p : r.best.leaves) CHECK(p->world_box.size().x > 15);
}

TEST_CASE("search: a section too thin for the connector takes a smaller one", "[search]") {
  // A 10 mm rod between two blocks: no room for a connector of 6 mm footprint in it, room for
  // one of 3 mm. Feasible when the smaller size is on the list, as the placement would use it.
  vdbops::TriangleMesh m = test::box_mesh({0, 0, 0}, {40, 40, 40});
  vdbops::append(m, test::box_mesh({40, 15, 15}, {80, 25, 25}));
  vdbops::append(m, test::box_mesh({80, 0, 0}, {120, 40, 40}));
  Fixture f(m, 1.0, "200x200x200");
  const BspTree root = root_tree(*f.ctx);
  const Part& part = *root.leaves[0];
  const vdbops::Plane through_rod{{1, 0, 0}, 60}, through_block{{1, 0, 0}, 20};
  f.ctx->params.connector_sizes = {{6, 12}};
  CHECK(connector_feasibility(*f.ctx, part, through_rod).value == kInfeasible);
  const double block_alone = connector_feasibility(*f.ctx, part, through_block).value;
  f.ctx->params.connector_sizes = {{6, 12}, {3, 6}};
  const auto rod = connector_feasibility(*f.ctx, part, through_rod);
  CHECK(rod.components == 1);
  CHECK(rod.value < kInfeasible);
  // A section with room for the large one is scored with it, as before.
  CHECK(connector_feasibility(*f.ctx, part, through_block).value == block_alone);
}

TEST_CASE("search: the candidate pass finds each section's extent exactly", "[search]") {
  // The extent connector_feasibility starts from, found for every offset of a normal in one
  // pass: the same numbers as section_extent finds for each plane.
  vdbops::TriangleMesh m = test::box_mesh({0, 0, 0}, {120, 40, 40});
  vdbops::append(m, test::box_mesh({40, 10, 40}, {70, 30, 90}));
  Fixture f(m, 2.0, "100x100x100");
  const BspTree root = root_tree(*f.ctx);
  const Part& part = *root.leaves[0];
  const std::vector<CutCandidate> cands = part_cuts(*f.ctx, part);
  REQUIRE(cands.size() > 500);
  size_t mismatched = 0, empty = 0;
  for (const CutCandidate& c : cands) {
    REQUIRE(c.section);
    const SectionExtent e = section_extent(*f.ctx, part, c.plane);
    mismatched += e.u0 != c.section->u0 || e.u1 != c.section->u1 || e.v0 != c.section->v0 ||
                  e.v1 != c.section->v1;
    empty += e.empty();
  }
  CHECK(mismatched == 0);
  CHECK(empty == 0);  // every candidate splits the part, so its section meets the surface
}

TEST_CASE("search: k copies searched part by part take k times the parts and cost of one",
          "[search]") {
  // One L-shaped bar alone, then three copies side by side, further apart than the printer's
  // diagonal (no part can hold pieces of two): the part-by-part search cuts the gaps first
  // and searches each copy as the one alone is searched.
  auto bar = [](double y) {
    vdbops::TriangleMesh m = test::box_mesh({0, y, 0}, {230, y + 40, 40});
    vdbops::append(m, test::box_mesh({0, y, 40}, {40, y + 40, 150}));
    return m;
  };
  auto search = [](const Fixture& f) {
    BeamOptions grids_only;
    grids_only.steps = false;
    const SearchResult grids = beam_search(*f.ctx, root_tree(*f.ctx), grids_only);
    IndependentSearch ind =
        independent_search(*f.ctx, root_tree(*f.ctx), 5, best_grid_trees(grids));
    ind.result.stats += grids.stats;
    return ind;
  };
  Fixture one(bar(0), 2.5, "100x100x100");
  const IndependentSearch single = search(one);
  REQUIRE(single.result.best.at_goal());
  CHECK(single.islands == 0);
  vdbops::TriangleMesh three = bar(0);
  vdbops::append(three, bar(250));
  vdbops::append(three, bar(500));
  Fixture f(three, 2.5, "100x100x100");
  const IndependentSearch ind = search(f);
  REQUIRE(ind.result.best.at_goal());
  CHECK(ind.islands == 3);
  CHECK(ind.subproblems == 3 * single.subproblems);
  CHECK(ind.result.best.leaves.size() == 3 * single.result.best.leaves.size());
  // The cost: three times one copy's, within 20 %.
  const SearchStats &s1 = single.result.stats, &s3 = ind.result.stats;
  INFO("candidates " << s3.candidates << " against " << s1.candidates << ", connector evaluations "
                     << s3.connector_evaluations << " against " << s1.connector_evaluations);
  CHECK(double(s3.candidates) == Approx(3.0 * double(s1.candidates)).epsilon(0.2));
  CHECK(double(s3.connector_evaluations) ==
        Approx(3.0 * double(s1.connector_evaluations)).epsilon(0.2));
  CHECK(s3.parts_enumerated == Approx(3.0 * s1.parts_enumerated).epsilon(0.2));
  // The gaps are cut through empty space: no seam, nothing for a connector.
  for (const Cut& c : ind.result.best.cuts)
    if (c.area == 0) CHECK(c.connector == 0);
  // The combined tree is scored as a whole: the same cuts made from the root give the same
  // score, bit for bit.
  BspTree again = root_tree(*f.ctx);
  for (const Cut& c : ind.result.best.cuts)
    again = with_cut_of_node(*f.ctx, again, c.plane, c.parent);
  REQUIRE(again.cuts.size() == ind.result.best.cuts.size());
  CHECK(again.score == ind.result.best.score);
  CHECK(again.terms.seam == ind.result.best.terms.seam);
  CHECK(again.terms.connector == ind.result.best.terms.connector);
  // Never worse than the whole-tree beam in parts here.
  const SearchResult whole = beam_search(*f.ctx);
  CHECK(ind.result.best.leaves.size() <= whole.best.leaves.size());
}

TEST_CASE("search: deterministic and never worse than greedy", "[search]") {
  vdbops::TriangleMesh m = test::box_mesh({0, 0, 0}, {220, 50, 50});
  vdbops::append(m, test::box_mesh({0, 0, 50}, {50, 50, 160}));
  Fixture f(m, 2.5, "100x100x100");
  const SearchResult a = beam_search(*f.ctx);
  const SearchResult b = beam_search(*f.ctx);
  REQUIRE(a.best.cuts.size() == b.best.cuts.size());
  for (size_t k = 0; k < a.best.cuts.size(); ++k) {
    CHECK(a.best.cuts[k].plane.normal == b.best.cuts[k].plane.normal);
    CHECK(a.best.cuts[k].plane.offset == b.best.cuts[k].plane.offset);
  }
  f.ctx->params.beam_width = 1;
  const SearchResult greedy = beam_search(*f.ctx);
  CHECK(a.best.at_goal());
  CHECK(a.best.score <= greedy.best.score + 1e-12);
}

TEST_CASE("search: a symmetric dumbbell yields its mirror plane", "[search]") {
  // Two balls joined by a bar along x, mirror plane x = 60; no mirror when one ball is larger.
  vdbops::TriangleMesh m = test::icosphere(20, 3, {0, 0, 0});
  vdbops::append(m, test::icosphere(20, 3, {120, 0, 0}));
  vdbops::append(m, test::box_mesh({10, -6, -6}, {110, 6, 6}));
  Fixture f(m, 1.0, "300x300x300");
  const auto sym = detect_symmetry(f.grid, f.samples);
  REQUIRE(sym);
  // The best of several mirror planes (x = 60, y = 0, z = 0 all are): any is exact.
  const Vec3 n = sym->plane.normal;
  const bool x_plane = std::abs(n.x) > 0.999 && std::abs(std::abs(sym->plane.offset) - 60) < 1.5;
  const bool y_or_z =
      (std::abs(n.y) > 0.999 || std::abs(n.z) > 0.999) && std::abs(sym->plane.offset) < 1.5;
  CHECK((x_plane || y_or_z));
  CHECK(sym->score > 0.9);
  // f_symmetry: mirrored cuts score 0, a lone off-centre cut does not.
  const vdbops::Plane mirror{{1, 0, 0}, 60};
  const std::vector<CutPoints> pair{{{{40, 0, 0}, {40, 5, 0}}}, {{{80, 0, 0}, {80, 5, 0}}}};
  CHECK(objective_symmetry(pair, mirror, 100) == Approx(0).margin(1e-12));
  const std::vector<CutPoints> lone{{{{40, 0, 0}, {40, 5, 0}}}};
  CHECK(objective_symmetry(lone, mirror, 100) == Approx(0.4));
}

TEST_CASE("search: a lopsided shape has no mirror plane", "[search]") {
  vdbops::TriangleMesh m = test::icosphere(15, 3, {0, 0, 0});
  vdbops::append(m, test::icosphere(10, 3, {40, 15, 5}));
  vdbops::append(m, test::box_mesh({-10, -60, -5}, {0, 0, 30}));
  Fixture f(m, 1.0, "300x300x300");
  CHECK_FALSE(detect_symmetry(f.grid, f.samples));
}
