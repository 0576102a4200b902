// chopper-make-samples OUTDIR: writes the project's own sample models (samples/README.md).
// chopper-make-samples --sculpture VOXEL_MM OUT.stl: the sculpture alone, meshed at that voxel
// (the same shape at any triangle count, for tools/bench/large.py's scaling study).
// Every sample is generated here from implicit shapes, so the repository ships no third-party
// meshes. Deterministic: the same binary writes the same files.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "src/kit/mesh_writer.h"
#include "vdb_ops/mesh_topology.h"
#include "vdb_ops/sdf_from_function.h"
#include "vdb_ops/sdf_to_mesh.h"

using vdbops::Vec3;

namespace {

double sphere(const Vec3& p, const Vec3& c, double r) {
  return vdbops::norm(p - c) - r;
}

double capsule(const Vec3& p, const Vec3& a, const Vec3& b, double r) {
  const Vec3 ab = b - a;
  const double t = std::clamp(vdbops::dot(p - a, ab) / vdbops::dot(ab, ab), 0.0, 1.0);
  return vdbops::norm(p - (a + ab * t)) - r;
}

/// Polynomial smooth minimum (blend radius k, mm).
double smin(double a, double b, double k) {
  const double h = std::clamp(0.5 + 0.5 * (b - a) / k, 0.0, 1.0);
  return b * (1 - h) + a * h - k * h * (1 - h);
}

/// A standing figure on a plinth, ~330 mm tall: bigger than a desktop printer, with thin limbs,
/// a mirror plane (x = 0) and concave joints — what Chopper is for.
double sculpture(const Vec3& p) {
  double d = vdbops::box_distance(p, {0, 0, 10}, {70, 50, 10});  // plinth
  const double k = 8;
  d = smin(d, capsule(p, {-22, 0, 20}, {-20, 4, 150}, 14), k);  // legs
  d = smin(d, capsule(p, {22, 0, 20}, {20, 4, 150}, 14), k);
  d = smin(d, capsule(p, {0, 4, 150}, {0, 0, 240}, 34), k);       // torso
  d = smin(d, capsule(p, {-34, 0, 235}, {-75, 10, 170}, 10), k);  // arms
  d = smin(d, capsule(p, {34, 0, 235}, {75, 10, 170}, 10), k);
  d = smin(d, capsule(p, {0, 0, 265}, {0, 0, 280}, 11), 6);  // neck
  d = smin(d, sphere(p, {0, -2, 302}, 27), 6);               // head
  return d;
}

/// A lumpy boulder ~120 mm across: the base of the "scan" sample.
double boulder(const Vec3& p) {
  const Vec3 c(0, 0, 55);
  const Vec3 q = p - c;
  const double bumps =
      4.0 * std::sin(0.11 * q.x) * std::sin(0.13 * q.y + 1.0) * std::sin(0.09 * q.z + 2.0) +
      2.0 * std::sin(0.31 * q.x + 0.7) * std::sin(0.27 * q.z);
  return vdbops::norm(Vec3(q.x, q.y * 1.15, q.z * 0.9)) - 55 + bumps;
}

/// Deterministic hash noise in [-1, 1].
double noise(uint32_t i) {
  i ^= i >> 16;
  i *= 0x7feb352dU;
  i ^= i >> 15;
  i *= 0x846ca68bU;
  i ^= i >> 16;
  return double(i) / double(UINT32_MAX) * 2.0 - 1.0;
}

vdbops::TriangleMesh mesh_of(double (*f)(const Vec3&), const vdbops::Box3& b, double h,
                             double adaptivity) {
  const vdbops::SdfGrid sdf = vdbops::sdf_from_function([f](const Vec3& p) { return f(p); }, b, h);
  return vdbops::sdf_to_mesh(sdf, {adaptivity});
}

/// Boulder with holes punched through its surface (three open caps) and jittered vertices:
/// an open, noisy range-scan stand-in.
vdbops::TriangleMesh scan_with_holes() {
  vdbops::Box3 b;
  b.add({-70, -70, -10});
  b.add({70, 70, 120});
  vdbops::TriangleMesh m = mesh_of(boulder, b, 2.0, 0.0);
  for (uint32_t i = 0; i < m.vertices.size(); ++i)
    m.vertices[i] += Vec3(noise(3 * i), noise(3 * i + 1), noise(3 * i + 2)) * 0.4;
  const Vec3 holes[3] = {{0, 0, 115}, {60, 0, 55}, {-25, -45, 30}};
  const double radius[3] = {22, 14, 10};
  vdbops::TriangleMesh out;
  out.vertices = m.vertices;
  for (const auto& t : m.triangles) {
    const Vec3 c = (m.vertices[t[0]] + m.vertices[t[1]] + m.vertices[t[2]]) / 3.0;
    bool keep = true;
    for (int k = 0; k < 3; ++k) keep &= vdbops::norm(c - holes[k]) > radius[k];
    if (keep) out.triangles.push_back(t);
  }
  return out;
}

/// Three boxes as a polygon soup: two share an edge (non-manifold), a third overlaps both, and
/// one face is duplicated: a broken CAD-export stand-in, 180 mm long.
vdbops::TriangleMesh nonmanifold_assembly() {
  vdbops::TriangleMesh out;
  auto add_box = [&](const Vec3& lo, const Vec3& hi) {
    vdbops::append(out, vdbops::box_mesh(lo, hi));
  };
  add_box({0, 0, 0}, {60, 60, 60});
  add_box({60, 60, 0}, {120, 120, 60});       // shares the edge x = y = 60 with the first
  add_box({90, 30, 20}, {180, 80, 50});       // overlaps the second
  out.triangles.push_back(out.triangles[0]);  // duplicate face
  return out;
}

void write_ply_ascii(const std::string& path, const vdbops::TriangleMesh& m) {
  FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw std::runtime_error(path + ": cannot create file");
  std::fprintf(f,
               "ply\nformat ascii 1.0\ncomment chopper-make-samples\nelement vertex %zu\n"
               "property float x\nproperty float y\nproperty float z\nelement face %zu\n"
               "property list uchar int vertex_indices\nend_header\n",
               m.vertices.size(), m.triangles.size());
  for (const auto& v : m.vertices) std::fprintf(f, "%g %g %g\n", v.x, v.y, v.z);
  for (const auto& t : m.triangles) std::fprintf(f, "3 %u %u %u\n", t[0], t[1], t[2]);
  std::fclose(f);
}

vdbops::TriangleMesh sculpture_mesh(double h, double adaptivity) {
  vdbops::Box3 b;
  b.add({-90, -60, -2});
  b.add({90, 60, 335});
  return mesh_of(sculpture, b, h, adaptivity);
}

}  // namespace

