/// @file geometry.h
/// @brief Small value types shared by every module: 3-vectors and axis-aligned boxes.
/// Units are whatever the caller's data is in (world millimetres everywhere in chopper-vdb).
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

namespace vdbops {

struct Vec3 {
  double x = 0, y = 0, z = 0;

  constexpr Vec3() = default;
  constexpr Vec3(double ax, double ay, double az) : x(ax), y(ay), z(az) {}

  double& operator[](int i) { return i == 0 ? x : (i == 1 ? y : z); }
  double operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }

  Vec3 operator+(const Vec3& o) const { return {x + o.x, y + o.y, z + o.z}; }
  Vec3 operator-(const Vec3& o) const { return {x - o.x, y - o.y, z - o.z}; }
  Vec3 operator-() const { return {-x, -y, -z}; }
  Vec3 operator*(double s) const { return {x * s, y * s, z * s}; }
  Vec3 operator/(double s) const { return {x / s, y / s, z / s}; }
  Vec3& operator+=(const Vec3& o) {
    x += o.x;
    y += o.y;
    z += o.z;
    return *this;
  }
  Vec3& operator-=(const Vec3& o) {
    x -= o.x;
    y -= o.y;
    z -= o.z;
    return *this;
  }
  Vec3& operator*=(double s) {
    x *= s;
    y *= s;
    z *= s;
    return *this;
  }
  bool operator==(const Vec3& o) const { return x == o.x && y == o.y && z == o.z; }
  bool operator!=(const Vec3& o) const { return !(*this == o); }
};

inline Vec3 operator*(double s, const Vec3& v) {
  return v * s;
}
inline double dot(const Vec3& a, const Vec3& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
inline Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline double norm(const Vec3& v) {
  return std::sqrt(dot(v, v));
}
inline Vec3 normalized(const Vec3& v) {
  const double n = norm(v);
  return n > 0 ? v / n : Vec3{};
}
inline Vec3 cwise_min(const Vec3& a, const Vec3& b) {
  return {std::min(a.x, b.x), std::min(a.y, b.y), std::min(a.z, b.z)};
}
inline Vec3 cwise_max(const Vec3& a, const Vec3& b) {
  return {std::max(a.x, b.x), std::max(a.y, b.y), std::max(a.z, b.z)};
}
inline bool is_finite(const Vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

/// Axis-aligned box; empty until a point is added.
struct Box3 {
  Vec3 lo{std::numeric_limits<double>::max(), std::numeric_limits<double>::max(),
          std::numeric_limits<double>::max()};
  Vec3 hi{-std::numeric_limits<double>::max(), -std::numeric_limits<double>::max(),
          -std::numeric_limits<double>::max()};

  bool empty() const { return lo.x > hi.x || lo.y > hi.y || lo.z > hi.z; }
  void add(const Vec3& p) {
    lo = cwise_min(lo, p);
    hi = cwise_max(hi, p);
  }
  void add(const Box3& b) {
    if (b.empty()) return;
    lo = cwise_min(lo, b.lo);
    hi = cwise_max(hi, b.hi);
  }
  bool contains(const Vec3& p) const {
    return p.x >= lo.x && p.y >= lo.y && p.z >= lo.z && p.x <= hi.x && p.y <= hi.y && p.z <= hi.z;
  }
  /// Do the two boxes share a point (touching counts)?
  bool overlaps(const Box3& o) const {
    return !(hi.x < o.lo.x || lo.x > o.hi.x || hi.y < o.lo.y || lo.y > o.hi.y || hi.z < o.lo.z ||
             lo.z > o.hi.z);
  }
  /// Every side moved out by @p d.
  Box3 grown(double d) const { return {lo - Vec3(d, d, d), hi + Vec3(d, d, d)}; }
  Vec3 size() const { return empty() ? Vec3{} : hi - lo; }
  Vec3 center() const { return (lo + hi) * 0.5; }
  double diagonal() const { return norm(size()); }
  double max_side() const {
    const Vec3 s = size();
    return std::max({s.x, s.y, s.z});
  }
};

/// Signed distance to the axis-aligned box of centre @p c and half-sizes @p half (exact inside
/// and out): the building block of generated models, coupons and test solids.
inline double box_distance(const Vec3& p, const Vec3& c, const Vec3& half) {
  const Vec3 q(std::abs(p.x - c.x) - half.x, std::abs(p.y - c.y) - half.y,
               std::abs(p.z - c.z) - half.z);
  const Vec3 o(std::max(q.x, 0.0), std::max(q.y, 0.0), std::max(q.z, 0.0));
  return norm(o) + std::min(std::max({q.x, q.y, q.z}), 0.0);
}

/// Plane n·x = d with unit normal n (mm).
struct Plane {
  Vec3 normal{0, 0, 1};
  double offset = 0;
  double signed_distance(const Vec3& p) const { return dot(normal, p) - offset; }
  /// Exactly the same plane (cuts are copied, never recomputed, so equality is exact).
  bool operator==(const Plane& o) const { return normal == o.normal && offset == o.offset; }
  bool operator!=(const Plane& o) const { return !(*this == o); }
};

/// The part of space a BSP leaf keeps of one cut: side · (n·x − d) ≤ 0.
struct HalfSpace {
  Plane plane;
  int side = 1;  ///< +1 keeps the negative side of the plane, −1 the positive side
  /// ≤ 0 inside the half-space; a signed distance (mm).
  double distance(const Vec3& p) const { return side * plane.signed_distance(p); }
  /// Outward normal of the cut face this half-space makes.
  Vec3 outward() const { return plane.normal * double(side); }
};

}  // namespace vdbops
