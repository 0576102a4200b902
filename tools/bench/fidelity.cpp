// chopper-fidelity: how far a run's parts are from the input surface, both ways, away from the
// cuts. Reads OUTDIR/report.json (the input file, its units and scale, the cut planes and the
// connectors) and OUTDIR/assembled/part_*.stl (the parts in the model's frame). Samples points
// evenly by area (seeded) on the parts and on the input and takes each one's exact distance to
// the other surface (nearest triangle through a uniform grid). Excluded: points within
// `band` of a cut plane (cut faces, labels, and the input where the seams run) and points on or
// near a connector (its peg, pocket or pin hole). Prints one JSON object.
//   build/chopper-fidelity OUTDIR [--samples N] [--band MM]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "src/input/mesh_reader.h"
#include "src/input/model_input.h"
#include "src/input/printer.h"
#include "vdb_ops/triangle_mesh.h"

namespace {

using vdbops::Vec3;

Vec3 closest_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  // Ericson, Real-Time Collision Detection 5.1.5: by Voronoi regions of the triangle.
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = vdbops::dot(ab, ap), d2 = vdbops::dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vec3 bp = p - b;
  const double d3 = vdbops::dot(ab, bp), d4 = vdbops::dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + ab * (d1 / (d1 - d3));
  const Vec3 cp = p - c;
  const double d5 = vdbops::dot(ab, cp), d6 = vdbops::dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + ac * (d2 / (d2 - d6));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  const double denom = 1 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

/// Exact distance to a triangle set: triangles bucketed by the cells their boxes touch,
/// searched in growing shells of cells until no closer triangle can remain.
class Distance {
 public:
  explicit Distance(const vdbops::TriangleMesh& m) : m_(m) {
    const vdbops::Box3 b = vdbops::bounds(m);
    lo_ = b.lo;
    const Vec3 size = b.hi - b.lo;
    const double volume = std::max(1e-9, size.x * size.y * size.z);
    cell_ = std::max(std::cbrt(volume / std::max<size_t>(1, m.triangles.size())) * 2,
                     std::max({size.x, size.y, size.z}) / 256);
    for (int a = 0; a < 3; ++a) n_[a] = std::max(1, int(std::ceil(size[a] / cell_)));
    cells_.resize(size_t(n_[0]) * n_[1] * n_[2]);
    for (size_t t = 0; t < m.triangles.size(); ++t) {
      vdbops::Box3 tb;
      for (uint32_t v : m.triangles[t]) tb.add(m.vertices[v]);
      int c0[3], c1[3];
      for (int a = 0; a < 3; ++a) {
        c0[a] = clamp_cell(int((tb.lo[a] - lo_[a]) / cell_), a);
        c1[a] = clamp_cell(int((tb.hi[a] - lo_[a]) / cell_), a);
      }
      for (int i = c0[0]; i <= c1[0]; ++i)
        for (int j = c0[1]; j <= c1[1]; ++j)
          for (int k = c0[2]; k <= c1[2]; ++k) cells_[index(i, j, k)].push_back(uint32_t(t));
    }
  }

  double operator()(const Vec3& p) const {
    int c[3];
    for (int a = 0; a < 3; ++a) c[a] = clamp_cell(int((p[a] - lo_[a]) / cell_), a);
    double best = 1e300;
    const int reach = std::max({n_[0], n_[1], n_[2]});
    for (int r = 0; r <= reach; ++r) {
      // Every triangle in shell r is at least (r − 1) cells away (p may sit anywhere in its
      // cell, or outside the grid's box in the clamped cell).
      if (best < 1e300 && (r - 1) * cell_ > best) break;
      for (int i = c[0] - r; i <= c[0] + r; ++i)
        for (int j = c[1] - r; j <= c[1] + r; ++j)
          for (int k = c[2] - r; k <= c[2] + r; ++k) {
            if (std::max({std::abs(i - c[0]), std::abs(j - c[1]), std::abs(k - c[2])}) != r)
              continue;
            if (i < 0 || j < 0 || k < 0 || i >= n_[0] || j >= n_[1] || k >= n_[2]) continue;
            for (uint32_t t : cells_[index(i, j, k)]) {
              const auto& tri = m_.triangles[t];
              const Vec3 q = closest_on_triangle(p, m_.vertices[tri[0]], m_.vertices[tri[1]],
                                                 m_.vertices[tri[2]]);
              best = std::min(best, vdbops::norm(q - p));
            }
          }
    }
    return best;
  }

