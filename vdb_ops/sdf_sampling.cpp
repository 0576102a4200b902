#include "sdf_sampling.h"

#include <cmath>

#include <openvdb/tools/MeshToVolume.h>
#include <openvdb/tools/VolumeToMesh.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include "detail/openvdb_grid.h"

namespace vdbops {

SolidSamples sample_solid(const SdfGrid& sdf) {
  SolidSamples out;
  if (sdf.empty()) return out;
  const auto& grid = vdb_grid(sdf);
  const auto& xf = grid.transform();
  const double h = sdf.voxel_size();
  out.voxel_volume = h * h * h;
  // Interior: voxels and tiles with negative values.
  for (auto it = grid.tree().cbeginValueAll(); it; ++it) {
    if (*it >= 0) continue;
    if (it.isVoxelValue()) {
      const openvdb::Vec3d p = xf.indexToWorld(it.getCoord());
      out.interior.emplace_back(float(p.x()), float(p.y()), float(p.z()));
      out.interior_phi.push_back(*it);
    } else {
      const openvdb::CoordBBox b = it.getBoundingBox();
      for (auto c = b.begin(); c; ++c) {
        const openvdb::Vec3d p = xf.indexToWorld(*c);
        out.interior.emplace_back(float(p.x()), float(p.y()), float(p.z()));
        out.interior_phi.push_back(*it);
      }
    }
  }
  // Surface: voxels within half a voxel of the zero set, projected along the gradient.
  auto acc = grid.getConstAccessor();
  for (auto it = grid.cbeginValueOn(); it; ++it) {
    const float v = *it;
    if (std::abs(v) > 0.5 * h) continue;
    const openvdb::Coord c = it.getCoord();
    const Vec3 g((acc.getValue(c.offsetBy(1, 0, 0)) - acc.getValue(c.offsetBy(-1, 0, 0))),
                 (acc.getValue(c.offsetBy(0, 1, 0)) - acc.getValue(c.offsetBy(0, -1, 0))),
                 (acc.getValue(c.offsetBy(0, 0, 1)) - acc.getValue(c.offsetBy(0, 0, -1))));
    const Vec3 n = normalized(g);
    if (norm(n) == 0) continue;
    const openvdb::Vec3d p = xf.indexToWorld(c);
    const Vec3 q = Vec3(p.x(), p.y(), p.z()) - n * double(v);
    out.surface.points.emplace_back(q);
    out.surface.normals.emplace_back(n);
  }
  const double area = sdf.area();
  const float each = out.surface.points.empty() ? 0.f : float(area / out.surface.points.size());
  out.surface.areas.assign(out.surface.points.size(), each);
  return out;
}

SdfGrid resample_filled(const SdfGrid& sdf, double h, double interior_band) {
  ensure_openvdb_initialized();
  std::vector<openvdb::Vec3s> points;
  std::vector<openvdb::Vec3I> tris;
  std::vector<openvdb::Vec4I> quads;
  openvdb::tools::volumeToMesh(vdb_grid(sdf), points, tris, quads, 0.0, 0.3);
  auto xform = make_transform(h, sdf.active_bounds().center());
  for (auto& p : points) {
    const openvdb::Vec3d q = xform->worldToIndex(openvdb::Vec3d(p));
    p = openvdb::Vec3s(float(q.x()), float(q.y()), float(q.z()));
  }
  openvdb::tools::QuadAndTriangleDataAdapter<openvdb::Vec3s, openvdb::Vec3I> tri_adapter(points,
                                                                                         tris);
  std::vector<openvdb::Vec4I> polys(quads);
  for (const auto& t : tris) polys.emplace_back(t[0], t[1], t[2], openvdb::util::INVALID_IDX);
  openvdb::tools::QuadAndTriangleDataAdapter<openvdb::Vec3s, openvdb::Vec4I> adapter(points, polys);
  const bool filled = !(interior_band < 1e30);
  const float in =
      filled ? std::numeric_limits<float>::max() : float(std::max(1.0, interior_band / h));
  auto grid = openvdb::tools::meshToVolume<openvdb::FloatGrid>(adapter, *xform, 3.0f, in);
  return wrap_grid(grid, 3 * h, filled ? 1e30 : in * h);
}

double inside_run(const SdfGrid& sdf, const Vec3& p, const Vec3& dir, double max_dist) {
  const PointSampler phi(sdf.impl());
  const double step_min = 0.5 * sdf.voxel_size();
  double t = 0;
  while (t < max_dist) {
    const double v = phi(p + dir * t);
    if (v > 0) return t;
    t += std::max(step_min, -v);
  }
  return max_dist;
}

std::vector<float> ambient_occlusion(const SdfGrid& sdf, const SurfaceSamples& s, int rays,
                                     double max_dist) {
  std::vector<float> ao(s.points.size(), 0.f);
  if (sdf.empty()) return ao;
  tbb::enumerable_thread_specific<PointSampler> samplers([&] { return PointSampler(sdf.impl()); });
  const double h = sdf.voxel_size();
  // Fixed spiral of directions on the hemisphere around +z (cosine-weighted), rotated per sample.
  std::vector<Vec3> dirs;
  for (int k = 0; k < rays; ++k) {
    const double u = (k + 0.5) / rays, phi_angle = k * 2.399963229728653;
    const double r = std::sqrt(u);
    dirs.emplace_back(r * std::cos(phi_angle), r * std::sin(phi_angle), std::sqrt(1 - u));
  }
  tbb::parallel_for(size_t(0), s.points.size(), [&](size_t i) {
    const PointSampler& phi = samplers.local();
    const Vec3 n = s.normals[i].d();
    const Vec3 a = std::abs(n.x) < 0.9 ? Vec3(1, 0, 0) : Vec3(0, 1, 0);
    const Vec3 u = normalized(cross(n, a)), v = cross(n, u);
    const Vec3 origin = s.points[i].d() + n * (1.5 * h);
    int hits = 0;
    for (const Vec3& d0 : dirs) {
      const Vec3 d = u * d0.x + v * d0.y + n * d0.z;
      double t = 0;
      while (t < max_dist) {
        const double val = phi(origin + d * t);
        if (val < 0.25 * h) {
          ++hits;
          break;
        }
        t += std::max(val, 0.5 * h);
      }
    }
    ao[i] = float(hits) / float(rays);
  });
  return ao;
}

}  // namespace vdbops
