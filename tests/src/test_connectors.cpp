#include <catch2/catch.hpp>

#include <cmath>
#include <set>

#include "search_fixture.h"
#include "src/connectors/annealing.h"
#include "src/connectors/connector_placement.h"
#include "src/connectors/connector_shapes.h"
#include "src/connectors/joint_capacity.h"
#include "src/labels/label_shape.h"
#include "test_common.h"
#include "vdb_ops/clip_by_planes.h"
#include "vdb_ops/mesh_to_sdf.h"
#include "vdb_ops/mesh_topology.h"
#include "vdb_ops/sdf_from_function.h"
#include "vdb_ops/sdf_to_mesh.h"

using namespace chopper;
using vdbops::Vec3;

namespace {

vdbops::SdfGrid block(const Vec3& lo, const Vec3& hi, double h) {
  vdbops::Box3 b;
  b.add(lo - Vec3(1, 1, 1));
  b.add(hi + Vec3(1, 1, 1));
  const Vec3 c = (lo + hi) * 0.5, half = (hi - lo) * 0.5;
  return vdbops::sdf_from_function([&](const Vec3& p) { return vdbops::box_distance(p, c, half); },
                                   b, h);
}

/// Where the level set crosses zero between @p inside and @p outside (bisection).
double crossing(const vdbops::SdfGrid& g, const Vec3& inside, const Vec3& outside) {
  Vec3 a = inside, b = outside;
  for (int i = 0; i < 40; ++i) {
    const Vec3 m = (a + b) * 0.5;
    (g.sample(m) < 0 ? a : b) = m;
  }
  return vdbops::norm((a + b) * 0.5 - inside);
}

Connector upright(double r, const Vec3& at, const Vec3& axis) {
  Connector c;
  c.radius = r;
  c.position = at;
  c.axis = axis;
  c.spin = Vec3(1, 0, 0);
  c.parts[0] = c.male_part = 0;
  c.parts[1] = c.female_part = 1;
  return c;
}

AnnealSite site(double x, double y, int component, double radius = 4) {
  AnnealSite s;
  s.position = Vec3(x, y, 0);
  s.a = Vec3(x, y, -8);
  s.b = Vec3(x, y, 8);
  s.radius = radius;
  s.component = component;
  return s;
}

}  // namespace

TEST_CASE("connectors: segment distance", "[connectors]") {
  CHECK(segment_distance({0, 0, 0}, {10, 0, 0}, {5, 3, 0}, {5, 3, 10}) == Approx(3));
  CHECK(segment_distance({0, 0, 0}, {10, 0, 0}, {13, 4, 0}, {20, 4, 0}) == Approx(5));
  CHECK(segment_distance({0, 0, 0}, {0, 0, 0}, {0, 2, 0}, {0, 2, 0}) == Approx(2));
  CHECK(segment_distance({0, 0, 0}, {10, 0, 0}, {0, 1, 0}, {10, 1, 0}) == Approx(1));  // parallel
}

TEST_CASE("connectors: eq. 10 by hand", "[connectors]") {
  AnnealProblem p;
  p.component_area = {10000};
  p.coverage_radius = {coverage_radius(5, 10000)};
  CHECK(p.coverage_radius[0] == Approx(50));  // min(20 × 5, 0.5 √10000)
  p.sites = {site(0, 0, 0), site(60, 0, 0), site(3, 0, 0)};
  AnnealParams a;
  const double one = 10000 / (M_PI * 2500) + a.connector_cost;
  CHECK(placement_energy(p, {0}, a) == Approx(one));
  // Two at 60 mm: each covers π 50², they share 2π (50 − 30)²: 13,195 mm², more than the
  // section, which counts as covered once.
  const double covered = 2 * M_PI * 2500 - 2 * M_PI * 400;
  REQUIRE(covered > 10000);
  CHECK(placement_energy(p, {0, 1}, a) == Approx(1 + 2 * a.connector_cost));
  a.connector_cost = 0;
  p.component_area = {20000};  // a section larger than both disks: both count in full
  CHECK(placement_energy(p, {0, 1}, a) == Approx(20000 / covered));
  // Sites 3 mm apart with 4 mm footprints interfere: w_I dominates.
  CHECK(placement_energy(p, {0, 2}, a) > 1e9);
  // No connector: C / ε.
  CHECK(placement_energy(p, {}, a) == Approx(20000 / 1e-5));
}

