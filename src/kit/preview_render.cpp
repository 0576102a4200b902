#include "preview_render.h"

#include "png_image.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace chopper {

using vdbops::Vec3;

Vec3 part_colour(size_t i) {
  const double h = std::fmod(0.08 + 0.618034 * double(i), 1.0) * 6.0, s = 0.55, v = 0.92;
  const int k = int(h);
  const double f = h - k, p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
  switch (k % 6) {
    case 0:
      return {v, t, p};
    case 1:
      return {q, v, p};
    case 2:
      return {p, v, t};
    case 3:
      return {p, q, v};
    case 4:
      return {t, p, v};
    default:
      return {v, p, q};
  }
}

namespace {}  // namespace

void render_preview(const std::vector<vdbops::TriangleMesh>& meshes, const std::string& path,
                    const RenderView& view) {
  vdbops::Box3 box;
  for (const auto& m : meshes) box.add(vdbops::bounds(m));
  const int W = view.width, H = view.height;
  std::vector<unsigned char> rgb(size_t(W) * H * 3);
  // Background: a soft vertical gradient.
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const double t = double(y) / H;
      unsigned char* p = &rgb[(size_t(y) * W + x) * 3];
      p[0] = (unsigned char)(235 - 40 * t);
      p[1] = (unsigned char)(238 - 38 * t);
      p[2] = (unsigned char)(243 - 30 * t);
    }
  if (box.empty()) return write_png(path, W, H, rgb);
  const double az = view.azimuth_deg * M_PI / 180, el = view.elevation_deg * M_PI / 180;
  // A frame (e1, e2, up) with e1 along x where possible; the eye direction in that frame.
  const Vec3 world_up = vdbops::normalized(view.up);
  const Vec3 seed = std::abs(world_up.x) < 0.9 ? Vec3(1, 0, 0) : Vec3(0, 1, 0);
  const Vec3 e1 = vdbops::normalized(seed - world_up * vdbops::dot(seed, world_up));
  const Vec3 e2 = vdbops::cross(world_up, e1);
  const Vec3 dir = e1 * (std::cos(el) * std::cos(az)) + e2 * (std::cos(el) * std::sin(az)) +
                   world_up * std::sin(el);  // to the eye
  const Vec3 right = vdbops::normalized(vdbops::cross(world_up, dir));
  const Vec3 up = vdbops::cross(dir, right);
  const Vec3 c = box.center();
  const double radius = 0.5 * box.diagonal();
  const double scale = 0.46 * std::min(W, H) / radius;
  const Vec3 key = vdbops::normalized(dir + right * 0.6 + up * 0.8);
  const Vec3 fill = vdbops::normalized(dir - right * 0.8 + up * 0.2);
  std::vector<float> depth(size_t(W) * H, -std::numeric_limits<float>::max());
  for (size_t mi = 0; mi < meshes.size(); ++mi) {
    const Vec3 colour =
        part_colour(mi < view.colours.size() ? view.colours[mi] : view.first_colour + mi);
    const auto& m = meshes[mi];
    for (const auto& t : m.triangles) {
      Vec3 s[3];
      double z[3];
      for (int k = 0; k < 3; ++k) {
        const Vec3 q = m.vertices[t[k]] - c;
        s[k] =
            Vec3(W * 0.5 + vdbops::dot(q, right) * scale, H * 0.5 - vdbops::dot(q, up) * scale, 0);
        z[k] = vdbops::dot(q, dir);
      }
      const Vec3 n = vdbops::normalized(
          vdbops::cross(m.vertices[t[1]] - m.vertices[t[0]], m.vertices[t[2]] - m.vertices[t[0]]));
      if (vdbops::dot(n, dir) <= 0) continue;  // back face
      const double shade = 0.25 + 0.6 * std::max(0.0, vdbops::dot(n, key)) +
                           0.25 * std::max(0.0, vdbops::dot(n, fill));
      const int x0 = std::max(0, int(std::floor(std::min({s[0].x, s[1].x, s[2].x})))),
                x1 = std::min(W - 1, int(std::ceil(std::max({s[0].x, s[1].x, s[2].x})))),
                y0 = std::max(0, int(std::floor(std::min({s[0].y, s[1].y, s[2].y})))),
                y1 = std::min(H - 1, int(std::ceil(std::max({s[0].y, s[1].y, s[2].y}))));
      const double area =
          (s[1].x - s[0].x) * (s[2].y - s[0].y) - (s[2].x - s[0].x) * (s[1].y - s[0].y);
      if (std::abs(area) < 1e-12) continue;
      for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) {
          const double px = x + 0.5, py = y + 0.5;
          const double w0 = ((s[1].x - px) * (s[2].y - py) - (s[2].x - px) * (s[1].y - py)) / area;
          const double w1 = ((s[2].x - px) * (s[0].y - py) - (s[0].x - px) * (s[2].y - py)) / area;
          const double w2 = 1 - w0 - w1;
          if (w0 < 0 || w1 < 0 || w2 < 0) continue;
          const float d = float(w0 * z[0] + w1 * z[1] + w2 * z[2]);
          float& zb = depth[size_t(y) * W + x];
          if (d <= zb) continue;
          zb = d;
          unsigned char* p = &rgb[(size_t(y) * W + x) * 3];
          for (int k = 0; k < 3; ++k)
            p[k] = (unsigned char)std::clamp(255.0 * colour[k] * shade, 0.0, 255.0);
        }
    }
  }
  write_png(path, W, H, rgb);
}

}  // namespace chopper
