#include "guidance.h"

#include <unistd.h>
#include <unordered_map>

#include "mesh_reader.h"
#include "number_list.h"
#include "src/errors.h"
#include "text_lines.h"

namespace chopper {
namespace {

using vdbops::Vec3;

SeamRegion parse_one(const std::string& text, const std::string& what) {
  SeamRegion r;
  if (text.rfind("sphere:", 0) == 0) {
    const auto v = parse_number_list(text.substr(7), 4, what, "sphere:X,Y,Z,R");
    if (!(v[3] > 0)) throw InputError(what + " '" + text + "': the radius must be positive");
    r.shape = SeamRegion::Shape::sphere;
    r.a = Vec3(v[0], v[1], v[2]);
    r.b = Vec3(v[3], 0, 0);
    return r;
  }
  if (text.rfind("box:", 0) == 0) {
    const auto v = parse_number_list(text.substr(4), 6, what, "box:X0,Y0,Z0,X1,Y1,Z1");
    r.shape = SeamRegion::Shape::box;
    r.a = vdbops::cwise_min(Vec3(v[0], v[1], v[2]), Vec3(v[3], v[4], v[5]));
    r.b = vdbops::cwise_max(Vec3(v[0], v[1], v[2]), Vec3(v[3], v[4], v[5]));
    return r;
  }
  throw InputError(what + " '" + text +
                   "': expected sphere:X,Y,Z,R, box:X0,Y0,Z0,X1,Y1,Z1 or a file of such lines");
}

/// Spatial hash of points for "is any within r of p" queries.
class PointHash {
 public:
  PointHash(const std::vector<Vec3>& points, double r) : r_(r) {
    for (const Vec3& p : points) cells_[key(cell(p.x), cell(p.y), cell(p.z))].push_back(p);
  }
  bool near(const Vec3& p) const {
    const int64_t cx = cell(p.x), cy = cell(p.y), cz = cell(p.z);
    for (int64_t dx = -1; dx <= 1; ++dx)
      for (int64_t dy = -1; dy <= 1; ++dy)
        for (int64_t dz = -1; dz <= 1; ++dz) {
          const auto it = cells_.find(key(cx + dx, cy + dy, cz + dz));
          if (it == cells_.end()) continue;
          for (const Vec3& q : it->second)
            if (vdbops::norm(q - p) <= r_) return true;
        }
    return false;
  }

 private:
  int64_t cell(double v) const { return int64_t(std::floor(v / r_)); }
  static uint64_t key(int64_t x, int64_t y, int64_t z) {
    return (uint64_t(x & 0x1fffff) << 42) | (uint64_t(y & 0x1fffff) << 21) | uint64_t(z & 0x1fffff);
  }
  double r_;
  std::unordered_map<uint64_t, std::vector<Vec3>> cells_;
};

enum class Paint { none, avoid, prefer };

Paint paint_of(const std::array<float, 3>& c) {
  const float r = c[0], g = c[1], b = c[2];
  if (r > 0.5f && r > 1.5f * g && r > 1.5f * b) return Paint::avoid;
  if (g > 0.5f && g > 1.5f * r && g > 1.5f * b) return Paint::prefer;
  return Paint::none;
}

}  // namespace

bool SeamRegion::contains(const Vec3& p) const {
  if (shape == Shape::sphere) return vdbops::norm(p - a) <= b.x;
  return p.x >= a.x && p.y >= a.y && p.z >= a.z && p.x <= b.x && p.y <= b.y && p.z <= b.z;
}

std::vector<SeamRegion> parse_seam_regions(const std::string& spec, const std::string& option) {
  if (spec.rfind("sphere:", 0) == 0 || spec.rfind("box:", 0) == 0) return {parse_one(spec, option)};
  if (access(spec.c_str(), F_OK) != 0)
    throw InputError(option + " '" + spec +
                     "': neither sphere:X,Y,Z,R, box:X0,Y0,Z0,X1,Y1,Z1 nor an existing file");
  std::vector<SeamRegion> out;
  for (const TextLine& line : meaningful_lines(read_file_bytes(spec, 1 << 20, "region file")))
    out.push_back(parse_one(line.text, spec + ":" + std::to_string(line.number)));
  if (out.empty()) throw InputError(option + " '" + spec + "': the file lists no region");
  return out;
}

PaintedPoints read_paint(const std::string& path, double spacing) {
  const ReadResult r = read_mesh(path);
  if (r.vertex_colours.size() != r.mesh.vertices.size())
    throw InputError(path + ": --paint needs a PLY with vertex colours (red, green, blue)");
  PaintedPoints out;
  std::vector<Paint> paint(r.vertex_colours.size());
  for (size_t v = 0; v < paint.size(); ++v) {
    paint[v] = paint_of(r.vertex_colours[v]);
    if (paint[v] == Paint::avoid) out.avoid.push_back(r.mesh.vertices[v]);
    if (paint[v] == Paint::prefer) out.prefer.push_back(r.mesh.vertices[v]);
  }
  // Large painted triangles: points across them, so the paint has no holes between corners.
  for (const auto& t : r.mesh.triangles) {
    for (Paint kind : {Paint::avoid, Paint::prefer}) {
      const int corners = (paint[t[0]] == kind) + (paint[t[1]] == kind) + (paint[t[2]] == kind);
      if (corners < 2) continue;
      const Vec3 &a = r.mesh.vertices[t[0]], &b = r.mesh.vertices[t[1]], &c = r.mesh.vertices[t[2]];
      const double longest =
          std::max({vdbops::norm(b - a), vdbops::norm(c - b), vdbops::norm(a - c)});
      const int n = std::min(200, int(std::ceil(longest / spacing)));
      if (n <= 1) continue;
      auto& into = kind == Paint::avoid ? out.avoid : out.prefer;
      for (int i = 0; i <= n; ++i)
        for (int j = 0; i + j <= n; ++j)
          into.push_back(a + (b - a) * (double(i) / n) + (c - a) * (double(j) / n));
    }
  }
  if (out.avoid.empty() && out.prefer.empty())
    throw InputError(path + ": no painted vertices (red = avoid, green = prefer) in --paint file");
  return out;
}

void SeamGuidance::scale(double s) {
  for (auto* list : {&avoid, &prefer})
    for (SeamRegion& r : *list) {
      r.a *= s;
      r.b *= s;
    }
  for (auto* list : {&paint.avoid, &paint.prefer})
    for (Vec3& p : *list) p *= s;
}

GuidanceCounts apply_guidance(const SeamGuidance& g, const vdbops::SurfaceSamples& surface,
                              double paint_radius, std::vector<float>& penalty) {
  GuidanceCounts counts;
  const PointHash avoid_paint(g.paint.avoid, paint_radius),
      prefer_paint(g.paint.prefer, paint_radius);
  auto inside = [](const std::vector<SeamRegion>& regions, const Vec3& p) {
    for (const SeamRegion& r : regions)
      if (r.contains(p)) return true;
    return false;
  };
  for (size_t i = 0; i < surface.points.size(); ++i) {
    const Vec3 p = surface.points[i].d();
    if (inside(g.avoid, p) || avoid_paint.near(p)) {
      penalty[i] += kAvoidPenalty;
      ++counts.avoided;
    } else if (inside(g.prefer, p) || prefer_paint.near(p)) {
      penalty[i] = kPreferPenalty;
      ++counts.preferred;
    }
  }
  return counts;
}

}  // namespace chopper
