#include "detail/triangle_band.h"

#include <algorithm>
#include <cmath>

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include "closest_point.h"

namespace vdbops {
namespace {

using openvdb::Coord;
using FloatLeaf = openvdb::FloatGrid::TreeType::LeafNodeType;
using IndexLeaf = openvdb::Int32Grid::TreeType::LeafNodeType;
constexpr int kDim = int(FloatLeaf::DIM);
constexpr size_t kMaxSlabs = 64;

/// A leaf a triangle's band may reach: the leaf's origin packed in 63 bits (21 per axis, in
/// leaves), then the triangle.
struct Reach {
  uint64_t leaf;
  uint32_t triangle;
  bool operator<(const Reach& o) const {
    return leaf != o.leaf ? leaf < o.leaf : triangle < o.triangle;
  }
};

constexpr int64_t kLeafBias = int64_t(1) << 20;

uint64_t leaf_key(int lx, int ly, int lz) {
  return uint64_t(lx + kLeafBias) << 42 | uint64_t(ly + kLeafBias) << 21 | uint64_t(lz + kLeafBias);
}

Coord leaf_origin(uint64_t key) {
  const uint64_t mask = (uint64_t(1) << 21) - 1;
  return Coord(int(int64_t(key >> 42 & mask) - kLeafBias) * kDim,
               int(int64_t(key >> 21 & mask) - kLeafBias) * kDim,
               int(int64_t(key & mask) - kLeafBias) * kDim);
}

int floor_div(int v, int d) {
  return v >= 0 ? v / d : -((-v + d - 1) / d);
}

/// The leaves with x index in [sx0, sx1] (in leaves) of triangle_band's grids, added to @p out.
template <typename LeafBox>
void make_slab(const std::vector<Vec3>& points, const std::vector<openvdb::Vec3I>& faces,
               const LeafBox& leaf_box, int sx0, int sx1, double band, double h, float background,
               bool with_nearest, TriangleBand& out) {
  const double band2 = band * band;
  // (A leaf whose centre is more than the band plus its half-diagonal from a triangle has no
  // voxel in that triangle's band.)
  const double leaf_reach = band + 0.5 * (kDim - 1) * std::sqrt(3.0) + 1e-6;
  // Every (leaf, triangle) pair within reach, in order.
  tbb::enumerable_thread_specific<std::vector<Reach>> found;
  tbb::parallel_for(tbb::blocked_range<size_t>(0, faces.size(), 256), [&](const auto& range) {
    std::vector<Reach>& local = found.local();
    for (size_t t = range.begin(); t < range.end(); ++t) {
      int lo[3], hi[3];
      leaf_box(t, lo, hi);
      if (hi[0] < sx0 || lo[0] > sx1) continue;
      const Vec3 &a = points[faces[t][0]], &b = points[faces[t][1]], &c = points[faces[t][2]];
      const bool one = lo[0] == hi[0] && lo[1] == hi[1] && lo[2] == hi[2];
      for (int x = std::max(lo[0], sx0); x <= std::min(hi[0], sx1); ++x)
        for (int y = lo[1]; y <= hi[1]; ++y)
          for (int z = lo[2]; z <= hi[2]; ++z) {
            if (!one) {
              const double half = 0.5 * (kDim - 1);
              const Vec3 centre(x * kDim + half, y * kDim + half, z * kDim + half);
              int feature = 0;
              if (norm(closest_on_triangle(centre, a, b, c, feature) - centre) > leaf_reach)
                continue;
            }
            local.push_back({leaf_key(x, y, z), uint32_t(t)});
          }
    }
  });
  size_t count = 0;
  for (const auto& local : found) count += local.size();
  std::vector<Reach> pairs;
  pairs.reserve(count);
  for (auto& local : found) {
    pairs.insert(pairs.end(), local.begin(), local.end());
    std::vector<Reach>().swap(local);
  }
  tbb::parallel_sort(pairs.begin(), pairs.end());
  std::vector<size_t> group;  // the first pair of each leaf, and the end
  for (size_t i = 0; i < pairs.size(); ++i)
    if (i == 0 || pairs[i].leaf != pairs[i - 1].leaf) group.push_back(i);
  group.push_back(pairs.size());

  // Each leaf from its triangles, on its own.
  const size_t leaves = group.size() - 1;
  std::vector<FloatLeaf*> distance_leaves(leaves, nullptr);
  std::vector<IndexLeaf*> nearest_leaves(leaves, nullptr);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, leaves, 4), [&](const auto& range) {
    double best[FloatLeaf::SIZE];
    int32_t which[FloatLeaf::SIZE];
    for (size_t g = range.begin(); g < range.end(); ++g) {
      const Coord origin = leaf_origin(pairs[group[g]].leaf);
      std::fill(std::begin(best), std::end(best), band2);
      std::fill(std::begin(which), std::end(which), -1);
      for (size_t i = group[g]; i < group[g + 1]; ++i) {
        const uint32_t t = pairs[i].triangle;
        const Vec3 &a = points[faces[t][0]], &b = points[faces[t][1]], &c = points[faces[t][2]];
        const Vec3 n = cross(b - a, c - a);
        const double nn = norm(n);
        const Vec3 unit = nn > 0 ? n * (1.0 / nn) : Vec3();
        int lo[3], hi[3];
        for (int k = 0; k < 3; ++k) {
          lo[k] = std::max(origin[k], int(std::ceil(std::min({a[k], b[k], c[k]}) - band)));
          hi[k] =
              std::min(origin[k] + kDim - 1, int(std::floor(std::max({a[k], b[k], c[k]}) + band)));
        }
        for (int x = lo[0]; x <= hi[0]; ++x)
          for (int y = lo[1]; y <= hi[1]; ++y)
            for (int z = lo[2]; z <= hi[2]; ++z) {
              const Vec3 p(x, y, z);
              const size_t slot = FloatLeaf::coordToOffset(Coord(x, y, z));
              const double plane = dot(p - a, unit);
              if (plane * plane >= best[slot]) continue;  // (the plane is no farther)
              int feature = 0;
              const Vec3 q = closest_on_triangle(p, a, b, c, feature);
              const Vec3 d = p - q;
              const double d2 = dot(d, d);
              if (d2 < best[slot]) {
                best[slot] = d2;
                which[slot] = int32_t(t);
              }
            }
      }
      if (std::all_of(std::begin(which), std::end(which), [](int32_t w) { return w < 0; }))
        continue;
      auto* dl = new FloatLeaf(origin, background, false);
      auto* nl = with_nearest ? new IndexLeaf(origin, 0, false) : nullptr;
      for (openvdb::Index i = 0; i < FloatLeaf::SIZE; ++i)
        if (which[i] >= 0) {
          dl->setValueOn(i, float(std::sqrt(best[i]) * h));
          if (nl) nl->setValueOn(i, which[i]);
        }
      distance_leaves[g] = dl;
      nearest_leaves[g] = nl;
    }
  });
  for (size_t g = 0; g < leaves; ++g)
    if (distance_leaves[g]) {
      out.distance->tree().addLeaf(distance_leaves[g]);
      if (with_nearest) out.nearest->tree().addLeaf(nearest_leaves[g]);
    }
}

}  // namespace

