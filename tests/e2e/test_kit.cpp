// End-to-end: the finished kit (assembly page in a real browser, build plates, user guidance,
// fixed cuts, part limits, config files) through the real chopper-vdb executable.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>

#include "src/input/mesh_reader.h"
#include "src/kit/mesh_writer.h"
#include "src/kit/write_3mf.h"
#include "test_common.h"
#include "vdb_ops/closest_point.h"
#include "vdb_ops/winding_number.h"

namespace fs = std::filesystem;

namespace {

nlohmann::json read_json(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

/// The 170 × 50 × 50 mm bar every test here cuts for a 100 mm printer: one cut, at 70..100 mm.
std::string bar(const test::TempDir& dir) {
  const std::string path = dir / "bar.stl";
  if (!fs::exists(path)) chopper::write_stl(path, test::box_mesh({0, 0, 0}, {170, 50, 50}));
  return path;
}

struct Chopped {
  test::CommandResult run;
  nlohmann::json report;
};

Chopped chop(const test::TempDir& dir, const std::string& out, const std::string& options) {
  Chopped c;
  c.run = test::run_chopper(bar(dir) + " -p 100x100x100 -q -o " + (dir / out) + " " + options);
  if (c.run.exit_code == 0) c.report = read_json(dir / (out + "/report.json"));
  return c;
}

/// Distance from @p p to the cut's plane.
double plane_distance(const nlohmann::json& cut, const vdbops::Vec3& p) {
  const auto& n = cut["normal"];
  return std::abs(n[0].get<double>() * p.x + n[1].get<double>() * p.y + n[2].get<double>() * p.z -
                  cut["offset_mm"].get<double>());
}

/// Headless Chromium as the tests run it: software WebGL (SwiftShader), its own profile, and no
/// network at all (every host name fails to resolve, every proxy connection is refused), so a
/// page that reached outside its folder would show it.
std::string chromium_command(const test::TempDir& dir) {
  return "timeout 120 /usr/bin/chromium --headless --no-sandbox --use-angle=swiftshader "
         "--enable-unsafe-swiftshader --disable-background-networking --disable-component-update "
         "--disable-sync --no-first-run --host-resolver-rules='MAP * ~NOTFOUND' "
         "--proxy-server=127.0.0.1:9 --user-data-dir=" +
         (dir / "profile") + " ";
}

}  // namespace

TEST_CASE("kit: assembly.html loads in headless Chromium, every image there and not blank",
          "[e2e][browser]") {
  test::TempDir dir;
  const Chopped c = chop(dir, "o", "--connector dowel --pack");
  INFO(c.run.output);
  REQUIRE(c.run.exit_code == 0);
  const std::string page = dir / "o/assembly.html";
  REQUIRE(fs::exists(page));
  REQUIRE(fs::exists("/usr/bin/chromium"));  // tools/install-deps.sh installs it
  const std::string chromium = chromium_command(dir);

  // The page alone: any console line from it (its viewer logs nothing) is an error.
  const auto log = test::run_command(chromium +
                                     "--enable-logging=stderr --v=0 --virtual-time-budget=5000 "
                                     "--dump-dom file://" +
                                     page);
  REQUIRE(log.exit_code == 0);
  CHECK_THAT(log.output, Catch::Contains("Assembly guide"));
  CHECK_THAT(log.output, !Catch::Contains("CONSOLE"));
  CHECK_THAT(log.output, !Catch::Contains("data-viewer-error"));

  // A harness frames it and checks every <img>: loaded, and more than a background gradient.
  std::ofstream(dir / "harness.html") << R"(<!DOCTYPE html><html><body>
<iframe id="f" src="file://)" << page << R"("></iframe><pre id="out">pending</pre><script>
document.getElementById('f').onload = function () {
  var d = this.contentDocument, lines = [];
  for (var i = 0; i < d.images.length; ++i) {
    var im = d.images[i], state = 'BROKEN';
    if (im.complete && im.naturalWidth > 0) {
      var c = document.createElement('canvas');
      c.width = im.naturalWidth; c.height = im.naturalHeight;
      var g = c.getContext('2d'); g.drawImage(im, 0, 0);
      var px = g.getImageData(0, 0, c.width, c.height).data, lo = 255, hi = 0;
      for (var k = 0; k < px.length; k += 4) { lo = Math.min(lo, px[k]); hi = Math.max(hi, px[k]); }
      state = hi - lo > 80 ? 'OK' : 'BLANK';
    }
    lines.push(state + ' ' + im.getAttribute('src'));
  }
  document.getElementById('out').textContent = 'IMAGES ' + d.images.length + '\n' + lines.join('\n') + '\nEND';
};
</script></body></html>)";
  const auto dom = test::run_command(chromium +
                                     "--allow-file-access-from-files "
                                     "--virtual-time-budget=10000 --dump-dom file://" +
                                     (dir / "harness.html"));
  REQUIRE(dom.exit_code == 0);
  INFO(dom.output);
  const std::smatch m = [&] {
    std::smatch s;
    std::regex_search(dom.output, s, std::regex("IMAGES (\\d+)\\n([^]*?)\\nEND"));
    return s;
  }();
  REQUIRE(m.size() == 3);
  const size_t parts = c.report["parts"].size(), steps = c.report["tree"]["cuts"].size();
  size_t runner_ups = 0;  // the other partitions shown, each with its picture
  for (const auto& r : c.report["search"]["runner_ups"]) runner_ups += !r["thumbnail"].is_null();
  CHECK(runner_ups >= 1);
  // preview, exploded, thumbnails, runner-ups, steps
  CHECK(std::stoul(m[1]) == 2 + parts + runner_ups + steps);
  const std::string lines = m[2];
  CHECK_THAT(lines, !Catch::Contains("BROKEN") && !Catch::Contains("BLANK"));
  CHECK_THAT(lines,
             Catch::Contains("OK assembly/step_01.png") && Catch::Contains("OK preview.png"));
  // The step names the pins it needs.
  CHECK_THAT(test::file_bytes(page), Catch::Contains("dowel pin") && Catch::Contains("pin_00.stl"));
}

