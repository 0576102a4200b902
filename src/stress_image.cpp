#include "stress_image.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "png_image.h"

namespace chopper {

using vdbops::Vec3;

namespace {

/// Blue → cyan → green → yellow → red.
std::array<unsigned char, 3> heat(double t) {
  t = std::clamp(t, 0.0, 1.0);
  const double r = std::clamp(1.5 - std::abs(4 * t - 3), 0.0, 1.0);
  const double g = std::clamp(1.5 - std::abs(4 * t - 2), 0.0, 1.0);
  const double b = std::clamp(1.5 - std::abs(4 * t - 1), 0.0, 1.0);
  return {(unsigned char)(40 + 215 * r), (unsigned char)(40 + 215 * g),
          (unsigned char)(40 + 215 * b)};
}

}  // namespace

void render_stress_image(const vdbops::SolidSamples& samples, const std::vector<double>& load,
                         const std::vector<char>& on_seam, const Vec3& up_in, double voxel,
                         const std::string& path) {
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
  const int long_px = 640, margin = 20, bar = 24;
  const double scale = (long_px - 2 * margin) / std::max(r1 - r0 + voxel, eu1 - eu0 + voxel);
  const int W = int((r1 - r0 + voxel) * scale) + 2 * margin;
  const int H = int((eu1 - eu0 + voxel) * scale) + 2 * margin + bar;
  std::vector<double> best(size_t(W) * H, -1);
  std::vector<char> seam(size_t(W) * H, 0);
  std::vector<double> sorted(load);
  double top = 0;
  if (!sorted.empty()) {
    const size_t k = std::min(sorted.size() - 1, size_t(0.99 * double(sorted.size())));
    std::nth_element(sorted.begin(), sorted.begin() + std::ptrdiff_t(k), sorted.end());
    top = sorted[k];
  }
  const int splat = std::max(1, int(std::ceil(voxel * scale)));
  for (size_t s = 0; s < samples.interior.size(); ++s) {
    const Vec3 q = samples.interior[s].d();
    const int x0 = margin + int((vdbops::dot(right, q) - r0) * scale);
    const int y0 = H - bar - margin - int((vdbops::dot(up, q) - eu0) * scale) - splat;
    for (int y = std::max(0, y0); y < std::min(H, y0 + splat); ++y)
      for (int x = std::max(0, x0); x < std::min(W, x0 + splat); ++x) {
        const size_t i = size_t(y) * W + x;
        best[i] = std::max(best[i], top > 0 ? load[s] / top : 0.0);
        seam[i] |= on_seam[s];
      }
  }
  std::vector<unsigned char> rgb(size_t(W) * H * 3, 250);
  for (size_t i = 0; i < best.size(); ++i) {
    if (best[i] < 0) continue;
    const auto c = seam[i] ? std::array<unsigned char, 3>{20, 20, 20} : heat(best[i]);
    for (int k = 0; k < 3; ++k) rgb[3 * i + k] = c[k];
  }
  // Colour bar along the bottom: 0 on the left, the 99th percentile on the right.
  for (int y = H - bar + 6; y < H - 6; ++y)
    for (int x = margin; x < W - margin; ++x) {
      const auto c = heat(double(x - margin) / std::max(1, W - 2 * margin - 1));
      for (int k = 0; k < 3; ++k) rgb[3 * (size_t(y) * W + x) + k] = c[k];
    }
  write_png(path, W, H, rgb);
}

}  // namespace chopper
