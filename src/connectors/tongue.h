/// @file tongue.h
/// @brief The thin-wall joint: where a cross-section is too thin for a peg (walls of shells and
/// hollow sculptures, 3–6 mm), a tongue runs along the middle of the section on one part and
/// sits in a groove of the other, glued. Designed from the input's exact section (a 4 mm wall
/// is two voxels of the search grid): the tongue's footprint is the section inset by the groove
/// wall and the clearance, the groove's by the groove wall alone, both kept clear of the parts'
/// other cut faces (room for another groove there) and of the pegs already placed. Both are
/// level-set CSG edits like the pegs; parts carrying them are built at TongueDesign::voxel.
#pragma once

#include <memory>
#include <vector>

#include "vdb_ops/geometry.h"
#include "vdb_ops/shape_csg.h"
#include "vdb_ops/triangle_mesh.h"

namespace chopper {

/// The joint's dimensions (mm). With the defaults a wall of 3 mm takes a 1 mm tongue, a
/// 4 mm wall a 2 mm tongue in a 2.4 mm groove.
struct TongueDesign {
  double groove_wall = 0.8;  ///< solid kept on either side of the groove: two 0.4 mm perimeters
  double min_width = 1.0;    ///< narrowest tongue worth printing: 2.5 extrusion widths
  double height = 3.0;       ///< how far the tongue stands out of its cut face
  /// A wall that leans from the cut's normal leaves less room along it: the tongue is shortened
  /// to this before the interface is given up.
  double min_height = 2.0;
  double chamfer = 0.3;  ///< on the tongue's top edges: it finds its groove
  /// mm² of tongue footprint below which the interface is glued: a sliver's few mm² of tongue
  /// are not worth building two whole parts at the joint's voxel (fertility at 375 mm: a 21 mm²
  /// tongue took the parts stage from 4.6 to 13.3 s).
  double min_area = 30;
  /// The voxel the parts with a tongue or groove are built at: the groove wall is two voxels,
  /// the clearance half of one (sub-voxel, as the pegs' is).
  double voxel = 0.4;
};

/// A keep-out around a connector already placed: its axis segment and the radius of what it
/// takes out of the solid, walls included.
struct KeepOut {
  vdbops::Vec3 a, b;
  double radius = 0;
};

/// Everything about the component a tongue is designed on.
struct TongueSite {
  vdbops::Plane plane;
  vdbops::Vec3 u, v;  ///< in-plane axes of the section lattice
  vdbops::Vec3 origin;
  double pixel = 0;                                     ///< of the lattice
  std::vector<std::pair<int, int>> pixels;              ///< the component's lattice pixels (i, j)
  std::vector<vdbops::HalfSpace> neg_other, pos_other;  ///< the parts' other cut faces
  std::vector<KeepOut> keep_out;
};

class TongueShape {
 public:
  /// The tongue a component can take standing @p d.height (along the cut's normal) out of the
  /// male part's face into the female's space, extruded along unit @p axis (the normal's
  /// side; leaned into a wall that leans: tongue_axis), or null when its footprint is under
  /// min_area or narrower than min_width everywhere. The footprint is where the section at
  /// the cut face, a millimetre into the male and the groove's depth into the female all
  /// leave room (a leaning wall narrows it).
  /// @param mesh  the input, closed and consistently oriented (mm); @p orientation −1: inward
  static std::shared_ptr<const TongueShape> design(const TongueSite& site, const vdbops::Vec3& axis,
                                                   const vdbops::TriangleMesh& mesh,
                                                   double orientation, double clearance,
                                                   const TongueDesign& d);

  /// Tongue (grown on the male, into the female's space) or groove (carved from the female):
  /// negative inside, a distance near the surface.
  double sdf(const vdbops::Vec3& x, bool groove) const;
  /// Boxes that together hold the shape's zero set (one edit each: the CSG touches only them).
  std::vector<vdbops::Box3> tiles() const;
  const vdbops::Vec3& axis() const { return axis_; }

  double footprint_mm2() const { return area_; }      ///< of the tongue
  double perimeter_mm() const { return perimeter_; }  ///< of its footprint
  double max_width_mm() const { return max_width_; }
  double height_mm() const { return d_.height; }
  double groove_depth_mm() const { return d_.height + clearance_; }
  double clearance_mm() const { return clearance_; }
  double voxel_mm() const { return d_.voxel; }
  double tongue_volume_mm3() const { return area_ * d_.height; }
  double groove_volume_mm3() const { return groove_area_ * (d_.height + clearance_); }
  /// The footprint's point nearest the component's centre (where reports place the joint).
  const vdbops::Vec3& anchor() const { return anchor_; }
  /// Corners of the footprint's tiles on the cut plane (what the tongue adds to the male's box
  /// is these at_height(height)).
  const std::vector<vdbops::Vec3>& outline_points() const { return outline_; }
  /// The point @p t above the cut-plane point @p p along the axis (t along the normal).
  vdbops::Vec3 at_height(const vdbops::Vec3& p, double t) const;

 private:
  TongueShape() = default;
  double profile(double pu, double pv) const;     ///< signed in-plane distance to the section
  double height_of(const vdbops::Vec3& x) const;  ///< along the normal, into the female
  double other(const vdbops::Vec3& x) const;

  TongueSite site_;
  vdbops::Vec3 axis_;
  TongueDesign d_;
  double clearance_ = 0;
  int k_ = 0;     ///< raster nodes per lattice pixel side
  double q_ = 0;  ///< raster pitch
  int i0_ = 0, j0_ = 0, ni_ = 0, nj_ = 0;
  std::vector<int> tile_of_;     ///< per lattice pixel in the window: raster tile or −1
  std::vector<float> raster_;    ///< (k + 1)² values per tile
  std::vector<char> tile_used_;  ///< the groove's footprint reaches the tile
  double area_ = 0, groove_area_ = 0, perimeter_ = 0, max_width_ = 0;
  vdbops::Vec3 anchor_;
  std::vector<vdbops::Vec3> outline_;
};

/// The direction a tongue on this component is extruded along, on the side of @p normal (± the
/// cut's): the normal, or where every wall the section crosses leans from it the same way (a
/// plate cut obliquely) the direction along them all — the tongue runs inside the walls and the
/// two parts slide together along it. Along the normal, a 4 mm wall leaning by 30° leaves a
/// tongue room for only 1.2 mm of height.
vdbops::Vec3 tongue_axis(const TongueSite& site, const vdbops::TriangleMesh& mesh,
                         const vdbops::Vec3& normal);

/// The edits that grow the tongue on its male part, or carve the groove from the female.
std::vector<vdbops::ShapeEdit> tongue_edits(const std::shared_ptr<const TongueShape>& shape,
                                            bool groove);

}  // namespace chopper
