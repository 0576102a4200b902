/// @file mesh_topology.h
/// @brief Defect census of a triangle soup, and the closed/manifold/oriented check every output
/// mesh must pass before it is written. Vertices are welded by exact position first, so an
/// unwelded STL soup is judged by its geometry, not by its indexing.
#pragma once

#include <cstddef>

#include "triangle_mesh.h"

namespace vdbops {

struct MeshTopology {
  size_t triangles = 0;
  size_t vertices = 0;              ///< distinct positions referenced by triangles
  size_t boundary_edges = 0;        ///< edges with one face
  size_t nonmanifold_edges = 0;     ///< edges with three or more faces
  size_t inconsistent_edges = 0;    ///< two-face edges whose faces run the same way
  size_t nonmanifold_vertices = 0;  ///< vertices whose faces form more than one fan
  size_t degenerate_faces = 0;      ///< repeated vertex or zero area
  size_t duplicate_faces = 0;       ///< same three vertices as an earlier face
  size_t shells = 0;                ///< connected components (sharing vertices)
  double signed_volume = 0;         ///< mm³, meaningful when closed

  /// Every edge has exactly two faces.
  bool closed() const { return boundary_edges == 0 && nonmanifold_edges == 0; }
  /// Closed, every pair of faces agrees on orientation, no pinched vertices, no degenerate faces.
  bool closed_manifold_oriented() const {
    return closed() && inconsistent_edges == 0 && nonmanifold_vertices == 0 &&
           degenerate_faces == 0;
  }
};

MeshTopology analyze_topology(const TriangleMesh& mesh);

/// |cross of two edges| (twice the area) at or below which a face of @p mesh has no area: the
/// census' degenerate-face test (relative to the model's size).
double zero_area_limit(const TriangleMesh& mesh);

/// Per vertex, the first vertex at exactly its position (itself if none before it).
std::vector<uint32_t> weld_map(const TriangleMesh& mesh);

/// Merge vertices with identical coordinates, drop unreferenced vertices and faces that repeat a
/// vertex after merging. Face order and orientation are kept.
TriangleMesh weld_exact(const TriangleMesh& mesh);

/// weld_exact, then collapse every edge shorter than @p eps (its ends merge; faces that lose
/// a vertex go). Removes the sliver quads a surface extractor makes where the surface passes
/// through a lattice point.
TriangleMesh collapse_short_edges(const TriangleMesh& mesh, double eps);

/// Collapse the shortest edge of every face whose area is at most @p area_eps (mm²), repeated
/// until none is left (or a few rounds): marching-cubes output can hold micron-sized slivers that
/// no single edge-length threshold catches.
TriangleMesh remove_degenerate_faces(const TriangleMesh& mesh, double area_eps);

}  // namespace vdbops

namespace vdbops {

/// Flip faces so that faces sharing a two-face edge agree, then flip each connected patch so its
/// signed volume is not negative. Expects a welded mesh (see weld_exact). Makes overlapping and
/// inverted shells add up in the winding number instead of cancelling.
TriangleMesh orient_consistently(const TriangleMesh& welded);

/// Edges of a welded mesh with an odd number of faces (open boundaries, odd fans): where the
/// winding number can pass 0.5 away from the surface.
std::vector<std::array<uint32_t, 2>> open_edges(const TriangleMesh& welded);

/// Edges of @p mesh (by vertex index, as given: weld first for edges by position) that do not
/// have exactly two faces: open and non-manifold ones.
std::vector<std::array<uint32_t, 2>> rough_edges(const TriangleMesh& mesh);

}  // namespace vdbops
