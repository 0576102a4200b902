#include "runner_ups.h"

#include <cstdio>
#include <map>

namespace chopper {
namespace {

/// The leaf (node id) of @p tree's BSP holding @p p.
int leaf_of(const std::vector<TreeCut>& cuts, const std::map<int, size_t>& cut_at,
            const vdbops::Vec3& p) {
  int node = 0;
  for (auto it = cut_at.find(node); it != cut_at.end(); it = cut_at.find(node)) {
    const TreeCut& c = cuts[it->second];
    node = c.plane.signed_distance(p) <= 0 ? c.negative_child : c.positive_child;
  }
  return node;
}

}  // namespace

void describe_runner_ups(RunReport& report, const std::vector<vdbops::TriangleMesh>& assembled,
                         const RenderView& base_view, const std::string& base_command,
                         double mm_per_unit, const std::string& output_dir,
                         const StagingFolder& out) {
  const size_t shown = std::min(kRunnerUpsShown, report.runner_ups.size());
  if (shown > 0) out.make_dir("runner_ups");
  for (size_t k = 0; k < shown; ++k) {
    TreeTerms& t = report.runner_ups[k];
    std::map<int, size_t> cut_at;  // node id → the cut that splits it
    for (size_t c = 0; c < t.cuts.size(); ++c) cut_at[t.cuts[c].parent] = c;
    // Every triangle of the assembled parts goes to the runner-up's cell holding its centre.
    std::map<int, vdbops::TriangleMesh> cells;
    for (const vdbops::TriangleMesh& m : assembled)
      for (const auto& tri : m.triangles) {
        const vdbops::Vec3 centre =
            (m.vertices[tri[0]] + m.vertices[tri[1]] + m.vertices[tri[2]]) * (1.0 / 3);
        vdbops::TriangleMesh& cell = cells[leaf_of(t.cuts, cut_at, centre)];
        const uint32_t base = uint32_t(cell.vertices.size());
        for (uint32_t v : tri) cell.vertices.push_back(m.vertices[v]);
        cell.triangles.push_back({base, base + 1, base + 2});
      }
    std::vector<vdbops::TriangleMesh> meshes;
    RenderView view = base_view;
    view.width = view.height = 320;
    view.colours.clear();
    for (auto& [node, cell] : cells) {
      view.colours.push_back(meshes.size());
      meshes.push_back(std::move(cell));
    }
    char name[48];
    std::snprintf(name, sizeof name, "runner_ups/runner_up_%zu.png", k + 1);
    t.thumbnail = name;
    render_preview(meshes, out.path(t.thumbnail), view);
    std::string command = base_command;
    for (size_t c = t.fixed_cuts; c < t.cuts.size(); ++c) {
      const vdbops::Plane& p = t.cuts[c].plane;
      char cut[160];
      std::snprintf(cut, sizeof cut, " --cut %.9g,%.9g,%.9g,%.9g@%d", p.normal.x, p.normal.y,
                    p.normal.z, p.offset / mm_per_unit, t.cuts[c].parent);
      command += cut;
    }
    t.command = command + " -o '" + output_dir + "-runner-up-" + std::to_string(k + 1) + "'";
  }
}

}  // namespace chopper
