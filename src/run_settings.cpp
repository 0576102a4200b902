#include "run_settings.h"

#include <algorithm>

namespace chopper {

RunSettings run_settings(const RunOptions& opt) {
  RunSettings s;
  s.mm_per_unit = unit_scale(opt.units) * opt.scale;
  s.min_printer_side = std::min({opt.printer.size.x, opt.printer.size.y, opt.printer.size.z});
  s.load.scale = s.mm_per_unit;
  s.load.close_holes = opt.close_holes;
  s.load.read.max_file_bytes = uint64_t(opt.max_file_bytes);

  ResolutionParams& rp = s.resolution;
  rp.requested_voxel = opt.voxel_size;
  rp.min_printer_side = s.min_printer_side;
  rp.printer_diagonal = vdbops::norm(opt.printer.size);
  rp.max_memory_bytes = opt.max_memory_bytes;
  // A hollow part's cavity lies `wall` deep: the level set must hold distances that far in.
  rp.interior_band_mm = std::max(opt.interior_band_mm, opt.hollow_wall);

  s.material = material_preset(opt.material);
  ConnectorSpec& spec = s.connector;
  spec = opt.connector;
  if (!(spec.radius > 0)) spec.radius = default_connector_radius(s.min_printer_side);
  if (spec.clearance < 0) spec.clearance = s.material.clearance_mm;
  if (opt.connector_depth > 0) spec.depth_ratio = opt.connector_depth / spec.radius;
  spec.min_radius = std::min(spec.min_radius, spec.radius);
  s.anneal = opt.anneal;

  SearchParams& sp = s.search;
  sp.printer = opt.printer;
  sp.rotate = opt.rotate;
  sp.beam_width = opt.beam_width;
  sp.plane_spacing = opt.plane_spacing;
  sp.diversity = opt.diversity;
  sp.weights = opt.weights;
  sp.max_parts = opt.max_parts;
  sp.stop_at_deadline = opt.time_limit_s > 0;
  // The search tests room for the connector's whole footprint (pocket, clearance and walls),
  // for the sizes the placement tries on a thin section.
  sp.connector_sizes.clear();
  for (double r = spec.radius;; r = spec.smaller(r)) {
    sp.connector_sizes.push_back({spec.footprint(r), spec.reach(r)});
    if (r <= spec.min_radius) break;
  }
  sp.fragility_tau = 1.5 * 2 * spec.pocket_radius(spec.radius, ConnectorType::prism);

  s.labels = opt.labels;
  s.label.depth = opt.label_depth;

  s.fem = opt.up && opt.fem;
  if (s.fem) {
    fem::FemSettings& fs = s.fem_settings;
    fs.material.young_modulus = s.material.young_mpa;
    fs.material.poisson_ratio = s.material.poisson;
    fs.material.density = s.material.density_g_cm3 * 1e-6;  // g/cm³ → kg/mm³
    fs.up = Eigen::Vector3d(opt.up->x, opt.up->y, opt.up->z).normalized();
    fs.support = opt.support;
  }
  return s;
}

}  // namespace chopper
