#include "cut_evaluation.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <numeric>
#include <optional>
#include <unordered_map>

#include <tbb/parallel_for.h>

#include "candidate_normals.h"
#include "connector_feasibility.h"
#include "symmetry.h"
#include "vdb_ops/sdf_sampling.h"

namespace chopper {

using vdbops::Vec3;

namespace {

/// Above this many samples a part's volume histograms are counted from a regular subset.
constexpr size_t kCountedSamples = 150000;

double printer_volume(const PrinterBox& p) {
  return p.size.x * p.size.y * p.size.z;
}

/// Summaries of the tree's leaves other than @p skip, and its cuts' seams and connectors.
struct TreeBase {
  std::vector<PartSummary> others;
  std::vector<double> seams, connectors;
  double structure = 0;
};

TreeBase tree_base(const BspTree& tree, const Part& skip) {
  TreeBase b;
  for (const auto& p : tree.leaves)
    if (p->id != skip.id) b.others.push_back({p->theta, p->volume, p->last_seam});
  for (const auto& c : tree.cuts) {
    b.seams.push_back(c.seam);
    b.connectors.push_back(c.connector);
    b.structure += c.structure;
  }
  return b;
}

ObjectiveTerms cheap_terms(const SearchContext& ctx, const TreeBase& base, const CutCandidate& c) {
  std::vector<PartSummary> parts = base.others;
  parts.push_back(c.below);
  parts.push_back(c.above);
  std::vector<double> seams = base.seams;
  seams.push_back(c.seam);
  ObjectiveTerms t;
  t.part = objective_part(parts, ctx.theta0);
  t.util = objective_util(parts, printer_volume(ctx.params.printer));
  t.seam = objective_seam(seams, parts, ctx.theta0);
  t.fragility = c.fragile ? kInfeasible : 0.0;
  t.connector = objective_connector(base.connectors);  // the new cut's term comes later
  t.structure = base.structure + c.structure;
  return t;
}

/// f_symmetry of the tree's cuts plus one more cross-section (0 without a mirror plane).
class SymmetryTerm {
 public:
  SymmetryTerm(const SearchContext& ctx, const BspTree& tree) {
    if (!ctx.symmetry) return;
    std::vector<CutPoints> cuts;
    for (const auto& c : tree.cuts) cuts.push_back({c.spread});
    match_.emplace(cuts, *ctx.symmetry, ctx.d0);
  }
  double operator()(const std::vector<Vec3>& new_spread) const {
    return match_ ? match_->with(new_spread) : 0;
  }

 private:
  std::optional<MirrorMatch> match_;
};

double theta_of_extent(const Vec3& size, const SearchContext& ctx) {
  return tiling_count(size, ctx.params.printer, ctx.params.rotate);
}

/// Θ in the model's frame (SearchParams::theta_in_model_frame) of a part whose box there is
/// @p model_box and which @p fits the printer in some frame.
double model_frame_theta(const Vec3& model_box, bool fits, const SearchContext& ctx) {
  return fits ? 1.0 : std::max(2.0, theta_of_extent(model_box, ctx));
}

/// Where a part's box ends across its cut faces. Its samples' box, grown by a search voxel for
/// the surface beyond the outermost sample, overshoots a cut face, which is exactly its plane:
/// a slab between two cuts would have to be two voxels thinner than the printer to fit (on a
/// 6 mm search grid, a sixth of the parts of a big bust). Only faces whose normal is one of the
/// frame's axes bound the box; a small allowance keeps rounding in the files inside the printer.
struct BoxLimits {
  Vec3 lo{-1e300, -1e300, -1e300}, hi{1e300, 1e300, 1e300};

