#include "part_stage.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <optional>
#include <stdexcept>

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "simplify_mesh.h"
#include "src/connectors/connector_shapes.h"
#include "src/connectors/tongue.h"
#include "src/labels/label_shape.h"
#include "vdb_ops/clip_by_planes.h"
#include "vdb_ops/exact_outer_surface.h"
#include "vdb_ops/hollow.h"
#include "vdb_ops/sdf_to_mesh.h"
#include "vdb_ops/snap_to_surface.h"
#include "vdb_ops/surface_sides.h"

namespace chopper {
namespace {

/// The mesh as the files store it, in single precision (STL, 3MF), with its topology. Marching
/// cubes can leave micron slivers, and rounding (after a rotation, too) can flatten one into a
/// zero-area face: those are collapsed when that keeps the mesh closed.
vdbops::MeshTopology settle_to_float(vdbops::TriangleMesh& mesh) {
  for (vdbops::Vec3& v : mesh.vertices) v = vdbops::Vec3(float(v.x), float(v.y), float(v.z));
  vdbops::MeshTopology topo = vdbops::analyze_topology(mesh);
  if (topo.degenerate_faces == 0) return topo;
  const double diag = vdbops::bounds(mesh).diagonal();
  vdbops::TriangleMesh fixed = vdbops::remove_degenerate_faces(mesh, 1e-12 * diag * diag);
  const vdbops::MeshTopology t = vdbops::analyze_topology(fixed);
  if (!t.closed_manifold_oriented()) return topo;
  mesh = std::move(fixed);
  return t;
}

struct RemeshedPart {
  vdbops::TriangleMesh mesh;
  vdbops::TriangleMesh light;  ///< at the light adaptivity
  vdbops::MeshTopology topo;   ///< of mesh
  double hollowed_mm3 = 0;     ///< the cavity (grid volumes)
  bool unsnapped = false;
  SurfaceSteps surface;
};

std::string topology_problem(const vdbops::MeshTopology& topo) {
  return std::to_string(topo.boundary_edges) + " boundary, " +
         std::to_string(topo.nonmanifold_edges) + " non-manifold edges, " +
         std::to_string(topo.nonmanifold_vertices) + " pinched vertices, " +
         std::to_string(topo.inconsistent_edges) + " flipped edges, " +
         std::to_string(topo.degenerate_faces) + " degenerate faces";
}

bool sound(const vdbops::MeshTopology& topo) {
  return topo.closed_manifold_oriented() && topo.signed_volume > 0;
}

/// Is @p v on the geometry an edit made (a peg, a pocket, a label's letters)?
bool on_edit(const std::vector<vdbops::ShapeEdit>& edits, const vdbops::Vec3& v, double h) {
  for (const vdbops::ShapeEdit& e : edits) {
    if (!e.box.grown(2 * h).contains(v)) continue;
    if (std::abs(e.sdf(v)) < 1.5 * h) return true;
  }
  return false;
}

/// mm: a chord of the snapped surface that misses the input by more is split. A smooth surface
/// meshed at the output voxel sags less than this, an edge of the input more: the splits go
/// where the input has edges and corners. (0.03 left the falcon's input → parts p95 at 0.0202
/// mm and the 1 m bust's at 0.0219; 0.025 brings them to 0.018 and 0.0195 for 1-6 % larger
/// files and 0-8 % more time.)
constexpr double kSplitSag = 0.025;

/// × voxel: how far the decimation may move an open input's surface where it is the level
/// set's (off every input triangle: caps, overlapping sheets, rims), a resampling at about a
/// voxel anyway. (The merged range scans: files 83 → 45 MB, 9 % more time, input → parts and
/// parts → input p95 the same to 0.3 %; a range scan 31.5 → 24.4 MB. 0.05: 58 and 26.6 MB.)
constexpr double kLevelSetDrift = 0.1;

/// A tongue's two parts are built at the joint's 0.4 mm voxel for its groove walls; away from
/// the tongue and groove (four voxels beyond the edits' boxes) they are meshed at this
/// adaptivity (OpenVDB merges voxels whose normals differ by less than acos(1 − A), here 5.7°):
/// fewer triangles to snap and decimate (fertility at 375 mm: parts stage 10.0 → 8.0 s; at 0.01,
/// 7.2 s, but the airplane's surface missed the input by 0.154 mm).
constexpr double kJointFarAdaptivity = 0.005;

/// A part clipped from a closed input keeps only its connectors, labels and cut-face rims
/// from the level set's mesh (the rest is the input's triangles): a tongue's part, meshed at
/// the joint's 0.4 mm voxel, is first meshed this coarsely away from the edits, and again as
/// usual only if the clip fails. (The airplane's tongue parts: 130k → 45k triangles meshed,
/// the same part files but for the triangulation of one cut face, total 3.01 → 2.90 s. For
/// every part: no faster there, and the 2.4 m sculpture's parts stage 94 → 102 s, its 23 parts
/// that cannot be clipped meshed twice.)
constexpr double kClipFarAdaptivity = 0.5;

/// An open input's caps (the level set's surface over its holes and open backs, where no input
/// triangle is within three voxels) are meshed at this adaptivity, the rest as usual: fewer
/// triangles to snap and decimate where there is no input to be faithful to. (A range scan at
/// 300 mm, whose back is all cap: parts stage 5.9 → 4.5 s, files 24 → 23 MB, input → parts the
/// same; the merged scans, mostly covered: 16.7 → 15.9 s.)
constexpr double kCapAdaptivity = 0.3;

/// mm: an input vertex or crease point that the snapped surface misses by more gets a vertex:
/// ridges and tips the level set rounded off, which no chord of the snapped surface runs near.
constexpr double kCoverMiss = 0.05;

/// The part as a mesh cutter makes it (vdbops::exact_outer_surface): the closed input's own
/// triangles clipped to the cell, the cut faces triangulated from their outlines, connectors
/// and labels as remeshed. False, with the reason in the part's steps, when that is not sound.
bool clip_from_input(RemeshedPart& out, const std::vector<vdbops::HalfSpace>& bounds,
                     const std::vector<vdbops::ShapeEdit>& edits, const SurfaceRefinement& refine,
                     const vdbops::SdfGrid& model, double h) {
  vdbops::ExactSurfaceParams ep;
  ep.plane_tolerance = 1e-3 * h;  // as cut_face_areas: float rounding, not geometry
  ep.rim_reach = 0.5 * h;
  ep.volume_slack = 0.5 * h;
  ep.inside_limit = 2 * h;
  // Connector and label geometry off the input's surface (the outer surface beside a pocket
  // is the input's); a hollow's cavity: more than a voxel inside the input and more than a
  // voxel from every cut plane (a marching-cubes bevel along two cut planes' edge is inside
  // too, but beside the planes; it goes, and the edge comes out sharp).
  const bool hollowed = out.hollowed_mm3 > 0;
  ep.keep = [&](const vdbops::Vec3& v) {
    const double phi = model.sample(v);
    if (std::abs(phi) > 0.5 * h && on_edit(edits, v, h)) return true;
    if (!hollowed || phi > -h) return false;
    for (const vdbops::HalfSpace& b : bounds)
      if (std::abs(b.distance(v)) <= h) return false;
    return true;
  };
  vdbops::ExactSurface exact =
      vdbops::exact_outer_surface(out.mesh, bounds, *refine.closed_input, model, ep);
  if (exact.failure.empty()) {
    const vdbops::MeshTopology topo = settle_to_float(exact.mesh);
    if (sound(topo)) {
      out.surface.snapped = out.surface.clipped = true;
      out.mesh = std::move(exact.mesh);
      out.topo = topo;
      out.surface.triangles = out.mesh.triangles.size();
      return true;
    }
    exact.failure = "not closed after clipping (" + topology_problem(topo) + ")";
  }
  out.surface.why_not_clipped = exact.failure;
  return false;
}

/// The remeshed part's outer surface from the input: clipped from it where it is closed and
/// that works, else put onto it (vertices within @p reach) and then simplified within the
/// tolerance; each step kept only if the mesh stays closed, manifold and outward.
void refine_surface(RemeshedPart& out, const std::vector<vdbops::HalfSpace>& bounds,
                    const std::vector<vdbops::ShapeEdit>& edits, const SurfaceRefinement& refine,
                    const vdbops::SdfGrid& model, double h, double reach) {
  out.surface.meshed_triangles = out.mesh.triangles.size();
  if (refine.closed_input && clip_from_input(out, bounds, edits, refine, model, h)) return;
  const auto frozen = [&](const vdbops::Vec3& v) { return on_edit(edits, v, h); };
  const double plane_tol = 1e-3 * h;  // as cut_face_areas: float rounding, not geometry
  vdbops::SnapParams sp;
  sp.reach = reach;
  sp.tolerance = std::max(refine.tolerance, kSplitSag);
  sp.cover_tolerance = refine.trust ? 0 : kCoverMiss;
  sp.plane_tolerance = plane_tol;
  sp.input_orientation = refine.input_orientation;
  sp.trust = refine.trust.get();
  sp.frozen = frozen;
  sp.corners = &refine.input_corners;
  sp.creases = &refine.input_creases;
  vdbops::SnapStats stats;
  vdbops::TriangleMesh snapped =
      vdbops::snap_to_surface(out.mesh, bounds, *refine.input, sp, &stats);
  vdbops::TriangleMesh light;
  if (refine.tolerance > 0) {
    BoundedSimplifyParams bp;
    bp.tolerance = refine.tolerance;
    // An open input's caps, overlaps and rims are the level set's surface, a resampling at h:
    // held to a fraction of h, not to the input's tolerance.
    if (refine.trust) bp.level_set_tolerance = kLevelSetDrift * h;
    bp.plane_tolerance = plane_tol;
    bp.frozen = frozen;
    bp.input = refine.input.get();
    // (Up to two voxels, as marching cubes and the splits make them: the drift bound alone, as
    // ever. 3 left the sculpture sample's input 0.165 mm off a new face.)
    bp.checked_edge = 2 * h;
    light = simplify_within(snapped, bounds, bp);
  }
  // The first of simplified, snapped that is closed, manifold and outward (one check when all
  // went well); else the surface as meshed.
  for (vdbops::TriangleMesh* m : {&light, &snapped}) {
    if (m->triangles.empty()) continue;
    const vdbops::MeshTopology topo = settle_to_float(*m);
    if (!sound(topo)) continue;
    out.surface.snapped = true;
    out.surface.split_edges = stats.split_edges;
    out.mesh = std::move(*m);
    out.topo = topo;
    break;
  }
  out.surface.triangles = out.mesh.triangles.size();
}

/// A leaf on the fine grid: clipped, hollowed (when @p hollow), connectors grown and carved,
/// remeshed, cut faces snapped flat, slivers collapsed; with the topology census the output
/// check reads.
/// @param model  the model's level set over (at least) the leaf's cell
/// @param snap_reach  mm a vertex may move onto the input: the voxel its surface was resampled
///                    from (a joint part's grid is the usual one away from its joints)
RemeshedPart remesh_part(const vdbops::SdfGrid& model, const std::vector<vdbops::HalfSpace>& bounds,
                         const vdbops::HollowSpec* hollow,
                         const std::vector<vdbops::ShapeEdit>& connectors, double adaptivity,
                         double light_adaptivity, double far_adaptivity, double snap_reach,
                         const SurfaceRefinement& refine) {
  if (model.empty()) return {};
  vdbops::SdfGrid part = vdbops::clip_by_planes(model, bounds);
  if (part.empty()) return {};
  double hollowed = 0;
  if (hollow) part = vdbops::hollow(part, *hollow, &hollowed);
  if (!connectors.empty()) part = vdbops::apply_shapes(part, connectors);
  vdbops::SdfToMeshParams mp;
  mp.adaptivity = adaptivity;
  std::vector<vdbops::Box3> fine;
  const double grow = 4 * model.voxel_size();
  for (const vdbops::ShapeEdit& e : connectors) fine.push_back(e.box.grown(grow));
  if (refine.trust && !hollow) {
    // (A hollow's cavity is kept as meshed, as ever.)
    const double h = model.voxel_size();
    const std::vector<vdbops::Box3> near =
        refine.input->cells_near(part.active_bounds(), 8 * h, 3 * h);
    fine.insert(fine.end(), near.begin(), near.end());
    far_adaptivity = std::max(far_adaptivity, kCapAdaptivity);
  }
  RemeshedPart out{
      vdbops::sdf_to_mesh(part, mp, far_adaptivity, fine), {}, {}, hollowed, false, {}};
  if (out.mesh.triangles.empty()) return out;  // a sliver below the output resolution
  // Snapping can land two vertices on one point (two sheets of a thin fold within the
  // tolerance of a plane) and the sliver collapse can pinch a fan; marching cubes' own mesh is
  // closed. So the first of snapped + collapsed, snapped, as meshed that is closed and manifold.
  const double h = model.voxel_size();
  vdbops::TriangleMesh snapped = out.mesh;
  if (vdbops::snap_to_planes(snapped, model, bounds, 0.5 * h) == 0) {
    out.topo = settle_to_float(out.mesh);
  } else {
    vdbops::TriangleMesh collapsed = vdbops::collapse_short_edges(snapped, 1e-4 * h);
    for (vdbops::TriangleMesh* m : {&collapsed, &snapped, &out.mesh}) {
      const vdbops::MeshTopology topo = settle_to_float(*m);
      if (sound(topo) || m == &out.mesh) {
        out.unsnapped = m == &out.mesh;
        if (m != &out.mesh) out.mesh = std::move(*m);
        out.topo = topo;
        break;
      }
    }
  }
  if (refine.input && sound(out.topo) && !out.unsnapped)
    refine_surface(out, bounds, connectors, refine, model, h, snap_reach);
  // The viewer's copy: a clipped part is already about as light as the input (and exact);
  // else the level set at the light adaptivity.
  if (light_adaptivity > 0 && out.surface.clipped) {
    out.light = out.mesh;
  } else if (light_adaptivity > 0) {
    mp.adaptivity = light_adaptivity;
    out.light = vdbops::sdf_to_mesh(part, mp);
  }
  return out;
}

/// The shell of a hollowed leaf: `wall` under its surface, wall + label depth under each cut
/// face, and a solid cylinder (the connector's footprint and reach plus the wall) around each
/// of its connectors.
vdbops::HollowSpec hollow_spec(double wall, double label_depth, const Part& leaf,
                               const std::vector<Connector>& connectors,
                               const ConnectorSpec& spec) {
  vdbops::HollowSpec h;
  h.wall = wall;
  h.cap = wall + label_depth;
  h.faces = leaf.bounds;
  for (const Connector& c : connectors)
    if (c.parts[0] == leaf.id || c.parts[1] == leaf.id)
      h.keep.push_back(
          {c.position, c.axis, spec.footprint(c.radius) + wall, spec.reach(c.radius) + wall});
  return h;
}

/// How a leaf is built: the voxel of its surface, the grids it is made from (null: clipped from
/// the model-wide grid) and OpenVDB's adaptivity away from its joints.
struct PartGrid {
  double voxel = 0;
  const vdbops::PartLevelSets* grids = nullptr;
  double far_adaptivity = 0;
  bool joint = false;      ///< built at a tongue's joint voxel
  double usual_voxel = 0;  ///< the voxel it would have without
};

PartGrid part_grid(const Part& leaf, const PartSources& src, const PartRecipe& recipe) {
  PartGrid g;
  g.voxel = src.part_grids ? src.voxel : src.model.voxel_size();
  if (src.part_grids && !src.voxel_given) {
    // Small parts get a finer voxel: 150 across, as a printer-sized part has.
    const vdbops::Box3 cell = src.part_grids->cell_box(leaf.bounds);
    if (!cell.empty()) g.voxel = std::max(0.3, std::min(g.voxel, cell.max_side() / 150));
  }
  // A tongue's groove walls are two joint voxels thick: its two parts are built at that.
  g.grids = src.part_grids;
  g.usual_voxel = g.voxel;
  for (const Connector& c : recipe.connectors)
    if (c.tongue && (c.parts[0] == leaf.id || c.parts[1] == leaf.id) &&
        c.tongue->voxel_mm() < g.voxel && src.joint_grids) {
      g.grids = src.joint_grids;
      g.voxel = c.tongue->voxel_mm();
      g.far_adaptivity = kJointFarAdaptivity;
      g.joint = true;
    }
  return g;
}

}  // namespace

SurfaceRefinement surface_refinement(const vdbops::TriangleMesh& input,
                                     const vdbops::MeshTopology& topology,
                                     const vdbops::SdfGrid& level_set, double tolerance) {
  SurfaceRefinement r;
  r.tolerance = tolerance;
  if (tolerance <= 0) {
    r.why_not_snapped = "--surface-tolerance 0";
  } else if (!vdbops::PartLevelSets::signable(topology)) {
    // Holes, inner faces and flipped shells: trusted only where the level set runs along them.
    r.input = std::make_shared<const vdbops::TriangleIndex>(input);
    r.trust =
        std::make_shared<const vdbops::SurfaceTrust>(vdbops::surface_sides(*r.input, level_set));
    if (r.trust->trusted == 0) {
      r.input = nullptr;
      r.trust = nullptr;
      r.why_not_snapped = "no sheet of the input has the level set along it alone";
    }
  } else {
    r.input = std::make_shared<const vdbops::TriangleIndex>(input);
    r.input_corners = vdbops::sharp_corners(input);
    r.input_creases = vdbops::sharp_creases(input);
    r.input_orientation = topology.signed_volume < 0 ? -1 : 1;
    r.closed_input = std::make_shared<const vdbops::TriangleMesh>(
        vdbops::welded_outward(input, r.input_orientation));
  }
  return r;
}

BuiltParts build_parts(const std::vector<std::shared_ptr<const Part>>& leaves,
                       const PartSources& src, const PartRecipe& recipe,
                       const std::function<void(double)>& progress) {
  BuiltParts out;
  out.parts.resize(leaves.size());
  std::atomic<size_t> finished{0};
  std::vector<PartGrid> how(leaves.size());
  std::vector<size_t> order(leaves.size());
  for (size_t k = 0; k < leaves.size(); ++k) {
    how[k] = part_grid(*leaves[k], src, recipe);
    order[k] = k;
  }
  // The costliest parts first (the cost of one goes with its surface in output voxels): the
  // last part to start is a small one, not the 0.4 mm tongue part the others wait for.
  auto cost = [&](size_t k) {
    return double(leaves[k]->surface.size() + 1) / (how[k].voxel * how[k].voxel);
  };
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return cost(a) > cost(b); });
  // The surfaces a part may get, best first: the input's (clipped or snapped), snapped only,
  // the level set's as meshed. (Made once: the refinement carries the input's creases.)
  SurfaceRefinement snapped_only = recipe.surface;
  snapped_only.closed_input = nullptr;
  const SurfaceRefinement as_meshed;
  std::atomic<size_t> next{0};
  auto build_one = [&](size_t k) {
    const Part& leaf = *leaves[k];
    BuiltPart& f = out.parts[k];
    f.leaf = &leaf;
    std::vector<vdbops::ShapeEdit> edits = connector_edits(recipe.connectors, recipe.spec, leaf.id);
    for (const PartLabel& l : recipe.labels)
      if (l.part == leaf.id) edits.push_back(label_edit(l.text, l.at));
    std::optional<vdbops::HollowSpec> shell;
    if (recipe.hollow_wall > 0)
      shell =
          hollow_spec(recipe.hollow_wall, recipe.label_depth, leaf, recipe.connectors, recipe.spec);
    const PartGrid& g = how[k];
    f.voxel = g.voxel;
    vdbops::SdfGrid near;
    if (g.joint) {
      // From the triangles only around the joints, connectors and labels; elsewhere the part at
      // its usual voxel, resampled (its outer surface is snapped onto the input anyway).
      std::vector<vdbops::Box3> exact;
      for (const vdbops::ShapeEdit& e : edits) exact.push_back(e.box.grown(8 * f.voxel));
      const vdbops::SdfGrid usual =
          src.part_grids ? src.part_grids->around(leaf.bounds, g.usual_voxel, src.interior_band_mm)
                         : src.model;
      near = g.grids->around(leaf.bounds, f.voxel, src.interior_band_mm, exact, &usual);
    } else {
      near = g.grids ? g.grids->around(leaf.bounds, f.voxel, src.interior_band_mm) : src.model;
    }
    // (A part clipped from the model-wide grid shares it: its own grid is the clip, made later.)
    f.grid_bytes = g.grids ? near.memory_bytes() : 0;
    // An open input is trusted where the part's own grid, finer than the model's, runs along
    // it: a strip a voxel wide beside each rim, not a model voxel.
    const SurfaceRefinement* refine = &recipe.surface;
    std::optional<SurfaceRefinement> own;
    if (g.grids && recipe.surface.trust && !near.empty()) {
      own = recipe.surface;
      own->trust = std::make_shared<const vdbops::SurfaceTrust>(vdbops::surface_sides_within(
          *own->input, near, *recipe.surface.trust, near.active_bounds()));
      refine = &*own;
    }
    auto build = [&](const std::vector<vdbops::HalfSpace>& bounds) {
      auto remesh = [&](double far_adaptivity) {
        return remesh_part(near, bounds, shell ? &*shell : nullptr, edits, recipe.adaptivity,
                           recipe.light_adaptivity, far_adaptivity, g.usual_voxel, *refine);
      };
      // (A hollow's cavity is kept from the mesh: not coarser there.)
      const bool clip_first = refine->closed_input && !shell && g.joint;
      RemeshedPart r = remesh(clip_first ? kClipFarAdaptivity : g.far_adaptivity);
      if (clip_first && !r.surface.clipped) r = remesh(g.far_adaptivity);
      f.mesh = std::move(r.mesh);
      f.light = std::move(r.light);
      f.topo = r.topo;
      f.hollowed_mm3 = r.hollowed_mm3;
      f.unsnapped = r.unsnapped;
      f.surface = r.surface;
      if (f.mesh.triangles.empty() || !sound(f.topo)) return false;
      // (A face with pegs, or with anything else beyond its plane, never goes on the bed.)
      const std::vector<double> areas = cut_face_areas(f.mesh, bounds, 1e-3 * f.voxel);
      f.place = place_for_print(f.mesh, bounds, areas, recipe.printer, recipe.rotate,
                                &leaf.obb.frame.axis);
      if (f.place.face_down >= int(leaf.bounds.size())) f.place.face_down = -1;  // a trim
      return true;
    };
    std::vector<vdbops::HalfSpace> bounds = leaf.bounds;
    bool built = build(bounds);
    // The exact fit test, on the final surface: a near miss is trimmed to the printer in the
    // pose that misses least and built again.
    if (built && !f.place.fits) {
      const Placement miss = f.place;
      std::vector<vdbops::HalfSpace> trimmed = bounds;
      for (const vdbops::HalfSpace& t : trim_to_printer(miss, recipe.printer, 2 * f.voxel))
        trimmed.push_back(t);
      if (trimmed.size() > bounds.size()) {
        BuiltPart untrimmed = f;
        if (build(trimmed) && f.place.fits) {
          bounds = std::move(trimmed);
          f.trimmed_mm = vdbops::norm(
              vdbops::cwise_max(miss.print_size - recipe.printer.size, vdbops::Vec3()));
        } else {
          f = std::move(untrimmed);
        }
      }
    }
    progress(double(++finished) / double(leaves.size()));
    if (!built) return;
    f.printable = transformed(f.mesh, f.place);
    vdbops::MeshTopology placed = settle_to_float(f.printable);
    while (!placed.closed_manifold_oriented() && f.surface.meshed_triangles > 0) {
      // A sliver of the clipped or refined surface that the rotation to the bed rounds flat:
      // the snapped surface instead of the clipped one, else the level set's own (its faces
      // are a voxel across).
      refine = f.surface.clipped ? &snapped_only : &as_meshed;
      built = build(bounds);  // (with the trim, if there was one)
      if (!built) return;
      if (refine == &snapped_only)
        f.surface.why_not_clipped = "a sliver rounded flat when the part was turned to the bed";
      f.printable = transformed(f.mesh, f.place);
      placed = settle_to_float(f.printable);
    }
    if (!placed.closed_manifold_oriented()) f.topo = placed;  // reported below
  };
  // Each worker takes the next part in that order; a part's own parallel loops are isolated,
  // so a thread waiting in one never starts another part and holds the first one up.
  const int workers = std::min<int>(tbb::this_task_arena::max_concurrency(), int(leaves.size()));
  tbb::parallel_for(
      0, workers,
      [&](int) {
        for (size_t i; (i = next++) < order.size();)
          tbb::this_task_arena::isolate([&] { build_one(order[i]); });
      },
      tbb::simple_partitioner());
  for (size_t k = 0; k < leaves.size(); ++k) {
    const BuiltPart& f = out.parts[k];
    if (f.mesh.triangles.empty()) {
      char text[160];
      std::snprintf(text, sizeof text,
                    "part %zu (%.0f mm³ on the search grid) is thinner than the %.2g mm output "
                    "voxel everywhere: not written",
                    k, leaves[k]->volume, f.voxel);
      out.warnings.push_back(text);
      continue;
    }
    if (!sound(f.topo))
      throw std::runtime_error("internal error: part " + std::to_string(k) +
                               " is not closed, manifold and outward-oriented (" +
                               topology_problem(f.topo) + ")");
    char text[220];
    if (f.trimmed_mm > 0) {
      std::snprintf(text, sizeof text,
                    "part %zu: its final surface missed the printer by %.2f mm in every pose; "
                    "trimmed flat by half of that at both ends",
                    k, f.trimmed_mm);
      out.warnings.push_back(text);
    }
    if (!f.place.fits) {
      std::snprintf(text, sizeof text,
                    "part %zu does not fit the printer: %.1f x %.1f x %.1f mm in its best pose", k,
                    f.place.print_size.x, f.place.print_size.y, f.place.print_size.z);
      out.warnings.push_back(text);
    }
    if (f.unsnapped)
      out.warnings.push_back("part " + std::to_string(k) +
                             ": cut faces left as meshed (within half a voxel of their planes): "
                             "snapping them flat would have made the mesh non-manifold");
  }
  return out;
}

}  // namespace chopper
