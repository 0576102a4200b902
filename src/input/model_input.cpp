#include "model_input.h"

#include <cmath>

#include "src/errors.h"

namespace chopper {
namespace {

/// A scan with a few small holes, pinched vertices or flipped faces becomes a closed, oriented
/// mesh (vdbops::close_holes), so it is cut exactly as a closed model; anything else is left
/// as read (the winding number makes its level set) with the reason in model.closing.
void close_small_holes(LoadedModel& model) {
  if (model.topology.closed_manifold_oriented()) return;
  model.closing = vdbops::close_holes(model.mesh);
  if (!model.closing.why_not.empty()) return;
  model.mesh = std::move(model.closing.mesh);
  model.closing.mesh = {};
  model.topology = model.closing.topology;
}

}  // namespace

LoadedModel load_model(const std::string& path, const LoadOptions& options) {
  if (!(options.scale > 0) || !std::isfinite(options.scale))
    throw InputError("--scale must be a positive number");
  ReadResult read = read_mesh(path, options.read);
  LoadedModel m;
  m.path = path;
  m.format = read.format;
  m.repaired_faces = read.repaired_faces;
  m.mesh = std::move(read.mesh);
  vdbops::remove_unreferenced_vertices(m.mesh);
  if (options.scale != 1.0)
    for (auto& v : m.mesh.vertices) v *= options.scale;
  m.box = vdbops::bounds(m.mesh);
  m.topology = vdbops::analyze_topology(m.mesh);
  m.file_topology = m.topology;
  if (m.topology.degenerate_faces == m.topology.triangles)
    throw InputError(path + ": all " + std::to_string(m.topology.triangles) +
                     " triangles are degenerate (zero area)");
  const vdbops::Vec3 s = m.box.size();
  if (std::min({s.x, s.y, s.z}) <= 0)
    throw InputError(path +
                     ": the model is flat (zero thickness along an axis), no volume to print");
  if (options.close_holes) close_small_holes(m);
  return m;
}

}  // namespace chopper
