#include "structure_analysis.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace chopper {

namespace {

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  const size_t k = std::min(v.size() - 1, size_t(q * double(v.size())));
  std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(k), v.end());
  return v[k];
}

}  // namespace

StructureAnalysis analyse_structure(const vdbops::SolidSamples& samples, double hs,
                                    const fem::FemSettings& settings,
                                    const MaterialPreset& material, size_t max_voxels) {
  StructureAnalysis out;
  const auto& pts = samples.interior;
  if (pts.empty()) return out;
  // Lattice coordinates of the samples (voxel centres of the search grid).
  const vdbops::Vec3 p0 = pts[0].d();
  std::vector<std::array<int, 3>> ijk(pts.size());
  for (size_t s = 0; s < pts.size(); ++s) {
    const vdbops::Vec3 q = (pts[s].d() - p0) * (1.0 / hs);
    ijk[s] = {int(std::lround(q.x)), int(std::lround(q.y)), int(std::lround(q.z))};
  }
  // Coarsen while over budget: a coarse voxel is solid when any of its children is.
  double h = hs;
  int shift = 0;
  std::vector<fem::Voxel> voxels;
  std::vector<uint32_t> voxel_of(pts.size());
  while (true) {
    std::unordered_map<uint64_t, uint32_t> index;
    voxels.clear();
    for (size_t s = 0; s < pts.size(); ++s) {
      const int i = ijk[s][0] >> shift, j = ijk[s][1] >> shift, k = ijk[s][2] >> shift;
      auto [it, fresh] = index.emplace(fem::lattice_key(i, j, k), uint32_t(voxels.size()));
      if (fresh) voxels.push_back({i, j, k});
      voxel_of[s] = it->second;
    }
    if (voxels.size() <= max_voxels || shift >= 4) break;
    ++shift;
    h *= 2;
  }
  out.fem_voxel = h;
  out.fem_voxels = voxels.size();
  out.fem = fem::solve_self_weight(voxels, h, settings);
  out.per_sample.resize(pts.size());
  std::vector<double> loads(pts.size());
  for (size_t s = 0; s < pts.size(); ++s) {
    out.per_sample[s] = out.fem.stress[voxel_of[s]];
    loads[s] = fem::utilisation(out.per_sample[s], material.tensile_mpa, material.shear_mpa);
  }
  out.load_p95 = percentile(loads, 0.95);
  return out;
}

CutStress cut_stress(const std::vector<fem::Stress>& per_sample,
                     const std::vector<uint32_t>& on_cut, const vdbops::Vec3& n,
                     const MaterialPreset& material) {
  if (per_sample.empty()) return {};
  std::vector<fem::Stress> at;
  at.reserve(on_cut.size());
  for (uint32_t i : on_cut) at.push_back(per_sample[i]);
  return cut_stress(at, n, material);
}

CutStress cut_stress(const std::vector<fem::Stress>& at_points, const vdbops::Vec3& n,
                     const MaterialPreset& material) {
  CutStress c;
  if (at_points.empty()) return c;
  std::vector<double> t, s;
  for (const fem::Stress& st : at_points) {
    const fem::PlaneLoad l = fem::plane_load(st, Eigen::Vector3d(n.x, n.y, n.z));
    t.push_back(l.tension);
    s.push_back(l.shear);
    c.tension_mean += l.tension;
    c.shear_mean += l.shear;
  }
  c.samples = at_points.size();
  c.tension_mean /= double(c.samples);
  c.shear_mean /= double(c.samples);
  c.tension_p95 = percentile(t, 0.95);
  c.shear_p95 = percentile(s, 0.95);
  const double load =
      std::max(c.tension_p95 / material.tensile_mpa, c.shear_p95 / material.shear_mpa);
  c.safety_factor = load > 0 ? 1.0 / load : 1e9;
  return c;
}

}  // namespace chopper