TriangleBand triangle_band(const std::vector<Vec3>& points,
                           const std::vector<openvdb::Vec3I>& faces,
                           const openvdb::math::Transform::Ptr& xform, double band,
                           bool with_nearest, size_t slab_pairs) {
  const double h = xform->voxelSize()[0];
  TriangleBand out;
  out.distance = openvdb::FloatGrid::create(float(band * h));
  out.distance->setTransform(xform);
  if (with_nearest) {
    out.nearest = openvdb::Int32Grid::create(0);
    out.nearest->setTransform(xform);
  }
  // Each triangle's leaves: the leaf-index box of its box grown by the band.
  auto leaf_box = [&](size_t t, int lo[3], int hi[3]) {
    const Vec3 &a = points[faces[t][0]], &b = points[faces[t][1]], &c = points[faces[t][2]];
    for (int k = 0; k < 3; ++k) {
      lo[k] = floor_div(int(std::floor(std::min({a[k], b[k], c[k]}) - band)), kDim);
      hi[k] = floor_div(int(std::ceil(std::max({a[k], b[k], c[k]}) + band)), kDim);
    }
  };
  // Slabs of equal width, as many as the pairs' bound asks for (up to kMaxSlabs: each slab
  // looks at every triangle's box).
  int x0 = INT32_MAX, x1 = INT32_MIN;
  size_t bound = 0;
  for (size_t t = 0; t < faces.size(); ++t) {
    int lo[3], hi[3];
    leaf_box(t, lo, hi);
    x0 = std::min(x0, lo[0]);
    x1 = std::max(x1, hi[0]);
    bound += size_t(hi[0] - lo[0] + 1) * size_t(hi[1] - lo[1] + 1) * size_t(hi[2] - lo[2] + 1);
  }
  if (faces.empty()) return out;
  const int slabs = int(std::min<size_t>(
      {size_t(x1 - x0 + 1), bound / std::max<size_t>(slab_pairs, 1) + 1, kMaxSlabs}));
  const float background = out.distance->background();
  for (int slab = 0; slab < slabs; ++slab) {
    const int sx0 = x0 + int(int64_t(x1 - x0 + 1) * slab / slabs),
              sx1 = x0 + int(int64_t(x1 - x0 + 1) * (slab + 1) / slabs) - 1;
    make_slab(points, faces, leaf_box, sx0, sx1, band, h, background, with_nearest, out);
  }
  return out;
}

}  // namespace vdbops