TEST_CASE("connectors: annealing covers every component without interference", "[connectors]") {
  AnnealProblem p;
  // Two components: a 100 × 100 grid of sites and a small one with two overlapping sites.
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 20; ++j) p.sites.push_back(site(5.0 * i, 5.0 * j, 0));
  p.sites.push_back(site(300, 0, 1));
  p.sites.push_back(site(302, 0, 1));
  p.component_area = {10000, 100};
  p.coverage_radius = {coverage_radius(3, 10000), coverage_radius(3, 100)};
  AnnealParams a;
  a.iterations = 60000;
  const AnnealResult r = anneal_connectors(p, a);
  CHECK(r.interfering_pairs == 0);
  int in0 = 0, in1 = 0;
  for (int k : r.chosen) (p.sites[k].component == 0 ? in0 : in1)++;
  CHECK(in0 >= 2);  // a large section gets several, spread out,
  CHECK(in0 <= 3);  // but none past full coverage (two disks of r_C = 50 mm cover 10,000 mm²)
  CHECK(in1 == 1);  // the two small sites interfere: exactly one
  CHECK(r.energy == Approx(placement_energy(p, r.chosen, a)));
  // Seeded: the same answer again; another seed still valid.
  CHECK(anneal_connectors(p, a).chosen == r.chosen);
  a.seed = 7;
  CHECK(anneal_connectors(p, a).interfering_pairs == 0);
}

TEST_CASE("connectors: a component the annealer left bare gets a site when one can be freed",
          "[connectors]") {
  // Component 0 (one cut) has two chosen sites, A at x = 0 and B at x = 50; component 1 (another
  // cut) has one site, C, that interferes with A only: the annealer's answer {A, B} leaves it
  // bare. Dropping A keeps component 0 covered by B and lets C in.
  AnnealProblem p;
  p.sites = {site(0, 0, 0), site(50, 0, 0), site(1, 0, 1)};
  p.component_area = {2000, 50};
  p.coverage_radius = {coverage_radius(3, 2000), coverage_radius(3, 50)};
  REQUIRE(sites_interfere(p.sites[0], p.sites[2]));
  REQUIRE_FALSE(sites_interfere(p.sites[1], p.sites[2]));
  CHECK(cover_bare_components(p, {0, 1}) == std::vector<int>{1, 2});
  // A free site is taken as it is; nothing is dropped.
  p.sites.push_back(site(200, 0, 1));
  CHECK(cover_bare_components(p, {0, 1}) == std::vector<int>{0, 1, 3});
  // When the only conflicting site is its component's last, it moves to another of its sites
  // clear of the rest (B); with none such, the component stays bare.
  p.sites.pop_back();
  CHECK(cover_bare_components(p, {0}) == std::vector<int>{1, 2});
  p.sites[1] = site(2, 0, 0);  // B now interferes with C too
  CHECK(cover_bare_components(p, {0}) == std::vector<int>{0});
}

