#include "simplify_mesh.h"

// OpenMesh's property containers trip GCC 12's -Wmaybe-uninitialized inside libstdc++ when
// optimised (a false positive in third-party templates, instantiated only in this file).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Tools/Decimater/BaseDecimaterT.hh>
#include <OpenMesh/Tools/Decimater/ModNormalFlippingT.hh>
#include <OpenMesh/Tools/Decimater/ModQuadricT.hh>

#include <algorithm>
#include <array>
#include <cfloat>
#include <cmath>
#include <queue>
#include <utility>

#include <tbb/parallel_for.h>

#include "vdb_ops/closest_point.h"
#include "vdb_ops/mesh_topology.h"

namespace chopper {
namespace {

struct DoubleTraits : OpenMesh::DefaultTraits {
  typedef OpenMesh::Vec3d Point;
  typedef OpenMesh::Vec3d Normal;
};
using OMesh = OpenMesh::TriMesh_ArrayKernelT<DoubleTraits>;

vdbops::Vec3 vec(const OMesh::Point& p) {
  return {p[0], p[1], p[2]};
}

/// The input triangles each vertex lies on (vertex i's: items[start[i] .. start[i + 1]),
/// ascending), and the vertices only an exact collapse may remove.
struct ExactCollapses {
  std::vector<uint32_t> start, items;
  std::vector<char> exact_only;
  bool empty() const { return start.empty(); }
};

/// Do the sorted triangle lists of @p a, @p b and @p c share one?
bool share_one(const uint32_t* a, const uint32_t* a_end, const uint32_t* b, const uint32_t* b_end,
               const uint32_t* c, const uint32_t* c_end) {
  while (a < a_end && b < b_end && c < c_end) {
    const uint32_t top = std::max({*a, *b, *c});
    if (*a == top && *b == top && *c == top) return true;
    while (a < a_end && *a < top) ++a;
    while (b < b_end && *b < top) ++b;
    while (c < c_end && *c < top) ++c;
  }
  return false;
}

/// The print meshes' decimation criterion, in one pass over the removed vertex's fan.
/// An estimate of how far the simplified surface has drifted from the mesh it started as, kept
/// per face: (the largest estimate of the old fan) + (the removed vertex's distance to the
/// nearest face of the new fan). It is the priority (the least drift first) and no collapse may
/// take it past the tolerance, turn a face further than the normal bound, leave a sliver or grow
/// a fan past kMaxValence. It is not a bound: a ridge's vertex can go when one new face runs
/// along the ridge and the others cut across it. What holds the error is the lock in
/// simplify_within (a vertex standing off its ring by ¾ of the tolerance stays): unlocked, the
/// rocker arm's files halved but a face stood 1.5 mm off; the true bound (the largest distance
/// to the face replacing each old face) lets almost nothing go at 0.01-0.03 mm on a 1 mm mesh,
/// as it adds up along collapse chains. (OpenMesh's ModHausdorffT keeps every removed point on the
/// face it falls on and measures them all again at each collapse: on a flat face they pile up,
/// and an 18,800-triangle box took 30 s.) An exact collapse (a flat fan, or a new fan whose
/// every face lies on one input triangle) adds nothing and is allowed where the lock or the
/// freeze stops the others: a faceted input's vertices beside its creases, connectors' and
/// labels' flat walls. The faces it leaves can be long, so a collapse that is not exact and
/// makes a long edge is checked against the old fan edge by edge too (checked_edge).
template <typename MeshT>
class ModDriftT : public OpenMesh::Decimater::ModBaseT<MeshT> {
 public:
  DECIMATING_MODULE(ModDriftT, MeshT, Drift);

  explicit ModDriftT(MeshT& mesh) : Base(mesh, false) { mesh.add_property(drift_); }
  ~ModDriftT() override { Base::mesh().remove_property(drift_); }