TEST_CASE("kit: --pack puts parts and pins on plates, apart and inside the bed", "[e2e]") {
  test::TempDir dir;
  const Chopped c = chop(dir, "o", "--connector dowel --pack --plate-spacing 4");
  INFO(c.run.output);
  REQUIRE(c.run.exit_code == 0);
  const auto& plates = c.report["plates"]["plates"];
  REQUIRE(plates.size() >= 1);
  CHECK(c.report["totals"]["plates"] == plates.size());
  std::map<std::string, vdbops::Vec3> size;  // print footprint of every file
  for (const auto& p : c.report["parts"])
    size[p["file"]] = {p["print_size_mm"][0].get<double>(), p["print_size_mm"][1].get<double>(), 0};
  for (const auto& p : c.report["connectors"]["pins"])
    size[p["file"]] =
        vdbops::bounds(chopper::read_mesh(dir / ("o/" + p["file"].get<std::string>())).mesh).size();
  size_t items = 0;
  for (const auto& plate : plates) {
    const auto objects = chopper::read_3mf_objects(dir / ("o/" + plate["file"].get<std::string>()));
    REQUIRE(objects.size() == plate["items"].size());
    std::vector<vdbops::Box3> boxes;
    for (const auto& item : plate["items"]) {
      vdbops::Vec3 s = size.at(item["file"]);
      if (item["turned"].get<bool>()) std::swap(s.x, s.y);
      vdbops::Box3 b;
      b.add(vdbops::Vec3(item["x_mm"].get<double>(), item["y_mm"].get<double>(), 0));
      b.add(b.lo + vdbops::Vec3(s.x, s.y, 0));
      CHECK(b.hi.x <= 100 + 1e-6);
      CHECK(b.hi.y <= 100 + 1e-6);
      for (const auto& o : boxes)
        CHECK((b.lo.x >= o.hi.x + 4 - 1e-6 || o.lo.x >= b.hi.x + 4 - 1e-6 ||
               b.lo.y >= o.hi.y + 4 - 1e-6 || o.lo.y >= b.hi.y + 4 - 1e-6));
      boxes.push_back(b);
      ++items;
    }
  }
  CHECK(items == c.report["parts"].size() + c.report["connectors"]["pins"].size());
  // Two 85 × 50 bar halves share a 100 mm bed (50 + 4 + 50 > 100, so not side by side; the pins
  // fill the rest): fewer plates than files.
  CHECK(plates.size() < items);
}

TEST_CASE("kit: --avoid and --paint move the seam out of a region, --prefer into one", "[e2e]") {
  test::TempDir dir;
  const Chopped plain = chop(dir, "plain", "");
  REQUIRE(plain.run.exit_code == 0);
  REQUIRE(plain.report["tree"]["cuts"].size() == 1);
  // Unguided, the seam runs through (85, 0, 25) on the bar's front face.
  const vdbops::Vec3 spot(85, 0, 25);
  REQUIRE(plane_distance(plain.report["tree"]["cuts"][0], spot) < 10);

  const Chopped avoid = chop(dir, "avoid", "--avoid sphere:85,0,25,10");
  INFO(avoid.run.output);
  REQUIRE(avoid.run.exit_code == 0);
  CHECK(avoid.report["guidance"]["avoided_samples"].get<int>() > 0);
  for (const auto& cut : avoid.report["tree"]["cuts"]) CHECK(plane_distance(cut, spot) > 10);
  CHECK(avoid.report["warnings"].empty());

  // A region off the model: the run goes on and says so, in the report even when quiet.
  const Chopped nowhere = chop(dir, "nowhere", "--avoid sphere:500,500,500,5");
  REQUIRE(nowhere.run.exit_code == 0);
  CHECK(nowhere.run.output.empty());
  REQUIRE(nowhere.report["warnings"].size() == 1);
  CHECK(nowhere.report["warnings"][0] == "--avoid regions touch no surface of the model");

  // The same region painted red on a PLY patch of the front face.
  std::ofstream(dir / "paint.ply") << "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\n"
                                      "property float y\nproperty float z\nproperty uchar red\n"
                                      "property uchar green\nproperty uchar blue\nelement face 2\n"
                                      "property list uchar int vertex_indices\nend_header\n"
                                      "78 0 18 255 0 0\n92 0 18 255 0 0\n92 0 32 255 0 0\n"
                                      "78 0 32 255 0 0\n3 0 1 2\n3 0 2 3\n";
  const Chopped painted = chop(dir, "painted", "--paint " + (dir / "paint.ply"));
  INFO(painted.run.output);
  REQUIRE(painted.run.exit_code == 0);
  CHECK(painted.report["guidance"]["avoided_samples"].get<int>() > 0);
  for (const auto& cut : painted.report["tree"]["cuts"]) CHECK(plane_distance(cut, spot) > 7);

  // A band round the bar at x = 70..76 where the user wants the seam.
  const Chopped prefer = chop(dir, "prefer", "--prefer box:70,-1,-1,76,51,51");
  REQUIRE(prefer.run.exit_code == 0);
  REQUIRE(prefer.report["tree"]["cuts"].size() == 1);
  const double x = prefer.report["tree"]["cuts"][0]["offset_mm"].get<double>();
  CHECK(prefer.report["tree"]["cuts"][0]["normal"][0].get<double>() == Approx(1));
  CHECK(x > 70);
  CHECK(x < 76);

  // Regions from a file, and malformed ones.
  std::ofstream(dir / "regions.txt") << "# where the seam must not go\nsphere:85,0,25,10\n\n";
  const Chopped from_file = chop(dir, "file", "--avoid " + (dir / "regions.txt"));
  REQUIRE(from_file.run.exit_code == 0);
  CHECK(from_file.report["tree"]["cuts"] == avoid.report["tree"]["cuts"]);
  for (const std::string& bad : std::vector<std::string>{
           "--avoid sphere:1,2,3", "--avoid box:0,0,0,1,1,x", "--prefer sphere:0,0,0,-1",
           "--avoid " + (dir / "none.txt"), "--paint " + bar(dir)}) {
    const Chopped b = chop(dir, "bad", bad);
    INFO(bad << ": " << b.run.output);
    CHECK(b.run.exit_code == 2);
    CHECK(std::count(b.run.output.begin(), b.run.output.end(), '\n') == 1);
    CHECK_FALSE(fs::exists(dir / "bad"));
  }
}