TEST_CASE("connectors: level-set CSG adds and removes exact volumes", "[connectors]") {
  const double h = 0.25;
  const vdbops::SdfGrid cube = block({0, 0, 0}, {30, 30, 30}, h);
  const double v0 = cube.volume();
  CHECK(v0 == Approx(27000).epsilon(0.005));
  const Vec3 c(15, 15, 15);
  vdbops::ShapeEdit hole{[c](const Vec3& p) { return vdbops::norm(p - c) - 8; }, {}, false};
  hole.box.add(c - Vec3(8, 8, 8));
  hole.box.add(c + Vec3(8, 8, 8));
  const double sphere = 4.0 / 3 * M_PI * 512;
  CHECK(vdbops::apply_shapes(cube, {hole}).volume() == Approx(v0 - sphere).epsilon(0.005));
  // A peg on top adds its analytic volume.
  ConnectorSpec spec;
  const Connector peg = upright(4, {15, 15, 30}, {0, 0, 1});
  const double with_peg = vdbops::apply_shapes(cube, {peg_edit(peg, spec)}).volume();
  CHECK(with_peg - v0 == Approx(peg_volume(spec, 4)).epsilon(0.03));
  // Its pocket in the top face removes the pocket's volume.
  const Connector pocket = upright(4, {15, 15, 30}, {0, 0, -1});
  const double with_pocket = vdbops::apply_shapes(cube, {pocket_edit(pocket, spec)}).volume();
  CHECK(v0 - with_pocket == Approx(pocket_volume(spec, 4, ConnectorType::prism)).epsilon(0.03));
}

TEST_CASE("connectors: the clearance is kept at sub-voxel accuracy", "[connectors]") {
  // Male peg and female pocket of the same connector: the gap between a peg flat and the pocket
  // flat facing it is the clearance, radially and at the bottom, even on a coarse grid.
  for (double h : {0.15, 0.5}) {
    for (double clearance : {0.1, 0.3}) {
      ConnectorSpec spec;
      spec.clearance = clearance;
      const double r = 4;
      const vdbops::SdfGrid male =
          vdbops::apply_shapes(block({7, 7, 12}, {23, 23, 20}, h),
                               {peg_edit(upright(r, {15, 15, 20}, {0, 0, 1}), spec)});
      const vdbops::SdfGrid female =
          vdbops::apply_shapes(block({7, 7, 20}, {23, 23, 31}, h),
                               {pocket_edit(upright(r, {15, 15, 20}, {0, 0, 1}), spec)});
      // Flat normal of the first flat (between corners 0 and 1): angle 36°.
      const Vec3 n(std::cos(M_PI / 5), std::sin(M_PI / 5), 0);
      const Vec3 axis_mid(15, 15, 20 + 0.5 * spec.depth(r));
      const double peg_flat = crossing(male, axis_mid, axis_mid + n * 10);
      const double pocket_flat = 10 - crossing(female, axis_mid + n * 10, axis_mid);
      INFO("h " << h << " clearance " << clearance);
      CHECK(peg_flat == Approx(r * std::cos(M_PI / 5)).margin(0.05));
      CHECK(pocket_flat - peg_flat == Approx(clearance).margin(0.05));
      // Bottom: the pocket goes depth + clearance deep.
      const Vec3 axis(15.5, 15.5, 0);
      const double bottom = 30.5 - crossing(female, axis + Vec3(0, 0, 30.5), axis + Vec3(0, 0, 20));
      CHECK(bottom == Approx(20 + spec.depth(r) + clearance).margin(0.05));
    }
  }
}

TEST_CASE("connectors: dowel pins are closed and of their analytic volume", "[connectors]") {
  ConnectorSpec spec;
  spec.type = ConnectorType::dowel;
  const vdbops::TriangleMesh pin = pin_mesh(spec, 3, 0.15);
  const vdbops::MeshTopology t = vdbops::analyze_topology(pin);
  CHECK(t.closed_manifold_oriented());
  CHECK(vdbops::signed_volume(pin) == Approx(pin_volume(spec, 3)).epsilon(0.02));
  const vdbops::Box3 b = vdbops::bounds(pin);
  CHECK(b.size().z == Approx(2 * spec.depth(3)).margin(0.1));
  CHECK(b.size().x == Approx(6).margin(0.1));
}

