#include "symmetry.h"

#include <cmath>

#include <tbb/parallel_for.h>

namespace chopper {

using vdbops::Vec3;

namespace {

Vec3 reflect(const Vec3& p, const vdbops::Plane& m) {
  return p - m.normal * (2 * m.signed_distance(p));
}

}  // namespace

std::optional<SymmetryPlane> detect_symmetry(const vdbops::SdfGrid& grid,
                                             const vdbops::SolidSamples& samples, int directions,
                                             size_t max_samples, double accept) {
  if (samples.interior.empty() || samples.surface.points.empty()) return std::nullopt;
  Vec3 centre;
  for (const auto& p : samples.interior) centre += p.d();
  centre = centre / double(samples.interior.size());
  std::vector<Vec3> pts;
  const size_t stride = std::max<size_t>(1, samples.surface.points.size() / max_samples);
  for (size_t i = 0; i < samples.surface.points.size(); i += stride)
    pts.push_back(samples.surface.points[i].d());
  const double tol = 1.5 * grid.voxel_size();
  std::vector<double> score(static_cast<size_t>(directions), 0.0);
  std::vector<Vec3> normals(static_cast<size_t>(directions));
  // Fibonacci points on the upper hemisphere: one of each ± pair.
  for (int k = 0; k < directions; ++k) {
    const double z = 1.0 - (k + 0.5) / directions, r = std::sqrt(1 - z * z);
    const double a = k * 2.399963229728653;
    normals[k] = Vec3(r * std::cos(a), r * std::sin(a), z);
  }
  // The world axes too: many models are modelled upright and mirrored about one of them.
  normals.push_back({1, 0, 0});
  normals.push_back({0, 1, 0});
  normals.push_back({0, 0, 1});
  score.resize(normals.size());
  auto evaluate = [&](const Vec3& n) {
    const vdbops::Plane m{n, vdbops::dot(n, centre)};
    size_t hit = 0;
    for (const Vec3& p : pts) hit += std::abs(grid.sample(reflect(p, m))) < tol;
    return double(hit) / double(pts.size());
  };
  tbb::parallel_for(size_t(0), normals.size(), [&](size_t k) { score[k] = evaluate(normals[k]); });
  size_t best = 0;
  for (size_t k = 1; k < normals.size(); ++k)
    if (score[k] > score[best]) best = k;
  // Refine the best direction: tilts of 4, 2, 1 and 0.5 degrees about two perpendicular axes.
  Vec3 n = normals[best];
  double s = score[best];
  for (double step : {4.0, 2.0, 1.0, 0.5}) {
    const double a = step * M_PI / 180;
    bool improved = true;
    while (improved) {
      improved = false;
      const Vec3 e1 =
          vdbops::normalized(vdbops::cross(n, std::abs(n.x) < 0.9 ? Vec3(1, 0, 0) : Vec3(0, 1, 0)));
      const Vec3 e2 = vdbops::cross(n, e1);
      const Vec3 tries[4] = {vdbops::normalized(n + e1 * a), vdbops::normalized(n - e1 * a),
                             vdbops::normalized(n + e2 * a), vdbops::normalized(n - e2 * a)};
      for (const Vec3& t : tries) {
        const double st = evaluate(t);
        if (st > s) {
          s = st;
          n = t;
          improved = true;
        }
      }
    }
  }
  if (s < accept) return std::nullopt;
  return SymmetryPlane{{n, vdbops::dot(n, centre)}, s};
}

MirrorMatch::MirrorMatch(const std::vector<CutPoints>& cuts, const vdbops::Plane& mirror, double d0)
    : mirror_(mirror), d0_(d0) {
  for (const auto& c : cuts) points_.insert(points_.end(), c.points.begin(), c.points.end());
  for (const Vec3& q : points_) reflected_.push_back(reflect(q, mirror));
  for (const Vec3& p : points_) {
    double best = 1e300;
    for (const Vec3& r : reflected_) best = std::min(best, vdbops::norm(p - r));
    nearest_.push_back(best);
  }
}

double MirrorMatch::with(const std::vector<Vec3>& extra) const {
  const size_t n = points_.size() + extra.size();
  if (n == 0) return 0;
  std::vector<Vec3> extra_reflected;
  for (const Vec3& q : extra) extra_reflected.push_back(reflect(q, mirror_));
  double sum = 0;
  for (size_t i = 0; i < points_.size(); ++i) {
    double best = nearest_[i];
    for (const Vec3& r : extra_reflected) best = std::min(best, vdbops::norm(points_[i] - r));
    sum += best * best;
  }
  for (const Vec3& p : extra) {
    double best = 1e300;
    for (const Vec3& r : reflected_) best = std::min(best, vdbops::norm(p - r));
    for (const Vec3& r : extra_reflected) best = std::min(best, vdbops::norm(p - r));
    sum += best * best;
  }
  return std::sqrt(sum / double(n)) / d0_;
}

double objective_symmetry(const std::vector<CutPoints>& cuts, const vdbops::Plane& mirror,
                          double d0) {
  return MirrorMatch(cuts, mirror, d0).with({});
}

}  // namespace chopper
