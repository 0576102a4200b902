#include "label_shape.h"

#include <algorithm>
#include <cmath>

#include "stroke_font.h"

namespace chopper {

using vdbops::Vec3;

double text_width(const std::string& text, double height) {
  double w = 0;
  layout_text(text, w);
  return w * height;
}

vdbops::ShapeEdit label_edit(const std::string& text, const LabelPlacement& at) {
  double w = 0;
  std::vector<Stroke2> strokes = layout_text(text, w);
  // Glyph units → mm in the face, text centred on at.center.
  for (auto& s : strokes) {
    s[0] = (s[0] - 0.5 * w) * at.height;
    s[2] = (s[2] - 0.5 * w) * at.height;
    s[1] = (s[1] - 0.5) * at.height;
    s[3] = (s[3] - 0.5) * at.height;
  }
  const double half = 0.5 * at.stroke;
  // Deboss cuts from a little above the face down to depth; emboss grows from inside up.
  const double t0 = at.emboss ? -half : -at.depth, t1 = at.emboss ? at.depth : half + 1.0;
  auto f = [strokes, at, half, t0, t1](const Vec3& p) {
    const Vec3 d = p - at.center;
    const double x = vdbops::dot(d, at.right), y = vdbops::dot(d, at.up),
                 t = vdbops::dot(d, at.out);
    double best = 1e300;
    for (const auto& s : strokes) {
      const double ex = s[2] - s[0], ey = s[3] - s[1], len2 = ex * ex + ey * ey;
      const double u =
          len2 > 0 ? std::clamp(((x - s[0]) * ex + (y - s[1]) * ey) / len2, 0.0, 1.0) : 0.0;
      best = std::min(best, std::hypot(x - s[0] - u * ex, y - s[1] - u * ey));
    }
    return std::max({best - half, t0 - t, t - t1});
  };
  vdbops::Box3 box;
  const double hw = 0.5 * w * at.height + at.stroke, hh = 0.5 * at.height + at.stroke;
  for (double sx : {-hw, hw})
    for (double sy : {-hh, hh})
      for (double st : {t0, t1}) box.add(at.center + at.right * sx + at.up * sy + at.out * st);
  return {f, box, at.emboss};
}

}  // namespace chopper