TEST_CASE("kit: --cut fixes planes the search continues from, --max-parts limits", "[e2e]") {
  test::TempDir dir;
  const Chopped fixed = chop(dir, "fixed", "--cut 2,0,0,120");  // x = 60, normal unnormalised
  INFO(fixed.run.output);
  REQUIRE(fixed.run.exit_code == 0);
  const auto& cuts = fixed.report["tree"]["cuts"];
  REQUIRE(cuts.size() == 2);  // 60 + 110: the right piece needs a second cut
  CHECK(cuts[0]["fixed"] == true);
  CHECK(cuts[0]["offset_mm"].get<double>() == Approx(60));
  CHECK(cuts[1]["fixed"] == false);
  CHECK(fixed.report["guidance"]["fixed_cuts"] == 1);
  for (const auto& p : fixed.report["parts"]) CHECK(p["fits_printer"] == true);
  // Parts rebuilt at their own voxel (the model grid at 0.425 mm, part 1 at 0.33 mm): the pegs
  // standing beyond x = 60, where that grid does not reach, were once flattened onto the face
  // (non-manifold part, internal error).
  const Chopped rebuilt = chop(dir, "rebuilt", "--cut 2,0,0,120 --voxel-size 0.33");
  INFO(rebuilt.run.output);
  REQUIRE(rebuilt.run.exit_code == 0);
  CHECK(rebuilt.report["level_set"]["part_grids"] == "per part, from the triangles");
  CHECK(rebuilt.report["connectors"]["type"] == "prism");
  CHECK(rebuilt.report["connectors"]["pegs_volume_mm3"].get<double>() > 0);

  const Chopped miss = chop(dir, "miss", "--cut 1,0,0,500");
  CHECK(miss.run.exit_code == 2);
  CHECK_THAT(miss.run.output, Catch::Contains("does not cross"));

  const Chopped two = chop(dir, "two", "--max-parts 2");
  CHECK(two.run.exit_code == 0);
  const Chopped one = chop(dir, "one", "--max-parts 1");
  CHECK(one.run.exit_code == 2);
  CHECK_THAT(one.run.output, Catch::Contains("no partition into at most 1 part found"));
  CHECK_FALSE(fs::exists(dir / "one"));
  // With a fixed cut along the bar both halves need cutting again: four parts at least.
  const Chopped three = chop(dir, "three", "--cut 0,0,1,25 --max-parts 3");
  CHECK(three.run.exit_code == 2);
  // The volume bound answers before any search: 425 cm³ cannot go in one 64 cm³ printer.
  const auto tiny = test::run_chopper(bar(dir) + " -p 40x40x40 -q --max-parts 5 -o " + (dir / "t"));
  CHECK(tiny.exit_code == 2);
  CHECK_THAT(tiny.output, Catch::Contains("fills 7 printer volumes"));
}

TEST_CASE("kit: --config gives options, the command line wins, --print-config round-trips",
          "[e2e]") {
  test::TempDir dir;
  std::ofstream(dir / "a.ini") << "# test settings\nprinter = 100x100x100\nlabels = none\n"
                                  "connector = dowel\navoid = sphere:85,0,25,10\n";
  const auto r = test::run_chopper(bar(dir) + " --config " + (dir / "a.ini") + " -q -o " +
                                   (dir / "o") + " --connector prism");
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const auto report = read_json(dir / "o/report.json");
  CHECK(report["connectors"]["type"] == "prism");  // the command line wins
  CHECK(report["guidance"]["avoid_regions"] == 1);
  for (const auto& p : report["parts"]) CHECK(p["labels"].empty());  // labels = none

  const auto printed =
      test::run_chopper(bar(dir) + " --config " + (dir / "a.ini") + " --print-config");
  REQUIRE(printed.exit_code == 0);
  CHECK_THAT(printed.output, Catch::Contains("printer = 100x100x100") &&
                                 Catch::Contains("avoid = sphere:85,0,25,10") &&
                                 Catch::Contains("beam-width = 4"));
  std::ofstream(dir / "b.ini") << printed.output;
  const auto again =
      test::run_chopper(bar(dir) + " --config " + (dir / "b.ini") + " -o " + (dir / "o2"));
  INFO(again.output);
  REQUIRE(again.exit_code == 0);
  // The same cuts (the avoid region came through); the connector type is the config's own.
  const auto a = report, b = read_json(dir / "o2/report.json");
  REQUIRE(a["tree"]["cuts"].size() == b["tree"]["cuts"].size());
  for (size_t k = 0; k < a["tree"]["cuts"].size(); ++k) {
    CHECK(a["tree"]["cuts"][k]["normal"] == b["tree"]["cuts"][k]["normal"]);
    CHECK(a["tree"]["cuts"][k]["offset_mm"] == b["tree"]["cuts"][k]["offset_mm"]);
  }
  CHECK(a["connectors"]["type"] == "prism");
  CHECK(b["connectors"]["type"] == "dowel");  // as the config said

  std::ofstream(dir / "bad.ini") << "printer = 100x100x100\nno-such-option = 3\n";
  const auto bad =
      test::run_chopper(bar(dir) + " --config " + (dir / "bad.ini") + " -o " + (dir / "x"));
  CHECK(bad.exit_code == 2);
  CHECK_THAT(bad.output, Catch::Contains("bad.ini") && Catch::Contains("no-such-option"));
  // fuzz_config and fuzz_options: Boost's error formatting looped forever on an option named
  // with one of its own placeholders; such text is refused up front.
  std::ofstream(dir / "loop.ini") << "clearan%original_token% = 1\n";
  const auto loop =
      test::run_chopper(bar(dir) + " --config " + (dir / "loop.ini") + " -o " + (dir / "x"));
  CHECK(loop.exit_code == 2);
  CHECK_THAT(loop.output, Catch::Contains("loop.ini contains '%original_token%'"));
  const auto loop2 = test::run_chopper(bar(dir) + " '--w-%option%' 1 -o " + (dir / "x"));
  CHECK(loop2.exit_code == 2);
  CHECK_THAT(loop2.output, Catch::Contains("argument 2 contains '%option%'"));
  // fuzz_config, second campaign: a malformed line holding %invalid_line% looped the same way.
  std::ofstream(dir / "loop3.ini") << "x]'%invalid_line%'\n";
  const auto loop3 =
      test::run_chopper(bar(dir) + " --config " + (dir / "loop3.ini") + " -o " + (dir / "x"));
  CHECK(loop3.exit_code == 2);
  CHECK_THAT(loop3.output, Catch::Contains("loop3.ini contains '%invalid_line%'"));
  const auto missing =
      test::run_chopper(bar(dir) + " --config " + (dir / "nope.ini") + " -o " + (dir / "x"));
  CHECK(missing.exit_code == 2);
  CHECK_THAT(missing.output, Catch::Contains("nope.ini: cannot open"));
}

