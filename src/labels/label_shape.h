/// @file label_shape.h
/// @brief Text as a level-set edit on a flat face: strokes become capsules of the given width,
/// limited to a slab below (deboss) or above (emboss) the face.
#pragma once

#include <string>

#include "vdb_ops/shape_csg.h"

namespace chopper {

struct LabelPlacement {
  vdbops::Vec3 center;  ///< on the face, mm: the middle of the text
  vdbops::Vec3 right;   ///< unit, reading direction
  vdbops::Vec3 up;      ///< unit, ⟂ right, in the face
  vdbops::Vec3 out;     ///< unit outward normal of the face
  double height = 5;    ///< mm, glyph height
  double stroke = 0.8;  ///< mm, line width
  double depth = 0.6;   ///< mm into (deboss) or out of (emboss) the face
  bool emboss = false;
};

/// The edit that writes @p text; its width in mm is text_width(text, height) + stroke.
vdbops::ShapeEdit label_edit(const std::string& text, const LabelPlacement& where);
double text_width(const std::string& text, double height);

}  // namespace chopper
