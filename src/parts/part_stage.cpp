#include "part_stage.h"

#include <atomic>
#include <cstdio>
#include <optional>
#include <stdexcept>

#include <tbb/parallel_for.h>

#include "src/connectors/connector_shapes.h"
#include "src/labels/label_shape.h"
#include "vdb_ops/clip_by_planes.h"
#include "vdb_ops/hollow.h"
#include "vdb_ops/sdf_to_mesh.h"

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
};

/// A leaf on the fine grid: clipped, hollowed (when @p hollow), connectors grown and carved,
/// remeshed, cut faces snapped flat, slivers collapsed; with the topology census the output
/// check reads.
/// @param model  the model's level set over (at least) the leaf's cell
RemeshedPart remesh_part(const vdbops::SdfGrid& model, const std::vector<vdbops::HalfSpace>& bounds,
                         const vdbops::HollowSpec* hollow,
                         const std::vector<vdbops::ShapeEdit>& connectors, double adaptivity,
                         double light_adaptivity) {
  if (model.empty()) return {};
  vdbops::SdfGrid part = vdbops::clip_by_planes(model, bounds);
  if (part.empty()) return {};
  double hollowed = 0;
  if (hollow) part = vdbops::hollow(part, *hollow, &hollowed);
  if (!connectors.empty()) part = vdbops::apply_shapes(part, connectors);
  vdbops::SdfToMeshParams mp;
  mp.adaptivity = adaptivity;
  RemeshedPart out{vdbops::sdf_to_mesh(part, mp), {}, {}, hollowed};
  if (out.mesh.triangles.empty()) return out;  // a sliver below the output resolution
  if (light_adaptivity > 0) {
    mp.adaptivity = light_adaptivity;
    out.light = vdbops::sdf_to_mesh(part, mp);
  }
  // Snapping can land two vertices on one point (two sheets of a thin fold within the
  // tolerance of a plane) and the sliver collapse can pinch a fan; marching cubes' own mesh is
  // closed. So the first of snapped + collapsed, snapped, as meshed that is closed and manifold.
  const double h = model.voxel_size();
  vdbops::TriangleMesh snapped = out.mesh;
  if (vdbops::snap_to_planes(snapped, model, bounds, 0.5 * h) == 0) {
    out.topo = settle_to_float(out.mesh);
    return out;
  }
  vdbops::TriangleMesh collapsed = vdbops::collapse_short_edges(snapped, 1e-4 * h);
  for (vdbops::TriangleMesh* m : {&collapsed, &snapped, &out.mesh}) {
    const vdbops::MeshTopology topo = settle_to_float(*m);
    const bool good = topo.closed_manifold_oriented() && topo.signed_volume > 0;
    if (good || m == &out.mesh) {
      out.unsnapped = m == &out.mesh;
      if (m != &out.mesh) out.mesh = std::move(*m);
      out.topo = topo;
      break;
    }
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

std::string topology_problem(const vdbops::MeshTopology& topo) {
  return std::to_string(topo.boundary_edges) + " boundary, " +
         std::to_string(topo.nonmanifold_edges) + " non-manifold edges, " +
         std::to_string(topo.nonmanifold_vertices) + " pinched vertices, " +
         std::to_string(topo.inconsistent_edges) + " flipped edges, " +
         std::to_string(topo.degenerate_faces) + " degenerate faces";
}

}  // namespace

BuiltParts build_parts(const std::vector<std::shared_ptr<const Part>>& leaves,
                       const PartSources& src, const PartRecipe& recipe,
                       const std::function<void(double)>& progress) {
  BuiltParts out;
  out.parts.resize(leaves.size());
  std::atomic<size_t> finished{0};
  tbb::parallel_for(size_t(0), leaves.size(), [&](size_t k) {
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
    f.voxel = src.part_grids ? src.voxel : src.model.voxel_size();
    if (src.part_grids && !src.voxel_given) {
      // Small parts get a finer voxel: 150 across, as a printer-sized part has.
      const vdbops::Box3 cell = src.part_grids->cell_box(leaf.bounds);
      if (!cell.empty()) f.voxel = std::max(0.3, std::min(f.voxel, cell.max_side() / 150));
    }
    const vdbops::SdfGrid near =
        src.part_grids ? src.part_grids->around(leaf.bounds, f.voxel, src.interior_band_mm)
                       : src.model;
    RemeshedPart r = remesh_part(near, leaf.bounds, shell ? &*shell : nullptr, edits,
                                 recipe.adaptivity, recipe.light_adaptivity);
    f.mesh = std::move(r.mesh);
    f.light = std::move(r.light);
    f.topo = r.topo;
    f.hollowed_mm3 = r.hollowed_mm3;
    f.unsnapped = r.unsnapped;
    progress(double(++finished) / double(leaves.size()));
    if (f.mesh.triangles.empty()) return;
    if (!f.topo.closed_manifold_oriented() || f.topo.signed_volume <= 0) return;
    // (A face with pegs, or with anything else beyond its plane, never goes on the bed.)
    const std::vector<double> areas = cut_face_areas(f.mesh, leaf.bounds, 1e-3 * f.voxel);
    f.place = place_for_print(f.mesh, leaf.bounds, areas, recipe.printer, recipe.rotate,
                              &leaf.obb.frame.axis);
    f.printable = transformed(f.mesh, f.place);
    const vdbops::MeshTopology placed = settle_to_float(f.printable);
    if (!placed.closed_manifold_oriented()) f.topo = placed;  // reported below
  });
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
    if (!f.topo.closed_manifold_oriented() || f.topo.signed_volume <= 0)
      throw std::runtime_error("internal error: part " + std::to_string(k) +
                               " is not closed, manifold and outward-oriented (" +
                               topology_problem(f.topo) + ")");
    if (f.unsnapped)
      out.warnings.push_back("part " + std::to_string(k) +
                             ": cut faces left as meshed (within half a voxel of their planes): "
                             "snapping them flat would have made the mesh non-manifold");
  }
  return out;
}

}  // namespace chopper