TEST_CASE("kit: --hollow makes closed shells, solid at the cuts and around every connector",
          "[e2e]") {
  test::TempDir dir;
  const Chopped c = chop(dir, "o", "--hollow 3");
  INFO(c.run.output);
  REQUIRE(c.run.exit_code == 0);
  const auto& r = c.report;
  REQUIRE(r["hollow"]["wall_mm"] == 3.0);
  const double model = 170.0 * 50 * 50;
  CHECK(r["hollow"]["removed_mm3"].get<double>() > 0.4 * model);
  // Every part is closed (the run checks it) and what it lost is what the report says.
  double kept = 0, removed = 0;
  std::map<int, vdbops::TriangleMesh> assembled;  // by part id
  for (const auto& p : r["parts"]) {
    CHECK(p["closed_manifold"] == true);
    kept += p["volume_mm3"].get<double>();
    removed += p["hollowed_mm3"].get<double>();
    assembled[p["id"]] =
        chopper::read_mesh(dir / ("o/" + p["assembled_file"].get<std::string>())).mesh;
    CHECK(vdbops::analyze_topology(assembled[p["id"]]).shells >= 2);  // outside and cavity
  }
  const auto& conn = r["connectors"];
  CHECK(kept + removed == Approx(model + conn["pegs_volume_mm3"].get<double>() -
                                 conn["pockets_volume_mm3"].get<double>())
                              .epsilon(0.02));
  // Around each connector, in its pocket's wall on both sides of the cut, the parts are solid.
  size_t checked = 0;
  for (const auto& cut : r["tree"]["cuts"])
    for (const auto& k : cut["connectors"]) {
      const vdbops::Vec3 at(k["position_mm"][0], k["position_mm"][1], k["position_mm"][2]);
      const vdbops::Vec3 axis(k["axis"][0], k["axis"][1], k["axis"][2]);
      const vdbops::Vec3 u = vdbops::normalized(vdbops::cross(axis, {0.3, 0.5, 0.8}));
      const vdbops::Vec3 v = vdbops::cross(axis, u);
      const double ring =
          k["radius_mm"].get<double>() + 1.3 * k["clearance_mm"].get<double>() + 0.6;
      for (int side = 0; side < 2; ++side) {
        const vdbops::WindingNumber w(assembled.at(k["parts"][side].get<int>()));
        // At the pocket's depth: past the cap under the face, solid only by the kept cylinder.
        const double depth = k["depth_mm"].get<double>() * (side == 0 ? -1 : 1);
        for (int a = 0; a < 5; ++a) {
          const double t = 2 * M_PI * a / 5 + 0.3;
          const vdbops::Vec3 p = at + axis * depth + (u * std::cos(t) + v * std::sin(t)) * ring;
          CHECK(std::abs(w(p)) > 0.5);
          ++checked;
        }
      }
    }
  CHECK(checked >= 10);
}

TEST_CASE("kit: batch runs a list or a folder, one folder each, failures reported and passed",
          "[e2e]") {
  test::TempDir dir;
  fs::create_directories(dir / "in");
  chopper::write_stl(dir / "in/bar.stl", test::box_mesh({0, 0, 0}, {170, 50, 50}));
  chopper::write_stl(dir / "in/cube.stl", test::box_mesh({0, 0, 0}, {40, 40, 40}));
  std::ofstream(dir / "bad.stl") << "solid nothing here\n";
  std::ofstream(dir / "list.txt") << "in/bar.stl\n# a comment\n\nin/cube.stl\nbad.stl\n";
  const auto r = test::run_chopper("batch " + (dir / "list.txt") +
                                   " -p 100x100x100 -q --labels none -o " + (dir / "out"));
  INFO(r.output);
  CHECK(r.exit_code == 2);  // bad.stl's: bad input
  CHECK(read_json(dir / "out/bar/report.json")["parts"].size() == 2);
  CHECK(read_json(dir / "out/cube/report.json")["parts"].size() == 1);
  CHECK_FALSE(fs::exists(dir / "out/bad"));
  CHECK_THAT(r.output, Catch::Contains("2 of 3 models done, 1 failed"));
  std::ifstream tsv(dir / "out/batch_summary.tsv");
  std::vector<std::string> rows;
  for (std::string line; std::getline(tsv, line);) rows.push_back(line);
  REQUIRE(rows.size() == 4);
  CHECK_THAT(rows[1], Catch::Contains("bar.stl") && Catch::Contains("\t0\t2\t"));
  CHECK_THAT(rows[3], Catch::Contains("\t2\t0\t") && Catch::Contains("bad.stl:"));
  // A folder: every model in it.
  const auto f = test::run_chopper("batch " + (dir / "in") +
                                   " -p 100x100x100 -q --labels none -o " + (dir / "out2"));
  CHECK(f.exit_code == 0);
  CHECK(fs::exists(dir / "out2/bar/report.json"));
  CHECK(fs::exists(dir / "out2/cube/report.json"));
  std::ofstream(dir / "empty.txt") << "# nothing\n";
  const auto e =
      test::run_chopper("batch " + (dir / "empty.txt") + " -p 100x100x100 -o " + (dir / "out3"));
  CHECK(e.exit_code == 2);
  CHECK_THAT(e.output, Catch::Contains("empty.txt: names no model"));
}

