#include "assembly_guide.h"

#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include "preview_render.h"

namespace chopper {
namespace {

std::string escaped(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string format(const char* fmt, double a, double b = 0, double c = 0) {
  char buf[128];
  std::snprintf(buf, sizeof buf, fmt, a, b, c);
  return buf;
}

std::string part_list(const RunReport& r, const std::vector<size_t>& parts) {
  std::string s = parts.size() == 1 ? "part " : "parts ";
  for (size_t i = 0; i < parts.size(); ++i)
    s += (i ? ", " : "") + std::to_string(r.parts[parts[i]].number);
  return s;
}

std::string step_image(size_t step) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "assembly/step_%02zu.png", step);
  return buf;
}

/// What to do at the step that closes cut @p k: the connectors, pins, labels and bare faces.
std::string step_text(const RunReport& r, size_t k, const std::map<int, int>& number_of_id) {
  const CutReport& cut = r.cuts[k];
  // A leaf thinner than the output voxel meshes empty and is not a part.
  auto number = [&](int id) {
    const auto it = number_of_id.find(id);
    return it == number_of_id.end() ? std::string("(a sliver, not printed)")
                                    : std::to_string(it->second);
  };
  std::ostringstream html;
  std::map<std::pair<std::string, std::string>, int> pegs;  // (male, female) numbers → count
  int dowels = 0;
  std::vector<std::pair<std::string, std::string>> tongues;  // (male, female) numbers
  for (const ConnectorReport& c : cut.connectors) {
    const std::string female = number(c.parts[0] == c.male_part ? c.parts[1] : c.parts[0]);
    if (c.type == "prism") {
      ++pegs[{number(c.male_part), female}];
    } else if (c.type == "tongue") {
      tongues.push_back({number(c.male_part), female});
    } else {
      ++dowels;
    }
  }
  html << "<ul>\n";
  for (const auto& [pair, n] : pegs)
    html << "<li>" << n << " peg" << (n == 1 ? "" : "s") << " on part " << pair.first
         << " go into the pockets of part " << pair.second << ".</li>\n";
  for (const auto& [male, female] : tongues)
    html << "<li>The tongue along the thin wall of part " << male
         << " goes into the groove of part " << female
         << ": glue in the groove, press the tongue home along its length.</li>\n";
  if (dowels > 0) {
    std::string pins;
    for (const PinReport& p : r.pins)
      if (p.cut == int(k))
        pins += (pins.empty() ? "" : ", ") + p.file.substr(p.file.rfind('/') + 1);
    html << "<li>Push " << dowels << " dowel pin" << (dowels == 1 ? "" : "s") << " ("
         << escaped(pins) << ") halfway into the holes of one side, then close the joint.</li>\n";
  }
  std::string labels;
  for (const PartReport& p : r.parts)
    for (const auto& [text, c] : p.labels)
      if (c == int(k)) labels += (labels.empty() ? "" : ", ") + ("<b>" + escaped(text) + "</b>");
  if (!labels.empty()) html << "<li>The faces to join are marked " << labels << ".</li>\n";
  for (const ComponentReport& g : cut.interfaces)
    if (g.connectors == 0)
      html << "<li>The " << format("%.0f", g.area_mm2) << " mm² contact of parts "
           << number(g.parts[0]) << " and " << number(g.parts[1]) << " has no connector ("
           << escaped(g.problem) << "): glue it.</li>\n";
  if (cut.connectors.empty() && cut.interfaces.empty())
    html << "<li>Glue the faces together.</li>\n";
  html << "</ul>\n";
  return html.str();
}

/// Up to four other partitions the search ranked next, each with the command that makes it.
std::string runner_ups_html(const RunReport& r) {
  std::ostringstream html;
  size_t shown = 0;
  for (const TreeTerms& t : r.runner_ups) shown += !t.thumbnail.empty();
  if (shown == 0) return "";
  html << "<h2>Other partitions</h2>\n<p>The search's next best, by total score (lower is "
          "better; this kit: "
       << format("%.3f", r.objective.total) << ", " << r.objective.parts
       << " parts). To print one instead, run its command.</p>\n<div class=\"runners\">\n";
  for (size_t k = 0; k < r.runner_ups.size(); ++k) {
    const TreeTerms& t = r.runner_ups[k];
    if (t.thumbnail.empty()) continue;
    html << "<div class=\"runner\"><img src=\"" << escaped(t.thumbnail) << "\" alt=\"runner-up "
         << k + 1 << "\"><br><b>" << t.parts << " parts</b> ("
         << (t.grid         ? "grid"
             : t.guillotine ? "guillotine"
                            : "beam")
         << "), total " << format("%.3f", t.total) << "<br>f_part " << format("%.3f", t.part)
         << ", f_util " << format("%.3f", t.util) << ", f_connector " << format("%.3g", t.connector)
         << ", f_fragility " << format("%.3g", t.fragility) << ", f_seam " << format("%.3f", t.seam)
         << ", f_symmetry " << format("%.3f", t.symmetry) << ", f_structure "
         << format("%.3f", t.structure) << "<br><code>" << escaped(t.command) << "</code></div>\n";
  }
  html << "</div>\n";
  return html.str();
}

const char* kStyle = R"(body{font-family:sans-serif;max-width:1000px;margin:2em auto;color:#222}
table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:4px 8px;text-align:left}
img{max-width:100%}.pics img{width:48%}.step{border-top:1px solid #ddd;margin-top:1.5em}
.step img{width:420px;float:right;margin-left:1em}.step:after{content:"";display:block;clear:both}
td img{width:120px}
#viewer{border:1px solid #ccc;border-radius:6px;padding:8px;margin-bottom:1.5em}
#viewer-canvas{width:100%;height:540px;display:block;touch-action:none;background:#f4f4f4}
#viewer .bar{display:flex;flex-wrap:wrap;gap:8px;align-items:center;margin-top:6px}
#viewer-step-text{min-height:2em}#viewer-info{color:#333}
.runners{display:flex;flex-wrap:wrap;gap:12px}.runner{width:230px;font-size:90%}
.runner img{width:230px}.runner code{font-size:80%;word-break:break-all})";

