// Plate packing, seam-guidance regions and the assembly order, as pure functions.
#include <catch2/catch.hpp>

#include <random>

#include "src/errors.h"
#include "src/input/guidance.h"
#include "src/kit/assembly_guide.h"
#include "src/kit/plate_packing.h"

using chopper::Footprint;

namespace {

bool apart(const Footprint& a, const chopper::PlacedFootprint& pa, const Footprint& b,
           const chopper::PlacedFootprint& pb, double spacing) {
  const double aw = pa.turned ? a.d : a.w, ad = pa.turned ? a.w : a.d;
  const double bw = pb.turned ? b.d : b.w, bd = pb.turned ? b.w : b.d;
  const double e = 1e-9;
  return pa.x + aw + spacing <= pb.x + e || pb.x + bw + spacing <= pa.x + e ||
         pa.y + ad + spacing <= pb.y + e || pb.y + bd + spacing <= pa.y + e;
}

}  // namespace

TEST_CASE("plates: four 45 mm squares share one 100 mm bed, a fifth opens a second", "[plates]") {
  std::vector<Footprint> items(4, {45, 45});
  auto placed = chopper::pack_plates(items, 100, 100, 5);
  for (const auto& p : placed) CHECK(p.plate == 0);
  items.push_back({45, 45});
  placed = chopper::pack_plates(items, 100, 100, 5);
  int second = 0;
  for (const auto& p : placed) second += p.plate == 1;
  CHECK(second == 1);
  // With 11 mm spacing two no longer fit side by side.
  placed = chopper::pack_plates(std::vector<Footprint>(2, {45, 45}), 100, 100, 11);
  CHECK(placed[1].plate == 1);
}

TEST_CASE("plates: a long box turns to fit, one larger than the bed stands alone", "[plates]") {
  // 40 × 90 on a 100 × 50 bed only goes on turned.
  auto placed = chopper::pack_plates({{40, 90}}, 100, 50, 5);
  CHECK(placed[0].plate == 0);
  CHECK(placed[0].turned);
  placed = chopper::pack_plates({{120, 20}, {10, 10}}, 100, 100, 5);  // a diagonal fit
  CHECK(placed[0].plate != placed[1].plate);
  CHECK(placed[0].x == 0);
  CHECK(placed[0].y == 0);
}

TEST_CASE("plates: random boxes stay on the bed and apart, plates near the area bound",
          "[plates]") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> side(5, 95);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<Footprint> items(1 + rng() % 30);
    double area = 0;
    for (auto& f : items) {
      f = {side(rng), side(rng)};
      area += (f.w + 2) * (f.d + 2);
    }
    const auto placed = chopper::pack_plates(items, 100, 100, 2);
    int plates = 0;
    for (size_t i = 0; i < items.size(); ++i) {
      const auto& p = placed[i];
      plates = std::max(plates, p.plate + 1);
      CHECK(p.x >= 0);
      CHECK(p.y >= 0);
      CHECK(p.x + (p.turned ? items[i].d : items[i].w) <= 100 + 1e-9);
      CHECK(p.y + (p.turned ? items[i].w : items[i].d) <= 100 + 1e-9);
      for (size_t j = 0; j < i; ++j)
        if (placed[j].plate == p.plate) CHECK(apart(items[i], p, items[j], placed[j], 2));
    }
    CHECK(plates >= int(std::ceil(area / (102.0 * 102.0))));
    CHECK(plates <= int(items.size()));
  }
}

TEST_CASE("guidance: regions parse, contain what they should and change the penalty",
          "[guidance]") {
  const auto s = chopper::parse_seam_regions("sphere:1,2,3,4", "--avoid");
  REQUIRE(s.size() == 1);
  CHECK(s[0].contains({1, 2, 6.9}));
  CHECK_FALSE(s[0].contains({1, 2, 7.1}));
  const auto b = chopper::parse_seam_regions("box:10,0,0,0,5,5", "--avoid");  // corners any order
  CHECK(b[0].contains({5, 2, 2}));
  CHECK_FALSE(b[0].contains({11, 2, 2}));
  for (const char* bad : {"sphere:1,2,3", "sphere:1,2,3,0", "box:1,2,3,4,5", "cube:1,2,3,4",
                          "sphere:1,2,3,nan", "/no/such/file"})
    CHECK_THROWS_AS(chopper::parse_seam_regions(bad, "--avoid"), chopper::InputError);

  chopper::SeamGuidance g;
  g.avoid = chopper::parse_seam_regions("sphere:0,0,0,1", "--avoid");
  g.prefer = chopper::parse_seam_regions("box:-1,-1,-1,5,1,1", "--prefer");
  g.scale(10);  // file units of 1 cm: the sphere now has a 10 mm radius
  vdbops::SurfaceSamples surface;
  for (double x : {0.0, 9.0, 20.0, 80.0}) {
    surface.points.push_back(vdbops::Vec3f(float(x), 0, 0));
    surface.normals.push_back(vdbops::Vec3f(0, 1, 0));
    surface.areas.push_back(1);
  }
  std::vector<float> penalty(4, 0.5f);
  const auto counts = chopper::apply_guidance(g, surface, 1.0, penalty);
  CHECK(counts.avoided == 2);
  CHECK(counts.preferred == 1);
  CHECK(penalty[0] == 0.5f + chopper::kAvoidPenalty);  // avoid wins over prefer
  CHECK(penalty[2] == chopper::kPreferPenalty);
  CHECK(penalty[3] == 0.5f);
}

TEST_CASE("assembly: each cut joins the parts below its two children", "[assembly]") {
  // Root 0 → 1, 2; part 2 → 3, 4; part 3 → 5, 6. Leaves: 1, 4, 5, 6.
  chopper::RunReport r;
  for (int id : {1, 4, 5, 6}) {
    chopper::PartReport p;
    p.id = id;
    r.parts.push_back(p);
  }
  for (auto [parent, a, b] : std::vector<std::array<int, 3>>{{0, 1, 2}, {2, 3, 4}, {3, 5, 6}}) {
    chopper::CutReport c;
    c.parent = parent;
    c.negative_child = a;
    c.positive_child = b;
    r.cuts.push_back(c);
  }
  const auto sides = chopper::cut_sides(r);
  CHECK(sides[0][0] == std::vector<size_t>{0});
  CHECK(sides[0][1] == std::vector<size_t>{1, 2, 3});
  CHECK(sides[1][0] == std::vector<size_t>{2, 3});
  CHECK(sides[1][1] == std::vector<size_t>{1});
  CHECK(sides[2][0] == std::vector<size_t>{2});
  CHECK(sides[2][1] == std::vector<size_t>{3});
}
