#include "stress_image.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include "png_image.h"
#include "src/labels/stroke_font.h"

namespace chopper {

using vdbops::Vec3;

namespace {

using Rgb = std::array<unsigned char, 3>;

/// Blue → cyan → green → yellow → red.
Rgb heat(double t) {
  t = std::clamp(t, 0.0, 1.0);
  const double r = std::clamp(1.5 - std::abs(4 * t - 3), 0.0, 1.0);
  const double g = std::clamp(1.5 - std::abs(4 * t - 2), 0.0, 1.0);
  const double b = std::clamp(1.5 - std::abs(4 * t - 1), 0.0, 1.0);
  return {(unsigned char)(40 + 215 * r), (unsigned char)(40 + 215 * g),
          (unsigned char)(40 + 215 * b)};
}

struct Canvas {
  int w, h;
  std::vector<unsigned char> rgb;
  void set(int x, int y, const Rgb& c) {
    if (x < 0 || y < 0 || x >= w || y >= h) return;
    for (int k = 0; k < 3; ++k) rgb[3 * (size_t(y) * w + x) + k] = c[k];
  }
  /// @p text in the stroke font, glyph height @p size px, its baseline's left end at (x, y);
  /// @p align 0 = left, 0.5 = centred, 1 = right.
  void text(const std::string& text, double x, double y, double size, double align = 0) {
    double width = 0;
    const std::vector<Stroke2> strokes = layout_text(text, width);
    x -= align * width * size;
    const Rgb ink{30, 30, 30};
    for (const Stroke2& s : strokes) {
      const double x0 = x + s[0] * size, y0 = y - s[1] * size;
      const double x1 = x + s[2] * size, y1 = y - s[3] * size;
      const int steps = 1 + int(2 * std::hypot(x1 - x0, y1 - y0));
      for (int i = 0; i <= steps; ++i) {
        const double t = double(i) / steps;
        const int px = int(std::lround(x0 + t * (x1 - x0))),
                  py = int(std::lround(y0 + t * (y1 - y0)));
        set(px, py, ink);
        set(px + 1, py, ink);
        set(px, py + 1, ink);
      }
    }
  }
};

std::string direction_text(const Vec3& d) {
  char buf[64];
  auto c = [](double v) { return std::abs(v) < 5e-3 ? 0.0 : v; };
  std::snprintf(buf, sizeof buf, "%.2g,%.2g,%.2g", c(d.x), c(d.y), c(d.z));
  return buf;
}

}  // namespace

std::string mpa_text(double mpa) {
  if (!(mpa > 0)) return "0";
  const int decimals = std::clamp(2 - int(std::floor(std::log10(mpa))), 0, 6);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, mpa);
  return buf;
}

