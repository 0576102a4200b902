#include "load_stage.h"

#include <cstdio>

#include "src/errors.h"

namespace chopper {

namespace {

/// What close_holes changed, in words ("3 holes patched across their rims (2301 mm²), ..."),
/// or nothing when it changed nothing or was refused.
std::string repairs_made(const vdbops::ClosedHoles& c) {
  if (!c.why_not.empty() || !c.repaired()) return {};
  std::string done;
  auto add = [&](size_t n, const char* one, const char* many) {
    if (n == 0) return;
    char text[96];
    std::snprintf(text, sizeof text, "%s%zu %s", done.empty() ? "" : ", ", n, n == 1 ? one : many);
    done += text;
  };
  add(c.holes, "hole patched across its rim", "holes patched across their rims");
  if (c.holes > 0) {
    char area[48];
    std::snprintf(area, sizeof area, " (%.0f mm²)", c.patch_area_mm2);
    done += area;
  }
  add(c.dropped, "face of no area dropped", "faces of no area dropped");
  add(c.zipped, "crack zipped", "cracks zipped");
  add(c.welded, "rim vertex welded to one a micron away",
      "rim vertices welded to ones a micron away");
  add(c.split_vertices, "pinched vertex split", "pinched vertices split");
  add(c.flipped_faces, "flipped face turned", "flipped faces turned");
  if (c.holes > 0) done += "; --keep-holes leaves holes to the level set";
  return done;
}

}  // namespace

LoadedInput load_input(const LoadRequest& r) {
  LoadedInput in;
  in.model = load_model(r.path, r.load);
  const std::string repaired = repairs_made(in.model.closing);
  if (!repaired.empty()) in.warnings.push_back(r.path + " is not closed: " + repaired);
  const LoadedModel& model = in.model;
  in.guidance = {r.avoid, r.prefer, {}};
  // Paint is sampled at half a search voxel (estimated here from the model's size).
  const double paint_spacing = 0.5 * model.box.max_side() / r.search_voxels / r.load.scale;
  for (const std::string& path : r.paint) {
    const PaintedPoints p = read_paint(path, paint_spacing);
    in.guidance.paint.avoid.insert(in.guidance.paint.avoid.end(), p.avoid.begin(), p.avoid.end());
    in.guidance.paint.prefer.insert(in.guidance.paint.prefer.end(), p.prefer.begin(),
                                    p.prefer.end());
  }
  in.guidance.scale(r.load.scale);

  // Coordinates beyond ~1e12 mm lose sub-millimetre precision in the single-precision grids.
  const double far = std::max(vdbops::norm(model.box.lo), vdbops::norm(model.box.hi));
  if (!(far < 1e12)) {
    char text[48];
    std::snprintf(text, sizeof text, "%.3g", far);
    throw InputError(r.path + ": coordinates reach " + text +
                     " mm, too large to voxelise (check --units / --scale)");
  }
  in.theta0 = tiling_count(model.box.size(), r.printer, r.rotate);
  if (in.theta0 > 100000)
    throw InputError(r.path + ": the model (" + std::to_string(int64_t(model.box.max_side())) +
                     " mm) would need over 100,000 printer volumes; check --units / --scale");
  return in;
}

}  // namespace chopper
