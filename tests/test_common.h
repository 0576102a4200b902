/// @file test_common.h
/// @brief Shared fixtures: analytic meshes, ways to break them, and helpers to run the real
/// executable. Set CHOPPER_TEST_EXPORT=DIR to dump the meshes tests build as OBJ files.
#pragma once

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <string>

#include "src/kit/mesh_writer.h"
#include "vdb_ops/mesh_topology.h"
#include "vdb_ops/triangle_mesh.h"

namespace test {

using vdbops::TriangleMesh;
using vdbops::Vec3;

/// @p m with every triangle cut into four at its edges' midpoints, @p levels times (flat: the
/// new vertices stay on the old faces), welded.
inline TriangleMesh subdivided(TriangleMesh m, int levels) {
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<uint32_t, uint32_t>, uint32_t> mid;
    auto midpoint = [&](uint32_t a, uint32_t b) {
      const auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      m.vertices.push_back((m.vertices[a] + m.vertices[b]) * 0.5);
      return mid[key] = uint32_t(m.vertices.size() - 1);
    };
    std::vector<std::array<uint32_t, 3>> next;
    for (const auto& f : m.triangles) {
      const uint32_t a = midpoint(f[0], f[1]), b = midpoint(f[1], f[2]), d = midpoint(f[2], f[0]);
      next.push_back({f[0], a, d});
      next.push_back({f[1], b, a});
      next.push_back({f[2], d, b});
      next.push_back({a, b, d});
    }
    m.triangles = next;
  }
  return m;
}

