#include "winding_number.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace vdbops {
namespace {

constexpr double kInvFourPi = 0.25 / M_PI;
constexpr uint32_t kLeafSize = 8;

/// Signed solid angle of triangle (a, b, c) seen from the origin, divided by 4π.
double triangle_winding(const Vec3& a, const Vec3& b, const Vec3& c) {
  const double la = norm(a), lb = norm(b), lc = norm(c);
  const double det = dot(a, cross(b, c));
  const double div = la * lb * lc + dot(a, b) * lc + dot(b, c) * la + dot(c, a) * lb;
  return 2.0 * std::atan2(det, div) * kInvFourPi;
}

struct Node {
  Box3 box;
  Vec3 centre;       // area-weighted centroid
  Vec3 normal_sum;   // Σ a_t n_t (dipole moment)
  double moment[9];  // Σ a_t (c_t - centre)_i (n_t)_j (quadrupole moment)
  double moment_trace = 0;
  double far2 = 0;  // (β · bounding radius about centre)²: farther queries use the expansion
  uint32_t left = 0, right = 0;  // children (internal nodes)
  uint32_t begin = 0, end = 0;   // triangle range (leaves)
  bool leaf() const { return left == right; }
};

}  // namespace

struct WindingNumber::Impl {
  std::vector<Vec3> a, b, c;  // triangle corners, in BVH order
  std::vector<Node> nodes;
  double beta = 2;

  uint32_t build(std::vector<uint32_t>& order, std::vector<Vec3>& centroids, uint32_t begin,
                 uint32_t end, const TriangleMesh& mesh) {
    const auto id = static_cast<uint32_t>(nodes.size());
    nodes.emplace_back();
    Box3 cbox;
    for (uint32_t i = begin; i < end; ++i) cbox.add(centroids[order[i]]);
    if (end - begin <= kLeafSize) {
      nodes[id].begin = begin;
      nodes[id].end = end;
      return id;
    }
    const Vec3 s = cbox.size();
    const int axis = s.x >= s.y && s.x >= s.z ? 0 : (s.y >= s.z ? 1 : 2);
    const uint32_t mid = begin + (end - begin) / 2;
    std::nth_element(
        order.begin() + begin, order.begin() + mid, order.begin() + end,
        [&](uint32_t p, uint32_t q) { return centroids[p][axis] < centroids[q][axis]; });
    const uint32_t l = build(order, centroids, begin, mid, mesh);
    const uint32_t r = build(order, centroids, mid, end, mesh);
    nodes[id].left = l;
    nodes[id].right = r;
    nodes[id].begin = begin;
    nodes[id].end = end;
    return id;
  }

  // Moments bottom-up over the (already reordered) triangle arrays.
  void moments(uint32_t id) {
    Node& n = nodes[id];
    if (!n.leaf()) {
      moments(n.left);
      moments(n.right);
    }
    double area_sum = 0;
    Vec3 centre, nsum;
    for (uint32_t t = n.begin; t < n.end; ++t) {
      const Vec3 an = cross(b[t] - a[t], c[t] - a[t]) * 0.5;
      const double area = norm(an);
      centre += (a[t] + b[t] + c[t]) * (area / 3.0);
      area_sum += area;
      nsum += an;
      n.box.add(a[t]);
      n.box.add(b[t]);
      n.box.add(c[t]);
    }
    n.centre = area_sum > 0 ? centre / area_sum : n.box.center();
    n.normal_sum = nsum;
    std::fill(n.moment, n.moment + 9, 0.0);
    double r2 = 0;
    for (uint32_t t = n.begin; t < n.end; ++t) {
      const Vec3 an = cross(b[t] - a[t], c[t] - a[t]) * 0.5;
      const Vec3 d = (a[t] + b[t] + c[t]) / 3.0 - n.centre;
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) n.moment[3 * i + j] += d[i] * an[j];
      r2 = std::max({r2, dot(a[t] - n.centre, a[t] - n.centre),
                     dot(b[t] - n.centre, b[t] - n.centre), dot(c[t] - n.centre, c[t] - n.centre)});
    }
    n.far2 = beta * beta * r2;
    n.moment_trace = n.moment[0] + n.moment[4] + n.moment[8];
  }

  double far_field(const Node& n, const Vec3& q) const {
    const Vec3 x = n.centre - q;
    const double inv_r = 1.0 / std::sqrt(dot(x, x)), inv_r2 = inv_r * inv_r,
                 inv_r3 = inv_r2 * inv_r, inv_r5 = inv_r3 * inv_r2;
    // Order 1: ∇Φ(x) · N with Φ = -1/(4π|x|).
    const double w = dot(x, n.normal_sum) * inv_r3;
    // Order 2: Σ_ij H_ij M_ij with H = I/|x|³ − 3 x xᵀ/|x|⁵, that is tr(M)/|x|³ − 3 xᵀMx/|x|⁵
    // (the hottest expression of a signing: written out, one division).
    const double* M = n.moment;
    const double xmx = x.x * (M[0] * x.x + M[1] * x.y + M[2] * x.z) +
                       x.y * (M[3] * x.x + M[4] * x.y + M[5] * x.z) +
                       x.z * (M[6] * x.x + M[7] * x.y + M[8] * x.z);
    return (w + n.moment_trace * inv_r3 - 3.0 * xmx * inv_r5) * kInvFourPi;
  }
};