TEST_CASE("connectors: a debossed label removes about stroke area × depth", "[connectors]") {
  const vdbops::SdfGrid plate = block({0, 0, 0}, {60, 20, 5}, 0.1);
  LabelPlacement at;
  at.center = Vec3(30, 10, 5);
  at.right = Vec3(1, 0, 0);
  at.up = Vec3(0, 1, 0);
  at.out = Vec3(0, 0, 1);
  at.height = 8;
  at.stroke = 1;
  at.depth = 0.6;
  // "1" is a 1 × 8 mm stem, a 2.26 mm diagonal and a 3.52 mm foot: about 13.8 mm² of ink.
  const double removed =
      plate.volume() - vdbops::apply_shapes(plate, {label_edit("1", at)}).volume();
  CHECK(removed == Approx(13.8 * 0.6).epsilon(0.2));
  at.emboss = true;
  const double added = vdbops::apply_shapes(plate, {label_edit("1", at)}).volume() - plate.volume();
  CHECK(added == Approx(13.8 * 0.6).epsilon(0.25));
  CHECK(text_width("10", 8) > text_width("1", 8));
  CHECK_THROWS(text_width("?", 8));
}

TEST_CASE("connectors: placed on a cut box, inside the solid, clear of the surface",
          "[connectors]") {
  // 160 long for a 100 mm printer: halves of 80 mm keep room for an 8 mm peg; at 180 the halves
  // are 90 mm and a peg would push either over the printer, so the cut gets dowels.
  const double length = GENERATE(160.0, 180.0);
  test::Fixture f(test::box_mesh({0, 0, 0}, {length, 60, 60}), 2.0, "100x100x100");
  const SearchResult found = beam_search(*f.ctx);
  REQUIRE(found.best.cuts.size() == 1);
  ConnectorSpec spec;
  spec.radius = 4;
  spec.clearance = 0.2;
  AnnealParams a;
  a.iterations = 50000;
  const ConnectorPlan plan =
      plan_connectors({f.grid, f.samples, found.best, f.ctx->params.printer, true}, spec, a);
  REQUIRE(plan.components.size() == 1);
  CHECK(plan.components[0].area == Approx(3600).epsilon(0.1));
  CHECK(plan.components[0].problem.empty());
  REQUIRE(plan.connectors.size() >= 2);  // a 60 × 60 face takes several
  CHECK(plan.interfering_pairs == 0);
  const auto& plane = found.best.cuts[0].plane;
  for (const Connector& c : plan.connectors) {
    CHECK(std::abs(plane.signed_distance(c.position)) < 1e-9);
    CHECK(std::abs(vdbops::dot(c.axis, plane.normal)) == Approx(1));
    if (length == 160) {
      CHECK(c.type == ConnectorType::prism);
      CHECK(c.male_part == c.parts[0]);
    } else {
      CHECK(c.type == ConnectorType::dowel);
      CHECK(c.male_part == -1);
    }
    // The pocket and its wall stay inside the box.
    for (double t : {0.0, spec.reach(c.radius)})
      CHECK(f.grid.sample(c.position + c.axis * t) < -spec.footprint(c.radius) + 0.5);
  }
}

TEST_CASE("connectors: a section too thin for any connector is reported", "[connectors]") {
  // A 180 × 4 × 60 fin: the 4 mm section has no room for a 1.5 mm peg with 1.2 mm walls.
  test::Fixture f(test::box_mesh({0, 0, 0}, {180, 4, 60}), 1.0, "100x100x100");
  const SearchResult found = beam_search(*f.ctx);
  REQUIRE(!found.best.cuts.empty());
  const ConnectorPlan plan =
      plan_connectors({f.grid, f.samples, found.best, f.ctx->params.printer, true}, ConnectorSpec{},
                      AnnealParams{});
  CHECK(plan.connectors.empty());
  REQUIRE(!plan.components.empty());
  CHECK(plan.components[0].problem.find("too thin") != std::string::npos);
}