TEST_CASE("kit: a sculpture five times the printer: closed parts that fit, each on its own grid",
          "[e2e]") {
  test::TempDir dir;
  // The 328 mm sample on a 60 mm printer (36 printer boxes: Θ in the model's frame), coarse
  // settings to stay within the CI budget; the model grid is at 328/400 = 0.82 mm, every part
  // is rebuilt from the triangles at 0.6 mm.
  const std::string sample = std::string(CHOPPER_SOURCE_DIR) + "/samples/sculpture.stl";
  const auto r = test::run_chopper(sample + " -p 60x60x60 -q -o " + (dir / "o") +
                                   " --beam-width 1 --plane-spacing 8 --voxel-size 0.6");
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const auto report = read_json(dir / "o/report.json");
  CHECK(report["level_set"]["part_grids"] == "per part, from the triangles");
  CHECK(report["search"]["theta_frame"] == "model");
  const auto& parts = report["parts"];
  const size_t cells = report["search"]["occupied_grid_cells"];
  INFO(parts.size() << " parts, " << cells << " occupied printer cells");
  CHECK(parts.size() >= 15);
  CHECK(parts.size() <= cells + cells / 2);
  // The search part by part runs here (36 printer boxes) and beats the grid partition, which
  // stays a candidate: fewer parts, and no worse seams than the grid's when it is chosen.
  const auto& search = report["search"];
  REQUIRE(search["independent"].is_object());
  const int grid = search["grid_parts"];
  INFO("independent " << search["independent"]["parts"] << ", grid " << grid << ", chosen "
                      << search["chosen"]);
  CHECK(search["independent"]["parts"].get<int>() < grid);
  CHECK(int(parts.size()) < grid);
  CHECK(search["chosen"] != "grid");
  CHECK(search["objective"]["f_seam"].get<double>() <=
        search["grid_objective"]["f_seam"].get<double>());
  double total = 0;
  for (const auto& p : parts) {
    CHECK(p["fits_printer"] == true);
    CHECK(p["voxel_size_mm"].get<double>() <= 0.6 + 1e-9);
    const auto mesh = chopper::read_mesh(dir / ("o/" + p["file"].get<std::string>())).mesh;
    const auto topo = vdbops::analyze_topology(mesh);
    CHECK(topo.closed_manifold_oriented());
    const vdbops::Box3 b = vdbops::bounds(mesh);
    CHECK(b.hi.x <= 60 + 1e-3);
    CHECK(b.hi.y <= 60 + 1e-3);
    CHECK(b.hi.z <= 60 + 1e-3);
    total += topo.signed_volume;
  }
  // Volume: the rebuilt parts add up to the model-wide measure, connectors accounted.
  const auto& conn = report["connectors"];
  CHECK(total ==
        Approx(report["level_set"]["volume_mm3"].get<double>() +
               conn["pegs_volume_mm3"].get<double>() - conn["pockets_volume_mm3"].get<double>())
            .epsilon(0.01));
}

TEST_CASE("kit: pieces further apart than the printer's diagonal are searched apart", "[e2e]") {
  // Three L-bars 76 mm apart on a 40 mm printer (diagonal 69 mm): no part can hold pieces of
  // two, so the part-by-part search cuts the gaps through empty space first and searches each
  // bar on its own. The empty cuts are no interfaces: no connector, no bare interface.
  test::TempDir dir;
  vdbops::TriangleMesh m;
  for (double y : {0.0, 100.0, 200.0}) {
    vdbops::append(m, test::box_mesh({0, y, 0}, {120, y + 24, 24}));
    vdbops::append(m, test::box_mesh({0, y, 24}, {24, y + 24, 90}));
  }
  chopper::write_stl(dir / "bars.stl", m);
  const auto r = test::run_chopper((dir / "bars.stl") + " -p 40x40x40 -q -o " + (dir / "o") +
                                   " --beam-width 1 --plane-spacing 8 --voxel-size 0.8");
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const auto report = read_json(dir / "o/report.json");
  const auto& ind = report["search"]["independent"];
  REQUIRE(ind.is_object());
  CHECK(ind["islands"] == 3);
  CHECK(ind["parts"].get<int>() <= report["search"]["grid_parts"].get<int>());
  CHECK(report["search"]["candidates"].get<double>() > 0);  // the sub-searches' counts
  CHECK(report["connectors"]["interfaces_without_connector"] == 0);
  CHECK(report["connectors"]["count"].get<int>() > 0);
  for (const auto& p : report["parts"]) {
    const auto mesh = chopper::read_mesh(dir / ("o/" + p["file"].get<std::string>())).mesh;
    CHECK(vdbops::analyze_topology(mesh).closed_manifold_oriented());
    CHECK(p["fits_printer"] == true);
  }
}

