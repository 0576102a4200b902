#include <catch2/catch.hpp>

#include <random>

#include "test_common.h"
#include "vdb_ops/winding_number.h"

using namespace vdbops;

TEST_CASE("winding_number: closed sphere is 1 inside, 0 outside", "[vdb_ops]") {
  // Default accuracy (beta = 2) is what the sign test needs: far from the 0.5 threshold.
  const WindingNumber wn(test::icosphere(10, 4));
  CHECK(wn({0, 0, 0}) == Approx(1.0).margin(0.1));
  CHECK(wn({3, -2, 4}) == Approx(1.0).margin(0.1));
  CHECK(wn({20, 0, 0}) == Approx(0.0).margin(0.02));
  CHECK(wn({0, 0, -10.5}) == Approx(0.0).margin(0.1));
  CHECK(wn({0, 0, 9.5}) == Approx(1.0).margin(0.1));
  CHECK(wn.exact({0, 0, 0}) == Approx(1.0).margin(1e-9));
  CHECK(wn.exact({20, 0, 0}) == Approx(0.0).margin(1e-9));
}

TEST_CASE("winding_number: hierarchical evaluation matches the exact sum", "[vdb_ops]") {
  const auto mesh = test::punch_hole(test::torus_mesh(20, 6), {26, 0, 0}, 5);
  const WindingNumber wn(mesh);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-30, 30);
  const WindingNumber precise(mesh, 4.0);
  double worst = 0, worst_precise = 0;
  for (int i = 0; i < 500; ++i) {
    const Vec3 q(u(rng), u(rng), u(rng) * 0.4);
    const double e = wn.exact(q);
    worst = std::max(worst, std::abs(wn(q) - e));
    worst_precise = std::max(worst_precise, std::abs(precise(q) - e));
  }
  CHECK(worst < 0.05);
  // The far-field expansion converges: a stricter opening criterion is more accurate.
  CHECK(worst_precise < worst / 2);
}

TEST_CASE("winding_number: a hole gives 0.5 at its centre, orientation flips the sign",
          "[vdb_ops]") {
  // Hemisphere-like open sphere: at the centre of the missing cap w is about 0.5.
  const auto open = test::punch_hole(test::icosphere(10, 4), {0, 0, 10}, 14.2);
  const WindingNumber wn(open);
  CHECK(wn({0, 0, 0}) == Approx(0.5).margin(0.05));
  auto inverted = test::icosphere(10, 3);
  for (auto& t : inverted.triangles) std::swap(t[1], t[2]);
  CHECK(WindingNumber(inverted)({1, 1, 1}) == Approx(-1.0).margin(0.1));
}
