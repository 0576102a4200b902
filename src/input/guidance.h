/// @file guidance.h
/// @brief The paper's user guidance (Section 3.2, Figure 11): regions where seams should not or
/// should run, as spheres, boxes or paint on a PLY, turned into changes of the seam penalty.
/// Coordinates are those of INPUT, scaled like it (--units, --scale).
#pragma once

#include <string>
#include <vector>

#include "vdb_ops/geometry.h"
#include "vdb_ops/sdf_sampling.h"

namespace chopper {

struct SeamRegion {
  enum class Shape { sphere, box } shape = Shape::sphere;
  vdbops::Vec3 a, b;  ///< sphere: centre, (radius, 0, 0); box: low and high corners
  bool contains(const vdbops::Vec3& p) const;
};

/// One region, "sphere:X,Y,Z,R" or "box:X0,Y0,Z0,X1,Y1,Z1"; or a text file of such lines (blank
/// lines and # comments allowed). @throws InputError naming the text or file and the problem.
std::vector<SeamRegion> parse_seam_regions(const std::string& spec, const std::string& option);

/// Painted points of a PLY with vertex colours: red-dominant paint is "avoid", green "prefer".
/// Triangles with at least two painted corners are filled with points at @p spacing.
struct PaintedPoints {
  std::vector<vdbops::Vec3> avoid, prefer;
};
PaintedPoints read_paint(const std::string& path, double spacing);

struct SeamGuidance {
  std::vector<SeamRegion> avoid, prefer;
  PaintedPoints paint;
  bool empty() const {
    return avoid.empty() && prefer.empty() && paint.avoid.empty() && paint.prefer.empty();
  }
  /// Multiplies every coordinate (and radius) by @p s: file units to mm.
  void scale(double s);
};

/// Added to the seam penalty (which is 0..1 from ambient occlusion) inside an avoided region:
/// a seam through it costs as much as one ten times as long anywhere else.
constexpr float kAvoidPenalty = 10.0f;

/// The seam penalty inside a preferred region: negative, so a seam there lowers f_seam by as
/// much as a seam of the same length through the most exposed surface raises it.
constexpr float kPreferPenalty = -1.0f;

struct GuidanceCounts {
  size_t avoided = 0, preferred = 0;  ///< surface samples changed
};

/// Raises the penalty of samples in avoided regions by kAvoidPenalty and sets it to
/// kPreferPenalty in preferred ones (avoid wins where both apply). Painted points reach @p
/// paint_radius mm around them.
GuidanceCounts apply_guidance(const SeamGuidance& guidance, const vdbops::SurfaceSamples& surface,
                              double paint_radius, std::vector<float>& penalty);

}  // namespace chopper