TEST_CASE("kit: the 3D viewer draws every part, plays every step and explodes, offline",
          "[e2e][browser]") {
  test::TempDir dir;
  const Chopped c = chop(dir, "o", "");
  INFO(c.run.output);
  REQUIRE(c.run.exit_code == 0);
  REQUIRE(c.report["view"]["viewer"].is_object());  // tools/install-deps.sh installs libjs-three
  for (const char* f : {"three.min.js", "OrbitControls.js", "kit.js", "viewer.js"})
    CHECK(fs::exists(dir / (std::string("o/viewer/") + f)));
  const std::string page = dir / "o/assembly.html";
  // A harness frames the page, reads the canvas, moves the explode slider as a user would (its
  // input event), and reads the canvas again.
  std::ofstream(dir / "harness.html") << R"(<!DOCTYPE html><html><body>
<iframe id="f" src="file://)" << page << R"(" width="1000" height="800"></iframe>
<pre id="out">pending</pre><script>
function stats(c) {
  var t = document.createElement('canvas'); t.width = c.width; t.height = c.height;
  var g = t.getContext('2d'); g.drawImage(c, 0, 0);
  var px = g.getImageData(0, 0, t.width, t.height).data, drawn = 0, hash = 0;
  for (var i = 0; i < px.length; i += 4) {
    if (Math.abs(px[i] - 244) + Math.abs(px[i + 1] - 244) + Math.abs(px[i + 2] - 244) > 30) ++drawn;
    hash = (hash * 31 + px[i] + 7 * px[i + 1] + 13 * px[i + 2]) % 1000000007;
  }
  return {drawn: drawn / (t.width * t.height), hash: hash};
}
document.getElementById('f').onload = function () {
  var d = this.contentDocument;
  setTimeout(function () {
    var c = d.getElementById('viewer-canvas'), a = stats(c), s = d.getElementById('viewer-explode');
    s.value = 100; s.dispatchEvent(new Event('input'));
    setTimeout(function () {
      var b = stats(c);
      document.getElementById('out').textContent = 'VIEWER parts=' +
        c.getAttribute('data-viewer-parts') + ' steps=' + c.getAttribute('data-viewer-steps') +
        ' drawn=' + a.drawn.toFixed(4) + ' drawn_exploded=' + b.drawn.toFixed(4) +
        ' changed=' + (a.hash !== b.hash) + ' error=' +
        (d.body.getAttribute('data-viewer-error') || 'none') + ' END';
    }, 1500);
  }, 2500);
};
</script></body></html>)";
  const auto dom = test::run_command(chromium_command(dir) +
                                     "--allow-file-access-from-files --window-size=1100,1000 "
                                     "--virtual-time-budget=15000 --dump-dom file://" +
                                     (dir / "harness.html"));
  REQUIRE(dom.exit_code == 0);
  std::smatch m;
  REQUIRE(std::regex_search(dom.output, m,
                            std::regex("VIEWER parts=(\\d+) steps=(\\d+) drawn=([0-9.]+) "
                                       "drawn_exploded=([0-9.]+) changed=(\\w+) error=(.*?) END")));
  INFO(m[0]);
  CHECK(std::stoul(m[1]) == c.report["parts"].size());
  CHECK(std::stoul(m[2]) == c.report["tree"]["cuts"].size());
  CHECK(std::stod(m[3]) > 0.02);  // the model covers a good part of the canvas
  CHECK(std::stod(m[4]) > 0.02);
  CHECK(m[5] == "true");  // the slider moved the parts
  CHECK(m[6] == "none");
}

TEST_CASE("kit: a runner-up's command line makes that partition", "[e2e]") {
  test::TempDir dir;
  const Chopped c = chop(dir, "o", "--connector none --labels none");
  INFO(c.run.output);
  REQUIRE(c.run.exit_code == 0);
  const auto& runners = c.report["search"]["runner_ups"];
  REQUIRE(!runners.empty());
  const auto& r = runners[0];
  std::string command = r["command"].get<std::string>();
  INFO(command);
  // The command names its own output folder; run it with ours, from the program we test.
  command = command.substr(std::string("chopper-vdb").size(),
                           command.rfind(" -o ") - std::string("chopper-vdb").size());
  CHECK_THAT(command, Catch::Contains("--cut"));
  const auto rerun = test::run_chopper(command + " -q -o " + (dir / "again"));
  INFO(rerun.output);
  REQUIRE(rerun.exit_code == 0);
  const nlohmann::json again = read_json(dir / "again/report.json");
  CHECK(again["search"]["objective"]["parts"] == r["parts"]);
  CHECK(again["search"]["objective"]["total"].get<double>() ==
        Approx(r["total"].get<double>()).epsilon(1e-6));
  CHECK(again["tree"]["cuts"].size() == r["cuts"].size());
}

TEST_CASE("kit: a sharp-edged bar comes out with its edges and corners, in smaller files",
          "[e2e]") {
  test::TempDir dir;
  // A bar of three printer lengths, off the voxel lattice.
  const vdbops::Vec3 lo(0.37, 0.21, 0.13), hi(230.37, 40.21, 40.13);
  chopper::write_stl(dir / "l.stl", test::box_mesh(lo, hi));
  auto run = [&](const std::string& out, const std::string& extra) {
    const auto r =
        test::run_chopper((dir / "l.stl") + " --printer 100x100x100 -q -o " + (dir / out) + extra);
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
    std::ifstream in(dir / (out + "/report.json"));
    return nlohmann::json::parse(in);
  };
  const nlohmann::json snapped = run("snap", ""), meshed = run("meshed", " --surface-tolerance 0");
  // Points along the input's 12 edges, clear of the cut planes by a voxel and a millimetre;
  // those within 1 mm of a corner apart (the corners themselves are exact, the last few
  // tenths of a millimetre of the edges into them not always).
  std::vector<vdbops::Vec3> edge, corner;
  auto along = [&](vdbops::Vec3 a, vdbops::Vec3 b) {
    for (double t = 0; t <= 1; t += 0.002) {
      const vdbops::Vec3 p = a + (b - a) * t;
      (std::min(vdbops::norm(p - a), vdbops::norm(p - b)) < 1.0 ? corner : edge).push_back(p);
    }
  };
  for (double y : {lo.y, hi.y})
    for (double z : {lo.z, hi.z}) along({lo.x, y, z}, {hi.x, y, z});
  for (double x : {lo.x, hi.x})
    for (double z : {lo.z, hi.z}) along({x, lo.y, z}, {x, hi.y, z});
  for (double x : {lo.x, hi.x})
    for (double y : {lo.y, hi.y}) along({x, y, lo.z}, {x, y, hi.z});
  auto worst = [&](const nlohmann::json& report, const std::string& out, size_t& bytes,
                   double& at_corners) {
    vdbops::TriangleMesh parts;
    bytes = 0;
    for (const auto& p : report["parts"]) {
      const auto mesh =
          chopper::read_mesh(dir / (out + "/" + p["assembled_file"].get<std::string>())).mesh;
      CHECK(vdbops::analyze_topology(mesh).closed_manifold_oriented());
      CHECK(p["fits_printer"].get<bool>());
      vdbops::append(parts, mesh);
      bytes += fs::file_size(dir / (out + "/" + p["file"].get<std::string>()));
    }
    const double band = report["settings"]["voxel_size_mm"].get<double>() + 1.0;
    const vdbops::TriangleIndex index(parts);
    auto farthest = [&](const std::vector<vdbops::Vec3>& points) {
      double w = 0;
      size_t used = 0;
      for (const vdbops::Vec3& p : points) {
        bool near_cut = false;
        for (const auto& c : report["tree"]["cuts"]) {
          const vdbops::Vec3 n(c["normal"][0], c["normal"][1], c["normal"][2]);
          near_cut |= std::abs(vdbops::dot(n, p) - c["offset_mm"].get<double>()) < band;
        }
        if (near_cut) continue;
        ++used;
        w = std::max(w, index.closest(p).distance);
      }
      CHECK(used > 50);
      return w;
    };
    at_corners = farthest(corner);
    return farthest(edge);
  };
  size_t bytes_snapped = 0, bytes_meshed = 0;
  double c_snapped = 0, c_meshed = 0;
  const double w_snapped = worst(snapped, "snap", bytes_snapped, c_snapped);
  const double w_meshed = worst(meshed, "meshed", bytes_meshed, c_meshed);
  INFO("edge deviation: level set "
       << w_meshed << " mm, snapped " << w_snapped << " mm; near the corners " << c_meshed << " -> "
       << c_snapped << " mm; STL " << bytes_meshed << " -> " << bytes_snapped << " bytes");
  CHECK(w_meshed > 0.2);
  CHECK(c_meshed > 0.4);
  // Clipped from the input: its edges and corners exactly, to single-precision rounding.
  CHECK(w_snapped < 1e-3);
  CHECK(c_snapped < 1e-3);
  CHECK(bytes_snapped < bytes_meshed);
  CHECK(snapped["surface"]["outer_surface"].get<std::string>().rfind("the input's", 0) == 0);
  for (const auto& p : snapped["parts"]) {
    CHECK(p["surface"]["on_input"].get<bool>());
    CHECK(p["surface"]["clipped_input"].get<bool>());
  }
}

