#include "part_level_set.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <openvdb/tools/Interpolation.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include "closest_point.h"
#include "detail/openvdb_grid.h"
#include "detail/triangle_band.h"
#include "surface_sides.h"
#include "winding_number.h"

namespace vdbops {
namespace {

using openvdb::Coord;
using openvdb::FloatGrid;
using LeafT = FloatGrid::TreeType::LeafNodeType;

/// a · x ≤ b.
struct Bound {
  Vec3 a;
  double b;
};

}  // namespace

struct PartLevelSets::Impl {
  TriangleMesh mesh;                // welded, outward
  std::vector<Vec3> face_normal;    // unit, per triangle
  std::vector<Vec3> vertex_normal;  // angle-weighted
  std::vector<Vec3> edge_normal;    // 3 per triangle: edge k runs from corner k to k + 1
  Box3 box;                         // of the mesh
  SdfGrid model;
  // Of the input, made by create_for_surface (null from create): signs can then disagree off
  // the surface, where its sheets have no side.
  std::shared_ptr<const WindingNumber> winding;
  Box3 input_box;  // nothing beyond it is inside (as mesh_to_sdf)

  /// |w| of the input at @p p: 0 off the input's box, where mesh_to_sdf cut a cap flat.
  double winding_at(const Vec3& p) const {
    return input_box.contains(p) ? std::abs((*winding)(p)) : 0.0;
  }

