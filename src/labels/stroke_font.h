/// @file stroke_font.h
/// @brief A built-in single-stroke font (digits, '.', '-', ',', ':', parentheses and the
/// capitals that part labels and picture captions use), so no font file is needed: each glyph
/// is a few polylines in a 0.6 × 1 cell.
#pragma once

#include <array>
#include <string>
#include <vector>

namespace chopper {

using Stroke2 = std::array<double, 4>;  ///< x0, y0, x1, y1 in glyph units (height 1)

/// Segments of @p text laid out left to right from (0, 0), glyph height 1.
/// @param width  receives the advance of the whole text (glyph units)
/// @throws std::invalid_argument for a character the font lacks
std::vector<Stroke2> layout_text(const std::string& text, double& width);

}  // namespace chopper