TEST_CASE(
    "kit: an open scan is snapped where its sheet is trusted, its hole capped by the level "
    "set, closed parts",
    "[e2e]") {
  test::TempDir dir;
  // A faceted sphere (edges ~8 mm, 14° between faces) with a hole of radius 25 mm, on a 1.5 mm
  // voxel: the level set rounds every crease between facets. (--keep-holes: not patched.)
  const vdbops::Vec3 hole(0, 0, 55);
  const vdbops::TriangleMesh scan = test::punch_hole(test::icosphere(55, 3), hole, 25);
  chopper::write_stl(dir / "scan.stl", scan);
  auto run = [&](const std::string& out, const std::string& extra) {
    const auto r =
        test::run_chopper((dir / "scan.stl") + " --printer 100x100x100 --voxel-size 1.5" +
                          " --keep-holes -q -o " + (dir / out) + extra);
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
    std::ifstream in(dir / (out + "/report.json"));
    return nlohmann::json::parse(in);
  };
  // Points of the input away from the hole's rim and from the cuts: its vertices (corners of
  // five or six facets) and its facets' centres.
  std::vector<vdbops::Vec3> corners = scan.vertices, centres;
  for (const auto& t : scan.triangles)
    centres.push_back((scan.vertices[t[0]] + scan.vertices[t[1]] + scan.vertices[t[2]]) / 3.0);
  auto worst = [&](const nlohmann::json& report, const std::string& out,
                   const std::vector<vdbops::Vec3>& points) {
    vdbops::TriangleMesh parts;
    for (const auto& p : report["parts"]) {
      const auto mesh =
          chopper::read_mesh(dir / (out + "/" + p["assembled_file"].get<std::string>())).mesh;
      CHECK(vdbops::analyze_topology(mesh).closed_manifold_oriented());
      vdbops::append(parts, mesh);
    }
    REQUIRE(report["parts"].size() > 1);
    const vdbops::TriangleIndex index(parts);
    double w = 0;
    size_t used = 0;
    for (const vdbops::Vec3& v : points) {
      bool near_cut = vdbops::norm(v - hole) < 40;
      for (const auto& c : report["tree"]["cuts"]) {
        const vdbops::Vec3 n(c["normal"][0], c["normal"][1], c["normal"][2]);
        near_cut |= std::abs(vdbops::dot(n, v) - c["offset_mm"].get<double>()) < 4;
      }
      if (near_cut) continue;
      ++used;
      w = std::max(w, index.closest(v).distance);
    }
    CHECK(used > 100);
    return w;
  };
  const nlohmann::json snapped = run("snap", ""), meshed = run("meshed", " --surface-tolerance 0");
  const double c_snapped = worst(snapped, "snap", corners),
               c_meshed = worst(meshed, "meshed", corners);
  const double f_snapped = worst(snapped, "snap", centres),
               f_meshed = worst(meshed, "meshed", centres);
  INFO("corners: level set " << c_meshed << " mm, snapped " << c_snapped << " mm; facets "
                             << f_meshed << " -> " << f_snapped << " mm");
  // (No corner snapping for open inputs: a scan's noise would be all corners.)
  CHECK(c_meshed > 0.1);
  CHECK(c_snapped < 0.5 * c_meshed);
  CHECK(f_snapped < 0.015);  // the decimation's 0.01 mm and a little
  CHECK(f_snapped < f_meshed);
  CHECK(snapped["surface"]["outer_surface"].get<std::string>().rfind(
            "the input's triangles where the level set runs along them", 0) == 0);
  CHECK(meshed["surface"]["outer_surface"].get<std::string>().rfind("the level set", 0) == 0);
  // The cap over the hole is the level set's: its parts' volume matches the level set's run.
  double v_snapped = 0, v_meshed = 0;
  for (const auto& p : snapped["parts"]) v_snapped += p["volume_mm3"].get<double>();
  for (const auto& p : meshed["parts"]) v_meshed += p["volume_mm3"].get<double>();
  CHECK(v_snapped == Approx(v_meshed).epsilon(0.01));
}

