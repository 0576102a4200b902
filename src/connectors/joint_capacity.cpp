#include "joint_capacity.h"

#include <algorithm>
#include <cmath>

namespace chopper {

JointCapacity joint_capacity(int count, double r, ConnectorType type, const ConnectorSpec& spec,
                             double shear_mpa) {
  JointCapacity c;
  if (count <= 0 || type == ConnectorType::none) return c;
  // Prism: a regular pentagon of circumradius r; dowel: a pin of radius r. Each pulls out of
  // one pocket (a dowel's two pockets hold it alike: the first to let go decides).
  const double section =
      type == ConnectorType::prism ? 2.5 * r * r * std::sin(2 * M_PI / 5) : M_PI * r * r;
  const double perimeter =
      type == ConnectorType::prism ? 10 * r * std::sin(M_PI / 5) : 2 * M_PI * r;
  c.shear_n = count * section * shear_mpa;
  c.pull_n = count * perimeter * spec.depth(r) * kGlueShearMpa;
  return c;
}

JointCapacity tongue_capacity(double area_mm2, double perimeter_mm, double height_mm,
                              double shear_mpa) {
  return {area_mm2 * shear_mpa, perimeter_mm * height_mm * kGlueShearMpa};
}

JointLoad joint_load(const JointCapacity& capacity, double tension_mpa, double shear_mpa,
                     double area_mm2) {
  JointLoad l;
  l.tension_n = std::max(0.0, tension_mpa) * area_mm2;
  l.shear_n = std::max(0.0, shear_mpa) * area_mm2;
  l.safety_factor = 1e9;
  if (l.tension_n > 0) l.safety_factor = std::min(l.safety_factor, capacity.pull_n / l.tension_n);
  if (l.shear_n > 0) l.safety_factor = std::min(l.safety_factor, capacity.shear_n / l.shear_n);
  return l;
}

}  // namespace chopper