  void add(const Frame& f, const vdbops::Vec3& outward, double reach) {
    constexpr double kParallel = 1 - 1e-9, kAllowance = 0.01;  // mm
    for (int a = 0; a < 3; ++a) {
      const double c = vdbops::dot(outward, f.axis[a]);
      if (c > kParallel) hi[a] = std::min(hi[a], reach + kAllowance);
      if (c < -kParallel) lo[a] = std::max(lo[a], -reach - kAllowance);
    }
  }
  void add(const Frame& f, const vdbops::HalfSpace& hs) {
    add(f, hs.outward(), hs.side * hs.plane.offset);
  }
  /// The extent [lo_s, hi_s] along the frame's axes, limited.
  Vec3 size(const Vec3& lo_s, const Vec3& hi_s) const {
    Vec3 s;
    for (int a = 0; a < 3; ++a) s[a] = std::min(hi_s[a], hi[a]) - std::max(lo_s[a], lo[a]);
    return s;
  }
};

BoxLimits limits_of(const Frame& f, const std::vector<vdbops::HalfSpace>& bounds) {
  BoxLimits l;
  for (const auto& hs : bounds) l.add(f, hs);
  return l;
}

/// Points along the edges where two of the part's cut faces meet inside the solid. Where two
/// cuts make a sharp wedge no sample comes near its edge (the nearest centre inside can be a few
/// voxels away), and the edge is the part's extreme across both faces.
std::vector<vdbops::Vec3f> cut_edge_points(const SearchContext& ctx, const Part& part,
                                           const OrientedBox& sample_box) {
  const double h = ctx.grid.voxel_size();
  const auto& B = part.bounds;
  std::vector<Vec3> pts;
  for (size_t i = 0; i < B.size(); ++i)
    for (size_t j = i + 1; j < B.size(); ++j) {
      const Vec3 ni = B[i].plane.normal, nj = B[j].plane.normal, u = vdbops::cross(ni, nj);
      const double uu = vdbops::dot(u, u);
      if (uu < 1e-6) continue;  // parallel faces never meet
      // The point on both planes nearest the origin, then the line clipped by the other faces
      // and by the samples' box (a generous bound on the part).
      const Vec3 p0 =
          (vdbops::cross(nj, u) * B[i].plane.offset + vdbops::cross(u, ni) * B[j].plane.offset) /
          uu;
      const Vec3 dir = u / std::sqrt(uu);
      double t0 = -1e300, t1 = 1e300;
      auto clip = [&](double a, double c) {  // keep a·t + c ≤ 0
        if (std::abs(a) < 1e-12) {
          if (c > 0) t1 = -1e300;
        } else if (a > 0) {
          t1 = std::min(t1, -c / a);
        } else {
          t0 = std::max(t0, -c / a);
        }
      };
      for (size_t k = 0; k < B.size(); ++k)
        if (k != i && k != j)
          clip(B[k].side * vdbops::dot(B[k].plane.normal, dir), B[k].distance(p0));
      for (int a = 0; a < 3; ++a) {
        const Vec3& ax = sample_box.frame.axis[a];
        const double da = vdbops::dot(ax, dir), pa = vdbops::dot(ax, p0);
        clip(da, pa - sample_box.hi[a] - 2 * h);
        clip(-da, sample_box.lo[a] - 2 * h - pa);
      }
      if (!(t0 <= t1)) continue;
      // Every half voxel from the line's own origin p0, not from the clipped ends: a part's
      // children sample the same points on the edges they inherit, so their boxes never
      // reach past their parent's there (a grid partition's piece cut one printer side long
      // would not fit by a fraction of a millimetre, and be cut again into a sliver).
      const double step = 0.5 * h;
      for (double k = std::ceil(t0 / step); k * step <= t1; k += 1)
        pts.push_back(p0 + dir * (k * step));
      pts.push_back(p0 + dir * t0);
      pts.push_back(p0 + dir * t1);
    }
  // Points within half a search voxel of the search grid's surface: the fine surface can lie
  // beyond the coarse one.
  const std::vector<double> phi = ctx.grid.sample(pts);
  std::vector<vdbops::Vec3f> inside;
  for (size_t k = 0; k < pts.size(); ++k)
    if (phi[k] < 0.5 * h) inside.emplace_back(pts[k]);
  return inside;
}

/// The part's box in frame @p f: its rim and surface samples and its cut edges' points, with
/// their reach, limited by its cut faces.
OrientedBox part_box(const SearchContext& ctx, const Part& part,
                     const std::vector<vdbops::Vec3f>& edge_points, const Frame& f) {
  const double h = ctx.grid.voxel_size();
  std::vector<uint32_t> all_edge(edge_points.size());
  std::iota(all_edge.begin(), all_edge.end(), 0u);
  const OrientedBox in = box_in_frame(ctx.samples.interior, part.rim, f);
  const OrientedBox on = box_in_frame(ctx.samples.surface.points, part.surface, f);
  const OrientedBox edge = box_in_frame(edge_points, all_edge, f);
  const BoxLimits l = limits_of(f, part.bounds);
  OrientedBox b;
  b.frame = f;
  for (int a = 0; a < 3; ++a) {
    const double lo = std::min({in.lo[a] - kInteriorReach * h, on.lo[a] - kSurfaceReach * h,
                                edge.lo[a] - kSurfaceReach * h}),
                 hi = std::max({in.hi[a] + kInteriorReach * h, on.hi[a] + kSurfaceReach * h,
                                edge.hi[a] + kSurfaceReach * h});
    b.lo[a] = std::max(lo, l.lo[a]);
    b.hi[a] = std::min(hi, l.hi[a]);
  }
  return b;
}

/// RMS over sample points of the difference between two planes' signed distances (the sign of
/// the second plane chosen to match).
double plane_rms(const vdbops::Plane& a, const vdbops::Plane& b, const std::vector<Vec3>& pts) {
  double s1 = 0, s2 = 0;
  for (const Vec3& p : pts) {
    const double da = a.signed_distance(p), db = b.signed_distance(p);
    s1 += (da - db) * (da - db);
    s2 += (da + db) * (da + db);
  }
  return std::sqrt(std::min(s1, s2) / double(std::max<size_t>(1, pts.size())));
}

/// A surface sample's share of ε(C) (eq. 7) for a cut of normal @p n within a voxel of it:
/// penalty × area × sinθ over the band's width, normalised by the model's diagonal.
double seam_weight(const SearchContext& ctx, uint32_t i, const Vec3& n) {
  const vdbops::SurfaceSamples& S = ctx.samples.surface;
  return ctx.seam_penalty[i] * S.areas[i] * vdbops::norm(vdbops::cross(S.normals[i].d(), n)) /
         (2 * ctx.grid.voxel_size()) / ctx.d0;
}

const std::vector<Vec3>& candidate_normals() {
  static const std::vector<Vec3> normals = octahedron_normals(3);
  return normals;
}

}  // namespace

std::shared_ptr<const FragilityRays> cast_fragility_rays(const SearchContext& ctx) {
  return std::make_shared<const FragilityRays>(ctx.grid, ctx.samples.surface, candidate_normals(),
                                               ctx.params.fragility_tn, ctx.params.fragility_tau);
}

double structural_load(const SearchContext& ctx, uint32_t sample, const Vec3& n) {
  const fem::PlaneLoad l = fem::plane_load(ctx.stress[sample], Eigen::Vector3d(n.x, n.y, n.z));
  return ctx.alpha_tension * l.tension + ctx.alpha_shear * l.shear;
}

std::shared_ptr<Part> make_part(const SearchContext& ctx, int id,
                                std::vector<vdbops::HalfSpace> bounds,
                                std::vector<uint32_t> interior, std::vector<uint32_t> surface,
                                const std::vector<Frame>& extra_frames) {
  auto p = std::make_shared<Part>();
  p->id = id;
  p->bounds = std::move(bounds);
  p->interior = std::move(interior);
  p->surface = std::move(surface);
  p->volume = double(p->interior.size()) * ctx.samples.voxel_volume;
  // Boxes from the samples that can be extreme (part_box).
  const double h = ctx.grid.voxel_size();
  for (uint32_t i : p->interior) {
    bool r = ctx.samples.interior_phi[i] > -2 * h;
    for (const auto& hs : p->bounds) r = r || hs.distance(ctx.samples.interior[i].d()) > -2 * h;
    if (r) p->rim.push_back(i);
  }
  const OrientedBox obb = minimum_obb(ctx.samples.interior, p->interior, p->rim);
  const std::vector<vdbops::Vec3f> edges = cut_edge_points(ctx, *p, obb);
  // The frame whose box fits (any frame that does: the grid partition's world box, say), else
  // the one of the fewest printer boxes, then the smallest.
  struct Choice {
    OrientedBox box;
    double theta;
    bool fits;
    double volume() const { return box.size().x * box.size().y * box.size().z; }
  };
  auto choice = [&](const OrientedBox& b) {
    return Choice{b, theta_of_extent(b.size(), ctx),
                  fits_printer(b.size(), ctx.params.printer, ctx.params.rotate)};
  };
  Choice best = choice(part_box(ctx, *p, edges, obb.frame));
  std::vector<Frame> frames{Frame{}};
  frames.insert(frames.end(), extra_frames.begin(), extra_frames.end());
  for (const Frame& f : frames) {
    const Choice c = choice(part_box(ctx, *p, edges, f));
    if (&f == &frames[0]) p->world_box = c.box;
    if (c.fits != best.fits
            ? c.fits
            : c.theta < best.theta || (c.theta == best.theta && c.volume() < best.volume()))
      best = c;
  }
  p->obb = best.box;
  p->theta = best.theta;
  p->fits = best.fits;
  if (ctx.params.theta_in_model_frame)
    p->theta = model_frame_theta(p->world_box.size(), p->fits, ctx);
  return p;
}

std::vector<CutCandidate> part_cuts(const SearchContext& ctx, const Part& part) {
  const size_t base_normals = candidate_normals().size();
  std::vector<Vec3> normals = candidate_normals();
  for (const Vec3& a : part.obb.frame.axis) normals.push_back(a);
  const auto& S = ctx.samples.surface;
  const auto& V = ctx.samples.interior;
  const double h = ctx.grid.voxel_size();
  const double spacing = std::max(ctx.params.plane_spacing, h);
  std::vector<std::vector<CutCandidate>> per_normal(normals.size());
  // The extremes of either side in any direction lie on its boundary: the model surface or a
  // cut face, whose rim is again on a surface. So the boxes need only the part's rim samples
  // (and the new cut's), the volumes need them all.
  const std::vector<uint32_t>& rim = part.rim;
  std::vector<vdbops::Vec3f> positions(part.interior.size());
  for (size_t s = 0; s < positions.size(); ++s) positions[s] = V[part.interior[s]];
  // Projections on the part's own box frame do not depend on the normal: once per part.
  auto on_part_frame = [&](const std::vector<vdbops::Vec3f>& pts,
                           const std::vector<uint32_t>& subset) {
    std::vector<double> proj(subset.size() * 3);
    tbb::parallel_for(size_t(0), subset.size(), [&](size_t r) {
      const Vec3 p = pts[subset[r]].d();
      for (int a = 0; a < 3; ++a) proj[3 * r + a] = vdbops::dot(part.obb.frame.axis[a], p);
    });
    return proj;
  };
  const std::vector<double> part_proj = on_part_frame(V, rim),
                            surface_proj = on_part_frame(S.points, part.surface);

  tbb::parallel_for(size_t(0), normals.size(), [&](size_t ni) {
    const Vec3 n = normals[ni];
    double tmin = 1e300, tmax = -1e300;
    for (uint32_t r : rim) {
      const double t = vdbops::dot(n, V[r].d());
      tmin = std::min(tmin, t);
      tmax = std::max(tmax, t);
    }
    if (!(tmax - tmin > 2 * h)) return;
    // Fine bins of one voxel: volumes, and side boxes in three frames from the interior
    // voxels (they cover the cut face as well as the model surface).
    const int nb = int((tmax - tmin) / h) + 2;
    const double inv_bin = 1.0 / h;
    auto bin_of = [&](double t) { return std::clamp(int((t - tmin) * inv_bin), 0, nb - 1); };
    const Frame frames[3] = {Frame{}, part.obb.frame, frame_on_normal(n)};
    std::vector<double> count(nb, 0), load(ctx.stress.empty() ? 0 : nb, 0);
    std::vector<std::array<double, 18>> mm(nb);  // per frame axis: min, max
    for (auto& m : mm)
      for (int k = 0; k < 9; ++k) {
        m[2 * k] = 1e300;
        m[2 * k + 1] = -1e300;
      }
    {
      // The hottest loop of the search: contiguous float positions, four interleaved counters
      // (consecutive samples tend to hit the same bin), a multiply instead of a divide.
      const float nx = float(n.x), ny = float(n.y), nz = float(n.z), t0 = float(tmin);
      const float inv_h = float(1.0 / h);
      std::vector<uint32_t> c4(4 * size_t(nb), 0);
      const size_t m = positions.size();
      // Large parts are counted from every stride-th sample (a volume to well under 1 %; the
      // boxes below still see every rim sample).
      const size_t stride = 1 + m / kCountedSamples;
      for (size_t s = 0; s < m; s += stride) {
        const vdbops::Vec3f& p = positions[s];
        const int b = std::clamp(int((nx * p.x + ny * p.y + nz * p.z - t0) * inv_h), 0, nb - 1);
        ++c4[4 * size_t(b) + (s & 3)];
      }
      for (int b = 0; b < nb; ++b)
        count[b] = double(stride) * (c4[4 * b] + c4[4 * b + 1] + c4[4 * b + 2] + c4[4 * b + 3]);
      if (!load.empty())
        for (uint32_t i : part.interior)
          load[bin_of(vdbops::dot(n, V[i].d()))] += structural_load(ctx, i, n);
    }
    // Each bin's box in the three frames, the samples grown by their reach (part_box).
    auto add_to_box = [&](const Vec3& p, const double* own_frame, double reach) {
      const double tn = vdbops::dot(n, p);
      // World frame: the coordinates; part frame: precomputed; normal frame: t and two dots.
      const double proj[9] = {p.x,
                              p.y,
                              p.z,
                              own_frame[0],
                              own_frame[1],
                              own_frame[2],
                              tn,
                              vdbops::dot(frames[2].axis[1], p),
                              vdbops::dot(frames[2].axis[2], p)};
      auto& m = mm[bin_of(tn)];
      for (int k = 0; k < 9; ++k) {
        m[2 * k] = std::min(m[2 * k], proj[k] - reach);
        m[2 * k + 1] = std::max(m[2 * k + 1], proj[k] + reach);
      }
    };
    for (size_t r = 0; r < rim.size(); ++r)
      add_to_box(V[rim[r]].d(), &part_proj[3 * r], kInteriorReach * h);
    for (size_t r = 0; r < part.surface.size(); ++r)
      add_to_box(S.points[part.surface[r]].d(), &surface_proj[3 * r], kSurfaceReach * h);
    // Prefix (below) and suffix (above) accumulations.
    std::vector<double> vol_below(nb + 1, 0);
    for (int b = 0; b < nb; ++b) vol_below[b + 1] = vol_below[b] + count[b];
    std::vector<std::array<double, 18>> pre(nb + 1), suf(nb + 1);
    for (int k = 0; k < 9; ++k) {
      pre[0][2 * k] = suf[nb][2 * k] = 1e300;
      pre[0][2 * k + 1] = suf[nb][2 * k + 1] = -1e300;
    }
    for (int b = 0; b < nb; ++b)
      for (int k = 0; k < 18; ++k)
        pre[b + 1][k] = k % 2 ? std::max(pre[b][k], mm[b][k]) : std::min(pre[b][k], mm[b][k]);
    for (int b = nb - 1; b >= 0; --b)
      for (int k = 0; k < 18; ++k)
        suf[b][k] = k % 2 ? std::max(suf[b + 1][k], mm[b][k]) : std::min(suf[b + 1][k], mm[b][k]);
    // The part's cut faces bound its sides' boxes in each frame; so does the new cut.
    BoxLimits inherited[3];
    for (int f = 0; f < 3; ++f) inherited[f] = limits_of(frames[f], part.bounds);
    auto side_theta = [&](const std::array<double, 18>& m, double d, int side) {
      double best = 1e300;
      bool fits = false;
      Vec3 sizes[3];
      for (int f = 0; f < 3; ++f) {
        BoxLimits limits = inherited[f];
        limits.add(frames[f], n * double(side), side * d);
        Vec3 lo, hi;
        for (int a = 0; a < 3; ++a) {
          lo[a] = m[2 * (3 * f + a)];
          hi[a] = m[2 * (3 * f + a) + 1];
        }
        sizes[f] = limits.size(lo, hi);
        const double t = theta_of_extent(sizes[f], ctx);
        best = std::min(best, t);
        // (A box that fits, turned or not, tiles in at most 2: the costly turned test only then.)
        if (ctx.params.theta_in_model_frame && !fits && t <= 2)
          fits = fits_printer(sizes[f], ctx.params.printer, ctx.params.rotate);
      }
      // frames[0] is the world's: the model's frame.
      return ctx.params.theta_in_model_frame ? model_frame_theta(sizes[0], fits, ctx) : best;
    };
    // Offsets every `spacing` strictly inside the part.
    std::vector<double> offsets;
    for (double d = tmin + spacing; d < tmax - 0.5 * h; d += spacing) offsets.push_back(d);
    if (offsets.empty()) return;
    const int k_count = int(offsets.size());
    auto offset_range = [&](double lo, double hi, int& a, int& b) {
      a = std::max(0, int(std::ceil((lo - tmin) / spacing)) - 1);
      b = std::min(k_count - 1, int(std::floor((hi - tmin) / spacing)) - 1);
    };
    // Seam (eq. 7): surface samples within a voxel of the plane, penalty × area × sinθ / band.
    // Each section's extent (section_extent) from the same samples, within a voxel inclusive.
    std::vector<double> seam(k_count, 0);
    std::vector<SectionExtent> sections(k_count);
    std::vector<int> fragile(k_count + 1, 0);
    for (uint32_t i : part.surface) {
      const Vec3 p = S.points[i].d(), ns = S.normals[i].d();
      const double t = vdbops::dot(n, p);
      int a, b;
      offset_range(t - h, t + h, a, b);
      if (a <= b) {
        const double w = seam_weight(ctx, i, n);
        for (int k = a; k <= b; ++k)
          if (std::abs(offsets[k] - t) < h) seam[k] += w;
      }
      // One offset more each side: offsets are summed, offset_range assumes exact multiples.
      if (std::max(a - 1, 0) <= std::min(b + 1, k_count - 1)) {
        const double pu = vdbops::dot(frames[2].axis[1], p), pv = vdbops::dot(frames[2].axis[2], p);
        for (int k = std::max(a - 1, 0); k <= std::min(b + 1, k_count - 1); ++k)
          if (std::abs(t - offsets[k]) <= h) sections[k].add(pu, pv);
      }
      // Fragility (eq. 6): a surface nearly parallel to the plane, with solid from it to the
      // plane, closer than τ: the cut would leave a thin fin. Forbids an interval of offsets.
      const double c = vdbops::dot(ns, n);
      if (std::abs(c) > ctx.params.fragility_tn) {
        const double s = c > 0 ? 1.0 : -1.0;
        const std::optional<double> cast = ctx.fragility_rays && ni < base_normals
                                               ? ctx.fragility_rays->run(i, int(ni))
                                               : std::nullopt;
        const double run =
            cast ? *cast : fragility_run(ctx.grid, p, n * -s, ctx.params.fragility_tau);
        const double reach = std::min(run, ctx.params.fragility_tau);
        if (s > 0)
          offset_range(t - reach, t - 0.5 * h, a, b);
        else
          offset_range(t + 0.5 * h, t + reach, a, b);
        if (a <= b) {
          fragile[a] += 1;
          fragile[b + 1] -= 1;
        }
      }
    }
    // Slivers are never worth a part: both sides must hold at least 2 % of the smaller of the
    // part and a printer volume (the utilization term alone is too weak against the seam term
    // to stop them, as the paper warns).
    const double min_side =
        0.02 * std::min(part.volume, printer_volume(ctx.params.printer)) / ctx.samples.voxel_volume;
    int running = 0;
    auto& out = per_normal[ni];
    for (int k = 0; k < k_count; ++k) {
      running += fragile[k];
      const double d = offsets[k];
      const int b = std::clamp(int((d - tmin) / h + 0.5), 1, nb - 1);
      if (vol_below[b] < std::max(8.0, min_side) ||
          vol_below[nb] - vol_below[b] < std::max(8.0, min_side))
        continue;
      CutCandidate c;
      c.normal_index = int(ni);
      c.offset_index = k;
      c.plane = {n, d};
      c.below = {side_theta(pre[b], d, 1), vol_below[b] * ctx.samples.voxel_volume, seam[k]};
      c.above = {side_theta(suf[b], d, -1),
                 (vol_below[nb] - vol_below[b]) * ctx.samples.voxel_volume, seam[k]};
      c.seam = seam[k];
      // Eq. 5: the load averaged over the cross-section, from the two voxel slabs at the plane.
      if (!load.empty() && count[b - 1] + count[b] > 0)
        c.structure = (load[b - 1] + load[b]) / (count[b - 1] + count[b]);
      c.fragile = running > 0;
      c.section = sections[k];
      add_cut_faces(*c.section, part, c.plane, frames[2].axis[1], frames[2].axis[2]);
      out.push_back(c);
    }
  });
  std::vector<CutCandidate> all;
  for (auto& v : per_normal) all.insert(all.end(), v.begin(), v.end());
  for (size_t k = 0; k < all.size(); ++k) all[k].index = k;
  return all;
}

std::vector<CutCandidate> with_tree_terms(const SearchContext& ctx, const BspTree& tree,
                                          const Part& part, std::vector<CutCandidate> cands) {
  const TreeBase base = tree_base(tree, part);
  for (CutCandidate& c : cands) {
    c.terms = cheap_terms(ctx, base, c);
    c.lower_bound = c.terms.total(ctx.params.weights);
  }
  return cands;
}

std::vector<CutCandidate> enumerate_cuts(const SearchContext& ctx, const BspTree& tree,
                                         const Part& part) {
  return with_tree_terms(ctx, tree, part, part_cuts(ctx, part));
}

std::vector<CutCandidate> select_cuts(const SearchContext& ctx, const BspTree& tree,
                                      const Part& part, std::vector<CutCandidate> cands,
                                      size_t* connector_evaluations, FeasibilityMemo* memo) {
  const auto order_lb = [](const CutCandidate& a, const CutCandidate& b) {
    if (a.lower_bound != b.lower_bound) return a.lower_bound < b.lower_bound;
    if (a.normal_index != b.normal_index) return a.normal_index < b.normal_index;
    return a.offset_index < b.offset_index;
  };
  std::sort(cands.begin(), cands.end(), order_lb);
  // Points of the part for the RMS plane distance.
  std::vector<Vec3> pts;
  const size_t stride = std::max<size_t>(1, part.interior.size() / 500);
  for (size_t i = 0; i < part.interior.size(); i += stride)
    pts.push_back(ctx.samples.interior[part.interior[i]].d());
  const double threshold = ctx.params.diversity * ctx.params.printer.diagonal();
  const size_t b = size_t(std::max(1, ctx.params.beam_width));

  // RMS distances between candidates, computed once per pair.
  std::unordered_map<uint64_t, double> rms_cache;
  auto rms = [&](size_t i, size_t j) {
    const uint64_t key = uint64_t(std::min(i, j)) * cands.size() + std::max(i, j);
    auto it = rms_cache.find(key);
    if (it != rms_cache.end()) return it->second;
    return rms_cache[key] = plane_rms(cands[i].plane, cands[j].plane, pts);
  };
  // Evaluated candidates by score; each batch is sorted and merged in (re-sorting them all per
  // batch made selection quadratic: 10 % of the shoe rack's run).
  const auto by_score = [&](size_t x, size_t y) {
    if (cands[x].score != cands[y].score) return cands[x].score < cands[y].score;
    return order_lb(cands[x], cands[y]);
  };
  std::vector<size_t> ranked, merged;
  auto add_evaluated = [&](std::vector<size_t> batch) {
    std::sort(batch.begin(), batch.end(), by_score);
    merged.resize(ranked.size() + batch.size());
    std::merge(ranked.begin(), ranked.end(), batch.begin(), batch.end(), merged.begin(), by_score);
    ranked.swap(merged);
  };
  auto diverse_top = [&]() {
    std::vector<size_t> chosen;
    for (size_t i : ranked) {
      bool different = true;
      for (size_t j : chosen)
        if (rms(i, j) < threshold) {
          different = false;
          break;
        }
      if (different) chosen.push_back(i);
      if (chosen.size() == b) break;
    }
    return chosen;
  };
  // A candidate cannot be chosen while a chosen one close to it scores no worse than its lower
  // bound: the greedy diverse pick reaches that one first and then rejects this one.
  auto blocked = [&](size_t i, const std::vector<size_t>& chosen) {
    for (size_t j : chosen) {
      const bool first = cands[j].score < cands[i].lower_bound ||
                         (cands[j].score == cands[i].lower_bound && order_lb(cands[j], cands[i]));
      if (first && rms(i, j) < threshold) return true;
    }
    return false;
  };
  // Evaluate unblocked candidates in ascending lower bound, a batch at a time (in parallel),
  // until every unevaluated one either has a lower bound no better than the b-th diverse full
  // score or is blocked: then nothing unevaluated can enter the top b (same as evaluating all).
  const size_t batch = 8;
  const SymmetryTerm symmetry(ctx, tree);
  std::vector<size_t> chosen;
  size_t first_open = 0;  // candidates before it are all evaluated
  while (true) {
    const double bth = chosen.size() == b ? cands[chosen.back()].score : 1e300;
    std::vector<size_t> todo;
    while (first_open < cands.size() && cands[first_open].evaluated) ++first_open;
    for (size_t i = first_open; i < cands.size() && todo.size() < batch; ++i) {
      if (cands[i].evaluated) continue;
      if (cands[i].lower_bound >= bth) break;
      if (!blocked(i, chosen)) todo.push_back(i);
    }
    if (todo.empty()) break;
    std::atomic<size_t> computed{0};
    tbb::parallel_for(size_t(0), todo.size(), [&](size_t k) {
      CutCandidate& c = cands[todo[k]];
      if (memo) c.feasibility = memo->at(c.index);
      if (!c.feasibility) {
        c.feasibility = std::make_shared<ConnectorFeasibility>(
            c.section ? connector_feasibility(ctx, part, c.plane, *c.section)
                      : connector_feasibility(ctx, part, c.plane));
        if (memo) (*memo)[c.index] = c.feasibility;  // each task its own slot
        ++computed;
      }
      c.terms.connector = std::max(c.terms.connector, c.feasibility->value);
      c.terms.symmetry = symmetry(c.feasibility->spread);
      c.score = c.terms.total(ctx.params.weights);
      c.evaluated = true;
    });
    add_evaluated(todo);
    if (connector_evaluations) *connector_evaluations += computed;
    chosen = diverse_top();
  }
  std::vector<CutCandidate> out;
  for (size_t i : chosen) out.push_back(cands[i]);
  return out;
}

bool plane_splits(const SearchContext& ctx, const Part& part, const vdbops::Plane& plane) {
  size_t above = 0;
  for (uint32_t i : part.interior) above += plane.signed_distance(ctx.samples.interior[i].d()) > 0;
  return above > 0 && above < part.interior.size();
}

CutCandidate plane_candidate(const SearchContext& ctx, const Part& part,
                             const vdbops::Plane& plane) {
  const double h = ctx.grid.voxel_size();
  CutCandidate c;
  c.plane = plane;
  for (uint32_t i : part.surface)
    if (std::abs(plane.signed_distance(ctx.samples.surface.points[i].d())) < h)
      c.seam += seam_weight(ctx, i, plane.normal);
  if (!ctx.stress.empty()) {
    double load = 0;
    size_t count = 0;
    for (uint32_t i : part.interior)
      if (std::abs(plane.signed_distance(ctx.samples.interior[i].d())) < h) {
        load += structural_load(ctx, i, plane.normal);
        ++count;
      }
    if (count > 0) c.structure = load / double(count);
  }
  return c;
}

BspTree apply_cut(const SearchContext& ctx, const BspTree& tree, const Part& part,
                  const CutCandidate& c) {
  BspTree t;
  t.cuts = tree.cuts;
  t.next_id = tree.next_id;
  std::vector<uint32_t> vin[2], sin[2];
  for (uint32_t i : part.interior)
    vin[c.plane.signed_distance(ctx.samples.interior[i].d()) > 0].push_back(i);
  for (uint32_t i : part.surface)
    sin[c.plane.signed_distance(ctx.samples.surface.points[i].d()) > 0].push_back(i);
  std::shared_ptr<Part> halves[2];
  for (int side = 0; side < 2; ++side) {
    std::vector<vdbops::HalfSpace> bounds = part.bounds;
    bounds.push_back({c.plane, side == 0 ? 1 : -1});
    halves[side] =
        make_part(ctx, t.next_id++, std::move(bounds), std::move(vin[side]), std::move(sin[side]),
                  {part.obb.frame, frame_on_normal(c.plane.normal)});
    halves[side]->last_seam = c.seam;
  }
  for (const auto& p : tree.leaves)
    if (p->id != part.id) t.leaves.push_back(p);
  t.leaves.push_back(halves[0]);
  t.leaves.push_back(halves[1]);
  Cut cut;
  cut.parent = part.id;
  cut.negative_child = halves[0]->id;
  cut.positive_child = halves[1]->id;
  cut.plane = c.plane;
  cut.seam = c.seam;
  cut.structure = c.structure;
  const ConnectorFeasibility f =
      c.feasibility ? *c.feasibility : connector_feasibility(ctx, part, c.plane);
  cut.connector = f.value;
  cut.area = f.area;
  cut.components = f.components;
  cut.spread = f.spread;
  t.terms.symmetry = SymmetryTerm(ctx, tree)(f.spread);
  t.cuts.push_back(cut);
  // Terms of the new tree from its actual parts (their boxes are refined beyond the estimate).
  std::vector<PartSummary> parts;
  for (const auto& p : t.leaves) parts.push_back({p->theta, p->volume, p->last_seam});
  std::vector<double> seams, conns;
  for (const auto& k : t.cuts) {
    seams.push_back(k.seam);
    conns.push_back(k.connector);
  }
  t.terms.part = objective_part(parts, ctx.theta0);
  t.terms.util = objective_util(
      parts, ctx.params.printer.size.x * ctx.params.printer.size.y * ctx.params.printer.size.z);
  t.terms.seam = objective_seam(seams, parts, ctx.theta0);
  t.terms.connector = objective_connector(conns);
  t.terms.structure = tree.terms.structure + c.structure;
  t.terms.fragility = std::max(tree.terms.fragility, c.fragile ? kInfeasible : 0.0);
  t.score = t.terms.total(ctx.params.weights);
  return t;
}

}  // namespace chopper
