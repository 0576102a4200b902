/// @file connector.h
/// @brief What a connector is: its type, its size rules, and one placed connector. Shared by
/// placement (annealing over cross-section sites), geometry (level-set CSG) and the report.
#pragma once

#include <algorithm>
#include <memory>
#include <string>

#include "vdb_ops/geometry.h"

namespace chopper {

class TongueShape;

enum class ConnectorType {
  prism,  ///< pentagonal peg on one part, pocket in the other (the paper's; stops rotation)
  dowel,  ///< pockets in both parts and a separate pin; both cut faces stay flat
  none,   ///< glue only
  /// Thin walls: a tongue along the section on one part, a groove in the other (tongue.h);
  /// chosen by the placement where no peg fits, never asked for.
  tongue,
};

/// "prism", "dowel", "none" → type. @throws InputError naming @p option.
ConnectorType parse_connector_type(const std::string& text,
                                   const std::string& option = "--connector");
const char* connector_type_name(ConnectorType t);

/// The connector design of a run. Sizes are the largest used; a cross-section component too
/// small for them gets a smaller connector (down to min_radius) rather than none.
struct ConnectorSpec {
  ConnectorType type = ConnectorType::prism;
  double radius = 3.75;      ///< mm, circumradius of the pentagon / radius of the pin
  double min_radius = 1.5;   ///< mm, smallest peg a 0.4 mm nozzle prints cleanly
  double depth_ratio = 2.0;  ///< depth into each side = depth_ratio × radius
  double clearance = 0.2;    ///< mm, radial and at the pocket bottom
  double wall = 1.2;         ///< mm of solid kept around every pocket

  double depth(double r) const { return depth_ratio * r; }
  /// Circumradius of the pocket: the pentagon's flats (or the pin's side) moved out by clearance.
  double pocket_radius(double r, ConnectorType t) const;
  /// Bounding radius of what a connector takes out of the solid, walls included (either type:
  /// a prism component may fall back to dowels).
  double footprint(double r) const { return pocket_radius(r, ConnectorType::prism) + wall; }
  /// How far the connector reaches from its cut, pocket bottom and wall included.
  double reach(double r) const { return depth(r) + clearance + wall; }
  /// The next size tried on a section with no room for radius @p r: 0.75 × r, not below
  /// min_radius. The placement and the search's feasibility step down alike.
  double smaller(double r) const { return std::max(min_radius, 0.75 * r); }
};

/// Default connector radius for a printer: a peg about 1/20 of the smallest printer side across,
/// 2–6 mm radius.
double default_connector_radius(double min_printer_side);

struct Connector {
  int cut = 0;            ///< index into the tree's cuts
  int component = 0;      ///< index into the placement's interface components
  vdbops::Vec3 position;  ///< on the cut plane, mm
  vdbops::Vec3 axis;      ///< unit; from the male (or negative) part into the other
  vdbops::Vec3 spin;      ///< unit, ⟂ axis: where the pentagon's first corner points
  double radius = 0;      ///< mm (tongue: half its widest width)
  ConnectorType type = ConnectorType::prism;
  int male_part = -1;       ///< part id carrying the peg (prism, tongue); −1 for dowel
  int female_part = -1;     ///< part id with the pocket (prism, tongue); −1 for dowel
  int parts[2] = {-1, -1};  ///< the two part ids it joins: [0] on the −axis side
  std::shared_ptr<const TongueShape> tongue;  ///< the joint's shape, for type tongue
};

}  // namespace chopper
