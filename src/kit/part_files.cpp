#include "part_files.h"

#include <cmath>
#include <cstdio>

#include "mesh_writer.h"
#include "preview_render.h"
#include "print_estimate.h"

namespace chopper {
namespace {

std::string numbered(const char* stem, size_t i, const char* extension) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%s_%02zu.%s", stem, i, extension);
  return buf;
}

}  // namespace

KitMeshes write_part_files(std::vector<BuiltPart>& parts, std::vector<Pin>& pins,
                           const BspTree& tree, const std::vector<PartLabel>& labels,
                           const MaterialPreset& material, const StagingFolder& out,
                           RunReport& report) {
  out.make_dir("parts");
  out.make_dir("assembled");
  KitMeshes kit;
  for (size_t k = 0; k < parts.size(); ++k) {
    BuiltPart& f = parts[k];
    if (f.mesh.triangles.empty()) continue;
    const Part& leaf = *f.leaf;
    PartReport pr;
    pr.id = leaf.id;
    pr.number = int(k);
    // File numbers are the label numbers.
    const std::string name = numbered("part", k, "stl");
    for (const PartLabel& l : labels)
      if (l.part == leaf.id) pr.labels.push_back({l.text, l.cut});
    pr.file = "parts/" + name;
    pr.assembled_file = "assembled/" + name;
    write_stl(out.path(pr.file), f.printable);
    RenderView thumb;
    thumb.width = thumb.height = 360;
    thumb.first_colour = k;
    pr.thumbnail = "parts/" + numbered("part", k, "png");
    render_preview({f.printable}, out.path(pr.thumbnail), thumb);
    write_stl(out.path(pr.assembled_file), f.mesh);
    pr.volume_mm3 = f.topo.signed_volume;
    pr.hollowed_mm3 = f.hollowed_mm3;
    pr.voxel_mm = f.voxel;
    pr.box = vdbops::bounds(f.mesh);
    pr.print_size = f.place.print_size;
    pr.rotation = f.place.rows;
    pr.translation = f.place.translation;
    pr.face_down_cut =
        f.place.face_down < 0 ? -1 : tree.cut_above(leaf.id, leaf.bounds[f.place.face_down].plane);
    pr.fits = f.place.fits;
    pr.triangles = f.mesh.triangles.size();
    pr.meshed_triangles = f.surface.meshed_triangles;
    pr.on_input = f.surface.snapped;
    pr.clipped_input = f.surface.clipped;
    pr.why_not_clipped = f.surface.why_not_clipped;
    pr.trimmed_mm = f.trimmed_mm;
    pr.grid_bytes = f.grid_bytes;
    pr.area_mm2 = vdbops::surface_area(f.mesh);
    const PrintEstimate est =
        estimate_print(pr.volume_mm3, pr.area_mm2, f.place.print_size.z, material.density_g_cm3);
    pr.deposited_cm3 = est.deposited_cm3;
    pr.grams = est.grams;
    pr.filament_m = est.filament_m;
    pr.hours = est.hours;
    pr.closed_manifold = true;
    report.parts_volume_mm3 += pr.volume_mm3;
    report.parts.push_back(pr);
    kit.files.push_back(pr.file);
    kit.printables.push_back(std::move(f.printable));
    kit.assembled.push_back(std::move(f.mesh));
    kit.light.push_back(std::move(f.light));
    kit.leaves.push_back(&leaf);
  }
  for (Pin& pin : pins) {
    PinReport p;
    p.file = "parts/" + numbered("pin", report.pins.size(), "stl");
    p.radius_mm = pin.radius_mm;
    p.length_mm = pin.length_mm;
    p.volume_mm3 = pin.volume_mm3;
    p.cut = pin.cut;
    p.connector = pin.connector;
    write_stl(out.path(p.file), pin.mesh);
    const PrintEstimate est = estimate_print(p.volume_mm3, 2 * M_PI * p.radius_mm * p.length_mm,
                                             p.length_mm, material.density_g_cm3);
    p.grams = est.grams;
    p.filament_m = est.filament_m;
    p.hours = est.hours;
    report.pins.push_back(p);
    kit.files.push_back(p.file);
    kit.printables.push_back(std::move(pin.mesh));
  }
  return kit;
}

}  // namespace chopper
