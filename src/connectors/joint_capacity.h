/// @file joint_capacity.h
/// @brief How much one interface's connectors hold, against the load the FEM puts on its cut.
/// A documented model, deliberately simple: the connectors shear across their cross-section
/// at the material's shear strength (prism: the pentagon, dowel: the pin's disc, tongue: its
/// footprint), and pull out of the pocket or groove they are glued in along their embedded
/// sides at the glue's shear strength;
/// the glued faces themselves are not counted (a margin the user gets for free). The load is
/// the cut's mean tension and mean shear (self-weight, voxel FEM) over the interface's area.
#pragma once

#include "connector.h"

namespace chopper {

/// Lap-shear strength of cyanoacrylate or epoxy on printed PLA/PETG (MPa): the low end of
/// published values, for a joint that is glued at all.
constexpr double kGlueShearMpa = 3.0;
/// The safety factor every interface should have under self-weight (with --up).
constexpr double kJointSafetyTarget = 2.0;

struct JointCapacity {
  double shear_n = 0;  ///< across the cut plane
  double pull_n = 0;   ///< along the connector axis
};

/// @p count connectors of circumradius @p radius and type @p type; @p shear_mpa the material's.
JointCapacity joint_capacity(int count, double radius, ConnectorType type,
                             const ConnectorSpec& spec, double shear_mpa);

/// A tongue of footprint @p area_mm2 and @p perimeter_mm standing @p height_mm into its groove:
/// it shears across its footprint, and pulls out along its glued sides.
JointCapacity tongue_capacity(double area_mm2, double perimeter_mm, double height_mm,
                              double shear_mpa);

struct JointLoad {
  double tension_n = 0, shear_n = 0;
  double safety_factor = 0;  ///< min(capacity / load) over the two; 1e9 without load
};

/// @p tension_mpa, @p shear_mpa  the cut's mean tension and shear; @p area_mm2 the interface's
JointLoad joint_load(const JointCapacity& capacity, double tension_mpa, double shear_mpa,
                     double area_mm2);

}  // namespace chopper