TEST_CASE("kit: a thin-walled tube is joined by a tongue and groove, closed parts that fit",
          "[e2e]") {
  test::TempDir dir;
  // 4 mm walls: too thin for any peg (5.9 mm of wall), the common case of shells and hollow
  // sculptures. One cut across, fixed.
  chopper::write_stl(dir / "tube.stl", test::tube_mesh(150, 60, 50, 4));
  const auto r = test::run_chopper((dir / "tube.stl") +
                                   " --printer 100x100x100 --cut 1,0,0,75 -q -o " + (dir / "o"));
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  std::ifstream in(dir / "o/report.json");
  const nlohmann::json report = nlohmann::json::parse(in);
  CHECK(report["connectors"]["interfaces_without_connector"] == 0);
  int tongues = 0;
  int male = -1;
  for (const auto& cut : report["tree"]["cuts"])
    for (const auto& c : cut["connectors"])
      if (c["type"] == "tongue") {
        ++tongues;
        male = c["male_part"];
        CHECK(c["tongue"]["width_mm"].get<double>() > 1.9);
        // The ring's middle line is 2 × (56 + 46) mm long, the tongue 2 mm wide along it.
        CHECK(c["tongue"]["footprint_mm2"].get<double>() == Approx(408).epsilon(0.15));
      }
  REQUIRE(tongues == 1);
  for (const auto& p : report["parts"]) {
    const auto mesh =
        chopper::read_mesh(dir / ("o/" + p["assembled_file"].get<std::string>())).mesh;
    CHECK(vdbops::analyze_topology(mesh).closed_manifold_oriented());
    CHECK(p["fits_printer"].get<bool>());
    CHECK(p["voxel_size_mm"].get<double>() <= 0.4);
    // The tongue stands 3 mm out of the male's cut face; the female ends at the cut.
    const vdbops::Box3 b = vdbops::bounds(mesh);
    const bool is_male = p["id"] == male;
    const double beyond = b.lo.x < 1 ? b.hi.x - 75 : 75 - b.lo.x;
    CHECK(beyond == Approx(is_male ? 3.0 : 0.0).margin(0.1));
  }
  std::ifstream guide(dir / "o/assembly.html");
  const std::string html((std::istreambuf_iterator<char>(guide)), {});
  CHECK(html.find("tongue") != std::string::npos);
}

TEST_CASE(
    "kit: an open tube at a voxel one model-wide grid cannot hold is rebuilt part by part, "
    "closed and on its sheet",
    "[e2e]") {
  test::TempDir dir;
  // A 600 mm open tube (no end caps: --keep-holes leaves them to the winding number), 30 mm
  // across, on a 100 mm printer. At 0.5 mm one grid needs ~46 MB: under a 50 MB budget the
  // parts get grids of their own beside a coarser model grid; under 40 MB not even that fits.
  vdbops::TriangleMesh tube;
  const int around = 64, along = 60;
  for (int j = 0; j <= along; ++j)
    for (int i = 0; i < around; ++i) {
      const double a = 2 * M_PI * i / around;
      tube.vertices.emplace_back(15 * std::cos(a), 15 * std::sin(a), 600.0 * j / along);
    }
  for (int j = 0; j < along; ++j)
    for (int i = 0; i < around; ++i) {
      const uint32_t a = j * around + i, b = j * around + (i + 1) % around;
      tube.triangles.push_back({a, b, b + around});
      tube.triangles.push_back({a, b + around, a + around});
    }
  chopper::write_stl(dir / "tube.stl", tube);
  const std::string args = (dir / "tube.stl") +
                           " --keep-holes -p 100x100x100 --voxel-size 0.5 --beam-width 1"
                           " --plane-spacing 20 -q";
  const auto r = test::run_chopper(args + " --max-memory 50M -o " + (dir / "o"));
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const auto report = read_json(dir / "o/report.json");
  CHECK(report["level_set"]["method"] == "winding-number");
  CHECK(report["level_set"]["part_grids"] == "per part, from the surface along the crossing");
  CHECK(report["level_set"]["voxel_size_mm"].get<double>() > 0.5);
  bool warned = false;
  for (const auto& w : report["warnings"])
    warned |= w.get<std::string>().find("rebuilt one at a time (one level set of it") !=
              std::string::npos;
  CHECK(warned);
  const vdbops::TriangleIndex input(tube);
  double volume = 0, worst = 0;
  size_t outer = 0;
  REQUIRE(report["parts"].size() >= 6);
  for (const auto& p : report["parts"]) {
    CHECK(p["fits_printer"] == true);
    CHECK(p["voxel_size_mm"].get<double>() == Approx(0.5));
    const auto mesh =
        chopper::read_mesh(dir / ("o/" + p["assembled_file"].get<std::string>())).mesh;
    CHECK(vdbops::analyze_topology(mesh).closed_manifold_oriented());
    volume += vdbops::signed_volume(mesh);
    // The outer wall, clear of the ends and the cuts: on the input's sheet (snapped where
    // trusted).
    for (const vdbops::Vec3& v : mesh.vertices) {
      bool near_cut = false;
      for (const auto& c : report["tree"]["cuts"]) {
        const vdbops::Vec3 n(c["normal"][0], c["normal"][1], c["normal"][2]);
        near_cut |= std::abs(vdbops::dot(n, v) - c["offset_mm"].get<double>()) < 1;
      }
      if (!near_cut && std::hypot(v.x, v.y) > 14 && v.z > 10 && v.z < 590) {
        ++outer;
        worst = std::max(worst, input.closest(v).distance);
      }
    }
  }
  CHECK(outer > 1000);
  CHECK(worst < 0.05);
  CHECK(volume == Approx(M_PI * 15 * 15 * 600).epsilon(0.02));
  // Below what the parts need: refused with the voxel that would fit, nothing written.
  const auto refused = test::run_chopper(args + " --max-memory 40M -o " + (dir / "o2"));
  CHECK(refused.exit_code == 2);
  CHECK_THAT(refused.output, Catch::Contains("would fit"));
  CHECK_FALSE(std::filesystem::exists(dir / "o2"));
}