/// Icosphere of radius @p r (subdivided @p levels times), outward oriented.
inline TriangleMesh icosphere(double r, int levels, const Vec3& c = {}) {
  const double t = (1 + std::sqrt(5.0)) / 2;
  TriangleMesh m;
  m.vertices = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  m.triangles = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                 {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                 {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                 {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  m = subdivided(std::move(m), levels);
  for (auto& v : m.vertices) v = vdbops::normalized(v) * r + c;
  return m;
}

using vdbops::box_mesh;

/// Torus around z with major radius @p R and minor radius @p r, outward oriented.
inline TriangleMesh torus_mesh(double R, double r, int nu = 96, int nv = 48) {
  TriangleMesh m;
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const double u = 2 * M_PI * i / nu, v = 2 * M_PI * j / nv;
      m.vertices.emplace_back((R + r * std::cos(v)) * std::cos(u),
                              (R + r * std::cos(v)) * std::sin(u), r * std::sin(v));
    }
  auto id = [&](int i, int j) { return uint32_t((i % nu) * nv + (j % nv)); };
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      m.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return m;
}

/// Remove the faces whose centroid lies within @p radius of @p centre (punch a hole).
inline TriangleMesh punch_hole(const TriangleMesh& m, const Vec3& centre, double radius) {
  TriangleMesh out;
  out.vertices = m.vertices;
  for (const auto& t : m.triangles) {
    const Vec3 c = (m.vertices[t[0]] + m.vertices[t[1]] + m.vertices[t[2]]) / 3.0;
    if (vdbops::norm(c - centre) > radius) out.triangles.push_back(t);
  }
  return out;
}

inline TriangleMesh flip_random_faces(TriangleMesh m, double fraction, unsigned seed) {
  std::mt19937 rng(seed);
  std::bernoulli_distribution flip(fraction);
  for (auto& t : m.triangles)
    if (flip(rng)) std::swap(t[1], t[2]);
  return m;
}

inline TriangleMesh duplicate_random_faces(TriangleMesh m, double fraction, unsigned seed) {
  std::mt19937 rng(seed);
  std::bernoulli_distribution dup(fraction);
  const size_t n = m.triangles.size();
  for (size_t i = 0; i < n; ++i)
    if (dup(rng)) m.triangles.push_back(m.triangles[i]);
  return m;
}

/// A square tube along x: outer section @p w × @p h (y, z from 0), walls @p wall thick, open at
/// both ends (a closed, outward shell: the thin walls of a hollow sculpture).
inline TriangleMesh tube_mesh(double length, double w, double h, double wall) {
  TriangleMesh m;
  auto ring = [&](double x, double inset) {
    const auto base = uint32_t(m.vertices.size());
    m.vertices.push_back({x, inset, inset});
    m.vertices.push_back({x, w - inset, inset});
    m.vertices.push_back({x, w - inset, h - inset});
    m.vertices.push_back({x, inset, h - inset});
    return base;
  };
  const uint32_t o0 = ring(0, 0), i0 = ring(0, wall), o1 = ring(length, 0), i1 = ring(length, wall);
  auto quad = [&](uint32_t a, uint32_t b, uint32_t c, uint32_t d) {
    m.triangles.push_back({a, b, c});
    m.triangles.push_back({a, c, d});
  };
  for (uint32_t k = 0; k < 4; ++k) {
    const uint32_t n = (k + 1) % 4;
    quad(o0 + k, o0 + n, o1 + n, o1 + k);  // outside
    quad(i0 + k, i1 + k, i1 + n, i0 + n);  // inside, facing the hole
    quad(o0 + k, i0 + k, i0 + n, o0 + n);  // end rims
    quad(o1 + k, o1 + n, i1 + n, i1 + k);
  }
  return m;
}

/// Like merged range scans: six open patches, each the part of a sphere of radius r seen from
/// one axis direction, overlapping at their rims, the k-th `spacing` × k off the first.
inline TriangleMesh overlapping_scans(double r, double spacing) {
  TriangleMesh scans;
  const Vec3 axes[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (int k = 0; k < 6; ++k) {
    const TriangleMesh sphere = icosphere(r + spacing * k, 4);
    TriangleMesh patch;
    patch.vertices = sphere.vertices;
    for (const auto& t : sphere.triangles) {
      const Vec3 c = (sphere.vertices[t[0]] + sphere.vertices[t[1]] + sphere.vertices[t[2]]) / 3.0;
      if (dot(c, axes[k]) > 0.3 * norm(c)) patch.triangles.push_back(t);
    }
    append(scans, patch);
  }
  return scans;
}

/// Every triangle gets its own three vertices (an STL-like soup).
inline TriangleMesh unweld(const TriangleMesh& m) {
  TriangleMesh out;
  for (const auto& t : m.triangles) {
    const auto base = uint32_t(out.vertices.size());
    for (uint32_t v : t) out.vertices.push_back(m.vertices[v]);
    out.triangles.push_back({base, base + 1, base + 2});
  }
  return out;
}

inline void maybe_export(const std::string& name, const TriangleMesh& m) {
  if (const char* dir = std::getenv("CHOPPER_TEST_EXPORT"))
    chopper::write_obj(std::string(dir) + "/" + name + ".obj", m);
}

/// A fresh empty temporary folder, removed with the object.
struct TempDir {
  std::filesystem::path path;
  TempDir() {
    path = std::filesystem::temp_directory_path() /
           ("chopper-test-" + std::to_string(std::random_device{}()));
    std::filesystem::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
  std::string operator/(const std::string& name) const { return (path / name).string(); }
};

inline std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

struct CommandResult {
  int exit_code = -1;
  std::string output;  ///< stdout + stderr
};

/// Run a shell command line, capturing stdout and stderr.
inline CommandResult run_command(const std::string& command) {
  const std::string cmd = command + " 2>&1";
  CommandResult r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) r.output.append(buf, n);
  const int status = pclose(p);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

/// Run the real chopper-vdb with @p args (a shell-quoted string).
inline CommandResult run_chopper(const std::string& args) {
  return run_command(std::string(CHOPPER_EXE) + " " + args);
}

/// ../shared/models next to the project, or "" when absent.
inline std::string shared_models_dir() {
  const std::filesystem::path p =
      std::filesystem::path(CHOPPER_SOURCE_DIR) / ".." / "shared" / "models";
  return std::filesystem::is_directory(p) ? p.lexically_normal().string() : "";
}

}  // namespace test
