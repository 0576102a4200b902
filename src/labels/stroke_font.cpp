#include "stroke_font.h"

#include <stdexcept>

namespace chopper {

namespace {

struct Glyph {
  char c;
  double advance;
  std::vector<std::vector<std::array<double, 2>>> lines;  // polylines
};

const std::vector<Glyph>& font() {
  static const std::vector<Glyph> glyphs = {
      {'0', 0.9, {{{0, 0}, {0.6, 0}, {0.6, 1}, {0, 1}, {0, 0}}, {{0.6, 1}, {0, 0}}}},
      {'1', 0.9, {{{0.12, 0.8}, {0.32, 1}, {0.32, 0}}, {{0.1, 0}, {0.54, 0}}}},
      {'2', 0.9, {{{0, 1}, {0.6, 1}, {0.6, 0.5}, {0, 0.5}, {0, 0}, {0.6, 0}}}},
      {'3', 0.9, {{{0, 1}, {0.6, 1}, {0.6, 0}, {0, 0}}, {{0.12, 0.5}, {0.6, 0.5}}}},
      {'4', 0.9, {{{0, 1}, {0, 0.45}, {0.6, 0.45}}, {{0.45, 1}, {0.45, 0}}}},
      {'5', 0.9, {{{0.6, 1}, {0, 1}, {0, 0.5}, {0.6, 0.5}, {0.6, 0}, {0, 0}}}},
      {'6', 0.9, {{{0.6, 1}, {0, 1}, {0, 0}, {0.6, 0}, {0.6, 0.5}, {0, 0.5}}}},
      {'7', 0.9, {{{0, 1}, {0.6, 1}, {0.2, 0}}}},
      {'8', 0.9, {{{0, 0}, {0.6, 0}, {0.6, 1}, {0, 1}, {0, 0}}, {{0, 0.5}, {0.6, 0.5}}}},
      {'9', 0.9, {{{0.6, 0.5}, {0, 0.5}, {0, 1}, {0.6, 1}, {0.6, 0}, {0, 0}}}},
      {'.', 0.45, {{{0.1, 0}, {0.1, 0.08}}}},
      {'-', 0.8, {{{0.08, 0.5}, {0.52, 0.5}}}},
      {' ', 0.6, {}},
      {'M', 1.0, {{{0, 0}, {0, 1}, {0.35, 0.45}, {0.7, 1}, {0.7, 0}}}},
      {'P', 0.9, {{{0, 0}, {0, 1}, {0.6, 1}, {0.6, 0.5}, {0, 0.5}}}},
      {'F', 0.9, {{{0.6, 1}, {0, 1}, {0, 0}}, {{0, 0.5}, {0.45, 0.5}}}},
  };
  return glyphs;
}

}  // namespace

std::vector<Stroke2> layout_text(const std::string& text, double& width) {
  std::vector<Stroke2> out;
  double x = 0;
  for (char ch : text) {
    const Glyph* g = nullptr;
    for (const Glyph& f : font())
      if (f.c == ch) g = &f;
    if (!g) throw std::invalid_argument(std::string("no glyph for '") + ch + "'");
    for (const auto& line : g->lines)
      for (size_t k = 1; k < line.size(); ++k)
        out.push_back({x + line[k - 1][0], line[k - 1][1], x + line[k][0], line[k][1]});
    x += g->advance;
  }
  width = x > 0 ? x - 0.3 : 0;  // the last glyph's spacing is not part of the text
  return out;
}

}  // namespace chopper
