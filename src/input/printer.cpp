#include "printer.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "src/errors.h"
#include "text_scanner.h"

namespace chopper {
PrinterBox parse_printer(const std::string& text, const std::string& option) {
  PrinterBox p;
  size_t start = 0;
  for (int c = 0; c < 3; ++c) {
    const size_t x = c < 2 ? text.find_first_of("xX*,", start) : text.size();
    if (x == std::string::npos)
      throw InputError(option + " '" + text + "': expected X x Y x Z in mm, e.g. 250x210x210");
    double v = 0;
    if (!parse_number(std::string_view(text).substr(start, x - start), v))
      throw InputError(option + " '" + text + "': '" + text.substr(start, x - start) +
                       "' is not a number");
    if (!(v > 0) || !std::isfinite(v))
      throw InputError(option + " '" + text + "': every side must be a positive size in mm");
    if (v > 1e5) throw InputError(option + " '" + text + "': sides over 100 m are not a printer");
    p.size[c] = v;
    start = x + 1;
  }
  return p;
}

double unit_scale(const std::string& units) {
  if (units == "mm") return 1.0;
  if (units == "cm") return 10.0;
  if (units == "m") return 1000.0;
  if (units == "in" || units == "inch") return 25.4;
  throw InputError("--units '" + units + "': expected mm, cm, m or in");
}

bool rectangle_fits_rotated(double a, double b, double A, double B) {
  // By sweep: the a × b rectangle turned by θ needs a cosθ + b sinθ by a sinθ + b cosθ.
  // Half-degree steps; the sweep is exact at 0° and 90°. (The search asks this for every
  // candidate side: the angles' cosines are tabled once.) Most rectangles asked do not fit at
  // any angle, which Carver's condition (1956) says exactly without the sweep: p × q (p ≥ q)
  // fits P × Q (P ≥ Q) iff p ≤ P and q ≤ Q, or p > P, q ≤ Q and
  // ((P + Q) / (p + q))² + ((P − Q) / (p − q))² ≥ 2. (5 % of a 1.2 m sculpture's run was here.)
  const double p = std::max(a, b), q = std::min(a, b), P = std::max(A, B), Q = std::min(A, B);
  if (q > Q) return false;
  if (p > P) {
    const double u = (P + Q) / (p + q), v = (P - Q) / (p - q);
    if (u * u + v * v < 2) return false;
  }
  static const std::array<std::array<double, 2>, 181> turns = [] {
    std::array<std::array<double, 2>, 181> t{};
    for (int step = 0; step <= 180; ++step)
      t[step] = {std::cos(step * M_PI / 360.0), std::sin(step * M_PI / 360.0)};
    return t;
  }();
  for (const auto& [c, s] : turns)
    if (a * c + b * s <= A && a * s + b * c <= B) return true;
  return false;
}

bool fits_printer(const vdbops::Vec3& extent, const PrinterBox& printer, bool rotate) {
  for (const auto& perm : kPermutations) {
    if (extent[perm[0]] <= printer.size.x && extent[perm[1]] <= printer.size.y &&
        extent[perm[2]] <= printer.size.z)
      return true;
    if (!rotate) return false;
  }
  // Turned about one printer axis: a long thin part can lie across the bed's diagonal.
  for (int k = 0; k < 3; ++k)         // the part's side that stays axis-aligned
    for (int ax = 0; ax < 3; ++ax) {  // the printer axis it goes along
      if (extent[k] > printer.size[ax]) continue;
      const double a = extent[(k + 1) % 3], b = extent[(k + 2) % 3];
      if (rectangle_fits_rotated(a, b, printer.size[(ax + 1) % 3], printer.size[(ax + 2) % 3]))
        return true;
    }
  return false;
}

double tiling_count(const vdbops::Vec3& extent, const PrinterBox& printer, bool rotate) {
  double best = HUGE_VAL;
  for (const auto& perm : kPermutations) {
    double n = 1;
    for (int k = 0; k < 3; ++k)
      n *= std::max(1.0, std::ceil(extent[perm[k]] / printer.size[k] - 1e-9));
    best = std::min(best, n);
    if (!rotate) break;
  }
  return best;
}

}  // namespace chopper