  /// @param loose  per vertex: its collapse is held to @p loose_tolerance instead (or null)
  void set_tolerance(double t, const std::vector<char>* loose = nullptr,
                     double loose_tolerance = 0) {
    tolerance_ = t;
    loose_ = loose;
    loose_tolerance_ = loose_tolerance;
  }
  void set_max_normal_change_deg(double deg) { min_cos_ = std::cos(deg * M_PI / 180); }
  void set_exact_collapses(const ExactCollapses* e) { exact_ = e; }
  void set_checked_edge(double mm) { checked_edge_ = mm; }

  void initialize() override {
    for (const auto f : Base::mesh().faces()) Base::mesh().property(drift_, f) = 0;
    valence_.resize(Base::mesh().n_vertices());
    for (const auto v : Base::mesh().vertices())
      valence_[size_t(v.idx())] = Base::mesh().valence(v);
  }

  float collapse_priority(const CollapseInfo& ci) override {
    // Halfedge collapses on a flat region pile its faces into fans around a few vertices, and
    // every later collapse there re-weighs a whole fan: a box face of 10,000 triangles took
    // seconds.
    if (valence_[size_t(ci.v0.idx())] + valence_[size_t(ci.v1.idx())] > kMaxValence + 4)
      return float(Base::ILLEGAL_COLLAPSE);
    const double d = drift_after(ci);
    return d <= limit(ci) ? float(d) : float(Base::ILLEGAL_COLLAPSE);
  }

  void preprocess_collapse(const CollapseInfo& ci) override {
    pending_ = drift_after(ci);
    fan_.clear();
    for (const auto f : Base::mesh().vf_range(ci.v0))
      if (f != ci.fl && f != ci.fr) fan_.push_back(f);
  }

  void postprocess_collapse(const CollapseInfo& ci) override {
    for (const auto f : fan_) Base::mesh().property(drift_, f) = float(pending_);
    ++collapses_;
    // v1 took v0's edges; vl and vr lost one each (a legal collapse: no other common neighbour).
    for (const auto v : {ci.v1, ci.vl, ci.vr})
      if (v.is_valid()) valence_[size_t(v.idx())] = Base::mesh().valence(v);
  }

 private:
  /// Is the collapse exact: the fan flat (it stays the same plane), or every face of the new
  /// fan with its three corners on one input triangle (it lies on the input)?
  bool exact(const CollapseInfo& ci) {
    const MeshT& m = Base::mesh();
    if (planar_fan(ci.v0)) return true;
    if (!exact_ || exact_->empty()) return false;
    if (!may_be_exact(ci.v0, ci.v1)) return false;
    const uint32_t* items = exact_->items.data();
    for (const auto f : m.vf_range(ci.v0)) {
      if (f == ci.fl || f == ci.fr) continue;
      const uint32_t* span[6];
      int k = 0;
      for (const auto w : m.fv_range(f)) {
        const size_t i = size_t(w == ci.v0 ? ci.v1.idx() : w.idx());
        span[k++] = items + exact_->start[i];
        span[k++] = items + exact_->start[i + 1];
      }
      if (!share_one(span[0], span[1], span[2], span[3], span[4], span[5])) return false;
    }
    return true;
  }

  /// Can a collapse of @p v0 onto @p v1 be exact at all? Each face of v0's fan but the two at v1
  /// keeps its other two corners, which must then share an input triangle: a face whose two
  /// other corners share none (a "bad" face) rules out every target but its own corners. Found
  /// once per vertex (its collapses are asked in turn, as planar_fan), it spares the other
  /// targets the three-way test of every face.
  bool may_be_exact(typename MeshT::VertexHandle v0, typename MeshT::VertexHandle v1) {
    if (v0 != targets_vertex_ || targets_at_ != collapses_) {
      const MeshT& m = Base::mesh();
      targets_vertex_ = v0;
      targets_at_ = collapses_;
      targets_any_ = true;
      targets_.clear();
      for (const auto f : m.vf_range(v0)) {
        typename MeshT::VertexHandle c[2];
        int k = 0;
        for (const auto w : m.fv_range(f))
          if (w != v0 && k < 2) c[k++] = w;
        if (k < 2 || shares(c[0], c[1])) continue;
        if (targets_any_) {
          targets_ = {c[0], c[1]};
          targets_any_ = false;
        } else {
          targets_.erase(std::remove_if(targets_.begin(), targets_.end(),
                                        [&](const auto t) { return t != c[0] && t != c[1]; }),
                         targets_.end());
        }
      }
    }
    return targets_any_ || std::find(targets_.begin(), targets_.end(), v1) != targets_.end();
  }

