#include "pins.h"

#include <algorithm>

#include "src/connectors/connector_shapes.h"
#include "src/errors.h"

namespace chopper {

std::vector<Pin> make_pins(const std::vector<Connector>& connectors, size_t cuts,
                           const ConnectorSpec& spec, double h, const PrinterBox& printer) {
  std::vector<std::pair<double, vdbops::TriangleMesh>> made;  // one mesh per radius
  std::vector<int> per_cut(cuts, 0);
  std::vector<Pin> pins;
  for (const Connector& c : connectors) {
    const int index = per_cut[c.cut]++;
    if (c.type != ConnectorType::dowel) continue;
    auto it =
        std::find_if(made.begin(), made.end(), [&](const auto& m) { return m.first == c.radius; });
    if (it == made.end()) {
      // Pins are small: mesh them at a fifth of their radius at least, whatever the model's voxel.
      vdbops::TriangleMesh m = pin_mesh(spec, c.radius, std::min(h, 0.2 * c.radius));
      const vdbops::Box3 b = vdbops::bounds(m);
      for (auto& v : m.vertices) v -= vdbops::Vec3(b.lo.x, b.lo.y, b.lo.z);
      made.emplace_back(c.radius, std::move(m));
      it = made.end() - 1;
    }
    const vdbops::Box3 b = vdbops::bounds(it->second);
    if (!fits_printer(b.size(), printer, false))
      throw InputError("a dowel pin (" + std::to_string(b.size().z) +
                       " mm long) does not fit the printer");
    Pin pin;
    pin.mesh = it->second;
    pin.radius_mm = c.radius;
    pin.length_mm = 2 * spec.depth(c.radius);
    pin.volume_mm3 = vdbops::signed_volume(it->second);
    pin.cut = c.cut;
    pin.connector = index;
    pins.push_back(std::move(pin));
  }
  return pins;
}

}  // namespace chopper