namespace {

/// Split triangles (by the midpoint of the longest edge) until every edge is <= max_edge.
TriangleMesh split_long_edges(const TriangleMesh& mesh, double max_edge) {
  TriangleMesh out;
  out.vertices = mesh.vertices;
  std::vector<std::array<uint32_t, 3>> stack(mesh.triangles.rbegin(), mesh.triangles.rend());
  const double limit2 = max_edge * max_edge;
  while (!stack.empty()) {
    const auto t = stack.back();
    stack.pop_back();
    int longest = 0;
    double best = -1;
    for (int i = 0; i < 3; ++i) {
      const Vec3 e = out.vertices[t[(i + 1) % 3]] - out.vertices[t[i]];
      if (dot(e, e) > best) {
        best = dot(e, e);
        longest = i;
      }
    }
    if (best <= limit2) {
      out.triangles.push_back(t);
      continue;
    }
    const uint32_t a = t[longest], b = t[(longest + 1) % 3], c = t[(longest + 2) % 3];
    const auto m = static_cast<uint32_t>(out.vertices.size());
    out.vertices.push_back((out.vertices[a] + out.vertices[b]) * 0.5);
    stack.push_back({a, m, c});
    stack.push_back({m, b, c});
  }
  return out;
}

}  // namespace

WindingNumber::WindingNumber(const TriangleMesh& input, double beta, double max_edge)
    : impl_(new Impl) {
  impl_->beta = beta;
  const TriangleMesh split = max_edge > 0 ? split_long_edges(input, max_edge) : TriangleMesh{};
  const TriangleMesh& mesh = max_edge > 0 ? split : input;
  std::vector<uint32_t> order;
  std::vector<Vec3> centroids;
  order.reserve(mesh.triangles.size());
  for (uint32_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& f = mesh.triangles[t];
    if (f[0] == f[1] || f[1] == f[2] || f[0] == f[2]) continue;
    order.push_back(t);
  }
  centroids.resize(mesh.triangles.size());
  for (uint32_t t : order) {
    const auto& f = mesh.triangles[t];
    centroids[t] = (mesh.vertices[f[0]] + mesh.vertices[f[1]] + mesh.vertices[f[2]]) / 3.0;
  }
  if (order.empty()) return;
  impl_->nodes.reserve(2 * order.size() / kLeafSize + 2);
  impl_->build(order, centroids, 0, static_cast<uint32_t>(order.size()), mesh);
  impl_->a.resize(order.size());
  impl_->b.resize(order.size());
  impl_->c.resize(order.size());
  for (size_t i = 0; i < order.size(); ++i) {
    const auto& f = mesh.triangles[order[i]];
    impl_->a[i] = mesh.vertices[f[0]];
    impl_->b[i] = mesh.vertices[f[1]];
    impl_->c[i] = mesh.vertices[f[2]];
  }
  impl_->moments(0);
}

WindingNumber::~WindingNumber() = default;
WindingNumber::WindingNumber(WindingNumber&&) noexcept = default;
WindingNumber& WindingNumber::operator=(WindingNumber&&) noexcept = default;

double WindingNumber::operator()(const Vec3& q) const {
  const Impl& m = *impl_;
  if (m.nodes.empty()) return 0;
  uint32_t stack[128];
  int top = 0;
  stack[top++] = 0;
  double w = 0;
  while (top > 0) {
    const Node& n = m.nodes[stack[--top]];
    const Vec3 d = q - n.centre;
    if (dot(d, d) > n.far2) {
      w += m.far_field(n, q);
    } else if (n.leaf()) {
      for (uint32_t t = n.begin; t < n.end; ++t)
        w += triangle_winding(m.a[t] - q, m.b[t] - q, m.c[t] - q);
    } else {
      stack[top++] = n.left;
      stack[top++] = n.right;
    }
  }
  return w;
}

double WindingNumber::exact(const Vec3& q) const {
  const Impl& m = *impl_;
  double w = 0;
  for (size_t t = 0; t < m.a.size(); ++t) w += triangle_winding(m.a[t] - q, m.b[t] - q, m.c[t] - q);
  return w;
}

}  // namespace vdbops