TEST_CASE("connectors: two cuts on one plane each join only their own parts", "[connectors]") {
  // A slab cut at x = 90, then both halves at y = 90: two cuts on the same plane, each with one
  // interface of its own. Taking every part on the plane for each cut would give both cuts both
  // interfaces, and the placement would drop the copies as interfering.
  test::Fixture f(test::box_mesh({0, 0, 0}, {180, 180, 40}), 2.0, "100x100x100");
  const BspTree tree = with_fixed_cuts(
      *f.ctx, root_tree(*f.ctx), {vdbops::Plane{{1, 0, 0}, 90}, vdbops::Plane{{0, 1, 0}, 90}});
  REQUIRE(tree.cuts.size() == 3);
  REQUIRE(tree.leaves.size() == 4);
  ConnectorSpec spec;
  spec.radius = 4;
  const ConnectorPlan plan =
      plan_connectors({f.grid, f.samples, tree, f.ctx->params.printer, true}, spec, AnnealParams{});
  std::vector<int> per_cut(tree.cuts.size(), 0);
  std::set<std::pair<int, int>> pairs;
  for (const InterfaceComponent& ic : plan.components) {
    ++per_cut[size_t(ic.cut)];
    CHECK(pairs.insert({std::min(ic.parts[0], ic.parts[1]), std::max(ic.parts[0], ic.parts[1])})
              .second);
    CHECK(ic.problem.empty());
    CHECK(ic.connectors > 0);
  }
  CHECK(per_cut == std::vector<int>{2, 1, 1});  // x = 90 is split in two by the y cuts
  CHECK(tree.cut_above(tree.leaves[0]->id, tree.cuts[1].plane) !=
        tree.cut_above(tree.leaves[3]->id, tree.cuts[1].plane));
}

TEST_CASE("connectors: a joint's capacity and safety factor by hand", "[connectors]") {
  ConnectorSpec spec;  // depth 2 × radius
  // Two pentagonal pegs of circumradius 3 mm in a material of 30 MPa shear strength: each
  // shears across 2.5 × 9 × sin 72° = 21.40 mm² and pulls out along 10 × 3 × sin 36° =
  // 17.63 mm of perimeter over 6 mm of depth at the glue's 3 MPa.
  const JointCapacity c = joint_capacity(2, 3, ConnectorType::prism, spec, 30);
  CHECK(c.shear_n == Approx(2 * 21.399 * 30).epsilon(1e-3));
  CHECK(c.pull_n == Approx(2 * 17.634 * 6 * kGlueShearMpa).epsilon(1e-3));
  // A dowel pin shears across its disc and pulls out of one pocket.
  const JointCapacity d = joint_capacity(1, 2, ConnectorType::dowel, spec, 30);
  CHECK(d.shear_n == Approx(M_PI * 4 * 30));
  CHECK(d.pull_n == Approx(2 * M_PI * 2 * 4 * kGlueShearMpa));
  // 1,000 mm² under a mean tension of 0.01 MPa and shear of 0.02 MPa: 10 N and 20 N.
  const JointLoad l = joint_load(c, 0.01, 0.02, 1000);
  CHECK(l.tension_n == Approx(10));
  CHECK(l.shear_n == Approx(20));
  CHECK(l.safety_factor == Approx(std::min(c.pull_n / 10, c.shear_n / 20)));
  CHECK(joint_load(joint_capacity(0, 3, ConnectorType::prism, spec, 30), 0.01, 0, 1000)
            .safety_factor == 0);                         // bare: nothing holds it
  CHECK(joint_load(c, 0, 0, 1000).safety_factor == 1e9);  // no load
}