const char* kViewerHtml = R"(<div id="viewer">
<canvas id="viewer-canvas" aria-label="the parts in 3D: drag to turn, right-drag to pan, wheel or pinch to zoom, click a part"></canvas>
<div class="bar"><label>Explode <input id="viewer-explode" type="range" min="0" max="100" value="0"></label>
<button id="viewer-prev" type="button">&#9664; step</button><button id="viewer-next" type="button">step &#9654;</button>
<span id="viewer-step-label"></span>
<button id="viewer-up" type="button">Up</button><button id="viewer-reset" type="button">Reset view</button>
<label><input id="viewer-connectors" type="checkbox" checked> connectors</label></div>
<div id="viewer-step-text"></div><div id="viewer-info"></div>
</div>
<script src="viewer/three.min.js"></script><script src="viewer/OrbitControls.js"></script>
<script src="viewer/kit.js"></script><script src="viewer/viewer.js"></script>
)";

}  // namespace

std::vector<std::array<std::vector<size_t>, 2>> cut_sides(const RunReport& r) {
  std::map<int, int> parent;  // node id → parent node id
  for (const CutReport& c : r.cuts) {
    parent[c.negative_child] = c.parent;
    parent[c.positive_child] = c.parent;
  }
  std::vector<std::array<std::vector<size_t>, 2>> sides(r.cuts.size());
  for (size_t k = 0; k < r.cuts.size(); ++k)
    for (size_t p = 0; p < r.parts.size(); ++p)
      for (int node = r.parts[p].id;;) {
        if (node == r.cuts[k].negative_child) sides[k][0].push_back(p);
        if (node == r.cuts[k].positive_child) sides[k][1].push_back(p);
        const auto it = parent.find(node);
        if (it == parent.end()) break;
        node = it->second;
      }
  return sides;
}

