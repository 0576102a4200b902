#include "tongue.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include <tbb/parallel_for.h>

#include "annealing.h"
#include "vdb_ops/plane_section.h"

namespace chopper {

using vdbops::Vec3;

namespace {

/// Distances are exact this far from the section's outline (the profile needs them only near
/// the footprint's edge), clamped beyond.
constexpr double kReach = 5.0;
/// Raster pitch of the footprint's profile (mm): a tenth of a 1.2 mm tongue.
constexpr double kPitch = 0.125;

double max_distance(const std::vector<vdbops::HalfSpace>& bounds, const Vec3& p) {
  double d = -1e300;
  for (const auto& hs : bounds) d = std::max(d, hs.distance(p));
  return d;
}

}  // namespace

std::shared_ptr<const TongueShape> TongueShape::design(const TongueSite& site, const Vec3& axis,
                                                       const vdbops::TriangleMesh& mesh,
                                                       double orientation, double clearance,
                                                       const TongueDesign& d) {
  if (site.pixels.empty()) return nullptr;
  std::shared_ptr<TongueShape> s(new TongueShape());
  s->site_ = site;
  s->axis_ = axis;
  s->d_ = d;
  s->clearance_ = clearance;
  const double P = site.pixel, g = d.groove_wall, c = clearance, H = d.height;
  s->k_ = std::max(1, int(std::ceil(P / kPitch)));
  s->q_ = P / s->k_;
  const int k = s->k_;

  // The window of lattice pixels: the component dilated by one (its outline lies between).
  int i1 = std::numeric_limits<int>::min(), j1 = i1;
  s->i0_ = s->j0_ = std::numeric_limits<int>::max();
  for (const auto& [i, j] : site.pixels) {
    s->i0_ = std::min(s->i0_, i - 1);
    s->j0_ = std::min(s->j0_, j - 1);
    i1 = std::max(i1, i + 1);
    j1 = std::max(j1, j + 1);
  }
  s->ni_ = i1 - s->i0_ + 1;
  s->nj_ = j1 - s->j0_ + 1;
  s->tile_of_.assign(size_t(s->ni_) * s->nj_, -1);
  std::vector<std::pair<int, int>> tiles;
  for (const auto& [i, j] : site.pixels)
    for (int dj = -1; dj <= 1; ++dj)
      for (int di = -1; di <= 1; ++di) {
        int& t = s->tile_of_[size_t(j + dj - s->j0_) * s->ni_ + (i + di - s->i0_)];
        if (t >= 0) continue;
        t = int(tiles.size());
        tiles.push_back({i + di, j + dj});
      }
  auto at = [&](double x, double y) { return site.origin + site.u * (x * P) + site.v * (y * P); };

  // The section at the cut face, at the tongue's root in the male and at the groove's bottom in
  // the female: a wall that leans narrows the footprint to where every one leaves room.
  // Heights are along the cut's normal into the female; a leaning axis shifts each section.
  const double heights[3] = {-1.0, 0.0, H + c};
  const double side = vdbops::dot(axis, site.plane.normal) > 0 ? 1.0 : -1.0;
  std::vector<vdbops::PlaneSection> sections;
  for (double t : heights)
    sections.emplace_back(mesh, vdbops::Plane{site.plane.normal, site.plane.offset + side * t},
                          site.u, site.v, kReach, orientation);

  const size_t per_tile = size_t(k + 1) * (k + 1);
  s->raster_.assign(tiles.size() * per_tile, float(kReach));
  tbb::parallel_for(size_t(0), tiles.size(), [&](size_t t) {
    const auto [i, j] = tiles[t];
    for (int b = 0; b <= k; ++b)
      for (int a = 0; a <= k; ++a) {
        const Vec3 p = at(i - 0.5 + double(a) / k, j - 0.5 + double(b) / k);
        double v = -1e300;
        for (int h = 0; h < 3; ++h) {
          const Vec3 q = s->at_height(p, heights[h]);
          v = std::max(v,
                       sections[h].signed_distance(vdbops::dot(site.u, q), vdbops::dot(site.v, q)));
        }
        s->raster_[t * per_tile + size_t(b) * (k + 1) + a] = float(v);
      }
  });

  // Footprints, counted once per node (a tile's last row and column are the next one's first).
  auto clear_of_pegs = [&](const Vec3& p, double extra) {
    for (const KeepOut& o : site.keep_out)
      if (segment_distance(p, p, o.a, o.b) < o.radius + extra) return false;
    return true;
  };
  Vec3 centre;
  for (const auto& [i, j] : site.pixels) centre += at(i, j);
  centre = centre * (1.0 / double(site.pixels.size()));
  s->tile_used_.assign(tiles.size(), 0);
  size_t tongue_nodes = 0, groove_nodes = 0;
  double depth_sum = 0, deepest = 0, nearest = 1e300;
  for (size_t t = 0; t < tiles.size(); ++t) {
    const auto [i, j] = tiles[t];
    for (int b = 0; b < k; ++b)
      for (int a = 0; a < k; ++a) {
        const double v = s->raster_[t * per_tile + size_t(b) * (k + 1) + a];
        if (v > -g) continue;
        // The edits' boxes take in every tile where the profile has room for the groove: the
        // other faces and pegs cut the shape only within them (measured at each point's own
        // height there, at half the tongue's height here).
        s->tile_used_[t] = 1;
        const Vec3 p = at(i - 0.5 + double(a) / k, j - 0.5 + double(b) / k);
        const double other = s->other(s->at_height(p, 0.5 * H));
        if (other > -(H + c + g) || !clear_of_pegs(p, 0)) continue;
        ++groove_nodes;
        if (v > -(g + c) || other > -(H + 2 * c + g) || !clear_of_pegs(p, c)) continue;
        ++tongue_nodes;
        depth_sum += -v - (g + c);
        deepest = std::max(deepest, -v);
        const double dc = vdbops::norm(p - centre);
        if (dc < nearest) {
          nearest = dc;
          s->anchor_ = p;
        }
      }
  }
  const double q2 = s->q_ * s->q_;
  s->area_ = double(tongue_nodes) * q2;
  s->groove_area_ = double(groove_nodes) * q2;
  s->max_width_ = 2 * (deepest - (g + c));
  if (s->area_ < d.min_area || s->max_width_ < d.min_width) return nullptr;
  // A strip's depth below its edge grows linearly to half its width: the mean is a quarter.
  const double width = std::max(4 * depth_sum / double(tongue_nodes), s->q_);
  s->perimeter_ = 2 * (s->area_ / width + width);
  for (size_t t = 0; t < tiles.size(); ++t) {
    if (!s->tile_used_[t]) continue;
    const auto [i, j] = tiles[t];
    for (double di : {-0.5, 0.5})
      for (double dj : {-0.5, 0.5}) s->outline_.push_back(at(i + di, j + dj));
  }
  return s;
}

double TongueShape::profile(double pu, double pv) const {
  const double P = site_.pixel;
  const double x = (pu - vdbops::dot(site_.u, site_.origin)) / P;
  const double y = (pv - vdbops::dot(site_.v, site_.origin)) / P;
  const int i = int(std::floor(x + 0.5)), j = int(std::floor(y + 0.5));
  if (i < i0_ || j < j0_ || i >= i0_ + ni_ || j >= j0_ + nj_) return kReach;
  const int t = tile_of_[size_t(j - j0_) * ni_ + (i - i0_)];
  if (t < 0) return kReach;
  const double fx = std::clamp((x - (i - 0.5)) * k_, 0.0, double(k_));
  const double fy = std::clamp((y - (j - 0.5)) * k_, 0.0, double(k_));
  const int a = std::min(int(fx), k_ - 1), b = std::min(int(fy), k_ - 1);
  const double wx = fx - a, wy = fy - b;
  const float* r = &raster_[size_t(t) * (k_ + 1) * (k_ + 1)];
  auto val = [&](int aa, int bb) { return double(r[size_t(bb) * (k_ + 1) + aa]); };
  return (1 - wy) * ((1 - wx) * val(a, b) + wx * val(a + 1, b)) +
         wy * ((1 - wx) * val(a, b + 1) + wx * val(a + 1, b + 1));
}

Vec3 TongueShape::at_height(const Vec3& p, double t) const {
  return p + axis_ * (t / std::abs(vdbops::dot(axis_, site_.plane.normal)));
}

double TongueShape::height_of(const Vec3& x) const {
  return (vdbops::dot(axis_, site_.plane.normal) > 0 ? 1 : -1) * site_.plane.signed_distance(x);
}

double TongueShape::other(const Vec3& x) const {
  const bool female_pos = vdbops::dot(axis_, site_.plane.normal) > 0;
  const Vec3 p = at_height(x, -height_of(x));  // the male is measured at its face
  const auto& female = female_pos ? site_.pos_other : site_.neg_other;
  const auto& male = female_pos ? site_.neg_other : site_.pos_other;
  return std::max(max_distance(female, x), max_distance(male, p));
}

double TongueShape::sdf(const Vec3& x, bool groove) const {
  const double g = d_.groove_wall, c = clearance_, H = d_.height;
  const double t = height_of(x);
  const Vec3 foot = at_height(x, -t);  // along the axis onto the cut plane
  const double D = profile(vdbops::dot(site_.u, foot), vdbops::dot(site_.v, foot));
  const double inset = groove ? g : g + c;
  const double top = groove ? H + c : H;
  const double margin = groove ? H + c + g : H + 2 * c + g;
  // From a millimetre inside the male (no seam at its face) to the top; the groove opens a
  // millimetre early so its mouth is cleanly cut.
  double f = std::max({D + inset, other(x) + margin, -1.0 - t, t - top});
  if (!groove) f = std::max(f, (D + inset + t - (top - d_.chamfer)) / std::sqrt(2.0));
  for (const KeepOut& o : site_.keep_out)
    f = std::max(f, o.radius + (groove ? 0 : c) - segment_distance(x, x, o.a, o.b));
  return f;
}

std::vector<vdbops::Box3> TongueShape::tiles() const {
  // Tiles in blocks of 8 × 8 lattice pixels: few edits, each box a little larger than its
  // stretch of the strip.
  std::map<std::pair<int, int>, vdbops::Box3> blocks;
  const double P = site_.pixel;
  for (int j = 0; j < nj_; ++j)
    for (int i = 0; i < ni_; ++i) {
      const int t = tile_of_[size_t(j) * ni_ + i];
      if (t < 0 || !tile_used_[size_t(t)]) continue;
      const int li = i + i0_, lj = j + j0_;
      vdbops::Box3& b = blocks[{li >> 3, lj >> 3}];
      for (double di : {-0.5, 0.5})
        for (double dj : {-0.5, 0.5})
          for (double h : {-1.0, groove_depth_mm()})
            b.add(
                at_height(site_.origin + site_.u * ((li + di) * P) + site_.v * ((lj + dj) * P), h));
    }
  std::vector<vdbops::Box3> out;
  for (const auto& [key, b] : blocks) out.push_back(b);
  return out;
}

Vec3 tongue_axis(const TongueSite& site, const vdbops::TriangleMesh& mesh, const Vec3& normal) {
  vdbops::Box3 window;
  for (const auto& [i, j] : site.pixels)
    window.add(site.origin + site.u * (i * site.pixel) + site.v * (j * site.pixel));
  window = window.grown(2 * site.pixel);
  // The tongue must run along every wall the section crosses: perpendicular to their normals.
  // Σ ℓ m mᵀ over the crossing faces (ℓ the length of their trace on the plane): its smallest
  // eigenvector is the direction nearest perpendicular to them all (a plate: along the plate
  // and its cut edges; a tube's ring: the tube's axis, the normal itself).
  double M[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
  for (const auto& tri : mesh.triangles) {
    Vec3 ends[2];
    if (!vdbops::plane_crossing(mesh, tri, site.plane, ends)) continue;
    const Vec3 mid = (ends[0] + ends[1]) * 0.5;
    if (!window.contains(mid)) continue;
    const Vec3 &a = mesh.vertices[tri[0]], &b = mesh.vertices[tri[1]], &c = mesh.vertices[tri[2]];
    const Vec3 m = vdbops::normalized(vdbops::cross(b - a, c - a));
    const double length = vdbops::norm(ends[1] - ends[0]);
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 3; ++k) M[r][k] += length * m[r] * m[k];
  }
  const double trace = M[0][0] + M[1][1] + M[2][2];
  if (trace <= 0) return normal;
  // Power iteration on trace·I − M: its largest eigenvector is M's smallest.
  Vec3 e = normal;
  for (int it = 0; it < 100; ++it) {
    Vec3 next;
    for (int r = 0; r < 3; ++r)
      next[r] = trace * e[r] - (M[r][0] * e[0] + M[r][1] * e[1] + M[r][2] * e[2]);
    if (vdbops::norm(next) == 0) return normal;
    e = vdbops::normalized(next);
  }
  double lambda = 0;
  for (int r = 0; r < 3; ++r) lambda += e[r] * (M[r][0] * e[0] + M[r][1] * e[1] + M[r][2] * e[2]);
  if (lambda > 0.02 * trace) return normal;  // no direction runs along all the walls
  if (vdbops::dot(e, normal) < 0) e = e * -1.0;
  const double cos_lean = vdbops::dot(e, normal);
  // Under 2°: no lean to speak of; over 60°: a tongue that long sideways prints poorly.
  if (cos_lean > std::cos(2 * M_PI / 180) || cos_lean < 0.5) return normal;
  return e;
}

std::vector<vdbops::ShapeEdit> tongue_edits(const std::shared_ptr<const TongueShape>& shape,
                                            bool groove) {
  std::vector<vdbops::ShapeEdit> edits;
  for (const vdbops::Box3& b : shape->tiles())
    edits.push_back({[shape, groove](const Vec3& x) { return shape->sdf(x, groove); }, b, !groove});
  return edits;
}

}  // namespace chopper
