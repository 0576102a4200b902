#include "voxel_fem.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <numeric>
#include <unordered_map>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <Eigen/Eigenvalues>
#include <Eigen/SparseCholesky>

namespace fem {

namespace {

using Vec = std::vector<double>;

/// One level of the hierarchy: elements, their nodes, and the operator's pieces.
struct Level {
  double h = 1;
  std::vector<std::array<int, 3>> elems;
  std::vector<double> weight;  // fill fraction of each element
  std::vector<std::array<int, 8>> elem_nodes;
  std::vector<std::array<int, 3>> nodes;   // lattice coordinates
  std::array<std::vector<int>, 8> colors;  // elements by parity: no two of a colour share a node
  std::vector<char> fixed;                 // per node
  Vec inv_diag;                            // per dof, 0 at fixed dofs
  double omega = 0.5;                      // Jacobi damping: 1.2 / λmax(D⁻¹K)
  ElementStiffness K;
  // Prolongation from the next coarser level: per node of this level, up to 8 (coarse, weight).
  std::vector<std::array<std::pair<int, double>, 8>> parents;
  std::vector<int> parent_count;
  // Coarsest level only: a direct factorisation.
  std::unique_ptr<Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>>> direct;

  size_t dofs() const { return nodes.size() * 3; }
};

void build_topology(Level& L) {
  std::unordered_map<uint64_t, int> index;
  index.reserve(L.elems.size() * 2);
  L.elem_nodes.resize(L.elems.size());
  for (size_t e = 0; e < L.elems.size(); ++e) {
    const auto& c = L.elems[e];
    for (int n = 0; n < 8; ++n) {
      const int i = c[0] + (n & 1), j = c[1] + ((n >> 1) & 1), k = c[2] + ((n >> 2) & 1);
      auto [it, fresh] = index.emplace(lattice_key(i, j, k), int(L.nodes.size()));
      if (fresh) L.nodes.push_back({i, j, k});
      L.elem_nodes[e][n] = it->second;
    }
    L.colors[(c[0] & 1) | ((c[1] & 1) << 1) | ((c[2] & 1) << 2)].push_back(int(e));
  }
}

/// y = K x on the free dofs (fixed dofs of y are zero; x must be zero there).
void apply(const Level& L, const Vec& x, Vec& y) {
  std::fill(y.begin(), y.end(), 0.0);
  for (const auto& colour : L.colors)
    tbb::parallel_for(tbb::blocked_range<size_t>(0, colour.size(), 256), [&](const auto& r) {
      Eigen::Matrix<double, 24, 1> xe, ye;
      for (size_t q = r.begin(); q < r.end(); ++q) {
        const int e = colour[q];
        const auto& en = L.elem_nodes[e];
        for (int n = 0; n < 8; ++n)
          for (int d = 0; d < 3; ++d) xe[3 * n + d] = x[3 * size_t(en[n]) + d];
        ye.noalias() = L.K * xe;
        ye *= L.weight[e];
        for (int n = 0; n < 8; ++n)
          for (int d = 0; d < 3; ++d) y[3 * size_t(en[n]) + d] += ye[3 * n + d];
      }
    });
  for (size_t v = 0; v < L.nodes.size(); ++v)
    if (L.fixed[v]) y[3 * v] = y[3 * v + 1] = y[3 * v + 2] = 0;
}

/// Σ a_i b_i in fixed chunks summed in order: the same bits for any thread count.
double dot(const Vec& a, const Vec& b) {
  const size_t chunk = 8192, n = (a.size() + chunk - 1) / chunk;
  std::vector<double> part(n, 0.0);
  tbb::parallel_for(size_t(0), n, [&](size_t c) {
    double s = 0;
    for (size_t i = c * chunk; i < std::min(a.size(), (c + 1) * chunk); ++i) s += a[i] * b[i];
    part[c] = s;
  });
  return std::accumulate(part.begin(), part.end(), 0.0);
}

void compute_diagonal(Level& L) {
  Vec diag(L.dofs(), 0.0);
  for (size_t e = 0; e < L.elems.size(); ++e)
    for (int n = 0; n < 8; ++n)
      for (int d = 0; d < 3; ++d)
        diag[3 * size_t(L.elem_nodes[e][n]) + d] += L.weight[e] * L.K(3 * n + d, 3 * n + d);
  L.inv_diag.assign(L.dofs(), 0.0);
  for (size_t v = 0; v < L.nodes.size(); ++v)
    if (!L.fixed[v])
      for (int d = 0; d < 3; ++d)
        L.inv_diag[3 * v + d] = diag[3 * v + d] > 0 ? 1.0 / diag[3 * v + d] : 0.0;
}

/// Damped Jacobi sweeps; from a zero guess the first sweep needs no product with K.
void smooth(const Level& L, const Vec& b, Vec& x, Vec& tmp, int sweeps, bool zero_guess = false) {
  int s = 0;
  if (zero_guess && sweeps > 0) {
    for (size_t i = 0; i < x.size(); ++i) x[i] = L.omega * L.inv_diag[i] * b[i];
    s = 1;
  }
  for (; s < sweeps; ++s) {
    apply(L, x, tmp);
    for (size_t i = 0; i < x.size(); ++i) x[i] += L.omega * L.inv_diag[i] * (b[i] - tmp[i]);
  }
}

/// Damping from the largest eigenvalue of D⁻¹K (power iteration, fixed start: deterministic):
/// undamped Jacobi amplifies the stiffest modes of a hexahedral elasticity operator.
void choose_damping(Level& L) {
  Vec x(L.dofs()), y(L.dofs());
  for (size_t i = 0; i < x.size(); ++i) x[i] = L.inv_diag[i] > 0 ? 1.0 + double(i % 7) * 0.1 : 0.0;
  double lambda = 1;
  for (int it = 0; it < 12; ++it) {
    const double nx = std::sqrt(dot(x, x));
    if (!(nx > 0)) break;
    for (double& v : x) v /= nx;
    apply(L, x, y);
    for (size_t i = 0; i < y.size(); ++i) y[i] *= L.inv_diag[i];
    lambda = dot(x, y);
    std::swap(x, y);
  }
  // Power iteration approaches λmax from below: a margin keeps ω λmax under 2.
  L.omega = 1.2 / std::max(1.0, 1.1 * lambda);
}

/// The next coarser level: voxels merged 2×2×2, weighted by how much of them is solid.
std::unique_ptr<Level> coarsen(Level& fine, const Material& m) {
  auto C = std::make_unique<Level>();
  C->h = 2 * fine.h;
  std::unordered_map<uint64_t, int> index;
  for (size_t e = 0; e < fine.elems.size(); ++e) {
    const auto& c = fine.elems[e];
    const int i = c[0] >> 1, j = c[1] >> 1, k = c[2] >> 1;
    auto [it, fresh] = index.emplace(lattice_key(i, j, k), int(C->elems.size()));
    if (fresh) {
      C->elems.push_back({i, j, k});
      C->weight.push_back(0.0);
    }
    C->weight[it->second] += fine.weight[e] / 8.0;
  }
  build_topology(*C);
  C->K = hex_stiffness(C->h, m);
  // Prolongation: trilinear interpolation of the coarse nodes at each fine node.
  std::unordered_map<uint64_t, int> cnode;
  for (size_t v = 0; v < C->nodes.size(); ++v)
    cnode.emplace(lattice_key(C->nodes[v][0], C->nodes[v][1], C->nodes[v][2]), int(v));
  fine.parents.assign(fine.nodes.size(), {});
  fine.parent_count.assign(fine.nodes.size(), 0);
  C->fixed.assign(C->nodes.size(), 0);
  for (size_t v = 0; v < fine.nodes.size(); ++v) {
    const auto& p = fine.nodes[v];
    int lo[3], hi[3];
    for (int a = 0; a < 3; ++a) {
      lo[a] = p[a] >> 1;
      hi[a] = (p[a] & 1) ? lo[a] + 1 : lo[a];
    }
    int count = 0;
    for (int ci = lo[0]; ci <= hi[0]; ++ci)
      for (int cj = lo[1]; cj <= hi[1]; ++cj)
        for (int ck = lo[2]; ck <= hi[2]; ++ck) {
          const double w =
              (lo[0] == hi[0] ? 1 : 0.5) * (lo[1] == hi[1] ? 1 : 0.5) * (lo[2] == hi[2] ? 1 : 0.5);
          const int c = cnode.at(lattice_key(ci, cj, ck));
          fine.parents[v][count++] = {c, w};
          if (fine.fixed[v]) C->fixed[c] = 1;  // a coarse node touching a support is a support
        }
    fine.parent_count[v] = count;
  }
  compute_diagonal(*C);
  choose_damping(*C);
  return C;
}

void factorize(Level& L) {
  std::vector<int> free_index(L.dofs(), -1);
  int n = 0;
  for (size_t v = 0; v < L.nodes.size(); ++v)
    if (!L.fixed[v])
      for (int d = 0; d < 3; ++d) free_index[3 * v + d] = n++;
  std::vector<Eigen::Triplet<double>> trip;
  trip.reserve(L.elems.size() * 576);
  for (size_t e = 0; e < L.elems.size(); ++e)
    for (int a = 0; a < 24; ++a) {
      const int ra = free_index[3 * size_t(L.elem_nodes[e][a / 3]) + a % 3];
      if (ra < 0) continue;
      for (int b = 0; b < 24; ++b) {
        const int rb = free_index[3 * size_t(L.elem_nodes[e][b / 3]) + b % 3];
        if (rb >= 0) trip.emplace_back(ra, rb, L.weight[e] * L.K(a, b));
      }
    }
  Eigen::SparseMatrix<double> A(n, n);
  A.setFromTriplets(trip.begin(), trip.end());
  L.direct = std::make_unique<Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>>>(A);
  if (L.direct->info() != Eigen::Success) L.direct.reset();
}

/// One V-cycle from a zero guess: the preconditioner (symmetric: same sweeps down and up).
void vcycle(const std::vector<std::unique_ptr<Level>>& levels, size_t l, const Vec& b, Vec& x) {
  const Level& L = *levels[l];
  x.assign(L.dofs(), 0.0);
  if (l + 1 == levels.size()) {
    if (L.direct) {
      std::vector<int> free_dofs;
      for (size_t v = 0; v < L.nodes.size(); ++v)
        if (!L.fixed[v])
          for (int d = 0; d < 3; ++d) free_dofs.push_back(int(3 * v + d));
      Eigen::VectorXd rhs(free_dofs.size());
      for (size_t i = 0; i < free_dofs.size(); ++i) rhs[i] = b[free_dofs[i]];
      const Eigen::VectorXd sol = L.direct->solve(rhs);
      for (size_t i = 0; i < free_dofs.size(); ++i) x[free_dofs[i]] = sol[i];
    } else {
      Vec tmp(L.dofs());
      smooth(L, b, x, tmp, 30, true);
    }
    return;
  }
  const int sweeps = 2;
  Vec tmp(L.dofs());
  smooth(L, b, x, tmp, sweeps, true);
  apply(L, x, tmp);
  const Level& C = *levels[l + 1];
  Vec rc(C.dofs(), 0.0);
  for (size_t v = 0; v < L.nodes.size(); ++v) {
    if (L.fixed[v]) continue;
    for (int q = 0; q < L.parent_count[v]; ++q) {
      const auto [c, w] = L.parents[v][q];
      for (int d = 0; d < 3; ++d) rc[3 * size_t(c) + d] += w * (b[3 * v + d] - tmp[3 * v + d]);
    }
  }
  for (size_t v = 0; v < C.nodes.size(); ++v)
    if (C.fixed[v]) rc[3 * v] = rc[3 * v + 1] = rc[3 * v + 2] = 0;
  Vec xc;
  vcycle(levels, l + 1, rc, xc);
  tbb::parallel_for(size_t(0), L.nodes.size(), [&](size_t v) {
    if (L.fixed[v]) return;
    for (int q = 0; q < L.parent_count[v]; ++q) {
      const auto [c, w] = L.parents[v][q];
      for (int d = 0; d < 3; ++d) x[3 * v + d] += w * xc[3 * size_t(c) + d];
    }
  });
  smooth(L, b, x, tmp, sweeps);
}

/// Fixed nodes by the support rule; pieces that touch none are held at their own lowest nodes.
int choose_supports(Level& L, const FemSettings& s) {
  const size_t n = L.nodes.size();
  L.fixed.assign(n, 0);
  auto pos = [&](size_t v) -> Eigen::Vector3d {
    return Eigen::Vector3d(L.nodes[v][0], L.nodes[v][1], L.nodes[v][2]) * L.h;
  };
  std::vector<int> incident(n, 0);
  for (const auto& en : L.elem_nodes)
    for (int v : en) ++incident[v];
  auto fix_lowest = [&](const std::vector<int>& candidates) {
    std::vector<double> heights;
    for (int v : candidates) heights.push_back(pos(v).dot(s.up));
    for (size_t i : lowest_supports(heights, s, 0.5 * L.h)) L.fixed[candidates[i]] = 1;
  };
  if (s.fixed_node) {
    for (size_t v = 0; v < n; ++v) L.fixed[v] = s.fixed_node(pos(v));
  } else {
    std::vector<int> exterior;
    for (size_t v = 0; v < n; ++v)
      if (incident[v] < 8) exterior.push_back(int(v));
    fix_lowest(exterior);
  }
  // Pieces joined to the rest through a face (4 shared nodes) are rigidly attached; one hanging
  // on an edge or a corner would hinge and make the system singular. Face-connected pieces
  // without a support are held at their own lowest exterior nodes, and counted.
  std::unordered_map<uint64_t, int> elem_at;
  for (size_t e = 0; e < L.elems.size(); ++e)
    elem_at.emplace(lattice_key(L.elems[e][0], L.elems[e][1], L.elems[e][2]), int(e));
  std::vector<int> parent(L.elems.size());
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  };
  for (size_t e = 0; e < L.elems.size(); ++e) {
    const auto& c = L.elems[e];
    const int nb[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    for (const auto& d : nb) {
      auto it = elem_at.find(lattice_key(c[0] + d[0], c[1] + d[1], c[2] + d[2]));
      if (it != elem_at.end()) parent[find(it->second)] = find(int(e));
    }
  }
  std::vector<std::vector<int>> pieces;
  std::unordered_map<int, int> piece_of_root;
  for (size_t e = 0; e < L.elems.size(); ++e) {
    auto [it, fresh] = piece_of_root.emplace(find(int(e)), int(pieces.size()));
    if (fresh) pieces.emplace_back();
    pieces[it->second].push_back(int(e));
  }
  int floating = 0;
  for (const auto& piece : pieces) {
    std::vector<int> nodes;
    for (int e : piece)
      for (int v : L.elem_nodes[e]) nodes.push_back(v);
    std::sort(nodes.begin(), nodes.end());
    nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
    bool supported = false;
    for (int v : nodes) supported |= L.fixed[v] != 0;
    if (supported) continue;
    ++floating;
    std::vector<int> exterior;
    for (int v : nodes)
      if (incident[v] < 8) exterior.push_back(v);
    fix_lowest(exterior.empty() ? nodes : exterior);
  }
  return floating;
}

}  // namespace

std::vector<size_t> lowest_supports(const std::vector<double>& heights, const FemSettings& s,
                                    double plane_band) {
  std::vector<size_t> out;
  if (heights.empty()) return out;
  std::vector<double> sorted = heights;
  std::sort(sorted.begin(), sorted.end());
  double cut;
  if (s.support == Support::plane) {
    cut = sorted[0] + plane_band;
  } else {
    const size_t k =
        std::min(sorted.size(),
                 std::max<size_t>(size_t(s.min_support_nodes),
                                  size_t(std::ceil(s.support_fraction * double(sorted.size())))));
    cut = sorted[k - 1] + 2e-9 * plane_band;  // the last one's ties too
  }
  for (size_t i = 0; i < heights.size(); ++i)
    if (heights[i] <= cut) out.push_back(i);
  return out;
}

PlaneLoad plane_load(const Stress& s, const Eigen::Vector3d& n) {
  Eigen::Matrix3d S;
  S << s[0], s[5], s[4], s[5], s[1], s[3], s[4], s[3], s[2];
  const Eigen::Vector3d t = S * n;
  const double tn = n.dot(t);
  return {std::max(0.0, tn), (t - tn * n).norm()};
}

double utilisation(const Stress& s, double tensile, double shear) {
  Eigen::Matrix3d S;
  S << s[0], s[5], s[4], s[5], s[1], s[3], s[4], s[3], s[2];
  const Eigen::Vector3d ev =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(S, Eigen::EigenvaluesOnly).eigenvalues();
  return std::max(0.0, ev[2]) / tensile + 0.5 * (ev[2] - ev[0]) / shear;
}

double von_mises(const Stress& s) {
  const double dxy = s[0] - s[1], dyz = s[1] - s[2], dzx = s[2] - s[0];
  return std::sqrt(0.5 * (dxy * dxy + dyz * dyz + dzx * dzx) +
                   3.0 * (double(s[3]) * s[3] + double(s[4]) * s[4] + double(s[5]) * s[5]));
}

FemResult solve_self_weight(const std::vector<Voxel>& voxels, double h, const FemSettings& s) {
  const auto start = std::chrono::steady_clock::now();
  FemResult out;
  if (voxels.empty()) return out;
  std::vector<std::unique_ptr<Level>> levels;
  levels.push_back(std::make_unique<Level>());
  Level& F = *levels[0];
  F.h = h;
  for (const Voxel& v : voxels) F.elems.push_back({v.i, v.j, v.k});
  F.weight.assign(F.elems.size(), 1.0);
  build_topology(F);
  F.K = hex_stiffness(h, s.material);
  out.unsupported_pieces = choose_supports(F, s);
  compute_diagonal(F);
  choose_damping(F);
  // Coarsen until a sparse Cholesky is cheap.
  while (levels.back()->nodes.size() > 4000 && levels.size() < 10) {
    auto next = coarsen(*levels.back(), s.material);
    if (next->nodes.size() * 10 > levels.back()->nodes.size() * 9) break;  // not shrinking
    levels.push_back(std::move(next));
  }
  if (levels.back()->nodes.size() <= 20000) factorize(*levels.back());
  out.levels = int(levels.size());
  out.dofs = F.dofs();
  for (char f : F.fixed) out.fixed_nodes += f != 0;

  // Gravity: each element's weight shared by its 8 nodes (kg/mm³ × mm³ × m/s² = N).
  Vec b(F.dofs(), 0.0);
  const double node_force = s.material.density * h * h * h * s.gravity / 8.0;
  for (const auto& en : F.elem_nodes)
    for (int v : en)
      for (int d = 0; d < 3; ++d) b[3 * size_t(v) + d] -= node_force * s.up[d];
  for (size_t v = 0; v < F.nodes.size(); ++v)
    if (F.fixed[v]) b[3 * v] = b[3 * v + 1] = b[3 * v + 2] = 0;

  // Preconditioned conjugate gradients.
  Vec x(F.dofs(), 0.0), r = b, z, p, Ap(F.dofs());
  const double bnorm = std::sqrt(dot(b, b));
  vcycle(levels, 0, r, z);
  p = z;
  double rz = dot(r, z);
  out.residual = bnorm > 0 ? 1.0 : 0.0;
  if (bnorm > 0) {
    for (int it = 0; it < s.max_iterations; ++it) {
      apply(F, p, Ap);
      const double pap = dot(p, Ap);
      if (!(pap > 0)) break;
      const double alpha = rz / pap;
      for (size_t i = 0; i < x.size(); ++i) {
        x[i] += alpha * p[i];
        r[i] -= alpha * Ap[i];
      }
      out.iterations = it + 1;
      out.residual = std::sqrt(dot(r, r)) / bnorm;
      if (out.residual < s.tolerance) break;
      vcycle(levels, 0, r, z);
      const double rz_new = dot(r, z);
      const double beta = rz_new / rz;
      rz = rz_new;
      for (size_t i = 0; i < p.size(); ++i) p[i] = z[i] + beta * p[i];
    }
  }
  out.converged = out.residual < s.tolerance;

  // Stress at each element's centre.
  const Eigen::Matrix<double, 6, 24> DB =
      elasticity_matrix(s.material) * strain_displacement(h, 0.5, 0.5, 0.5);
  out.stress.resize(F.elems.size());
  tbb::parallel_for(size_t(0), F.elems.size(), [&](size_t e) {
    Eigen::Matrix<double, 24, 1> ue;
    for (int n = 0; n < 8; ++n)
      for (int d = 0; d < 3; ++d) ue[3 * n + d] = x[3 * size_t(F.elem_nodes[e][n]) + d];
    const Eigen::Matrix<double, 6, 1> sig = DB * ue;
    for (int c = 0; c < 6; ++c) out.stress[e][c] = float(sig[c]);
  });
  for (size_t v = 0; v < F.nodes.size(); ++v)
    out.max_displacement = std::max(out.max_displacement,
                                    Eigen::Vector3d(x[3 * v], x[3 * v + 1], x[3 * v + 2]).norm());
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace fem