TEST_CASE("connectors: a 4 mm wall gets a tongue and groove, closed, with the clearance",
          "[connectors][tongue]") {
  // A square tube of 4 mm walls cut across: every peg needs 5.9 mm of wall, so the section
  // (a 4 mm ring) is bare without the thin-wall joint.
  const vdbops::TriangleMesh tube = test::tube_mesh(40, 60, 50, 4);
  test::Fixture f(tube, 1.0, "100x100x100");
  const BspTree tree = with_fixed_cuts(*f.ctx, root_tree(*f.ctx), {vdbops::Plane{{1, 0, 0}, 20}});
  REQUIRE(tree.leaves.size() == 2);
  ConnectorSpec spec;
  spec.radius = 3;
  const PlacementInput in{f.grid, f.samples, tree, f.ctx->params.printer, true};
  const ConnectorPlan bare = plan_connectors(in, spec, AnnealParams{});
  REQUIRE(bare.components.size() == 1);
  CHECK(bare.connectors.empty());
  CHECK(bare.components[0].problem.find("no tongue") != std::string::npos);

  TongueInput tongues;
  tongues.mesh = &tube;
  const ConnectorPlan plan = plan_connectors(in, spec, AnnealParams{}, tongues);
  REQUIRE(plan.components.size() == 1);
  CHECK(plan.components[0].problem.empty());
  REQUIRE(plan.connectors.size() == 1);
  const Connector& c = plan.connectors[0];
  REQUIRE(c.type == ConnectorType::tongue);
  REQUIRE(c.tongue);
  // The ring's middle line is 2 × (56 + 46) = 204 mm long; the tongue is 2 mm wide along it
  // (4 − 2 × (0.8 wall + 0.2 clearance)), wider in the corners.
  CHECK(c.tongue->footprint_mm2() == Approx(408).epsilon(0.1));
  CHECK(c.tongue->max_width_mm() > 1.9);
  CHECK(c.tongue->max_width_mm() < 3.0);
  CHECK(std::abs(c.position.x - 20) < 1e-9);

  // Both parts as the part stage builds them, at the joint's voxel.
  vdbops::MeshToSdfParams mp;
  mp.voxel_size = c.tongue->voxel_mm();
  const vdbops::SdfGrid model = vdbops::mesh_to_sdf(tube, mp);
  vdbops::SdfGrid male, female;
  for (const auto& leaf : tree.leaves) {
    const vdbops::SdfGrid clipped = vdbops::clip_by_planes(model, leaf->bounds);
    const vdbops::SdfGrid built =
        vdbops::apply_shapes(clipped, connector_edits(plan.connectors, spec, leaf->id));
    const double added = built.volume() - clipped.volume();
    if (leaf->id == c.male_part) {
      male = built;
      CHECK(added == Approx(c.tongue->tongue_volume_mm3()).epsilon(0.15));
    } else {
      female = built;
      CHECK(-added == Approx(c.tongue->groove_volume_mm3()).epsilon(0.15));
    }
    const vdbops::TriangleMesh m = vdbops::sdf_to_mesh(built, {});
    CHECK(vdbops::analyze_topology(m).closed_manifold_oriented());
  }
  REQUIRE(!male.empty());
  REQUIRE(!female.empty());
  // Across the bottom wall's middle (y = 30), half-way up the tongue: the tongue's sides and
  // the groove's walls, 0.2 mm apart.
  const double x = 20 + 0.5 * c.tongue->height_mm() * c.axis.x;
  const double tongue_lo = 2 - crossing(male, {x, 30, 2}, {x, 30, -1});
  const double tongue_hi = 2 + crossing(male, {x, 30, 2}, {x, 30, 5});
  const double groove_lo = 0.4 + crossing(female, {x, 30, 0.4}, {x, 30, 2});
  const double groove_hi = 3.6 - crossing(female, {x, 30, 3.6}, {x, 30, 2});
  CHECK(tongue_lo == Approx(1.0).margin(0.06));  // the tongue: z 1 .. 3
  CHECK(tongue_hi == Approx(3.0).margin(0.06));
  CHECK(tongue_lo - groove_lo == Approx(0.2).margin(0.06));
  CHECK(groove_hi - tongue_hi == Approx(0.2).margin(0.06));
}

