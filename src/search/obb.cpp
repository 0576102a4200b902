#include "obb.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

namespace chopper {

using vdbops::Vec3;

Frame frame_on_normal(const Vec3& n) {
  const Vec3 a =
      std::abs(n.x) < 0.6 ? Vec3(1, 0, 0) : (std::abs(n.y) < 0.6 ? Vec3(0, 1, 0) : Vec3(0, 0, 1));
  const Vec3 u = vdbops::normalized(vdbops::cross(n, a));
  return Frame{{n, u, vdbops::cross(n, u)}};
}

OrientedBox box_in_frame(const std::vector<vdbops::Vec3f>& points,
                         const std::vector<uint32_t>& subset, const Frame& frame) {
  OrientedBox b;
  b.frame = frame;
  b.lo = Vec3(1e300, 1e300, 1e300);
  b.hi = -b.lo;
  for (uint32_t i : subset) {
    const Vec3 p = points[i].d();
    for (int k = 0; k < 3; ++k) {
      const double t = vdbops::dot(frame.axis[k], p);
      b.lo[k] = std::min(b.lo[k], t);
      b.hi[k] = std::max(b.hi[k], t);
    }
  }
  return b;
}

namespace {

using P2 = std::array<double, 2>;

double cross(const P2& o, const P2& a, const P2& b) {
  return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
}

/// Drops the points strictly inside the octagon of the extremes along x, y, x + y and x − y
/// (Akl–Toussaint): none of them is a hull vertex, and they are most of a compact cloud.
void drop_interior(std::vector<P2>& p) {
  if (p.size() < 64) return;
  // Extremes in counter-clockwise order of direction: min y, max x − y, max x, max x + y, ...
  const double dir[8][2] = {{0, -1}, {1, -1}, {1, 0}, {1, 1}, {0, 1}, {-1, 1}, {-1, 0}, {-1, -1}};
  // One pass for all eight (the cloud is read once, not eight times); ties go to the first.
  std::array<P2, 8> ext;
  std::array<double, 8> best;
  best.fill(-1e300);
  for (const P2& q : p)
    for (int d = 0; d < 8; ++d) {
      const double t = dir[d][0] * q[0] + dir[d][1] * q[1];
      if (t > best[d]) {
        best[d] = t;
        ext[d] = q;
      }
    }
  std::vector<P2> oct;
  for (const P2& e : ext)
    if (oct.empty() || (e != oct.back() && e != oct.front())) oct.push_back(e);
  if (oct.size() < 3) return;
  auto strictly_inside = [&](const P2& q) {
    for (size_t i = 0; i < oct.size(); ++i)
      if (!(cross(oct[i], oct[(i + 1) % oct.size()], q) > 0)) return false;
    return true;
  };
  p.erase(std::remove_if(p.begin(), p.end(), strictly_inside), p.end());
}

std::vector<P2> hull(std::vector<P2> p) {
  drop_interior(p);
  std::sort(p.begin(), p.end());
  p.erase(std::unique(p.begin(), p.end()), p.end());
  if (p.size() < 3) return p;
  std::vector<P2> h(2 * p.size());
  size_t k = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i - 1]) <= 0) --k;
    h[k++] = p[i - 1];
  }
  h.resize(k - 1);
  return h;
}

/// Angle of the minimum-area bounding rectangle of a convex polygon (rotating calipers: one
/// side of the optimum lies on a hull edge).
double min_area_angle(const std::vector<P2>& h) {
  double best_area = 1e300, best_angle = 0;
  for (size_t i = 0; i < h.size(); ++i) {
    const P2& a = h[i];
    const P2& b = h[(i + 1) % h.size()];
    const double ang = std::atan2(b[1] - a[1], b[0] - a[0]);
    const double c = std::cos(ang), s = std::sin(ang);
    double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
    for (const P2& p : h) {
      const double x = c * p[0] + s * p[1], y = -s * p[0] + c * p[1];
      x0 = std::min(x0, x);
      x1 = std::max(x1, x);
      y0 = std::min(y0, y);
      y1 = std::max(y1, y);
    }
    const double area = (x1 - x0) * (y1 - y0);
    if (area < best_area) {
      best_area = area;
      best_angle = ang;
    }
  }
  return best_angle;
}

double box_volume(const OrientedBox& b) {
  const Vec3 s = b.size();
  return s.x * s.y * s.z;
}

}  // namespace

std::vector<std::array<double, 2>> convex_hull_2d(std::vector<std::array<double, 2>> pts) {
  return hull(std::move(pts));
}

void convex_hull_2d(std::vector<std::array<double, 2>> pts, double& area, double& perimeter) {
  const std::vector<P2> h = hull(std::move(pts));
  area = 0;
  perimeter = 0;
  for (size_t i = 0; i < h.size(); ++i) {
    const P2& a = h[i];
    const P2& b = h[(i + 1) % h.size()];
    area += a[0] * b[1] - b[0] * a[1];
    perimeter += std::hypot(b[0] - a[0], b[1] - a[1]);
  }
  area = std::abs(area) * 0.5;
}

OrientedBox minimum_obb(const std::vector<vdbops::Vec3f>& points,
                        const std::vector<uint32_t>& subset, const std::vector<uint32_t>& boundary,
                        size_t max_points) {
  std::vector<uint32_t> sample;
  const size_t stride = std::max<size_t>(1, subset.size() / max_points);
  for (size_t i = 0; i < subset.size(); i += stride) sample.push_back(subset[i]);
  if (sample.empty()) return OrientedBox{};
  // PCA.
  Vec3 mean;
  for (uint32_t i : sample) mean += points[i].d();
  mean = mean / double(sample.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (uint32_t i : sample) {
    const Vec3 d = points[i].d() - mean;
    const Eigen::Vector3d e(d.x, d.y, d.z);
    cov += e * e.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  Frame f;
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d v = eig.eigenvectors().col(2 - k);
    f.axis[k] = vdbops::normalized(Vec3(v.x(), v.y(), v.z()));
  }
  f.axis[2] = vdbops::cross(f.axis[0], f.axis[1]);
  OrientedBox best = box_in_frame(points, sample, f);
  // Rounds of 2D minimum rectangles about each axis.
  for (int round = 0; round < 3; ++round) {
    for (int k = 0; k < 3; ++k) {
      const Vec3 ax = best.frame.axis[k], u = best.frame.axis[(k + 1) % 3],
                 v = best.frame.axis[(k + 2) % 3];
      std::vector<P2> proj;
      proj.reserve(sample.size());
      for (uint32_t i : sample) {
        const Vec3 p = points[i].d();
        proj.push_back({vdbops::dot(u, p), vdbops::dot(v, p)});
      }
      const double ang = min_area_angle(hull(proj));
      const double c = std::cos(ang), s = std::sin(ang);
      Frame g = best.frame;
      g.axis[(k + 1) % 3] = vdbops::normalized(u * c + v * s);
      g.axis[(k + 2) % 3] = vdbops::normalized(vdbops::cross(ax, g.axis[(k + 1) % 3]));
      const OrientedBox cand = box_in_frame(points, sample, g);
      if (box_volume(cand) < box_volume(best)) best = cand;
    }
  }
  return box_in_frame(points, boundary.empty() ? subset : boundary, best.frame);
}

}  // namespace chopper