  /// Pseudonormal of the feature of triangle t the point lies nearest to.
  const Vec3& pseudonormal(uint32_t t, int feature) const {
    if (feature == 0) return face_normal[t];
    if (feature <= 3) return vertex_normal[mesh.triangles[t][feature - 1]];
    return edge_normal[3 * size_t(t) + size_t(feature - 4)];
  }
};

PartLevelSets::PartLevelSets(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
PartLevelSets::~PartLevelSets() = default;

namespace {

/// Face, vertex and edge pseudonormals of @p m (welded; faces wound outward). An edge that is
/// not shared by exactly two faces winding it opposite ways (a rim, a non-manifold or flipped
/// seam) and the vertices on it get none (zero): no side can be told there.
void pseudonormals(const TriangleMesh& m, std::vector<Vec3>& face_normal,
                   std::vector<Vec3>& vertex_normal, std::vector<Vec3>& edge_normal) {
  const size_t nt = m.triangles.size();
  face_normal.resize(nt);
  vertex_normal.assign(m.vertices.size(), Vec3());
  for (size_t t = 0; t < nt; ++t) {
    const auto& tri = m.triangles[t];
    const Vec3 &a = m.vertices[tri[0]], &b = m.vertices[tri[1]], &c = m.vertices[tri[2]];
    const Vec3 n = normalized(cross(b - a, c - a));
    face_normal[t] = n;
    for (int k = 0; k < 3; ++k) {
      const Vec3& p = m.vertices[tri[k]];
      const Vec3 u = m.vertices[tri[(k + 1) % 3]] - p, v = m.vertices[tri[(k + 2) % 3]] - p;
      vertex_normal[tri[k]] += n * std::atan2(norm(cross(u, v)), dot(u, v));
    }
  }
  // The faces of each edge, found by sorting the half-edges.
  struct HalfEdge {
    uint64_t key;
    uint32_t slot;  // 3 t + k
  };
  std::vector<HalfEdge> half(3 * nt);
  for (size_t t = 0; t < nt; ++t)
    for (int k = 0; k < 3; ++k) {
      const uint64_t u = m.triangles[t][k], v = m.triangles[t][(k + 1) % 3];
      half[3 * t + k] = {std::min(u, v) << 32 | std::max(u, v), uint32_t(3 * t + k)};
    }
  tbb::parallel_sort(half.begin(), half.end(),
                     [](const HalfEdge& x, const HalfEdge& y) { return x.key < y.key; });
  edge_normal.assign(3 * nt, Vec3());
  std::vector<char> no_side(m.vertices.size(), 0);
  for (size_t i = 0; i < half.size();) {
    size_t j = i + 1;
    while (j < half.size() && half[j].key == half[i].key) ++j;
    const uint32_t s = half[i].slot, r = half[j - 1].slot;
    auto from = [&](uint32_t slot) { return m.triangles[slot / 3][slot % 3]; };
    if (j - i == 2 && from(s) != from(r)) {
      const Vec3 n = normalized(face_normal[s / 3] + face_normal[r / 3]);
      edge_normal[s] = edge_normal[r] = n;
    } else {
      no_side[uint32_t(half[i].key >> 32)] = no_side[uint32_t(half[i].key)] = 1;
    }
    i = j;
  }
  for (size_t v = 0; v < no_side.size(); ++v)
    if (no_side[v]) vertex_normal[v] = Vec3();
}

}  // namespace

std::unique_ptr<PartLevelSets> PartLevelSets::create(const TriangleMesh& input, SdfGrid model) {
  auto impl = std::make_unique<Impl>();
  impl->mesh = weld_exact(input);
  const MeshTopology topo = analyze_topology(impl->mesh);
  if (!signable(topo) || model.empty()) return nullptr;
  TriangleMesh& m = impl->mesh;
  if (topo.signed_volume < 0)
    for (auto& t : m.triangles) std::swap(t[1], t[2]);
  pseudonormals(m, impl->face_normal, impl->vertex_normal, impl->edge_normal);
  impl->box = bounds(m);
  impl->model = std::move(model);
  return std::unique_ptr<PartLevelSets>(new PartLevelSets(std::move(impl)));
}

std::unique_ptr<PartLevelSets> PartLevelSets::create_for_surface(
    TriangleMesh surface, SdfGrid model, const TriangleMesh& input,
    std::shared_ptr<const WindingNumber> winding) {
  if (surface.triangles.empty() || model.empty() || input.triangles.empty()) return nullptr;
  auto impl = std::make_unique<Impl>();
  impl->mesh = std::move(surface);
  remove_unreferenced_vertices(impl->mesh);
  TriangleMesh& m = impl->mesh;
  pseudonormals(m, impl->face_normal, impl->vertex_normal, impl->edge_normal);
  // Only a sheet the model grid's crossing runs along alone, facing the way it is wound, is
  // the surface; beside overlapping scans, inner sheets and flaps the nearest sheet's side is
  // no sign (two scans a millimetre apart would leave a void between them), so there every
  // feature of the face loses its pseudonormal and the voxel takes the input's winding number.
  const SurfaceTrust trust = surface_sides(TriangleIndex(m), model);
  for (size_t t = 0; t < m.triangles.size(); ++t) {
    if (trust.side[t] == 1) continue;
    impl->face_normal[t] = Vec3();
    for (int k = 0; k < 3; ++k) impl->vertex_normal[m.triangles[t][k]] = Vec3();
  }
  // (An edge with an end that lost its pseudonormal loses its own: every edge of such a face
  // and of its neighbours at that corner.)
  for (size_t slot = 0; slot < impl->edge_normal.size(); ++slot) {
    const auto& tri = m.triangles[slot / 3];
    if (impl->vertex_normal[tri[slot % 3]] == Vec3() ||
        impl->vertex_normal[tri[(slot + 1) % 3]] == Vec3())
      impl->edge_normal[slot] = Vec3();
  }
  // (Oriented and split as mesh_to_sdf's signing was, so that both read the same w.)
  impl->winding = winding
                      ? std::move(winding)
                      : std::make_shared<const WindingNumber>(
                            orient_consistently(weld_exact(input)), 2.0, 8 * model.voxel_size());
  impl->input_box = bounds(input);
  impl->box = bounds(m);
  impl->model = std::move(model);
  return std::unique_ptr<PartLevelSets>(new PartLevelSets(std::move(impl)));
}

Box3 PartLevelSets::cell_box(const std::vector<HalfSpace>& keep, double grow) const {
  const Box3 box = impl_->box.grown(grow);
  std::vector<Bound> bounds;
  for (const HalfSpace& hs : keep)
    bounds.push_back({hs.plane.normal * double(hs.side), hs.plane.offset * hs.side});
  for (int axis = 0; axis < 3; ++axis) {
    Vec3 e;
    e[axis] = 1;
    bounds.push_back({e, box.hi[axis]});
    bounds.push_back({e * -1.0, -box.lo[axis]});
  }
  // The cell is a convex polytope: its box is the box of its vertices, each the meeting point
  // of three of the planes that satisfies all the others.
  const double eps = 1e-6 * (1 + box.diagonal());  // a micron per metre: rounding, not geometry
  Box3 out;
  const size_t n = bounds.size();
  for (size_t i = 0; i < n; ++i)
    for (size_t j = i + 1; j < n; ++j)
      for (size_t k = j + 1; k < n; ++k) {
        const Vec3 &a = bounds[i].a, &b = bounds[j].a, &c = bounds[k].a;
        const Vec3 bc = cross(b, c);
        const double det = dot(a, bc);
        if (std::abs(det) < 1e-12) continue;
        const Vec3 x = (bc * bounds[i].b + cross(c, a) * bounds[j].b + cross(a, b) * bounds[k].b) *
                       (1.0 / det);
        if (std::all_of(bounds.begin(), bounds.end(),
                        [&](const Bound& f) { return dot(f.a, x) <= f.b + eps; }))
          out.add(x);
      }
  return out;
}

namespace {

/// Outside the exact boxes, @p grid's band from @p coarse: a leaf wherever a coarse band voxel
/// within @p reach falls, its voxels the coarse grid's trilinear samples within the bands
/// (ex_mm outside, in_mm inside), the rest ±ex_mm; inside them, the voxels beyond the
/// triangles' band signed by the coarse grid. Each fine leaf reads the coarse values it spans
/// once (a few hundred, not eight per voxel): the values and the interpolation are OpenVDB's
/// BoxSampler's, so the samples are the same to the bit. Returns the leaves clear of the
/// exact boxes whose coarse values all lie beyond the bands (origin, inside), left unfilled:
/// the caller makes them tiles.
std::vector<std::pair<Coord, bool>> resample_outside(FloatGrid& grid, const FloatGrid& coarse,
                                                     const Box3& reach,
                                                     const std::vector<Box3>& exact, float ex_mm,
                                                     float in_mm) {
  const auto& xf = grid.transform();
  const auto& cxf = coarse.transform();
  {
    // The fine leaves under the corners of every coarse band voxel in reach, found per coarse
    // leaf in parallel, then made in order.
    std::vector<const LeafT*> coarse_leaves;
    coarse.tree().getNodes(coarse_leaves);
    std::vector<std::vector<Coord>> found(coarse_leaves.size());
    const double half = 0.5 * coarse.voxelSize()[0];
    tbb::parallel_for(size_t(0), coarse_leaves.size(), [&](size_t l) {
      const openvdb::CoordBBox lb = coarse_leaves[l]->getNodeBoundingBox();
      const openvdb::Vec3d lo = coarse.indexToWorld(lb.min()), hi = coarse.indexToWorld(lb.max());
      if (!reach.overlaps({Vec3(lo.x(), lo.y(), lo.z()), Vec3(hi.x(), hi.y(), hi.z())})) return;
      std::vector<Coord>& out = found[l];
      for (auto it = coarse_leaves[l]->cbeginValueOn(); it; ++it) {
        const openvdb::Vec3d c = coarse.indexToWorld(it.getCoord());
        if (!reach.contains(Vec3(c.x(), c.y(), c.z()))) continue;
        for (int k = 0; k < 8; ++k) {
          const openvdb::Vec3d corner =
              c + openvdb::Vec3d(k & 1 ? half : -half, k & 2 ? half : -half, k & 4 ? half : -half);
          const Coord origin = Coord::round(xf.worldToIndex(corner)) & ~(LeafT::DIM - 1);
          if (out.empty() || out.back() != origin) out.push_back(origin);
        }
      }
      std::sort(out.begin(), out.end());
      out.erase(std::unique(out.begin(), out.end()), out.end());
    });
    auto acc = grid.getAccessor();
    for (const std::vector<Coord>& origins : found)
      for (const Coord& o : origins) acc.touchLeaf(o);
  }
  std::vector<LeafT*> leaves;
  grid.tree().getNodes(leaves);
  std::vector<char> beyond(leaves.size(), 0);
  // (A leaf whose coarse values all lie beyond the bands has no voxel in them: the trilinear
  // samples of values all above a bound are above it, up to rounding, which the margin covers.)
  const float margin = 1e-4f * float(coarse.voxelSize()[0]);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, leaves.size(), 8), [&](const auto& range) {
    const FloatGrid::ConstAccessor acc = coarse.getConstAccessor();
    std::vector<float> cache;
    for (size_t i = range.begin(); i < range.end(); ++i) {
      LeafT& leaf = *leaves[i];
      const openvdb::CoordBBox lb = leaf.getNodeBoundingBox();
      const openvdb::Vec3d wlo = xf.indexToWorld(lb.min()), whi = xf.indexToWorld(lb.max());
      // The coarse voxels whose values the leaf's samples read (one more each way than the
      // floor of its ends: rounding may put a sample's floor one voxel out).
      const openvdb::Vec3d qlo = cxf.worldToIndex(wlo), qhi = cxf.worldToIndex(whi);
      const Coord c0(int(std::floor(qlo.x())) - 1, int(std::floor(qlo.y())) - 1,
                     int(std::floor(qlo.z())) - 1);
      const Coord c1(int(std::floor(qhi.x())) + 2, int(std::floor(qhi.y())) + 2,
                     int(std::floor(qhi.z())) + 2);
      const Coord n = c1 - c0 + Coord(1, 1, 1);
      cache.resize(size_t(n.x()) * n.y() * n.z());
      for (int x = 0; x < n.x(); ++x)
        for (int y = 0; y < n.y(); ++y)
          for (int z = 0; z < n.z(); ++z)
            cache[(size_t(x) * n.y() + y) * n.z() + z] = acc.getValue(c0.offsetBy(x, y, z));
      auto value = [&](const openvdb::Vec3i& c) {
        return cache[(size_t(c.x() - c0.x()) * n.y() + (c.y() - c0.y())) * n.z() +
                     (c.z() - c0.z())];
      };
      // A leaf clear of every exact box has no exact voxel.
      const Box3 wb{Vec3(wlo.x(), wlo.y(), wlo.z()), Vec3(whi.x(), whi.y(), whi.z())};
      const bool near_exact =
          std::any_of(exact.begin(), exact.end(), [&](const Box3& b) { return wb.overlaps(b); });
      if (!near_exact) {
        const auto [lo, hi] = std::minmax_element(cache.begin(), cache.end());
        if (*lo > ex_mm + margin || *hi < -in_mm - margin) {
          beyond[i] = *lo > ex_mm + margin ? 1 : 2;
          continue;
        }
      }
      // Each sample's coarse floor and fraction, per axis: both transforms scale and translate
      // each axis on its own, so this is the per-voxel arithmetic, done 24 times, not 512.
      int floor_of[3][LeafT::DIM];
      double frac_of[3][LeafT::DIM];
      for (int a = 0; a < 3; ++a)
        for (int k = 0; k < int(LeafT::DIM); ++k) {
          Coord c = lb.min();
          c[a] += k;
          const double q = cxf.worldToIndex(xf.indexToWorld(c))[a];
          floor_of[a][k] = int(std::floor(q));
          frac_of[a][k] = q - floor_of[a][k];
        }
      for (auto it = leaf.beginValueAll(); it; ++it) {
        const Coord o = it.getCoord() - lb.min();
        const bool is_exact = near_exact && [&] {
          const openvdb::Vec3d w = xf.indexToWorld(it.getCoord());
          return std::any_of(exact.begin(), exact.end(),
                             [&](const Box3& b) { return b.contains(Vec3(w.x(), w.y(), w.z())); });
        }();
        if (is_exact && it.isValueOn()) continue;  // the triangles' band
        const openvdb::Vec3i f(floor_of[0][o.x()], floor_of[1][o.y()], floor_of[2][o.z()]);
        const openvdb::Vec3d uvw(frac_of[0][o.x()], frac_of[1][o.y()], frac_of[2][o.z()]);
        float data[2][2][2];
        for (int a = 0; a < 2; ++a)
          for (int b = 0; b < 2; ++b)
            for (int c = 0; c < 2; ++c) data[a][b][c] = value(f + openvdb::Vec3i(a, b, c));
        const float v = openvdb::tools::BoxSampler::trilinearInterpolation(data, uvw);
        if (is_exact || v >= ex_mm || v <= -in_mm)
          leaf.setValueOff(it.pos(), v < 0 ? -ex_mm : ex_mm);
        else
          leaf.setValueOn(it.pos(), v);
      }
    }
  });
  std::vector<std::pair<Coord, bool>> out;  // origin, inside
  for (size_t i = 0; i < leaves.size(); ++i)
    if (beyond[i]) out.emplace_back(leaves[i]->origin(), beyond[i] == 2);
  return out;
}

/// Does the trilinear sign of @p phi change within the 8³ block at @p origin (index space of
/// @p xform), or between it and the next block along an axis? Sampled every other voxel, 0 to 8:
/// a change between two uniform blocks would be a crossing between two tiles. A block whose
/// centre's |phi| (a distance, or the band where the distance is more) exceeds the reach to its
/// far corners has none.
template <typename Sampler>
bool crossed(const Sampler& phi, const openvdb::math::Transform& xform, const Coord& origin) {
  const double centre = std::abs(phi.wsSample(xform.indexToWorld(origin.offsetBy(4, 4, 4))));
  if (centre > 4 * std::sqrt(3.0) * xform.voxelSize()[0] * 1.01) return false;
  int in = 0;
  for (int a = 0; a <= 8; a += 2)
    for (int b = 0; b <= 8; b += 2)
      for (int c = 0; c <= 8; c += 2)
        in += phi.wsSample(xform.indexToWorld(origin.offsetBy(a, b, c))) < 0;
  return in != 0 && in != 125;
}

/// The 8³ blocks of @p xform (origins, sorted) that a sign change of @p coarse's trilinear
/// samples within @p reach can fall in: those overlapping a coarse cell with corners of both
/// signs. (Such a cell has an edge whose ends differ, and in a narrow band one of them is
/// active: each active voxel's six edges are looked at, not every block's 125 samples.)
std::vector<Coord> crossing_blocks(const FloatGrid& coarse, const openvdb::math::Transform& xform,
                                   const Box3& reach) {
  std::vector<const LeafT*> leaves;
  coarse.tree().getNodes(leaves);
  std::vector<std::vector<Coord>> found(leaves.size());
  tbb::parallel_for(size_t(0), leaves.size(), [&](size_t l) {
    openvdb::CoordBBox lb = leaves[l]->getNodeBoundingBox();
    lb.expand(2);
    const openvdb::Vec3d lo = coarse.indexToWorld(lb.min()), hi = coarse.indexToWorld(lb.max());
    if (!reach.overlaps({Vec3(lo.x(), lo.y(), lo.z()), Vec3(hi.x(), hi.y(), hi.z())})) return;
    const auto acc = coarse.getConstAccessor();
    std::vector<Coord>& out = found[l];
    for (auto it = leaves[l]->cbeginValueOn(); it; ++it) {
      const Coord c = it.getCoord();
      const bool in = *it < 0;
      bool changes = false;
      for (int axis = 0; axis < 3 && !changes; ++axis)
        for (int d = -1; d <= 1 && !changes; d += 2) {
          Coord n = c;
          n[axis] += d;
          changes = (acc.getValue(n) < 0) != in;
        }
      if (!changes) continue;
      // (Every cell with this voxel at a corner or at the far end of one of its edges.)
      const openvdb::Vec3d a = xform.worldToIndex(coarse.indexToWorld(c.offsetBy(-2))),
                           b = xform.worldToIndex(coarse.indexToWorld(c.offsetBy(2)));
      const Coord f0 = Coord::floor(a).offsetBy(-1) & ~(LeafT::DIM - 1),
                  f1 = Coord::floor(b).offsetBy(1) & ~(LeafT::DIM - 1);
      for (int x = f0.x(); x <= f1.x(); x += LeafT::DIM)
        for (int y = f0.y(); y <= f1.y(); y += LeafT::DIM)
          for (int z = f0.z(); z <= f1.z(); z += LeafT::DIM) out.emplace_back(x, y, z);
    }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
  });
  std::vector<Coord> all;
  for (const auto& f : found) all.insert(all.end(), f.begin(), f.end());
  tbb::parallel_sort(all.begin(), all.end());
  all.erase(std::unique(all.begin(), all.end()), all.end());
  return all;
}

/// Where a surface's sheets, the winding number and the model grid sign a part's voxels, makes
/// every sign change meshable: a voxel signed against all six of its neighbours takes their
/// sign, then both voxels of every sign change between face neighbours are made active and
/// within the bands (a tile beside one becomes a leaf). volumeToMesh meshes a crossing only at an
/// active voxel, and one between two voxels at the band's edge would be a hole in the part.
void mend_crossings(FloatGrid& grid) {
  std::vector<LeafT*> leaves;
  grid.tree().getNodes(leaves);
  // A voxel signed against all six of its neighbours is one sign disagreeing with the others
  // around it: it would be a one-voxel void or speck. It takes theirs.
  {
    std::vector<std::vector<std::pair<Coord, float>>> flips(leaves.size());
    tbb::parallel_for(size_t(0), leaves.size(), [&](size_t i) {
      const auto acc = grid.getConstAccessor();
      for (auto it = leaves[i]->cbeginValueOn(); it; ++it) {
        const Coord c = it.getCoord();
        const bool in = *it < 0;
        float nearest = std::numeric_limits<float>::max();
        bool alone = true;
        for (int axis = 0; axis < 3 && alone; ++axis)
          for (int d = -1; d <= 1 && alone; d += 2) {
            Coord n = c;
            n[axis] += d;
            const float v = acc.getValue(n);
            alone = (v < 0) != in;
            nearest = std::min(nearest, std::abs(v));
          }
        if (alone) flips[i].emplace_back(c, in ? nearest : -nearest);
      }
    });
    auto acc = grid.getAccessor();
    for (const auto& list : flips)
      for (const auto& [c, v] : list) acc.touchLeaf(c)->setValueOn(LeafT::coordToOffset(c), v);
  }
  std::vector<std::vector<Coord>> found(leaves.size());
  tbb::parallel_for(size_t(0), leaves.size(), [&](size_t i) {
    const auto acc = grid.getConstAccessor();
    for (auto it = leaves[i]->cbeginValueAll(); it; ++it) {
      const Coord c = it.getCoord();
      const bool in = *it < 0;
      for (int axis = 0; axis < 3; ++axis)
        for (int d = -1; d <= 1; d += 2) {
          Coord n = c;
          n[axis] += d;
          if ((acc.getValue(n) < 0) == in) continue;
          if (!it.isValueOn()) found[i].push_back(c);
          if (!acc.isValueOn(n)) found[i].push_back(n);
        }
    }
  });
  // (Inside the bands too: every later edit turns a value at the band's edge off again.)
  const float within = 0.9f * grid.background();
  auto acc = grid.getAccessor();
  for (const auto& coords : found)
    for (const Coord& c : coords) {
      LeafT* leaf = acc.touchLeaf(c);
      const openvdb::Index i = LeafT::coordToOffset(c);
      const float v = leaf->getValue(i);
      leaf->setValueOn(i, std::clamp(v, -within, within));
    }
}

}  // namespace