TEST_CASE("connectors: a cut under load gets as many connectors as it needs to hold it",
          "[connectors]") {
  test::Fixture f(test::box_mesh({0, 0, 0}, {160, 60, 60}), 2.0, "100x100x100");
  const BspTree tree = with_fixed_cuts(*f.ctx, root_tree(*f.ctx), {vdbops::Plane{{1, 0, 0}, 80}});
  ConnectorSpec spec;
  spec.radius = 4;
  const PlacementInput in{f.grid, f.samples, tree, f.ctx->params.printer, true};
  const ConnectorPlan unloaded = plan_connectors(in, spec, AnnealParams{});
  REQUIRE(unloaded.components.size() == 1);
  // 0.45 MPa of tension over the 3,600 mm² section is 1,620 N; one 4 mm peg glued 8 mm deep
  // pulls out at 564 N: six for a safety factor of 2.
  JointLoads loads;
  loads.tension_mpa = {0.45};
  loads.shear_mpa = {0.0};
  loads.material_shear_mpa = 25;
  const JointCapacity one = joint_capacity(1, 4, ConnectorType::prism, spec, 25);
  CHECK(one.pull_n == Approx(564).epsilon(0.01));
  CHECK(unloaded.components[0].connectors < 6);
  const ConnectorPlan plan = plan_connectors(in, spec, AnnealParams{}, {}, loads);
  REQUIRE(plan.components.size() == 1);
  const InterfaceComponent& ic = plan.components[0];
  CHECK(ic.connectors == 6);
  const JointLoad load = joint_load(
      joint_capacity(ic.connectors, ic.radius, ConnectorType::prism, spec, 25), 0.45, 0, ic.area);
  CHECK(load.safety_factor >= 2);
  // Spread over the section, none closer to another than their pockets allow.
  for (size_t a = 0; a < plan.connectors.size(); ++a)
    for (size_t b = a + 1; b < plan.connectors.size(); ++b)
      CHECK(vdbops::norm(plan.connectors[a].position - plan.connectors[b].position) >
            2 * spec.footprint(4) - spec.wall);
}

TEST_CASE("connectors: a plate cut obliquely gets a tongue that runs inside it",
          "[connectors][tongue]") {
  // A 4 mm plate cut 30° off its edge's normal: along the cut's normal a 3 mm tongue would
  // leave the plate (it shifts 1.7 mm sideways); leaned into the plate it stays inside.
  const vdbops::TriangleMesh plate = test::box_mesh({0, 0, 0}, {100, 4, 60});
  test::Fixture f(plate, 1.0, "100x100x100");
  const Vec3 n(std::cos(M_PI / 6), std::sin(M_PI / 6), 0);
  const BspTree tree =
      with_fixed_cuts(*f.ctx, root_tree(*f.ctx), {vdbops::Plane{n, vdbops::dot(n, {50, 2, 30})}});
  REQUIRE(tree.leaves.size() == 2);
  TongueInput tongues;
  tongues.mesh = &plate;
  ConnectorSpec spec;
  spec.radius = 3;
  const ConnectorPlan plan = plan_connectors({f.grid, f.samples, tree, f.ctx->params.printer, true},
                                             spec, AnnealParams{}, tongues);
  for (const auto& ic : plan.components) INFO(ic.area << " " << ic.problem);
  REQUIRE(plan.components.size() == 1);
  INFO(plan.components[0].problem);
  REQUIRE(plan.connectors.size() == 1);
  const Connector& c = plan.connectors[0];
  REQUIRE(c.type == ConnectorType::tongue);
  CHECK(std::abs(c.axis.y) < 1e-9);  // in the plate
  CHECK(std::abs(vdbops::dot(c.axis, n)) == Approx(std::cos(M_PI / 6)));
  vdbops::MeshToSdfParams mp;
  mp.voxel_size = c.tongue->voxel_mm();
  const vdbops::SdfGrid model = vdbops::mesh_to_sdf(plate, mp);
  for (const auto& leaf : tree.leaves) {
    const vdbops::SdfGrid built =
        vdbops::apply_shapes(vdbops::clip_by_planes(model, leaf->bounds),
                             connector_edits(plan.connectors, spec, leaf->id));
    const vdbops::TriangleMesh m = vdbops::sdf_to_mesh(built, {});
    CHECK(vdbops::analyze_topology(m).closed_manifold_oriented());
    const vdbops::Box3 b = vdbops::bounds(m);
    CHECK(b.lo.y > -0.05);  // nothing leaves the plate's faces
    CHECK(b.hi.y < 4.05);
  }
}
