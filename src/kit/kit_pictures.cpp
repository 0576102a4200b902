#include "kit_pictures.h"

#include "preview_render.h"
#include "write_3mf.h"

namespace chopper {

void render_kit_pictures(const std::vector<vdbops::TriangleMesh>& assembled,
                         const std::vector<size_t>& colours,
                         const std::vector<vdbops::Vec3>& offsets, const vdbops::Vec3& up,
                         const StagingFolder& out) {
  RenderView front;
  front.colours = colours;
  front.up = up;
  render_preview(assembled, out.path("preview.png"), front);
  std::vector<vdbops::TriangleMesh> exploded;
  for (size_t m = 0; m < assembled.size(); ++m) {
    vdbops::TriangleMesh moved = assembled[m];
    for (auto& v : moved.vertices) v += offsets[m];
    exploded.push_back(std::move(moved));
  }
  RenderView side = front;
  side.elevation_deg = 12;  // from nearly level: the gaps between the parts show
  render_preview(exploded, out.path("exploded.png"), side);
}

void write_parts_3mf(const std::vector<vdbops::TriangleMesh>& printables,
                     const std::vector<std::string>& files, const std::string& path) {
  std::vector<NamedMesh> objects;
  double x = 0;
  for (size_t k = 0; k < printables.size(); ++k) {
    const vdbops::Box3 b = vdbops::bounds(printables[k]);
    objects.push_back({object_name(files[k]), &printables[k], vdbops::Vec3(x - b.lo.x, 0, 0)});
    x += b.size().x + 10;
  }
  write_3mf(path, objects);
}

}  // namespace chopper