void render_stress_image(const vdbops::SolidSamples& samples,
                         const std::vector<fem::Stress>& stress, const std::vector<char>& on_seam,
                         const Vec3& up_in, double voxel, const std::string& path) {
  const Vec3 up = vdbops::normalized(up_in);
  // Look along the horizontal axis in which the model is thinnest: the broad side faces us.
  Vec3 a = std::abs(up.x) < 0.9 ? Vec3(1, 0, 0) : Vec3(0, 1, 0);
  a = vdbops::normalized(a - up * vdbops::dot(a, up));
  const Vec3 b = vdbops::cross(up, a);
  double ea0 = 1e300, ea1 = -1e300, eb0 = 1e300, eb1 = -1e300, eu0 = 1e300, eu1 = -1e300;
  for (const auto& p : samples.interior) {
    const Vec3 q = p.d();
    ea0 = std::min(ea0, vdbops::dot(a, q));
    ea1 = std::max(ea1, vdbops::dot(a, q));
    eb0 = std::min(eb0, vdbops::dot(b, q));
    eb1 = std::max(eb1, vdbops::dot(b, q));
    eu0 = std::min(eu0, vdbops::dot(up, q));
    eu1 = std::max(eu1, vdbops::dot(up, q));
  }
  const bool view_a = ea1 - ea0 < eb1 - eb0;
  const Vec3 right = view_a ? b : a;
  const double r0 = view_a ? eb0 : ea0, r1 = view_a ? eb1 : ea1;
  // Caption above, colour bar with its labels below; the picture at least wide enough for them.
  const int long_px = 640, margin = 20, caption = 46, bar = 48;
  const double scale = (long_px - 2 * margin) / std::max(r1 - r0 + voxel, eu1 - eu0 + voxel);
  const int W = std::max(int((r1 - r0 + voxel) * scale) + 2 * margin, 420);
  const int H = int((eu1 - eu0 + voxel) * scale) + 2 * margin + caption + bar;
  const int x_left = (W - int((r1 - r0 + voxel) * scale)) / 2;
  std::vector<double> mises(stress.size());
  for (size_t s = 0; s < stress.size(); ++s) mises[s] = fem::von_mises(stress[s]);
  double top = 0;
  if (!mises.empty()) {
    std::vector<double> sorted(mises);
    const size_t k = std::min(sorted.size() - 1, size_t(0.99 * double(sorted.size())));
    std::nth_element(sorted.begin(), sorted.begin() + std::ptrdiff_t(k), sorted.end());
    top = sorted[k];
  }
  std::vector<double> best(size_t(W) * H, -1);
  std::vector<char> seam(size_t(W) * H, 0);
  const int splat = std::max(1, int(std::ceil(voxel * scale)));
  for (size_t s = 0; s < samples.interior.size(); ++s) {
    const Vec3 q = samples.interior[s].d();
    const int x0 = x_left + int((vdbops::dot(right, q) - r0) * scale);
    const int y0 = H - bar - margin - int((vdbops::dot(up, q) - eu0) * scale) - splat;
    for (int y = std::max(0, y0); y < std::min(H, y0 + splat); ++y)
      for (int x = std::max(0, x0); x < std::min(W, x0 + splat); ++x) {
        const size_t i = size_t(y) * W + x;
        best[i] = std::max(best[i], top > 0 ? mises[s] / top : 0.0);
        seam[i] |= on_seam[s];
      }
  }
  Canvas c{W, H, std::vector<unsigned char>(size_t(W) * H * 3, 250)};
  for (size_t i = 0; i < best.size(); ++i) {
    if (best[i] < 0) continue;
    const Rgb colour = seam[i] ? Rgb{20, 20, 20} : heat(best[i]);
    c.set(int(i % W), int(i / W), colour);
  }
  c.text("VON MISES STRESS (MPA), SELF-WEIGHT", margin, 22, 13);
  c.text("UP " + direction_text(up) + " IS UP, SEAMS BLACK, MAX THROUGH THE DEPTH", margin, 40, 9);
  // Colour bar: 0 at the left end, the 99th percentile at the right, a tick in the middle.
  const int y_bar = H - bar + 4, bar_h = 14, x0 = margin, x1 = W - margin;
  for (int y = y_bar; y < y_bar + bar_h; ++y)
    for (int x = x0; x < x1; ++x) c.set(x, y, heat(double(x - x0) / std::max(1, x1 - x0 - 1)));
  const Rgb ink{30, 30, 30};
  for (double t : {0.0, 0.5, 1.0}) {
    const int x = std::min(x1 - 1, x0 + int(t * (x1 - x0)));
    for (int y = y_bar + bar_h; y < y_bar + bar_h + 5; ++y) c.set(x, y, ink);
  }
  const double label_y = y_bar + bar_h + 18;
  c.text("0", x0, label_y, 10, 0);
  c.text(mpa_text(0.5 * top), 0.5 * (x0 + x1), label_y, 10, 0.5);
  c.text(mpa_text(top) + " MPA (P99)", x1, label_y, 10, 1);
  write_png(path, W, H, c.rgb);
}

}  // namespace chopper
