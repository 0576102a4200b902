#include "tet_fem.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <string>
#include <unordered_map>

#include <tetgen.h>
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/SparseCholesky>

#include "hex_element.h"

namespace fem {

namespace {

uint64_t pair_key(int a, int b) {
  if (a > b) std::swap(a, b);
  return (uint64_t(uint32_t(a)) << 32) | uint32_t(b);
}

/// The six edges of a tetrahedron in the order of the 10-node element's edge nodes.
constexpr int kEdges[6][2] = {{0, 1}, {1, 2}, {0, 2}, {0, 3}, {1, 3}, {2, 3}};

/// Gradients (rows, 1/mm) of the 10 quadratic shape functions at barycentric point @p L, for a
/// tetrahedron whose barycentric gradients are the rows 0..3 of @p g.
Eigen::Matrix<double, 10, 3> shape_gradients(const Eigen::Vector4d& L,
                                             const Eigen::Matrix<double, 4, 3>& g) {
  Eigen::Matrix<double, 10, 3> d;
  for (int a = 0; a < 4; ++a) d.row(a) = (4 * L[a] - 1) * g.row(a);
  for (int e = 0; e < 6; ++e) {
    const int i = kEdges[e][0], j = kEdges[e][1];
    d.row(4 + e) = 4 * (L[j] * g.row(i) + L[i] * g.row(j));
  }
  return d;
}

/// Strain-displacement matrix (Voigt xx, yy, zz, yz, xz, xy; engineering shear), 6 × 30.
Eigen::Matrix<double, 6, 30> strain_matrix(const Eigen::Matrix<double, 10, 3>& d) {
  Eigen::Matrix<double, 6, 30> B = Eigen::Matrix<double, 6, 30>::Zero();
  for (int a = 0; a < 10; ++a) {
    const double gx = d(a, 0), gy = d(a, 1), gz = d(a, 2);
    B(0, 3 * a) = gx;
    B(1, 3 * a + 1) = gy;
    B(2, 3 * a + 2) = gz;
    B(3, 3 * a + 1) = gz;
    B(3, 3 * a + 2) = gy;
    B(4, 3 * a) = gz;
    B(4, 3 * a + 2) = gx;
    B(5, 3 * a) = gy;
    B(5, 3 * a + 1) = gx;
  }
  return B;
}

int find_root(std::vector<int>& parent, int a) {
  while (parent[a] != a) a = parent[a] = parent[parent[a]];
  return a;
}

}  // namespace

TetMesh tetrahedralize_surface(const std::vector<Eigen::Vector3d>& vertices,
                               const std::vector<std::array<int, 3>>& triangles,
                               double max_volume) {
  if (vertices.size() < 4 || triangles.size() < 4) throw TetgenError("surface too small to mesh");
  if (vertices.size() >= (size_t(1) << 20))
    throw TetgenError("surface too large to mesh (" + std::to_string(vertices.size()) +
                      " vertices)");
  tetgenio in, out;
  in.firstnumber = 0;
  in.numberofpoints = int(vertices.size());
  in.pointlist = new REAL[3 * vertices.size()];
  for (size_t v = 0; v < vertices.size(); ++v)
    for (int d = 0; d < 3; ++d) in.pointlist[3 * v + d] = vertices[v][d];
  in.numberoffacets = int(triangles.size());
  in.facetlist = new tetgenio::facet[triangles.size()];
  for (size_t t = 0; t < triangles.size(); ++t) {
    tetgenio::facet& f = in.facetlist[t];
    tetgenio::init(&f);
    f.numberofpolygons = 1;
    f.polygonlist = new tetgenio::polygon[1];
    tetgenio::init(&f.polygonlist[0]);
    f.polygonlist[0].numberofvertices = 3;
    f.polygonlist[0].vertexlist = new int[3];
    for (int c = 0; c < 3; ++c) f.polygonlist[0].vertexlist[c] = triangles[t][c];
  }
  // p: the surface is a piecewise linear complex; q1.6: radius-edge ratio (2 keeps the count near
  // the volume bound); a: volume bound; z: zero-based; Q: quiet. TetGen signals failure by throwing
  // its exit code.
  std::string switches = "pq2.0a" + std::to_string(max_volume) + "zQ";
  try {
    tetrahedralize(switches.data(), &in, &out);
  } catch (int code) {
    throw TetgenError("TetGen failed (code " + std::to_string(code) +
                      "): the surface is not a closed, non-self-intersecting solid");
  }
  TetMesh m;
  m.nodes.resize(size_t(out.numberofpoints));
  for (int v = 0; v < out.numberofpoints; ++v)
    m.nodes[v] = {out.pointlist[3 * v], out.pointlist[3 * v + 1], out.pointlist[3 * v + 2]};
  const int corners = out.numberofcorners;
  for (int t = 0; t < out.numberoftetrahedra; ++t) {
    std::array<int, 4> c;
    for (int k = 0; k < 4; ++k) c[k] = out.tetrahedronlist[size_t(t) * corners + k];
    const Eigen::Vector3d a = m.nodes[c[1]] - m.nodes[c[0]], b = m.nodes[c[2]] - m.nodes[c[0]],
                          e = m.nodes[c[3]] - m.nodes[c[0]];
    if (a.cross(b).dot(e) < 0) std::swap(c[2], c[3]);
    m.tets.push_back(c);
  }
  if (m.tets.empty()) throw TetgenError("TetGen made no tetrahedra");
  if (m.nodes.size() >= (size_t(1) << 21)) throw TetgenError("TetGen made too many nodes");
  return m;
}

TetSolution::TetSolution(const TetMesh& mesh, const FemSettings& s) {
  const auto t0 = std::chrono::steady_clock::now();
  D_ = elasticity_matrix(s.material);
  // Quadratic elements: a node at the middle of every edge.
  nodes_ = mesh.nodes;
  std::unordered_map<uint64_t, int> edge_node;
  elements_.resize(mesh.tets.size());
  for (size_t t = 0; t < mesh.tets.size(); ++t) {
    Element& el = elements_[t];
    const auto& c = mesh.tets[t];
    for (int k = 0; k < 4; ++k) el.nodes[k] = c[k];
    for (int e = 0; e < 6; ++e) {
      const int i = c[kEdges[e][0]], j = c[kEdges[e][1]];
      auto [it, fresh] = edge_node.emplace(pair_key(i, j), int(nodes_.size()));
      if (fresh) nodes_.push_back(0.5 * (mesh.nodes[i] + mesh.nodes[j]));
      el.nodes[4 + e] = it->second;
    }
    Eigen::Matrix4d M;
    for (int k = 0; k < 4; ++k) M.col(k) << 1, mesh.nodes[c[k]];
    el.bary = M.inverse();
  }
  const size_t n = nodes_.size();
  stats_.tets = elements_.size();
  stats_.nodes = n;

  // Supports: the nodes of boundary faces (faces of one tetrahedron only), lowest first.
  // Corner indices fit 21 bits (tetrahedralize_surface's meshes are far smaller).
  std::vector<char> boundary(n, 0);
  {
    std::unordered_map<uint64_t, int> face_count;
    face_count.reserve(elements_.size() * 3);
    auto face_key = [](std::array<int, 3> f) {
      std::sort(f.begin(), f.end());
      return (uint64_t(f[0]) << 42) | (uint64_t(f[1]) << 21) | uint64_t(f[2]);
    };
    for (const Element& el : elements_)
      for (int skip = 0; skip < 4; ++skip) {
        std::array<int, 3> f;
        for (int c = 0, k = 0; c < 4; ++c)
          if (c != skip) f[k++] = el.nodes[c];
        ++face_count[face_key(f)];
      }
    const uint64_t mask = (uint64_t(1) << 21) - 1;
    for (const auto& [key, count] : face_count) {
      if (count != 1) continue;
      const int f[3] = {int(key >> 42), int((key >> 21) & mask), int(key & mask)};
      for (int c = 0; c < 3; ++c) {
        boundary[f[c]] = 1;
        boundary[edge_node.at(pair_key(f[c], f[(c + 1) % 3]))] = 1;
      }
    }
  }
  std::vector<char> fixed(n, 0);
  const Eigen::Vector3d up = s.up.normalized();
  double edge_sum = 0;
  for (const auto& el : elements_) edge_sum += (nodes_[el.nodes[0]] - nodes_[el.nodes[1]]).norm();
  const double mean_edge = edge_sum / double(std::max<size_t>(1, elements_.size()));
  auto fix_lowest = [&](const std::vector<int>& candidates) {
    std::vector<double> heights;
    for (int v : candidates) heights.push_back(nodes_[v].dot(up));
    for (size_t i : lowest_supports(heights, s, 0.25 * mean_edge)) fixed[candidates[i]] = 1;
  };
  std::vector<int> exterior;
  for (size_t v = 0; v < n; ++v)
    if (boundary[v]) exterior.push_back(int(v));
  if (s.fixed_node) {
    for (size_t v = 0; v < n; ++v) fixed[v] = s.fixed_node(nodes_[v]);
  } else {
    fix_lowest(exterior);
  }
  // Pieces (tetrahedra sharing nodes) with no support are held at their own lowest nodes.
  {
    std::vector<int> parent(n);
    std::iota(parent.begin(), parent.end(), 0);
    for (const auto& el : elements_)
      for (int k = 1; k < 10; ++k)
        parent[find_root(parent, el.nodes[k])] = find_root(parent, el.nodes[0]);
    std::unordered_map<int, std::vector<int>> pieces;
    for (size_t v = 0; v < n; ++v) pieces[find_root(parent, int(v))].push_back(int(v));
    std::vector<int> roots;
    for (const auto& [root, members] : pieces) roots.push_back(root);
    std::sort(roots.begin(), roots.end());  // deterministic order
    for (int root : roots) {
      const auto& members = pieces[root];
      if (std::any_of(members.begin(), members.end(), [&](int v) { return fixed[v] != 0; }))
        continue;
      ++stats_.unsupported_pieces;
      std::vector<int> outside;
      for (int v : members)
        if (boundary[v]) outside.push_back(v);
      fix_lowest(outside.empty() ? members : outside);
    }
  }
  std::vector<int> dof(3 * n, -1);
  int free_dofs = 0;
  for (size_t v = 0; v < n; ++v) {
    stats_.fixed_nodes += fixed[v] != 0;
    if (!fixed[v])
      for (int d = 0; d < 3; ++d) dof[3 * v + d] = free_dofs++;
  }
  stats_.dofs = size_t(free_dofs);

  // Assembly (lower triangle) in chunks of elements, and the consistent gravity load:
  // ∫ N dV is −V/20 at a corner and V/5 at an edge node.
  const double a = 0.5854101966249685, b = 0.1381966011250105;
  const Eigen::Vector4d gauss[4] = {{a, b, b, b}, {b, a, b, b}, {b, b, a, b}, {b, b, b, a}};
  const Eigen::Vector3d body = -s.material.density * s.gravity * up;  // N/mm³
  Eigen::VectorXd f = Eigen::VectorXd::Zero(free_dofs);
  Eigen::SparseMatrix<double> K(free_dofs, free_dofs);
  std::vector<Eigen::Triplet<double>> trip;
  const size_t chunk = 4000;
  for (size_t start = 0; start < elements_.size(); start += chunk) {
    trip.clear();
    const size_t end = std::min(elements_.size(), start + chunk);
    for (size_t t = start; t < end; ++t) {
      const Element& el = elements_[t];
      const Eigen::Matrix<double, 4, 3> g = el.bary.block<4, 3>(0, 1);
      const double V = std::abs(1.0 / el.bary.determinant()) / 6.0;
      Eigen::Matrix<double, 30, 30> Ke = Eigen::Matrix<double, 30, 30>::Zero();
      for (const auto& L : gauss) {
        const auto B = strain_matrix(shape_gradients(L, g));
        Ke.noalias() += (0.25 * V) * B.transpose() * D_ * B;
      }
      for (int p = 0; p < 30; ++p) {
        const int row = dof[3 * size_t(el.nodes[p / 3]) + p % 3];
        if (row < 0) continue;
        f[row] += body[p % 3] * (p / 3 < 4 ? -V / 20 : V / 5);
        for (int q = 0; q < 30; ++q) {
          const int col = dof[3 * size_t(el.nodes[q / 3]) + q % 3];
          if (col >= 0 && col <= row) trip.emplace_back(row, col, Ke(p, q));
        }
      }
    }
    Eigen::SparseMatrix<double> part(free_dofs, free_dofs);
    part.setFromTriplets(trip.begin(), trip.end());
    K += part;
  }
  trip = {};
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower> solver(K);
  displacement_ = Eigen::VectorXd::Zero(3 * n);
  if (solver.info() == Eigen::Success) {
    const Eigen::VectorXd u = solver.solve(f);
    stats_.solved = solver.info() == Eigen::Success && u.allFinite();
    if (stats_.solved)
      for (size_t k = 0; k < 3 * n; ++k)
        if (dof[k] >= 0) displacement_[k] = u[dof[k]];
  }
  for (size_t v = 0; v < n; ++v)
    stats_.max_displacement =
        std::max(stats_.max_displacement, displacement_.segment<3>(3 * v).norm());

  // The point-location grid: about two elements a cell.
  Eigen::Vector3d lo = nodes_[0], hi = nodes_[0];
  for (const auto& p : nodes_) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  origin_ = lo;
  const Eigen::Vector3d size = (hi - lo).cwiseMax(1e-9);
  cell_ = std::max(std::cbrt(size.prod() / double(std::max<size_t>(1, elements_.size())) * 2),
                   size.maxCoeff() / 200);
  for (int d = 0; d < 3; ++d) dims_[d] = std::max(1, int(std::ceil(size[d] / cell_)));
  cells_.assign(size_t(dims_[0]) * dims_[1] * dims_[2], {});
  for (size_t t = 0; t < elements_.size(); ++t) {
    Eigen::Vector3d elo = nodes_[elements_[t].nodes[0]], ehi = elo;
    for (int k = 1; k < 4; ++k) {
      elo = elo.cwiseMin(nodes_[elements_[t].nodes[k]]);
      ehi = ehi.cwiseMax(nodes_[elements_[t].nodes[k]]);
    }
    std::array<int, 3> c0, c1;
    for (int d = 0; d < 3; ++d) {
      c0[d] = std::clamp(int((elo[d] - origin_[d]) / cell_), 0, dims_[d] - 1);
      c1[d] = std::clamp(int((ehi[d] - origin_[d]) / cell_), 0, dims_[d] - 1);
    }
    for (int i = c0[0]; i <= c1[0]; ++i)
      for (int j = c0[1]; j <= c1[1]; ++j)
        for (int k = c0[2]; k <= c1[2]; ++k)
          cells_[(size_t(k) * dims_[1] + j) * dims_[0] + i].push_back(int(t));
  }
  stats_.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::optional<Stress> TetSolution::stress_at(const Eigen::Vector3d& p) const {
  std::array<int, 3> c;
  for (int d = 0; d < 3; ++d) {
    const double x = (p[d] - origin_[d]) / cell_;
    if (x < -1e-9 || x > dims_[d] + 1e-9) return std::nullopt;
    c[d] = std::clamp(int(x), 0, dims_[d] - 1);
  }
  for (int t : cells_[(size_t(c[2]) * dims_[1] + c[1]) * dims_[0] + c[0]]) {
    const Element& el = elements_[t];
    const Eigen::Vector4d L = el.bary * Eigen::Vector4d(1, p.x(), p.y(), p.z());
    if (L.minCoeff() < -1e-9) continue;
    Eigen::Matrix<double, 30, 1> ue;
    for (int a = 0; a < 10; ++a) ue.segment<3>(3 * a) = displacement_.segment<3>(3 * el.nodes[a]);
    const Eigen::Matrix<double, 6, 1> sigma =
        D_ * strain_matrix(shape_gradients(L, el.bary.block<4, 3>(0, 1))) * ue;
    Stress s;
    for (int k = 0; k < 6; ++k) s[k] = float(sigma[k]);
    return s;
  }
  return std::nullopt;
}

}  // namespace fem