 private:
  int clamp_cell(int c, int a) const { return std::clamp(c, 0, n_[a] - 1); }
  size_t index(int i, int j, int k) const { return (size_t(k) * n_[1] + j) * n_[0] + i; }
  const vdbops::TriangleMesh& m_;
  Vec3 lo_;
  double cell_ = 1;
  int n_[3] = {1, 1, 1};
  std::vector<std::vector<uint32_t>> cells_;
};

std::vector<Vec3> sample_surface(const vdbops::TriangleMesh& m, size_t n, uint64_t seed) {
  std::vector<double> cumulative;
  double total = 0;
  for (const auto& t : m.triangles) {
    const Vec3 a = m.vertices[t[0]], b = m.vertices[t[1]], c = m.vertices[t[2]];
    total += 0.5 * vdbops::norm(vdbops::cross(b - a, c - a));
    cumulative.push_back(total);
  }
  std::mt19937_64 rng(seed);
  auto unit = [&] { return double(rng() >> 11) * (1.0 / 9007199254740992.0); };
  std::vector<Vec3> out;
  if (total <= 0) return out;
  for (size_t s = 0; s < n; ++s) {
    const size_t t = size_t(std::lower_bound(cumulative.begin(), cumulative.end(), unit() * total) -
                            cumulative.begin());
    const auto& tri = m.triangles[std::min(t, m.triangles.size() - 1)];
    const double r1 = std::sqrt(unit()), r2 = unit();
    const Vec3 a = m.vertices[tri[0]], b = m.vertices[tri[1]], c = m.vertices[tri[2]];
    out.push_back(a * (1 - r1) + b * (r1 * (1 - r2)) + c * (r1 * r2));
  }
  return out;
}

struct Stats {
  size_t points = 0, excluded = 0;
  double mean = 0, p95 = 0, max = 0;
};

nlohmann::json to_json(const Stats& s) {
  return {{"points", s.points},
          {"excluded", s.excluded},
          {"mean_mm", s.mean},
          {"p95_mm", s.p95},
          {"max_mm", s.max}};
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: chopper-fidelity OUTDIR [--samples N] [--band MM]\n");
    return 2;
  }
  namespace fs = std::filesystem;
  const fs::path dir = argv[1];
  size_t samples = 200000;
  double band = -1;
  for (int i = 2; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--samples") samples = size_t(std::stoul(argv[i + 1]));
    if (a == "--band") band = std::stod(argv[i + 1]);
  }
  try {
    std::ifstream in(dir / "report.json");
    const nlohmann::json r = nlohmann::json::parse(in);
    const double voxel = r["settings"]["voxel_size_mm"];
    if (band < 0) band = voxel + 1.0;  // cut faces, and labels sunk up to ~0.6 mm
    chopper::LoadOptions load;
    load.scale = chopper::unit_scale(r["settings"]["units"]) * r["settings"]["scale"].get<double>();
    const vdbops::TriangleMesh input = chopper::load_model(r["input"]["file"], load).mesh;
    vdbops::TriangleMesh parts;
    for (const auto& p : r["parts"])
      vdbops::append(
          parts, chopper::read_mesh((dir / p["assembled_file"].get<std::string>()).string()).mesh);
    struct Plane {
      Vec3 n;
      double d;
    };
    struct Peg {
      Vec3 p, axis;
      double radius, half;
    };
    std::vector<Plane> planes;
    std::vector<Peg> pegs;
    for (const auto& c : r["tree"]["cuts"]) {
      planes.push_back({Vec3(c["normal"][0], c["normal"][1], c["normal"][2]), c["offset_mm"]});
      for (const auto& k : c["connectors"])
        pegs.push_back({Vec3(k["position_mm"][0], k["position_mm"][1], k["position_mm"][2]),
                        Vec3(k["axis"][0], k["axis"][1], k["axis"][2]),
                        k["radius_mm"].get<double>() + k["clearance_mm"].get<double>() + voxel,
                        k["depth_mm"].get<double>() + k["clearance_mm"].get<double>() + voxel});
    }
    auto excluded = [&](const Vec3& p) {
      for (const Plane& q : planes)
        if (std::abs(vdbops::dot(q.n, p) - q.d) < band) return true;
      for (const Peg& g : pegs) {
        const Vec3 v = p - g.p;
        const double along = vdbops::dot(v, g.axis);
        if (std::abs(along) <= g.half && vdbops::norm(v - g.axis * along) <= g.radius) return true;
      }
      return false;
    };
    auto measure = [&](const vdbops::TriangleMesh& from, const vdbops::TriangleMesh& to,
                       uint64_t seed) {
      const Distance dist(to);
      Stats s;
      std::vector<double> d;
      for (const Vec3& p : sample_surface(from, samples, seed)) {
        if (excluded(p)) {
          ++s.excluded;
          continue;
        }
        d.push_back(dist(p));
      }
      s.points = d.size();
      if (d.empty()) return s;
      for (double x : d) s.mean += x;
      s.mean /= double(d.size());
      std::sort(d.begin(), d.end());
      s.p95 = d[std::min(d.size() - 1, size_t(0.95 * double(d.size())))];
      s.max = d.back();
      return s;
    };
    const nlohmann::json out = {{"band_mm", band},
                                {"parts_to_input", to_json(measure(parts, input, 1))},
                                {"input_to_parts", to_json(measure(input, parts, 2))}};
    std::printf("%s\n", out.dump(1).c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "chopper-fidelity: %s: %s\n", argv[1], e.what());
    return 2;
  }
  return 0;
}
