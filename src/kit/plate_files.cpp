#include "plate_files.h"

#include <cstdio>

#include "plate_packing.h"
#include "write_3mf.h"

namespace chopper {

std::vector<PlateReport> write_plates(const std::vector<vdbops::TriangleMesh>& printables,
                                      const std::vector<std::string>& files,
                                      const PrinterBox& printer, double spacing,
                                      const StagingFolder& out) {
  std::vector<Footprint> footprints;
  std::vector<vdbops::Box3> boxes;
  for (const auto& m : printables) {
    boxes.push_back(vdbops::bounds(m));
    footprints.push_back({boxes.back().size().x, boxes.back().size().y});
  }
  const std::vector<PlacedFootprint> placed =
      pack_plates(footprints, printer.size.x, printer.size.y, spacing);
  int count = 0;
  for (const auto& p : placed) count = std::max(count, p.plate + 1);

  out.make_dir("plates");
  std::vector<PlateReport> plates(static_cast<size_t>(count));
  std::vector<vdbops::TriangleMesh> turned(printables.size());
  std::vector<std::vector<NamedMesh>> objects(static_cast<size_t>(count));
  for (size_t i = 0; i < printables.size(); ++i) {
    const PlacedFootprint& p = placed[i];
    const vdbops::Box3& b = boxes[i];
    const vdbops::TriangleMesh* mesh = &printables[i];
    vdbops::Vec3 offset(p.x - b.lo.x, p.y - b.lo.y, -b.lo.z);
    if (p.turned) {
      // A quarter turn about z, (x, y) → (y, −x), then back onto the bed's corner.
      turned[i] = printables[i];
      for (auto& v : turned[i].vertices) v = vdbops::Vec3(v.y - b.lo.y, b.hi.x - v.x, v.z);
      mesh = &turned[i];
      offset = vdbops::Vec3(p.x, p.y, -b.lo.z);
    } else if (footprints[i].w > printer.size.x || footprints[i].d > printer.size.y) {
      offset = vdbops::Vec3(0, 0, 0);  // a diagonal fit: its print pose is already on the bed
    }
    objects[size_t(p.plate)].push_back({object_name(files[i]), mesh, offset});
    plates[size_t(p.plate)].items.push_back({files[i], p.x, p.y, p.turned});
  }
  for (int k = 0; k < count; ++k) {
    char file[32];
    std::snprintf(file, sizeof file, "plates/plate_%02d.3mf", k);
    plates[size_t(k)].file = file;
    write_3mf(out.path(file), objects[size_t(k)]);
  }
  return plates;
}

}  // namespace chopper
