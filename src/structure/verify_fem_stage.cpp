#include "verify_fem_stage.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "vdb_ops/sdf_to_mesh.h"
#include "vdb_ops/triangle_mesh.h"

namespace chopper {

namespace {

/// The model's closed surface at voxel @p h, as TetGen's input arrays.
void coarse_surface(const vdbops::SdfGrid& model, double h, double adaptivity,
                    std::vector<Eigen::Vector3d>& vertices,
                    std::vector<std::array<int, 3>>& triangles) {
  const vdbops::SdfGrid coarse = vdbops::resample_filled(model, h, 3 * h);
  const vdbops::TriangleMesh m = vdbops::sdf_to_mesh(coarse, {adaptivity});
  vertices.clear();
  triangles.clear();
  for (const auto& v : m.vertices) vertices.push_back({v.x, v.y, v.z});
  for (const auto& t : m.triangles) triangles.push_back({int(t[0]), int(t[1]), int(t[2])});
}

}  // namespace

FemVerification verify_fem(const vdbops::SdfGrid& model, const vdbops::SolidSamples& samples,
                           const BspTree& tree, const std::vector<std::vector<uint32_t>>& on_cuts,
                           const StructureAnalysis& voxel, const fem::FemSettings& settings,
                           const MaterialPreset& material, const VerifyFemParams& params) {
  const auto t0 = std::chrono::steady_clock::now();
  FemVerification out;
  out.ran = true;
  double volume = 0;
  vdbops::Box3 box;
  for (const auto& leaf : tree.leaves) {
    volume += leaf->volume;
    box.add(leaf->world_box.lo);
    box.add(leaf->world_box.hi);
  }
  const vdbops::Vec3 size = box.hi - box.lo;
  // About 36 voxels along the longest side, coarser while the surface is too large for TetGen.
  double h = std::max({size.x, size.y, size.z}) / 36;
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<int, 3>> triangles;
  for (int tries = 0;; ++tries) {
    coarse_surface(model, h, 0.3, vertices, triangles);
    if (triangles.size() <= params.max_surface_triangles || tries == 3) break;
    h *= 1.5;
  }
  out.surface_voxel = h;
  out.surface_triangles = triangles.size();
  const double max_volume = volume / double(std::max<size_t>(1, params.target_tets));
  fem::TetMesh mesh;
  try {
    try {
      mesh = fem::tetrahedralize_surface(vertices, triangles, max_volume);
    } catch (const fem::TetgenError&) {
      // Merged (adaptive) faces can meet at slivers TetGen rejects; uniform faces do not.
      coarse_surface(model, h, 0.0, vertices, triangles);
      out.surface_triangles = triangles.size();
      mesh = fem::tetrahedralize_surface(vertices, triangles, max_volume);
    }
  } catch (const fem::TetgenError& e) {
    out.error = e.what();
    out.warnings.push_back(std::string("--verify-fem: ") + e.what());
    return out;
  }
  const fem::TetSolution solution(mesh, settings);
  out.stats = solution.stats();
  if (!out.stats.solved) {
    out.error = "the tetrahedral system could not be factorised";
    out.warnings.push_back("--verify-fem: " + out.error);
    return out;
  }
  for (size_t k = 0; k < tree.cuts.size(); ++k) {
    std::vector<fem::Stress> at_voxel, at_tet;
    for (uint32_t i : on_cuts[k]) {
      const vdbops::Vec3 p = samples.interior[i].d();
      const auto st = solution.stress_at({p.x, p.y, p.z});
      if (!st) continue;  // the coarse surface runs a little inside the level set here
      at_tet.push_back(*st);
      at_voxel.push_back(voxel.per_sample[i]);
    }
    CutCheck c;
    c.points = at_tet.size();
    const vdbops::Vec3 n = tree.cuts[k].plane.normal;
    c.voxel = cut_stress(at_voxel, n, material);
    c.tet = cut_stress(at_tet, n, material);
    out.cuts.push_back(c);
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace chopper