  /// Do vertices @p a and @p b lie on a common input triangle?
  bool shares(typename MeshT::VertexHandle a, typename MeshT::VertexHandle b) const {
    const uint32_t* items = exact_->items.data();
    const uint32_t *p = items + exact_->start[size_t(a.idx())],
                   *pe = items + exact_->start[size_t(a.idx()) + 1];
    const uint32_t *q = items + exact_->start[size_t(b.idx())],
                   *qe = items + exact_->start[size_t(b.idx()) + 1];
    return share_one(p, pe, q, qe, p, pe);  // (a's list twice: the two-way test)
  }

  /// Do all faces around @p v lie in one plane (so removing it in the plane changes nothing)?
  /// Asked for each of a vertex's collapses in turn: the answer holds until the next collapse.
  bool planar_fan(typename MeshT::VertexHandle v) {
    if (v == planar_vertex_ && planar_at_ == collapses_) return planar_;
    const MeshT& m = Base::mesh();
    typename MeshT::Normal first(0, 0, 0);
    bool flat = true;
    for (const auto f : m.vf_range(v)) {
      const auto& n = m.normal(f);
      if (first.sqrnorm() == 0) {
        first = n;
      } else if (OpenMesh::dot(first, n) < kPlanarCos) {
        flat = false;
        break;
      }
    }
    planar_vertex_ = v;
    planar_at_ = collapses_;
    planar_ = flat && first.sqrnorm() > 0;
    return planar_;
  }

  /// The new fan's drift bound (0 for an exact collapse), or infinity when the collapse is not
  /// allowed.
  /// The drift the collapse of ci.v0 may reach.
  double limit(const CollapseInfo& ci) const {
    return loose_ && (*loose_)[size_t(ci.v0.idx())] ? loose_tolerance_ : tolerance_;
  }

