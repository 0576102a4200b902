// chopper-fidelity: how far a run's parts are from the input surface, both ways, away from the
// cuts. Reads OUTDIR/report.json (the input file, its units and scale, the cut planes and the
// connectors) and OUTDIR/assembled/part_*.stl (the parts in the model's frame). Samples points
// evenly by area (seeded) on the parts and on the input and takes each one's exact distance to
// the other surface (vdbops::TriangleIndex). Excluded: points within
// `band` of a cut plane (cut faces, labels, and the input where the seams run) and points on or
// near a connector (its peg, pocket or pin hole; a tongue's and groove's slab along its cut). Input
// samples of a closed, oriented input on a feature thinner than two output voxels are counted — a
// wall (the ray from the sample along its inward normal meets the input again within two voxels) or
// a gap (the same ray outward: a slot, the inside of a fold) — and the maximum over the others
// reported too, with where it is. (A ray, not a nearest point: beside an edge or a crease the
// nearest point is on the neighbouring face, which is no thin feature.) Prints one JSON object.
//   build/chopper-fidelity OUTDIR [--samples N] [--band MM]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <tuple>
#include <vector>

#include <nlohmann/json.hpp>

#include "src/input/mesh_reader.h"
#include "src/input/model_input.h"
#include "src/input/printer.h"
#include "vdb_ops/closest_point.h"
#include "vdb_ops/mesh_topology.h"
#include "vdb_ops/triangle_mesh.h"