SdfGrid PartLevelSets::around(const std::vector<HalfSpace>& keep, double h, double interior_band_mm,
                              const std::vector<Box3>& exact, const SdfGrid* coarse) const {
  const Impl& im = *impl_;
  const double hm = im.model.voxel_size();
  const float ex = 3.0f, in = float(std::max(3.0, interior_band_mm / h));
  // The unsigned band reaches past both final bands and 1.5 model voxels: farther out than that
  // (√3/2 voxel of interpolation past the surface) a trilinear sample of the model grid has the
  // right sign, and that classifies every voxel and block the band leaves out.
  const float band = std::max({ex, in, float(1.5 * hm / h)});
  const double margin = (band + 2) * h;
  // Band voxels lie within the model's box grown by the band; every triangle within the band
  // of such a voxel in the cell lies within `reach`, so its closest triangle is among those kept.
  const Box3 cell = cell_box(keep, margin);
  if (cell.empty()) return {};
  const Box3 reach = cell.grown(margin);
  // Only the triangles that can be within the band of an exact box's voxels, when there are any.
  std::vector<Box3> exact_reach;
  for (const Box3& b : exact) exact_reach.push_back(b.grown(margin));

  // The triangles that can be within the band of the cell's box.
  std::vector<uint32_t> tris;
  std::vector<int32_t> local(im.mesh.vertices.size(), -1);
  std::vector<Vec3> points;  // in the index space of xform
  std::vector<openvdb::Vec3I> faces;
  const auto xform = make_transform(h, cell.center());
  for (size_t t = 0; t < im.mesh.triangles.size(); ++t) {
    const auto& tri = im.mesh.triangles[t];
    Box3 b;
    for (uint32_t v : tri) b.add(im.mesh.vertices[v]);
    if (!b.overlaps(reach)) continue;
    if (!exact.empty() && std::none_of(exact_reach.begin(), exact_reach.end(),
                                       [&](const Box3& e) { return b.overlaps(e); }))
      continue;
    openvdb::Vec3I f;
    for (int k = 0; k < 3; ++k) {
      int32_t& l = local[tri[k]];
      if (l < 0) {
        l = int32_t(points.size());
        const Vec3& p = im.mesh.vertices[tri[k]];
        const openvdb::Vec3d q = xform->worldToIndex(openvdb::Vec3d(p.x, p.y, p.z));
        points.emplace_back(q.x(), q.y(), q.z());
      }
      f[k] = uint32_t(l);
    }
    faces.push_back(f);
    tris.push_back(uint32_t(t));
  }

  const FloatGrid& model = vdb_grid(im.model);
  FloatGrid::Ptr grid;
  if (faces.empty()) {
    grid = FloatGrid::create(float(ex * h));  // the cell is all inside or all outside
    grid->setTransform(xform);
  } else {
    const TriangleBand unsigned_band = triangle_band(points, faces, xform, band);
    grid = unsigned_band.distance;
    const openvdb::Int32Grid& nearest = *unsigned_band.nearest;
    // Sign every band voxel and trim it to the final bands; the leaves' other voxels lie beyond
    // the band, where the model grid's sign is right.
    std::vector<LeafT*> leaves;
    grid->tree().getNodes(leaves);
    const float ex_mm = float(ex * h), in_mm = float(in * h);
    grid->tree().root().setBackground(ex_mm, false);
    tbb::parallel_for(tbb::blocked_range<size_t>(0, leaves.size(), 8), [&](const auto& range) {
      const FloatGrid::ConstAccessor model_acc = model.getConstAccessor();
      openvdb::tools::GridSampler<FloatGrid::ConstAccessor, openvdb::tools::BoxSampler> phi(
          model_acc, model.transform());
      auto index = nearest.getConstAccessor();
      for (size_t i = range.begin(); i < range.end(); ++i)
        for (auto it = leaves[i]->beginValueAll(); it; ++it) {
          const openvdb::Vec3d w = xform->indexToWorld(it.getCoord());
          const double coarse = phi.wsSample(w);
          if (!it.isValueOn()) {
            it.setValue(coarse < 0 ? -ex_mm : ex_mm);
            continue;
          }
          bool inside;
          float u = std::abs(*it);
          const Vec3 p(w.x(), w.y(), w.z());
          if (coarse < -2 * hm)
            inside = true;
          else if (coarse > 2 * hm)
            inside = false;
          else if (im.winding && u >= std::min(in_mm, ex_mm))
            inside = im.winding_at(p) >= 0.5;  // (no sheet's side is a sign so far off)
          else {
            const uint32_t t = tris[size_t(index.getValue(it.getCoord()))];
            const auto& tri = im.mesh.triangles[t];
            int feature = 0;
            const Vec3 q =
                closest_on_triangle(p, im.mesh.vertices[tri[0]], im.mesh.vertices[tri[1]],
                                    im.mesh.vertices[tri[2]], feature);
            const Vec3& n = im.pseudonormal(t, feature);
            if (n == Vec3()) {
              // No pseudonormal (a surface's rim, seam or untrusted face): the winding number's
              // side, at this voxel (the model grid's would round rims and overlaps to its
              // voxel).
              inside = im.winding_at(p) >= 0.5;
            } else {
              inside = dot(p - q, n) < 0;
            }
          }
          if (u >= (inside ? in_mm : ex_mm)) {
            leaves[i]->setValueOff(it.pos(), inside ? -ex_mm : ex_mm);
          } else {
            it.setValue(inside ? -std::max(u, float(1e-3 * h)) : u);
          }
        }
    });
  }
  std::vector<std::pair<Coord, bool>> beyond;
  if (!exact.empty())
    beyond = resample_outside(*grid, coarse ? vdb_grid(*coarse) : model, reach, exact,
                              float(ex * h), float(in * h));
  // Tiles: the blocks the band left empty are at least two model voxels from the surface, where
  // the model grid's sign is right.
  const float bg = grid->background();
  for (auto it = grid->tree().beginValueAll(); it; ++it)
    if (it.isTileValue()) it.setValue(bg);
  const openvdb::Vec3d lo = xform->worldToIndex(openvdb::Vec3d(reach.lo.x, reach.lo.y, reach.lo.z));
  const openvdb::Vec3d hi = xform->worldToIndex(openvdb::Vec3d(reach.hi.x, reach.hi.y, reach.hi.z));
  const Coord b0(int(std::floor(lo.x())) & ~7, int(std::floor(lo.y())) & ~7,
                 int(std::floor(lo.z())) & ~7);
  const Coord b1(int(std::ceil(hi.x())), int(std::ceil(hi.y())), int(std::ceil(hi.z())));
  {
    const FloatGrid::ConstAccessor model_acc = model.getConstAccessor();
    openvdb::tools::GridSampler<FloatGrid::ConstAccessor, openvdb::tools::BoxSampler> phi(
        model_acc, model.transform());
    const std::vector<Coord> crossings =
        im.winding ? crossing_blocks(model, *xform, reach) : std::vector<Coord>();
    auto acc = grid->getAccessor();
    for (int x = b0.x(); x <= b1.x(); x += 8)
      for (int y = b0.y(); y <= b1.y(); y += 8)
        for (int z = b0.z(); z <= b1.z(); z += 8) {
          const Coord o(x, y, z);
          if (acc.probeConstLeaf(o)) continue;
          if (std::binary_search(crossings.begin(), crossings.end(), o) &&
              crossed(phi, *xform, o)) {
            // The model grid's crossing farther from the surface than the band (next to a
            // sheet the surface leaves out): its values, so that it is meshed.
            LeafT* leaf = acc.touchLeaf(o);
            for (auto it = leaf->beginValueAll(); it; ++it)
              it.setValueOn(
                  std::clamp(float(phi.wsSample(xform->indexToWorld(it.getCoord()))), -bg, bg));
            continue;
          }
          if (phi.wsSample(xform->indexToWorld(o.offsetBy(4, 4, 4))) < 0)
            acc.addTile(1, o, -bg, false);
        }
  }
  // The resampled leaves with no voxel in the bands: tiles, inside or out as the coarse grid
  // said (after the loop above, which resets every tile and fills the empty blocks).
  {
    auto acc = grid->getAccessor();
    for (const auto& [origin, inside] : beyond) acc.addTile(1, origin, inside ? -bg : bg, false);
  }
  if (im.winding) mend_crossings(*grid);
  return wrap_grid(grid, ex * h, in * h);
}

}  // namespace vdbops