std::vector<AssemblyStep> assembly_steps(const RunReport& r) {
  std::map<int, int> number_of_id;
  for (const PartReport& p : r.parts) number_of_id[p.id] = p.number;
  const auto sides = cut_sides(r);
  std::vector<AssemblyStep> steps;
  for (size_t step = 1; step <= r.cuts.size(); ++step) {
    const size_t k = r.cuts.size() - step;  // the last cut closes first
    steps.push_back({k, "join " + part_list(r, sides[k][0]) + " and " + part_list(r, sides[k][1]),
                     step_text(r, k, number_of_id)});
  }
  return steps;
}

void write_assembly_guide(const RunReport& r, const std::vector<vdbops::TriangleMesh>& assembled,
                          const std::vector<AssemblyStep>& assembly, const vdbops::Vec3& up,
                          bool viewer, const StagingFolder& out) {
  const auto sides = cut_sides(r);
  if (!r.cuts.empty()) out.make_dir("assembly");

  std::ostringstream steps;
  for (size_t step = 1; step <= assembly.size(); ++step) {
    const size_t k = assembly[step - 1].cut;
    const CutReport& cut = r.cuts[k];
    // The picture: the two sides pulled apart along the cut normal, in their part colours.
    std::vector<vdbops::TriangleMesh> meshes;
    RenderView view;
    view.width = view.height = 480;
    view.up = up;
    vdbops::Box3 box;
    for (const auto& side : sides[k])
      for (size_t p : side) box.add(vdbops::bounds(assembled[p]));
    const double gap = box.empty() ? 0 : 0.12 * box.diagonal();
    for (int s = 0; s < 2; ++s)
      for (size_t p : sides[k][s]) {
        vdbops::TriangleMesh m = assembled[p];
        for (auto& v : m.vertices) v += cut.normal * (s == 0 ? -gap : gap);
        meshes.push_back(std::move(m));
        view.colours.push_back(size_t(r.parts[p].number));
      }
    render_preview(meshes, out.path(step_image(step)), view);
    steps << "<div class=\"step\"><h3>Step " << step << ": " << assembly[step - 1].title
          << "</h3>\n<img src=\"" << step_image(step) << "\" alt=\"step " << step << "\">\n<p>Cut "
          << k << ", normal "
          << format("(%.2f, %.2f, %.2f)", cut.normal.x, cut.normal.y, cut.normal.z) << ", "
          << format("%.0f", cut.area_mm2) << " mm² of contact.</p>\n"
          << assembly[step - 1].html << "</div>\n";
  }

  const KitTotals t = kit_totals(r);
  std::ostringstream html;
  html << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>Assembly of "
       << escaped(r.input_path) << "</title>\n<style>" << kStyle << "</style></head><body>\n";
  html << "<h1>Assembly guide</h1>\n";
  if (viewer) html << kViewerHtml;
  html << "<p>" << escaped(r.input_path) << " cut into <b>" << r.parts.size() << " parts</b> for a "
       << format("%.0f × %.0f × %.0f mm", r.printer.x, r.printer.y, r.printer.z)
       << " printer, with " << r.connector_count << " " << escaped(r.connector_type) << " connector"
       << (r.connector_count == 1 ? "" : "s");
  if (!r.pins.empty()) html << " and " << r.pins.size() << " pins";
  if (!r.plates.empty()) html << ", on " << r.plates.size() << " build plates";
  html << ". About " << format("%.0f g", t.grams) << " (" << format("%.1f m", t.filament_m)
       << " of 1.75 mm " << escaped(r.material) << "), " << format("%.1f hours", t.hours)
       << " of printing.</p>\n";
  html << "<div class=\"pics\"><img src=\"preview.png\" alt=\"assembled\">"
          "<img src=\"exploded.png\" alt=\"exploded\"></div>\n";
  html << runner_ups_html(r);
  html << "<h2>Steps</h2>\n<p>Print every part (the files in <code>parts/</code>, or "
          "<code>parts.3mf</code>), clean the pockets, and dry-fit each joint before gluing. Every "
          "cut face carries a label <i>this-partner</i>: face <b>3-5</b> of part 3 meets face "
          "<b>5-3</b> of part 5.</p>\n"
       << steps.str();
  html << "<div class=\"step\"><h3>Step " << r.cuts.size() + 1
       << ": done</h3><p>The model is complete.</p></div>\n";

  html << "<h2>Parts</h2>\n<table><tr><th></th><th>file</th><th>print size (mm)</th>"
          "<th>grams</th><th>filament (m)</th><th>hours</th><th>labels</th></tr>\n";
  for (const PartReport& p : r.parts) {
    std::string labels;
    for (const auto& [text, cut] : p.labels) labels += (labels.empty() ? "" : " ") + text;
    html << "<tr><td><img src=\"" << escaped(p.thumbnail) << "\" alt=\"part " << p.number
         << "\"></td><td><a href=\"" << escaped(p.file) << "\">" << escaped(p.file)
         << "</a></td><td>"
         << format("%.0f × %.0f × %.0f", p.print_size.x, p.print_size.y, p.print_size.z)
         << "</td><td>" << format("%.1f", p.grams) << "</td><td>" << format("%.2f", p.filament_m)
         << "</td><td>" << format("%.1f", p.hours) << "</td><td>" << escaped(labels)
         << "</td></tr>\n";
  }
  for (const PinReport& p : r.pins)
    html << "<tr><td></td><td><a href=\"" << escaped(p.file) << "\">" << escaped(p.file)
         << "</a></td><td>" << format("pin ⌀%.1f × %.1f", 2 * p.radius_mm, p.length_mm)
         << "</td><td>" << format("%.1f", p.grams) << "</td><td>" << format("%.2f", p.filament_m)
         << "</td><td>" << format("%.1f", p.hours) << "</td><td></td></tr>\n";
  html << "</table>\n";
  if (!r.plates.empty()) {
    html << "<h2>Build plates</h2>\n<ul>\n";
    for (const PlateReport& p : r.plates) {
      html << "<li><a href=\"" << escaped(p.file) << "\">" << escaped(p.file) << "</a>: ";
      for (size_t i = 0; i < p.items.size(); ++i)
        html << (i ? ", " : "") << escaped(p.items[i].file.substr(p.items[i].file.rfind('/') + 1));
      html << "</li>\n";
    }
    html << "</ul>\n";
  }

  html << "<h2>Settings</h2>\n<table>\n";
  auto row = [&](const std::string& key, const std::string& value) {
    html << "<tr><th>" << escaped(key) << "</th><td>" << escaped(value) << "</td></tr>\n";
  };
  row("input", r.input_path + " (" + r.input_format + ")");
  row("printer", format("%g × %g × %g mm", r.printer.x, r.printer.y, r.printer.z));
  row("units, scale", r.units + ", " + format("%g", r.scale));
  row("voxel size", format("%.3g mm (search grid %.3g mm)", r.voxel_size, r.search_voxel_size));
  row("beam width", std::to_string(r.beam_width));
  row("material", r.material);
  row("connectors",
      r.connector_type + format(", size %.2f mm, clearance %.2f mm, depth %.1f × size",
                                r.connector_radius_mm, r.connector_clearance_mm,
                                r.connector_depth_ratio));
  row("structure (FEM)", r.structure.ran ? format("up (%.2f, %.2f, %.2f)", r.structure.up.x,
                                                  r.structure.up.y, r.structure.up.z)
                                         : std::string("off"));
  row("version", "chopper-vdb " + r.version);
  html << "</table>\n<p>Full details: <a "
          "href=\"report.json\">report.json</a>.</p>\n</body></html>\n";

  std::ofstream file(out.path("assembly.html"));
  file << html.str();
  if (!file) throw std::runtime_error(out.path("assembly.html") + ": write failed");
}

}  // namespace chopper