  double drift_after(const CollapseInfo& ci) {
    const MeshT& m = Base::mesh();
    const bool is_exact = exact(ci);
    const double tolerance = limit(ci);
    if (!is_exact && exact_ && exact_->exact_only[size_t(ci.v0.idx())]) return 1e300;
    double bound = 0, nearest = is_exact ? 0 : 1e300;
    if (!is_exact) {
      for (const auto f : m.vf_range(ci.v0)) bound = std::max(bound, double(m.property(drift_, f)));
      if (bound > tolerance) return 1e300;  // past it already: no need for the geometry
    }
    const vdbops::Vec3 p0 = vec(ci.p0), p1 = vec(ci.p1);
    double longest_new = 0;
    for (const auto f : m.vf_range(ci.v0)) {
      if (f == ci.fl || f == ci.fr) continue;
      vdbops::Vec3 c[3];
      int k = 0, moved = 0;
      for (const auto v : m.fv_range(f)) {
        if (v == ci.v0) moved = k;
        c[k++] = vec(m.point(v));
      }
      const vdbops::Vec3 before = vdbops::cross(c[1] - c[0], c[2] - c[0]);
      c[moved] = p1;
      const vdbops::Vec3 after = vdbops::cross(c[1] - c[0], c[2] - c[0]);
      // No face turned past the bound, and no sliver (height under a thousandth of its longest
      // edge: single precision and the rotation onto the bed would round it flat).
      const double na = vdbops::norm(after);
      if (vdbops::dot(after, before) < min_cos_ * na * vdbops::norm(before)) return 1e300;
      double longest = 0;
      for (int e = 0; e < 3; ++e) longest = std::max(longest, vdbops::norm(c[(e + 1) % 3] - c[e]));
      longest_new = std::max(longest_new, longest);
      if (na < 1e-3 * longest * longest) return 1e300;
      if (is_exact) continue;
      int feature = 0;
      const vdbops::Vec3 q = vdbops::closest_on_triangle(p0, c[0], c[1], c[2], feature);
      nearest = std::min(nearest, vdbops::norm(q - p0));
    }
    if (is_exact || longest_new <= checked_edge_) return bound + nearest;
    // A long new face can cut across a crease of the old fan however near its removed vertex it
    // passes: each new edge's midpoint must also lie near the old fan (its height over the
    // nearest old face: beyond the fan's outline in that face's plane is no error).
    double cross = nearest;
    // (The old fan's corners read once, not once per new edge.)
    old_fan_.clear();
    for (const auto f : m.vf_range(ci.v0)) {
      std::array<vdbops::Vec3, 3> c;
      int k = 0;
      for (const auto v : m.fv_range(f)) c[size_t(k++)] = vec(m.point(v));
      old_fan_.push_back(c);
    }
    for (const auto w : m.vv_range(ci.v0)) {
      if (w == ci.v1) continue;
      const vdbops::Vec3 x = 0.5 * (p1 + vec(m.point(w)));
      double best = 1e300, height = 0;
      for (const auto& c : old_fan_) {
        int feature = 0;
        const double d =
            vdbops::norm(vdbops::closest_on_triangle(x, c[0], c[1], c[2], feature) - x);
        if (d >= best) continue;
        best = d;
        const vdbops::Vec3 n = vdbops::cross(c[1] - c[0], c[2] - c[0]);
        const double nn = vdbops::norm(n);
        height = nn > 0 ? std::abs(vdbops::dot(x - c[0], n)) / nn : d;
      }
      cross = std::max(cross, height);
      if (bound + cross > tolerance) return 1e300;
    }
    return bound + cross;
  }

  static constexpr size_t kMaxValence = 24;
  /// Faces whose unit normals agree this closely are in one plane: 4.5e-5 rad, 0.002 mm over 50
  /// mm (a flat level-set face meshes flat to float rounding, ~1e-7 rad).
  static constexpr double kPlanarCos = 1 - 1e-9;
  const ExactCollapses* exact_ = nullptr;
  double checked_edge_ = 0;
  size_t collapses_ = 0;  ///< made so far: planar_fan's answer is for this many
  typename MeshT::VertexHandle planar_vertex_;
  size_t planar_at_ = 0;
  bool planar_ = false;
  typename MeshT::VertexHandle targets_vertex_;  ///< may_be_exact's answer is for this vertex,
  size_t targets_at_ = 0;                        ///< after this many collapses:
  bool targets_any_ = true;                      ///< any target, or only
  std::vector<typename MeshT::VertexHandle> targets_;
  OpenMesh::FPropHandleT<float> drift_;
  double tolerance_ = 0;
  const std::vector<char>* loose_ = nullptr;
  double loose_tolerance_ = 0;
  double min_cos_ = 0.5;
  double pending_ = 0;
  std::vector<typename MeshT::FaceHandle> fan_;
  std::vector<size_t> valence_;  ///< each vertex's, kept up to date by postprocess_collapse
  std::vector<std::array<vdbops::Vec3, 3>> old_fan_;  ///< drift_after's scratch
};

/// OpenMesh's heap decimater (DecimaterT) tests every halfedge's legality — the one-ring test
/// TriConnectivity::is_collapse_ok, its costliest step — before asking the modules' priority.
/// On a snapped part most collapses fail the drift bound, which is cheaper; this one asks the
/// priority first and the legality only of a candidate that would win. Otherwise as
/// DecimaterT: each vertex's best collapse on a heap, re-tested when popped, its one-ring
/// re-weighed after each collapse (here a lazy heap: an entry whose vertex was re-weighed since
/// is skipped). Ties go to the lower vertex index: the same result with any thread count.
class LazyDecimater : public OpenMesh::Decimater::BaseDecimaterT<OMesh> {
 public:
  explicit LazyDecimater(OMesh& mesh) : BaseDecimaterT(mesh), m_(mesh) {}