int main(int argc, char** argv) {
  const bool one = argc == 4 && std::string(argv[1]) == "--sculpture";
  if (argc != 2 && !one) {
    std::fprintf(stderr,
                 "usage: chopper-make-samples OUTDIR\n"
                 "       chopper-make-samples --sculpture VOXEL_MM OUT.stl\n");
    return 2;
  }
  try {
    if (one) {
      const double h = std::atof(argv[2]);
      if (!(h >= 0.1 && h <= 20)) throw std::runtime_error("VOXEL_MM must be in [0.1, 20]");
      const vdbops::TriangleMesh m = sculpture_mesh(h, 0.0);
      chopper::write_stl(argv[3], m);
      std::printf("wrote %s (%zu triangles)\n", argv[3], m.triangles.size());
      return 0;
    }
    const std::string dir = argv[1];
    const vdbops::TriangleMesh figure = sculpture_mesh(2.5, 0.2);
    chopper::write_stl(dir + "/sculpture.stl", figure);
    chopper::write_obj(dir + "/scan_holes.obj", scan_with_holes());
    write_ply_ascii(dir + "/assembly_nonmanifold.ply", nonmanifold_assembly());
    std::printf(
        "wrote sculpture.stl (%zu triangles), scan_holes.obj, assembly_nonmanifold.ply to %s\n",
        figure.triangles.size(), argv[1]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "chopper-make-samples: %s\n", e.what());
    return 1;
  }
  return 0;
}