namespace {

using vdbops::Vec3;

struct Sample {
  Vec3 p, normal;  ///< normal: unit, as the triangle winds
};

std::vector<Sample> sample_surface(const vdbops::TriangleMesh& m, size_t n, uint64_t seed) {
  std::vector<double> cumulative;
  double total = 0;
  for (const auto& t : m.triangles) {
    const Vec3 a = m.vertices[t[0]], b = m.vertices[t[1]], c = m.vertices[t[2]];
    total += 0.5 * vdbops::norm(vdbops::cross(b - a, c - a));
    cumulative.push_back(total);
  }
  std::mt19937_64 rng(seed);
  auto unit = [&] { return double(rng() >> 11) * (1.0 / 9007199254740992.0); };
  std::vector<Sample> out;
  if (total <= 0) return out;
  for (size_t s = 0; s < n; ++s) {
    const size_t t = size_t(std::lower_bound(cumulative.begin(), cumulative.end(), unit() * total) -
                            cumulative.begin());
    const auto& tri = m.triangles[std::min(t, m.triangles.size() - 1)];
    const double r1 = std::sqrt(unit()), r2 = unit();
    const Vec3 a = m.vertices[tri[0]], b = m.vertices[tri[1]], c = m.vertices[tri[2]];
    out.push_back({a * (1 - r1) + b * (r1 * (1 - r2)) + c * (r1 * r2),
                   vdbops::normalized(vdbops::cross(b - a, c - a))});
  }
  return out;
}

/// How far the ray from @p p (on the surface) along @p dir runs before it meets the surface
/// again, up to @p limit: sphere tracing on the exact distance (each step the distance to the
/// nearest triangle, which the ray cannot cross within). @p outward (±1) turns the triangles'
/// normals outward; @p own is the sample's outward normal.
double ray_reach(const vdbops::TriangleIndex& index, const Vec3& p, const Vec3& dir, double limit,
                 double outward, const Vec3& own) {
  double t = 1e-2 * limit;  // off its own face (whose distance is then t itself)
  // A knife edge thinner than that first step (a low-poly fin) is crossed by it: the start then
  // lies on the wrong side of its nearest triangle.
  const vdbops::TriangleIndex::Hit start = index.closest(p + dir * t, limit);
  const double side = vdbops::dot(p + dir * t - start.point, index.face_normal(start.triangle));
  if (side * outward * vdbops::dot(dir, own) < 0) return t;
  for (int step = 0; step < 200 && t < limit; ++step) {
    const double d = index.closest(p + dir * t, limit).distance;
    if (d < 1e-3 * limit) return t;
    t += d;
  }
  return limit;
}

/// mm: samples nearer than this are not tested for a rim (the maximum cannot be there).
constexpr double kRimFrom = 0.05;

struct Stats {
  size_t points = 0, excluded = 0;
  double mean = 0, p95 = 0, max = 0;
  Vec3 worst;  ///< where the maximum is
  /// Input samples on features thinner than two output voxels (the exception), and the
  /// maximum over the others; −1 when not classified (parts → input, or an open input).
  long thin = -1;
  long gaps = -1;  ///< of them, in a gap narrower than two voxels (the rest in a thin wall)
  /// Not thin by their own ray, farther than kRimFrom, but within a voxel of a thin point of the
  /// input: the rim of a thin plate (a feather's edge: its ray runs along the plate) and the
  /// last voxel of a thin tip.
  long rims = -1;
  double max_rim = -1;  ///< over the rim samples
  Vec3 worst_rim;
  double max_thick = -1;  ///< over the samples neither thin nor on a rim
  Vec3 worst_thick;
  double max_ray_thick = -1;  ///< over the samples not thin by their own ray (rims included)
};

nlohmann::json to_json(const Stats& s) {
  return {{"points", s.points},
          {"excluded", s.excluded},
          {"mean_mm", s.mean},
          {"p95_mm", s.p95},
          {"max_mm", s.max},
          {"worst_mm", {s.worst.x, s.worst.y, s.worst.z}},
          {"thin_points", s.thin},
          {"gap_points", s.gaps},
          {"rim_points", s.rims},
          {"max_rim_mm", s.max_rim},
          {"worst_rim_mm", {s.worst_rim.x, s.worst_rim.y, s.worst_rim.z}},
          {"max_thick_mm", s.max_thick},
          {"max_ray_thick_mm", s.max_ray_thick},
          {"worst_thick_mm", {s.worst_thick.x, s.worst_thick.y, s.worst_thick.z}}};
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
      double d, band;
    };
    struct Peg {
      Vec3 p, axis;
      double radius, half;
    };
    std::vector<Plane> planes;
    std::vector<Peg> pegs;
    for (const auto& c : r["tree"]["cuts"]) {
      // A tongue runs along the whole section: the slab it and its groove (0.2 mm deeper)
      // stand in is left out, not a cylinder.
      double slab = band;
      for (const auto& k : c["connectors"])
        if (k.contains("tongue"))
          slab = std::max(
              slab, k["depth_mm"].get<double>() + k["clearance_mm"].get<double>() + 0.2 + voxel);
      planes.push_back(
          {Vec3(c["normal"][0], c["normal"][1], c["normal"][2]), c["offset_mm"], slab});
      for (const auto& k : c["connectors"])
        if (!k.contains("tongue"))
          pegs.push_back({Vec3(k["position_mm"][0], k["position_mm"][1], k["position_mm"][2]),
                          Vec3(k["axis"][0], k["axis"][1], k["axis"][2]),
                          k["radius_mm"].get<double>() + k["clearance_mm"].get<double>() + voxel,
                          k["depth_mm"].get<double>() + k["clearance_mm"].get<double>() + voxel});
    }
    auto excluded = [&](const Vec3& p) {
      for (const Plane& q : planes)
        if (std::abs(vdbops::dot(q.n, p) - q.d) < q.band) return true;
      for (const Peg& g : pegs) {
        const Vec3 v = p - g.p;
        const double along = vdbops::dot(v, g.axis);
        if (std::abs(along) <= g.half && vdbops::norm(v - g.axis * along) <= g.radius) return true;
      }
      return false;
    };
    // A closed, oriented input's samples are classified: a ray along the normal, inward (or
    // outward), that meets the input within two voxels lies in a wall (or gap) thinner than
    // two.
    const vdbops::MeshTopology input_topo = vdbops::analyze_topology(input);
    const double outward = input_topo.signed_volume < 0 ? -1 : 1;
    const bool classify = input_topo.closed_manifold_oriented();
    const vdbops::TriangleIndex input_index(input);
    const vdbops::TriangleIndex parts_index(parts);
    // Where the rays along the outward normal @p out of input point @p p meet the input again
    // within two voxels: 1 inward (a thin wall), 2 outward only (a narrow gap), else 0.
    auto thin_by_ray = [&](const Vec3& p, const Vec3& out) {
      if (ray_reach(input_index, p, out * -1.0, 2 * voxel, outward, out) < 2 * voxel) return 1;
      if (ray_reach(input_index, p, out, 2 * voxel, outward, out) < 2 * voxel) return 2;
      return 0;
    };
    auto measure = [&](const vdbops::TriangleMesh& from, const vdbops::TriangleIndex& dist,
                       uint64_t seed, bool thin_test) {
      Stats s;
      if (thin_test)
        s.thin = 0, s.gaps = 0, s.rims = 0, s.max_rim = 0, s.max_thick = 0, s.max_ray_thick = 0;
      std::vector<double> d;
      std::vector<std::tuple<Vec3, Vec3, double>>
          others;  // not thin by ray: where, normal, how far
      for (const Sample& sample : sample_surface(from, samples, seed)) {
        const Vec3& p = sample.p;
        if (excluded(p)) {
          ++s.excluded;
          continue;
        }
        d.push_back(dist.closest(p).distance);
        if (d.back() >= s.max) s.max = d.back(), s.worst = p;
        if (!thin_test) continue;
        const Vec3 out = sample.normal * outward;
        const int thin = thin_by_ray(p, out);
        s.thin += thin != 0;
        s.gaps += thin == 2;
        if (thin == 0) others.emplace_back(p, out, d.back());
      }
      // Rims: a sample the maximum could come from (farther than kRimFrom) whose neighbours on
      // the input within a voxel include a thin one (16 points around it in its tangent plane,
      // put onto the input, tested as the samples are).
      auto thin_near = [&](const Vec3& p, const Vec3& n) {
        const Vec3 u = vdbops::normalized(
            vdbops::cross(n, std::abs(n.x) < 0.9 ? Vec3(1, 0, 0) : Vec3(0, 1, 0)));
        const Vec3 w = vdbops::cross(n, u);
        for (double r : {0.5 * voxel, voxel})
          for (int k = 0; k < 8; ++k) {
            const double a = k * M_PI / 4;
            const auto hit = input_index.closest(p + (u * std::cos(a) + w * std::sin(a)) * r);
            if (thin_by_ray(hit.point, input_index.face_normal(hit.triangle) * outward))
              return true;
          }
        return false;
      };
      for (const auto& [p, n, dp] : others) {
        s.max_ray_thick = std::max(s.max_ray_thick, dp);
        if (dp > kRimFrom && thin_near(p, n)) {
          ++s.rims;
          if (dp > s.max_rim) s.max_rim = dp, s.worst_rim = p;
        } else if (dp >= s.max_thick) {
          s.max_thick = dp;
          s.worst_thick = p;
        }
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
    const nlohmann::json out = {
        {"band_mm", band},
        {"parts_to_input", to_json(measure(parts, input_index, 1, false))},
        {"input_to_parts", to_json(measure(input, parts_index, 2, classify))}};
    std::printf("%s\n", out.dump(1).c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "chopper-fidelity: %s: %s\n", argv[1], e.what());
    return 2;
  }
  return 0;
}