  /// Every allowed collapse, or until at most @p target_faces faces are left (0: no limit).
  size_t decimate(size_t target_faces = 0) {
    if (!is_initialized()) return 0;
    stamp_.assign(m_.n_vertices(), 0);
    for (const auto v : m_.vertices())
      if (!m_.status(v).deleted()) weigh(v);
    size_t collapses = 0, faces = m_.n_faces();
    std::vector<OMesh::VertexHandle> ring;
    while (!heap_.empty() && faces > target_faces) {
      const Entry top = heap_.top();
      heap_.pop();
      if (m_.status(m_.edge_handle(top.target)).deleted()) continue;
      const OMesh::VertexHandle v0 = top.vertex;
      if (top.stamp != stamp_[size_t(v0.idx())] || m_.from_vertex_handle(top.target) != v0)
        continue;
      CollapseInfo ci(m_, top.target);
      if (!is_collapse_legal(ci)) {
        weigh(v0);
        continue;
      }
      ring.clear();
      for (const auto w : m_.vv_range(ci.v0)) ring.push_back(w);
      preprocess_collapse(ci);
      m_.collapse(top.target);
      ++collapses;
      faces -= size_t(ci.fl.is_valid()) + size_t(ci.fr.is_valid());
      for (const auto f : m_.vf_range(ci.v1)) m_.set_normal(f, m_.calc_face_normal(f));
      postprocess_collapse(ci);
      ++stamp_[size_t(ci.v0.idx())];
      for (const auto w : ring) weigh(w);
    }
    return collapses;
  }

 private:
  struct Entry {
    float priority;
    uint32_t stamp;
    OMesh::VertexHandle vertex;
    OMesh::HalfedgeHandle target;
    bool operator<(const Entry& o) const {  // std::priority_queue: the largest on top
      if (priority != o.priority) return priority > o.priority;
      return target.idx() > o.target.idx();
    }
  };

  /// Vertex @p v's cheapest legal collapse onto the heap (a new stamp retires its old entry).
  void weigh(OMesh::VertexHandle v) {
    const uint32_t stamp = ++stamp_[size_t(v.idx())];
    if (m_.status(v).locked()) return;
    float best = FLT_MAX;
    OMesh::HalfedgeHandle target;
    for (const auto h : m_.voh_range(v)) {
      CollapseInfo ci(m_, h);
      const float prio = collapse_priority(ci);
      if (prio < 0 || prio >= best || !is_collapse_legal(ci)) continue;
      best = prio;
      target = h;
    }
    if (target.is_valid()) heap_.push({best, stamp, v, target});
  }

  OMesh& m_;
  std::vector<uint32_t> stamp_;
  std::priority_queue<Entry> heap_;
};

/// How far @p v stands off the mean of its neighbours along its normal: removing it moves the
/// surface there by about that much, so a vertex higher than the tolerance can never go, and
/// one higher than ¾ of it rarely does. Locking those up front spares the decimater weighing
/// their collapses, most of its cost on a curved part (at ¾: rocker arm, one thread, the parts
/// stage 8.5 → 5.9 s for 9 % more triangles).
double height_above_ring(const OMesh& m, OMesh::VertexHandle v) {
  OMesh::Point mean(0, 0, 0), normal(0, 0, 0);
  int n = 0;
  for (const auto w : m.vv_range(v)) mean += m.point(w), ++n;
  for (const auto f : m.vf_range(v)) normal += m.normal(f) * m.calc_face_area(f);
  const double len = normal.norm();
  if (n == 0 || len <= 0) return 0;
  return std::abs(OpenMesh::dot(normal / len, m.point(v) - mean / double(n)));
}

/// Our triangles as an OpenMesh mesh (vertex i is handle i); false when OpenMesh refuses a face
/// (a non-manifold configuration would leave a hole in the copy).
bool to_openmesh(const vdbops::TriangleMesh& mesh, OMesh& m) {
  std::vector<OMesh::VertexHandle> handles;
  handles.reserve(mesh.vertices.size());
  for (const vdbops::Vec3& v : mesh.vertices) handles.push_back(m.add_vertex({v.x, v.y, v.z}));
  for (const auto& t : mesh.triangles)
    if (!m.add_face(handles[t[0]], handles[t[1]], handles[t[2]]).is_valid()) return false;
  m.request_face_normals();
  m.update_face_normals();
  return true;
}

vdbops::TriangleMesh from_openmesh(OMesh& m) {
  m.garbage_collection();
  vdbops::TriangleMesh out;
  out.vertices.reserve(m.n_vertices());
  for (const auto v : m.vertices()) {
    const OMesh::Point& p = m.point(v);
    out.vertices.emplace_back(p[0], p[1], p[2]);
  }
  out.triangles.reserve(m.n_faces());
  for (const auto f : m.faces()) {
    std::array<uint32_t, 3> tri{};
    int k = 0;
    for (const auto v : m.fv_range(f)) tri[k++] = uint32_t(v.idx());
    out.triangles.push_back(tri);
  }
  return out;
}

}  // namespace

vdbops::TriangleMesh simplify_mesh(const vdbops::TriangleMesh& mesh, const SimplifyParams& params) {
  if (mesh.triangles.size() <= params.target_triangles) return mesh;
  OMesh m;
  if (!to_openmesh(mesh, m)) return mesh;
  // A heap decimater (the cheapest collapse first): deterministic and safe to run on several
  // meshes at once. (The multiple-choice one is faster on large inputs, but samples with the
  // C library's rand(), shared by every thread: kits came out different with -j 1 and -j 2.)
  // Quadric collapses, none turning a face further than the bound. Ours, which asks the
  // legality of the winner only: OpenMesh's DecimaterT asks it of every halfedge (the 1 m
  // igea's 51 viewer meshes: 15.8 → 6.5 s, the same triangles and volumes to 0.01 %).
  m.request_vertex_status();
  m.request_edge_status();
  m.request_face_status();
  LazyDecimater decimater(m);
  OpenMesh::Decimater::ModQuadricT<OMesh>::Handle quadric;
  OpenMesh::Decimater::ModNormalFlippingT<OMesh>::Handle flipping;
  decimater.add(quadric);
  decimater.add(flipping);
  decimater.module(quadric).unset_max_err();
  decimater.module(flipping).set_max_normal_deviation(params.max_normal_change_deg);
  if (!decimater.initialize() || decimater.decimate(params.target_triangles) == 0) return mesh;
  return from_openmesh(m);
}

namespace {

/// simplify_within on one slab: @p seam marks the vertices it shares with other slabs (kept).
vdbops::TriangleMesh simplify_block(const vdbops::TriangleMesh& mesh,
                                    const std::vector<vdbops::HalfSpace>& cell,
                                    const BoundedSimplifyParams& params,
                                    const std::vector<char>& seam) {
  OMesh m;
  if (!to_openmesh(mesh, m)) return mesh;
  // Which cut planes each vertex and face lies on (bit k: cell[k]).
  std::vector<uint64_t> vmask(mesh.vertices.size());
  for (size_t v = 0; v < mesh.vertices.size(); ++v)
    vmask[v] = vdbops::plane_mask(mesh.vertices[v], cell, params.plane_tolerance);
  const std::vector<uint64_t> fmask = vdbops::face_plane_masks(mesh, vmask);
  // OpenMesh's own constraints do the rest: a locked vertex is never removed, a feature vertex
  // moves only along a feature edge. Locked: connector and label geometry, and where two cut
  // faces meet. Feature: a cut face's rim (its edges between a face on the plane and one off
  // it), so every cut face keeps its outline on its plane, and a vertex inside a cut face can
  // only merge with another on the same plane.
  m.request_vertex_status();
  m.request_edge_status();
  m.request_face_status();
  ExactCollapses exact;
  exact.exact_only.assign(mesh.vertices.size(), 0);
  if (params.input) {
    exact.start.assign(mesh.vertices.size() + 1, 0);
    std::vector<uint32_t> touching;
    for (size_t v = 0; v < mesh.vertices.size(); ++v) {
      params.input->touching(mesh.vertices[v], params.on_input, touching);
      exact.items.insert(exact.items.end(), touching.begin(), touching.end());
      exact.start[v + 1] = uint32_t(exact.items.size());
    }
  }
  // Vertices on no input triangle are the level set's own surface: held to its tolerance.
  std::vector<char> loose;
  const bool two_tolerances = params.input && params.level_set_tolerance > params.tolerance;
  if (two_tolerances) {
    loose.resize(mesh.vertices.size());
    for (size_t v = 0; v < mesh.vertices.size(); ++v)
      loose[v] = exact.start[v] == exact.start[v + 1];
  }
  auto tolerance_of = [&](size_t v) {
    return two_tolerances && loose[v] ? params.level_set_tolerance : params.tolerance;
  };
  for (const auto v : m.vertices()) {
    uint64_t planes = 0;
    bool off_plane = false;
    for (const auto f : m.vf_range(v)) {
      planes |= fmask[size_t(f.idx())];
      off_plane |= fmask[size_t(f.idx())] == 0;
    }
    const size_t i = size_t(v.idx());
    const bool corner = (planes & (planes - 1)) != 0;
    if (corner || (!seam.empty() && seam[i]))
      m.status(v).set_locked(true);
    else if (params.frozen && params.frozen(mesh.vertices[i]))
      exact.exact_only[i] = 1;  // connector and label geometry: only where it stays the same
    else if (planes != 0 && off_plane)
      m.status(v).set_feature(true);
    else if (planes == 0 && height_above_ring(m, v) > 0.75 * tolerance_of(i)) {
      // No drift-bounded collapse (or hardly any) takes it within the tolerance; on the input,
      // an exact one may.
      if (exact.empty() || exact.start[i] == exact.start[i + 1])
        m.status(v).set_locked(true);
      else
        exact.exact_only[i] = 1;
    }
  }
  for (const auto e : m.edges()) {
    if (m.is_boundary(e)) continue;  // a slab's edge (its ends are on the seam: kept)
    const auto h = m.halfedge_handle(e, 0);
    const uint64_t a = fmask[size_t(m.face_handle(h).idx())];
    const uint64_t b = fmask[size_t(m.face_handle(m.opposite_halfedge_handle(h)).idx())];
    if ((a == 0) != (b == 0)) m.status(e).set_feature(true);
  }
  // Halfedge collapses, the least drift first (no new positions: every vertex kept stays where
  // it was, on the input).
  LazyDecimater decimater(m);
  ModDriftT<OMesh>::Handle drift;
  decimater.add(drift);
  decimater.module(drift).set_tolerance(params.tolerance, two_tolerances ? &loose : nullptr,
                                        params.level_set_tolerance);
  decimater.module(drift).set_max_normal_change_deg(params.max_normal_change_deg);
  decimater.module(drift).set_exact_collapses(&exact);
  decimater.module(drift).set_checked_edge(params.checked_edge);
  if (!decimater.initialize() || decimater.decimate() == 0) return mesh;
  return from_openmesh(m);
}

}  // namespace

vdbops::TriangleMesh simplify_within(const vdbops::TriangleMesh& mesh,
                                     const std::vector<vdbops::HalfSpace>& cell,
                                     const BoundedSimplifyParams& params) {
  if (cell.size() > 64 || mesh.triangles.empty()) return mesh;
  const size_t nf = mesh.triangles.size();
  const size_t blocks = (nf + params.block_faces - 1) / std::max<size_t>(params.block_faces, 1);
  if (blocks <= 1) return simplify_block(mesh, cell, params, {});
  // Slabs across the longest side, by face centre (ties by index: one order for any threads).
  const vdbops::Box3 box = vdbops::bounds(mesh);
  const vdbops::Vec3 size = box.hi - box.lo;
  const int axis = size.x >= size.y && size.x >= size.z ? 0 : size.y >= size.z ? 1 : 2;
  std::vector<std::pair<double, uint32_t>> order(nf);
  for (size_t f = 0; f < nf; ++f) {
    const auto& t = mesh.triangles[f];
    order[f] = {mesh.vertices[t[0]][axis] + mesh.vertices[t[1]][axis] + mesh.vertices[t[2]][axis],
                uint32_t(f)};
  }
  std::sort(order.begin(), order.end());
  std::vector<uint32_t> block_of(nf);
  for (size_t i = 0; i < nf; ++i) block_of[order[i].second] = uint32_t(i * blocks / nf);
  // A vertex is on the seam when faces of two slabs use it.
  constexpr uint32_t kNone = UINT32_MAX, kSeam = UINT32_MAX - 1;
  std::vector<uint32_t> owner(mesh.vertices.size(), kNone);
  for (size_t f = 0; f < nf; ++f)
    for (uint32_t v : mesh.triangles[f]) {
      uint32_t& o = owner[v];
      o = o == kNone || o == block_of[f] ? block_of[f] : kSeam;
    }
  std::vector<vdbops::TriangleMesh> slab(blocks), done(blocks);
  std::vector<std::vector<char>> seam(blocks);
  {
    std::vector<std::vector<int32_t>> local(blocks);
    for (auto& l : local) l.assign(mesh.vertices.size(), -1);
    for (size_t f = 0; f < nf; ++f) {
      const uint32_t b = block_of[f];
      std::array<uint32_t, 3> tri{};
      for (int k = 0; k < 3; ++k) {
        const uint32_t v = mesh.triangles[f][size_t(k)];
        int32_t& l = local[b][v];
        if (l < 0) {
          l = int32_t(slab[b].vertices.size());
          slab[b].vertices.push_back(mesh.vertices[v]);
          seam[b].push_back(owner[v] == kSeam);
        }
        tri[size_t(k)] = uint32_t(l);
      }
      slab[b].triangles.push_back(tri);
    }
  }
  tbb::parallel_for(size_t(0), blocks,
                    [&](size_t b) { done[b] = simplify_block(slab[b], cell, params, seam[b]); });
  // Seam vertices were kept where they were: the slabs join again by position, each position
  // one vertex, in the slabs' order.
  vdbops::TriangleMesh all, out;
  for (const vdbops::TriangleMesh& d : done) vdbops::append(all, d);
  const std::vector<uint32_t> first = vdbops::weld_map(all);
  std::vector<uint32_t> index(all.vertices.size());
  for (size_t v = 0; v < all.vertices.size(); ++v) {
    if (first[v] != v) {
      index[v] = index[first[v]];
      continue;
    }
    index[v] = uint32_t(out.vertices.size());
    out.vertices.push_back(all.vertices[v]);
  }
  for (const auto& t : all.triangles)
    out.triangles.push_back({index[t[0]], index[t[1]], index[t[2]]});
  return out;
}

}  // namespace chopper
