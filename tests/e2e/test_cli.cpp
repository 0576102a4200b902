// End-to-end: the real chopper-vdb executable on generated inputs, including every bad input
// the foundation issue lists, each with its exit code, its one-line message and no output.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <algorithm>
#include <cmath>

#include <fstream>
#include <nlohmann/json.hpp>

#include "src/input/mesh_reader.h"
#include "src/kit/write_3mf.h"
#include "test_common.h"
#include "vdb_ops/closest_point.h"

namespace fs = std::filesystem;

namespace {

std::string write_text(const test::TempDir& dir, const std::string& name, const std::string& text) {
  std::ofstream(dir / name, std::ios::binary) << text;
  return dir / name;
}

nlohmann::json read_json(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

/// The last non-empty line of the output (the error line).
std::string last_line(const std::string& s) {
  size_t end = s.find_last_not_of('\n');
  if (end == std::string::npos) return "";
  const size_t begin = s.rfind('\n', end);
  return s.substr(begin == std::string::npos ? 0 : begin + 1,
                  end - (begin == std::string::npos ? 0 : begin + 1) + 1);
}

}  // namespace

TEST_CASE("cli: a model that fits comes out as one closed part with a report", "[e2e]") {
  test::TempDir dir;
  const std::string input = dir / "sphere.stl";
  chopper::write_stl(input, test::punch_hole(test::icosphere(20, 4), {0, 0, 20}, 6));
  const std::string out = dir / "out";
  // (--keep-holes: the hole is the level set's to cap, by the winding number.)
  const auto r = test::run_chopper(input + " --printer 100x100x100 -o " + out +
                                   " -q --voxel-size 0.5 --keep-holes");
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const auto report = read_json(out + "/report.json");
  CHECK(report["input"]["closed_holes"].is_null());
  CHECK(report["input"]["triangles"].get<int>() > 5000);
  CHECK(report["input"]["boundary_edges"].get<int>() > 0);
  CHECK_FALSE(report["input"]["closed"].get<bool>());
  CHECK(report["level_set"]["method"] == "winding-number");
  CHECK(report["settings"]["voxel_size_mm"].get<double>() == 0.5);
  REQUIRE(report["parts"].size() == 1);
  const auto part = chopper::read_mesh(out + "/" + report["parts"][0]["file"].get<std::string>());
  const auto topo = vdbops::analyze_topology(part.mesh);
  CHECK(topo.closed_manifold_oriented());
  CHECK(topo.signed_volume == Approx(4.0 / 3.0 * M_PI * 8000).epsilon(0.02));
  CHECK(report["parts"][0]["volume_mm3"].get<double>() == Approx(topo.signed_volume).epsilon(1e-3));
  CHECK(report["timings_s"]["total"].get<double>() > 0);
  // Nothing is cut: no mirror plane is looked for.
  CHECK_FALSE(report["timings_s"].contains("symmetry"));
  CHECK(report["search"]["symmetry_plane"].is_null());
  CHECK(report["warnings"].empty());
  CHECK(r.output.empty());  // --quiet
}

TEST_CASE("cli: a scan's hole is patched and the scan cut exactly, its triangles kept", "[e2e]") {
  test::TempDir dir;
  const std::string input = dir / "sphere.stl";
  const vdbops::TriangleMesh scan = test::punch_hole(test::icosphere(40, 4), {0, 0, 40}, 12);
  chopper::write_stl(input, scan);
  const std::string out = dir / "out";
  const auto r = test::run_chopper(input + " --printer 60x60x60 -o " + out + " -q");
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const auto report = read_json(out + "/report.json");
  // The census is the file's; the patch is reported beside it.
  CHECK(report["input"]["boundary_edges"].get<int>() > 0);
  const auto& closing = report["input"]["closed_holes"];
  CHECK(closing["closed"].get<bool>());
  CHECK(closing["holes"] == 1);
  CHECK(closing["patch_triangles"].get<int>() > 0);
  CHECK(report["level_set"]["method"] == "meshToLevelSet");
  // The user is told (a warning, in the report even when quiet).
  INFO(report["warnings"].dump());
  CHECK(std::count_if(report["warnings"].begin(), report["warnings"].end(), [](const auto& w) {
          const std::string text = w;
          return text.find("1 hole patched across its rim") != std::string::npos &&
                 text.find("--keep-holes") != std::string::npos;
        }) == 1);
  REQUIRE(report["parts"].size() > 1);
  vdbops::TriangleMesh parts;
  double volume = 0;
  for (const auto& p : report["parts"]) {
    CHECK(p["surface"]["clipped_input"].get<bool>());
    const auto mesh = chopper::read_mesh(out + "/" + p["assembled_file"].get<std::string>()).mesh;
    const auto topo = vdbops::analyze_topology(mesh);
    CHECK(topo.closed_manifold_oriented());
    volume += topo.signed_volume;
    vdbops::append(parts, mesh);
  }
  // --info says beforehand what a run will patch.
  const auto info = test::run_chopper("--info " + input);
  REQUIRE(info.exit_code == 0);
  const auto census = nlohmann::json::parse(info.output);
  CHECK(census["closed_holes"]["closed"].get<bool>());
  CHECK(census["closed_holes"]["patch_triangles"] == closing["patch_triangles"]);
  // Connectors add and take away about as much; the cap is flatter than the missing piece.
  const double sphere = vdbops::signed_volume(test::icosphere(40, 4));
  CHECK(volume == Approx(sphere).epsilon(0.02));
  // Every corner of the scan's triangles is on the parts (to single precision).
  const vdbops::TriangleIndex index(parts);
  size_t off = 0;
  for (const auto& t : scan.triangles)
    for (const uint32_t v : t) off += index.closest(scan.vertices[v]).distance > 1e-4;
  CHECK(off == 0);
}

TEST_CASE("cli: a sphere a hair smaller than the printer stays whole", "[e2e]") {
  // 99.8 mm across on a 100 mm printer: the search samples' box overshoots the surface by up to
  // a voxel and called it too big (two halves); the mesh's own box says it fits.
  test::TempDir dir;
  const std::string input = dir / "ball.stl";
  chopper::write_stl(input, test::icosphere(49.9, 5));
  const std::string out = dir / "out";
  const auto r = test::run_chopper(input + " --printer 100x100x100 -q -o " + out);
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const auto report = read_json(out + "/report.json");
  REQUIRE(report["parts"].size() == 1);
  CHECK(report["parts"][0]["fits_printer"].get<bool>());
  CHECK(report["search"]["theta0"].get<double>() == 1);
  for (const auto& s : report["parts"][0]["print_size_mm"]) CHECK(s.get<double>() <= 100);
}

TEST_CASE("cli: info subcommand, --json, and the summary table", "[e2e]") {
  test::TempDir dir;
  chopper::write_stl(dir / "box.stl", test::box_mesh({0, 0, 0}, {30, 20, 10}));
  const auto a = test::run_chopper("info " + (dir / "box.stl"));
  const auto b = test::run_chopper((dir / "box.stl") + " --info");
  REQUIRE(a.exit_code == 0);
  CHECK(a.output == b.output);
  CHECK(nlohmann::json::parse(a.output)["triangles"] == 12);
  // --json: the report on stdout (-q keeps stderr silent, so the output is pure JSON).
  const auto j =
      test::run_chopper((dir / "box.stl") + " -p 100x100x100 -q --json -o " + (dir / "o"));
  REQUIRE(j.exit_code == 0);
  const auto rep = nlohmann::json::parse(j.output);
  CHECK(rep["parts"].size() == 1);
  CHECK(rep == read_json(dir / "o/report.json"));
  // Without -q the summary names the part and the totals.
  const auto s = test::run_chopper((dir / "box.stl") + " -p 100x100x100 -o " + (dir / "o2"));
  REQUIRE(s.exit_code == 0);
  CHECK_THAT(s.output, Catch::Contains("parts/part_00.stl") && Catch::Contains("1.75 mm pla"));
  // Piped: the summary, but no progress bar.
  CHECK_THAT(s.output, !Catch::Contains("[###") && !Catch::Contains("\r"));
}

TEST_CASE("cli: missing parent folders of OUTDIR are created", "[e2e]") {
  test::TempDir dir;
  chopper::write_stl(dir / "box.stl", test::box_mesh({0, 0, 0}, {10, 10, 10}));
  const auto r =
      test::run_chopper((dir / "box.stl") + " --printer 100x100x100 -q -o " + (dir / "a/b/out"));
  CHECK(r.exit_code == 0);
  CHECK(fs::exists(dir / "a/b/out/report.json"));
}

TEST_CASE("cli: units and scale", "[e2e]") {
  test::TempDir dir;
  const std::string input = dir / "box.obj";
  chopper::write_obj(input, test::box_mesh({0, 0, 0}, {4, 3, 2}));  // cm
  const auto r = test::run_chopper(input + " --printer 100x100x100 --units cm --scale 2 -o " +
                                   (dir / "o") + " -q");
  REQUIRE(r.exit_code == 0);
  const auto report = read_json(dir / "o/report.json");
  CHECK(report["input"]["bounding_box_mm"]["max"][0].get<double>() == Approx(80.0));
  CHECK(report["parts"][0]["volume_mm3"].get<double>() == Approx(80.0 * 60 * 40).epsilon(0.01));
}

TEST_CASE("cli: help, version, usage errors", "[e2e]") {
  CHECK(test::run_chopper("--help").exit_code == 0);
  CHECK_THAT(test::run_chopper("--version").output, Catch::Contains("chopper-vdb"));
  CHECK(test::run_chopper("").exit_code == 2);
  CHECK(test::run_chopper("--no-such-option").exit_code == 2);
}

TEST_CASE("cli: bad input gives one line naming the problem, exit 2, no output folder", "[e2e]") {
  test::TempDir dir;
  chopper::write_stl(dir / "ok.stl", test::box_mesh({0, 0, 0}, {10, 10, 10}));
  std::string trunc(80, ' ');
  const uint32_t n = 1000;
  trunc.append(reinterpret_cast<const char*>(&n), 4);
  trunc.append(50 * 10, '\0');
  struct Case {
    std::string name, file, extra, expect;
  };
  const std::vector<Case> cases = {
      {"missing file", dir / "nope.stl", "", "cannot open"},
      {"empty file", write_text(dir, "empty.stl", ""), "", "empty"},
      {"zero triangles", write_text(dir, "zero.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n"), "",
       "no triangles"},
      {"truncated binary STL", write_text(dir, "trunc.stl", trunc), "", "truncated binary STL"},
      {"ASCII garbage", write_text(dir, "garbage.stl", std::string(400, 'q')), "", "not an STL"},
      {"OBJ index out of range", write_text(dir, "idx.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n"),
       "", "out of range"},
      {"NaN coordinate", write_text(dir, "nan.obj", "v 0 0 0\nv 1 nan 0\nv 0 1 0\nf 1 2 3\n"), "",
       "NaN"},
      {"all faces degenerate",
       write_text(dir, "deg.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\nf 1 1 2\n"), "",
       "degenerate"},
      {"flat model",
       write_text(dir, "flat.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 4 3\n"), "",
       "flat"},
      {"1 km model at 0.1 mm", dir / "ok.stl", "--scale 100000 --voxel-size 0.1",
       "100,000 printer volumes"},
      {"voxel size beyond the memory budget", dir / "ok.stl",
       "--scale 10 --voxel-size 0.001 --max-memory 1G", "would fit"},
      {"directory as input", dir.path.string(), "", "directory"},
      {"file over the size limit", dir / "ok.stl", "--max-file-size 100", "over the limit"},
  };
  for (const auto& c : cases) {
    SECTION(c.name) {
      const std::string out = dir / "out";
      const auto r = test::run_chopper(c.file + " --printer 200x200x200 -o " + out + " " + c.extra);
      INFO(r.output);
      CHECK(r.exit_code == 2);
      const std::string line = last_line(r.output);
      CHECK_THAT(line, Catch::StartsWith("chopper-vdb: ") && Catch::Contains(c.expect));
      if (c.name != "voxel size beyond the memory budget")
        CHECK_THAT(line, Catch::Contains(fs::path(c.file).filename().string()));
      CHECK_FALSE(fs::exists(out));
      for (const auto& e : fs::directory_iterator(dir.path))
        CHECK_THAT(e.path().filename().string(), !Catch::Contains("partial"));
    }
  }
  SECTION("bad connector options") {
    for (const std::string o :
         {"--connector peg", "--clearance 5", "--material wood", "--connector-size -2", "--up 0,0",
          "--up 0,0,0", "--support floor"}) {
      const auto r = test::run_chopper((dir / "ok.stl") + " --printer 200x200x200 " + o + " -o " +
                                       (dir / "out"));
      INFO(o << ": " << r.output);
      CHECK(r.exit_code == 2);
      CHECK_THAT(last_line(r.output), Catch::Contains(o.substr(0, o.find(' '))));
      CHECK_FALSE(fs::exists(dir / "out"));
    }
  }
  SECTION("printer of zero or negative size") {
    for (const std::string p : {"0x100x100", "100x-5x100", "100x100"}) {
      const auto r =
          test::run_chopper((dir / "ok.stl") + " --printer " + p + " -o " + (dir / "out"));
      CHECK(r.exit_code == 2);
      CHECK_THAT(r.output, Catch::Contains("--printer"));
      CHECK_FALSE(fs::exists(dir / "out"));
    }
  }
}

TEST_CASE("cli: a model bigger than the printer is cut into parts that fit", "[e2e]") {
  test::TempDir dir;
  // An L-shaped bar, 280 mm long with a 150 mm arm: 4 parts for a 100 mm printer.
  vdbops::TriangleMesh m = test::box_mesh({0, 0, 0}, {280, 40, 40});
  vdbops::append(m, test::box_mesh({0, 0, 40}, {40, 40, 150}));
  chopper::write_stl(dir / "l.stl", m);
  const auto r = test::run_chopper((dir / "l.stl") + " --printer 100x100x100 -q -o " + (dir / "o"));
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const auto report = read_json(dir / "o/report.json");
  const auto& parts = report["parts"];
  CHECK(parts.size() >= 4);  // 280 mm needs 3 along the bar, the arm a 4th
  // 4 is optimal; the beam search finds 5 today (see the search issue's note).
  CHECK(parts.size() <= 6);
  CHECK(report["search"]["occupied_grid_cells"].get<size_t>() == 4);
  double total = 0;
  for (const auto& p : parts) {
    const auto mesh = chopper::read_mesh(dir / ("o/" + p["file"].get<std::string>())).mesh;
    const auto topo = vdbops::analyze_topology(mesh);
    CHECK(topo.closed_manifold_oriented());
    const vdbops::Box3 b = vdbops::bounds(mesh);
    // On the bed, inside the printer.
    CHECK(b.lo.z == Approx(0).margin(1e-3));
    CHECK(b.lo.x >= -1e-3);
    CHECK(b.lo.y >= -1e-3);
    CHECK(b.hi.x <= 100 + 1e-3);
    CHECK(b.hi.y <= 100 + 1e-3);
    CHECK(b.hi.z <= 100 + 1e-3);
    total += topo.signed_volume;
  }
  // Conservation with the connectors accounted: pegs added, pockets removed (exact volumes).
  const double volume = 280.0 * 40 * 40 + 40.0 * 40 * 110;
  const auto& conn = report["connectors"];
  CHECK(conn["type"] == "prism");
  CHECK(conn["count"].get<int>() >= int(parts.size()) - 1);
  CHECK(conn["interfaces_without_connector"] == 0);
  CHECK(total == Approx(volume + conn["pegs_volume_mm3"].get<double>() -
                        conn["pockets_volume_mm3"].get<double>())
                     .epsilon(0.005));
  for (const auto& cut : report["tree"]["cuts"]) {
    CHECK(cut["connectors"].size() >= 1);
    for (const auto& g : cut["interfaces"]) CHECK(g["connectors"].get<int>() >= 1);
    for (const auto& c : cut["connectors"]) {
      CHECK(c["clearance_mm"] == 0.2);  // PLA
      if (c["type"] == "prism") CHECK(c["male_part"] == c["parts"][0]);
    }
  }
  for (const auto& p : parts)
    CHECK(fs::file_size(dir / ("o/" + p["thumbnail"].get<std::string>())) > 1000);
  // Labels: "this-partner" on cut faces; every face is labelled or listed with the reason.
  size_t faces = 0, labelled = 0;
  for (const auto& p : parts) {
    const std::string file = p["file"];
    const std::string own = std::to_string(std::stoi(file.substr(file.size() - 6, 2)));
    for (const auto& l : p["labels"]) {
      const std::string text = l["text"];
      CHECK_THAT(text, Catch::StartsWith(own + "-"));
      ++labelled;
    }
  }
  faces = 2 * report["tree"]["cuts"].size();  // at least the two sides of every cut
  CHECK(labelled + report["unlabelled_faces"].size() >= faces);
  CHECK(labelled >= 1);
  CHECK(fs::file_size(dir / "o/exploded.png") > 5000);
  // Every part passes admesh (a real client's checker): no disconnected or degenerate facets.
  for (const auto& p : parts) {
    const auto a = test::run_command("admesh " + (dir / ("o/" + p["file"].get<std::string>())));
    INFO(a.output);
    REQUIRE(a.exit_code == 0);
    CHECK_THAT(a.output,
               Catch::Matches("[\\s\\S]*Total disconnected facets\\s*:\\s*0\\s+0[\\s\\S]*"));
    CHECK_THAT(a.output, Catch::Matches("[\\s\\S]*Degenerate facets\\s*:\\s*0[\\s\\S]*"));
  }
  // parts.3mf read back by lib3mf: the same parts, triangle counts and volumes.
  const auto objects = chopper::read_3mf_objects(dir / "o/parts.3mf");
  REQUIRE(objects.size() == parts.size() + report["connectors"]["pins"].size());
  for (size_t k = 0; k < parts.size(); ++k) {
    const auto mesh = chopper::read_mesh(dir / ("o/" + parts[k]["file"].get<std::string>())).mesh;
    CHECK(objects[k].name == "part_" + std::string(k < 10 ? "0" : "") + std::to_string(k));
    CHECK(objects[k].triangles == mesh.triangles.size());
    CHECK(objects[k].volume_mm3 == Approx(vdbops::signed_volume(mesh)).epsilon(1e-4));
  }
  CHECK(report["totals"]["grams"].get<double>() > 0);
  CHECK(report["totals"]["parts"] == parts.size());
  CHECK(report["tree"]["cuts"].size() == parts.size() - 1);
  // The preview is a real PNG of some size.
  std::ifstream png(dir / "o/preview.png", std::ios::binary);
  std::string head(8, '\0');
  png.read(head.data(), 8);
  CHECK(head == "\x89PNG\r\n\x1a\n");
  CHECK(fs::file_size(dir / "o/preview.png") > 5000);
}

TEST_CASE("cli: dowel connectors come with pins, flat faces and the volumes add up", "[e2e]") {
  test::TempDir dir;
  chopper::write_stl(dir / "bar.stl", test::box_mesh({0, 0, 0}, {170, 50, 50}));
  const auto r = test::run_chopper(
      (dir / "bar.stl") + " --printer 100x100x100 -q --connector dowel --material petg -o " +
      (dir / "o"));
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const auto report = read_json(dir / "o/report.json");
  const auto& conn = report["connectors"];
  CHECK(conn["clearance_mm"] == 0.25);
  REQUIRE(conn["count"].get<int>() >= 1);
  CHECK(conn["pins"].size() == conn["count"].get<size_t>());
  double pins = 0;
  for (const auto& p : conn["pins"]) {
    const auto mesh = chopper::read_mesh(dir / ("o/" + p["file"].get<std::string>())).mesh;
    CHECK(vdbops::analyze_topology(mesh).closed_manifold_oriented());
    CHECK(vdbops::bounds(mesh).lo.z == Approx(0).margin(1e-6));
    // A cylinder of the reported size, less its two small rim chamfers.
    const double r = p["radius_mm"].get<double>(), len = p["length_mm"].get<double>();
    const double v = vdbops::signed_volume(mesh);
    CHECK(v < M_PI * r * r * len);
    CHECK(v > 0.9 * M_PI * r * r * len);
    pins += v;
  }
  double parts = 0;
  for (const auto& p : report["parts"]) {
    parts += p["volume_mm3"].get<double>();
    CHECK(p["face_down_cut"].get<int>() >= 0);  // dowels keep the cut face flat for the bed
  }
  // Parts + pocket volume = the bar; the pins fill the pockets but for their clearance.
  const double bar = 170.0 * 50 * 50;
  CHECK(parts + conn["pockets_volume_mm3"].get<double>() == Approx(bar).epsilon(0.005));
  CHECK(pins < conn["pockets_volume_mm3"].get<double>());
}

TEST_CASE("cli: fit-test writes a labelled clearance coupon", "[e2e]") {
  test::TempDir dir;
  const auto r = test::run_chopper("fit-test -o " + (dir / "ft") + " --clearances 0.1,0.2,0.3");
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const auto info = read_json(dir / "ft/fit_test.json");
  REQUIRE(info["pockets"].size() == 3);
  CHECK(info["pockets"][1]["label"] == ".20");
  for (const char* f : {"female.stl", "male.stl", "groove.stl", "tongues.stl"}) {
    const auto mesh = chopper::read_mesh(dir / (std::string("ft/") + f)).mesh;
    CHECK(vdbops::analyze_topology(mesh).closed_manifold_oriented());
  }
  // The thin-wall joint's coupons: a 4 mm wall with a 2.4 mm groove, three tongues (one per
  // clearance) 0.2 mm narrower per 0.1 mm of clearance.
  const auto& tg = info["tongue_and_groove"];
  CHECK(tg["groove_width_mm"].get<double>() == Approx(2.4));
  CHECK(tg["tongues"].size() == 3);
  const auto tongues = chopper::read_mesh(dir / "ft/tongues.stl").mesh;
  CHECK(vdbops::analyze_topology(tongues).shells == 3);
  const auto groove = chopper::read_mesh(dir / "ft/groove.stl").mesh;
  CHECK(vdbops::signed_volume(groove) ==
        Approx(30 * 4 * 12 - 28.4 * 2.4 * 3.3).epsilon(0.02));  // less the groove, at .3
  // The bar lost three pockets and three labels; the male gained one peg.
  const auto female = chopper::read_mesh(dir / "ft/female.stl").mesh;
  const vdbops::Box3 b = vdbops::bounds(female);
  const double solid = b.size().x * b.size().y * b.size().z;
  CHECK(vdbops::signed_volume(female) < solid - 3 * 200);
  const auto bad = test::run_chopper("fit-test -o " + (dir / "ft2") + " --clearances 0.1,x");
  CHECK(bad.exit_code == 2);
  CHECK_THAT(bad.output, Catch::Contains("--clearances"));
  CHECK_FALSE(fs::exists(dir / "ft2"));
}

TEST_CASE("cli: with --up the FEM moves the cut off a thin, bent leg", "[e2e]") {
  // A block standing on a thin leg at its edge: the leg bends under the block's weight. Without
  // the stress the cheapest cut crosses the leg (the smallest seam); with it the cut leaves it.
  test::TempDir dir;
  vdbops::TriangleMesh m = test::box_mesh({0, 0, 0}, {60, 60, 10});
  vdbops::append(m, test::box_mesh({0, 23, 10}, {14, 37, 82}));
  vdbops::append(m, test::box_mesh({0, 0, 80}, {60, 60, 140}));
  chopper::write_stl(dir / "figure.stl", m);
  auto crosses_leg = [](const nlohmann::json& cut) {
    const vdbops::Vec3 n(cut["normal"][0], cut["normal"][1], cut["normal"][2]);
    const double d = cut["offset_mm"];
    int below = 0;
    for (int k = 0; k < 8; ++k) {
      const vdbops::Vec3 p(k & 1 ? 14 : 0, k & 2 ? 37 : 23, k & 4 ? 78 : 12);
      below += vdbops::dot(n, p) < d;
    }
    return below != 0 && below != 8;
  };
  for (const std::string mode : {"", "--up 0,0,1"}) {
    const std::string out = dir / (mode.empty() ? "plain" : "fem");
    const auto r =
        test::run_chopper((dir / "figure.stl") + " --printer 100x100x100 -q --search-voxels 100 " +
                          mode + " -o " + out);
    INFO(mode << ": " << r.output);
    REQUIRE(r.exit_code == 0);
    const auto report = read_json(out + "/report.json");
    const auto& cuts = report["tree"]["cuts"];
    REQUIRE(cuts.size() == 1);
    if (mode.empty()) {
      CHECK(crosses_leg(cuts[0]));
      CHECK(report["structure"].is_null());
      CHECK_FALSE(fs::exists(out + "/stress.png"));
    } else {
      CHECK_FALSE(crosses_leg(cuts[0]));
      const auto& st = report["structure"];
      CHECK(st["converged"] == true);
      CHECK(st["unsupported_pieces"] == 0);
      CHECK(cuts[0]["stress"]["safety_factor"].get<double>() > 1);
      CHECK(report["search"]["objective"]["f_structure"].get<double>() > 0);
      CHECK(fs::file_size(out + "/stress.png") > 2000);
    }
  }
}

TEST_CASE("cli: the search part by part beats the grid on three diagonal bars", "[e2e]") {
  // Three 420 mm bars along the xy diagonal, 250 mm apart, on a 150 mm printer: an axis grid
  // crosses each bar in more cells than the three cuts across it that the search finds.
  test::TempDir dir;
  vdbops::TriangleMesh m;
  const double c = std::cos(M_PI / 4), s = std::sin(M_PI / 4);
  for (int i = 0; i < 3; ++i) {
    vdbops::TriangleMesh bar = test::box_mesh({-210, -20, 0}, {210, 20, 40});
    for (vdbops::Vec3& p : bar.vertices)
      p = vdbops::Vec3(c * p.x - s * p.y - 250 * i * c, s * p.x + c * p.y + 250 * i * s, p.z);
    vdbops::append(m, bar);
  }
  chopper::write_stl(dir / "bars.stl", m);
  const std::string out = dir / "o";
  const auto r = test::run_chopper((dir / "bars.stl") +
                                   " --printer 150x150x150 -q --search-mode always -o " + out);
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const auto report = read_json(out + "/report.json");
  const auto& search = report["search"];
  REQUIRE(search["independent"].is_object());
  const int independent = search["independent"]["parts"], grid = search["grid_parts"];
  CHECK(independent > 0);
  CHECK(independent < grid);
  CHECK(independent == 9);  // three a bar
  CHECK(report["parts"].size() <= size_t(independent));
  CHECK(search["grid_objective"]["parts"] == grid);
  // Never: no independent search, and the report says so.
  const auto never = test::run_chopper(
      (dir / "bars.stl") + " --printer 150x150x150 -q --search-mode never -o " + out + "2");
  REQUIRE(never.exit_code == 0);
  CHECK(read_json(out + "2/report.json")["search"]["independent"].is_null());
  CHECK(test::run_chopper((dir / "bars.stl") + " --printer 150x150x150 -q --search-mode wide -o " +
                          out + "3")
            .exit_code == 2);
}

TEST_CASE("cli: --verify-fem checks the voxel FEM with TetGen on a tower with an arm", "[e2e]") {
  // A 40 mm square tower 300 mm tall standing on its base, with a 300 mm arm at its top. Cut
  // across the arm 60 mm from the tower and across the tower at 100 mm, the tension at the 95th
  // percentile of each section follows from beam theory: the arm carries its own weight as a
  // cantilever, the tower the arm's moment less the compression of everything above.
  test::TempDir dir;
  vdbops::TriangleMesh m = test::box_mesh({0, 0, 0}, {40, 40, 300});
  vdbops::append(m, test::box_mesh({40, 0, 260}, {340, 40, 300}));
  chopper::write_stl(dir / "gamma.stl", m);
  const std::string out = dir / "o";
  const auto r = test::run_chopper((dir / "gamma.stl") +
                                   " --printer 200x200x200 -q --up 0,0,1 --verify-fem"
                                   " --cut 1,0,0,100 --cut 0,0,1,100 -o " +
                                   out);
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const auto report = read_json(out + "/report.json");
  const auto& check = report["structure"]["verify_fem"];
  REQUIRE(check["error"].is_null());
  CHECK(check["tetrahedra"].get<int>() > 1000);
  CHECK(check["unsupported_pieces"] == 0);
  const double rho_g = 1.24e-6 * 9.81, d = 40, area = d * d, inertia = d * d * d * d / 12;
  const double arm_weight = rho_g * area * 300;
  const double arm = 0.9 * 3 * rho_g * 240 * 240 / d;  // 0.9 σmax: a linear profile's p95
  const double tower =
      0.9 * arm_weight * 170 * (d / 2) / inertia - (arm_weight + rho_g * area * 200) / area;
  int checked = 0;
  const auto& cuts = report["tree"]["cuts"];
  for (size_t k = 0; k < cuts.size(); ++k) {
    const bool across_arm = cuts[k]["normal"][0] == 1.0 && cuts[k]["offset_mm"] == 100.0;
    const bool across_tower = cuts[k]["normal"][2] == 1.0 && cuts[k]["offset_mm"] == 100.0;
    if (!across_arm && !across_tower) continue;
    const auto& c = check["cuts"][k];
    CHECK(c["points"].get<int>() > 100);
    const double tet = c["tetrahedral"]["tension_p95_mpa"];
    INFO("cut " << k << " tetrahedral " << tet << " voxel " << c["voxel"]["tension_p95_mpa"]);
    CHECK(tet == Approx(across_arm ? arm : tower).epsilon(0.10));
    ++checked;
  }
  CHECK(checked == 2);
  // Every interface's joint: capacity from its connectors, load from the FEM, safety factor
  // (PLA under self-weight: far above 2, so no warning).
  int joints = 0;
  for (const auto& cut : cuts)
    for (const auto& i : cut["interfaces"]) {
      if (i["connectors"].get<int>() == 0) continue;
      CHECK(i["capacity_n"]["shear"].get<double>() > 100);
      CHECK(i["capacity_n"]["pull_out"].get<double>() > 100);
      CHECK(i["load_n"]["tension"].get<double>() > 0);
      CHECK(i["safety_factor"].get<double>() > 2);
      ++joints;
    }
  CHECK(joints >= 2);
  for (const auto& w : report["warnings"])
    CHECK_THAT(w.get<std::string>(), !Catch::Contains("safety factor"));
  // It checks the FEM, which runs only with --up.
  const auto refused = test::run_chopper((dir / "gamma.stl") +
                                         " --printer 200x200x200 -q --verify-fem -o " + out + "2");
  CHECK(refused.exit_code == 2);
  CHECK_THAT(refused.output, Catch::Contains("--up"));
}

TEST_CASE("cli: the same run with 1 and 2 threads gives the same report and files", "[e2e]") {
  test::TempDir dir;
  vdbops::TriangleMesh m = test::box_mesh({0, 0, 0}, {150, 40, 40});
  vdbops::append(m, test::box_mesh({100, 0, 40}, {140, 40, 120}));
  chopper::write_stl(dir / "m.stl", m);
  for (int j : {1, 2}) {
    const auto r =
        test::run_chopper((dir / "m.stl") + " --printer 90x90x90 -q --pack -j " +
                          std::to_string(j) + " -o " + (dir / ("o" + std::to_string(j))));
    REQUIRE(r.exit_code == 0);
  }
  // The whole report, timings and the thread count itself aside, and the output folder the
  // runner-ups' commands name (o1-runner-up-1 and o2-runner-up-1).
  auto a = read_json(dir / "o1/report.json"), b = read_json(dir / "o2/report.json");
  const auto same_folder = [](std::string text) {
    for (size_t at = text.find("o1-runner-up"); at != std::string::npos;
         at = text.find("o1-runner-up", at))
      text[at + 1] = '2';
    return text;
  };
  for (auto* j : {&a, &b}) {
    (*j)["timings_s"] = nullptr;
    (*j)["settings"]["threads"] = nullptr;
    for (auto& r : (*j)["search"]["runner_ups"]) r["command"] = same_folder(r["command"]);
  }
  CHECK(a == b);
  std::vector<std::string> files{"parts.3mf", "assembly.html", "preview.png", "viewer/kit.js"};
  for (const auto& p : a["parts"]) files.push_back(p["file"]);
  for (const auto& p : a["plates"]["plates"]) files.push_back(p["file"]);
  for (const auto& f : files) {
    INFO(f);
    CHECK(same_folder(test::file_bytes(dir / ("o1/" + f))) == test::file_bytes(dir / ("o2/" + f)));
  }
}

TEST_CASE("cli: the committed samples are what the generator makes", "[e2e]") {
  test::TempDir dir;
  const std::string gen = fs::path(CHOPPER_EXE).parent_path() / "chopper-make-samples";
  REQUIRE(std::system((gen + " " + dir.path.string() + " > /dev/null").c_str()) == 0);
  for (const std::string name : {"sculpture.stl", "scan_holes.obj", "assembly_nonmanifold.ply"}) {
    INFO(name);
    CHECK(test::file_bytes(dir / name) ==
          test::file_bytes(std::string(CHOPPER_SOURCE_DIR) + "/samples/" + name));
  }
}

TEST_CASE("cli: an existing output folder is kept unless --force", "[e2e]") {
  test::TempDir dir;
  chopper::write_stl(dir / "box.stl", test::box_mesh({0, 0, 0}, {10, 10, 10}));
  fs::create_directories(dir / "o");
  write_text(dir, "o/keep.txt", "mine");
  const auto r = test::run_chopper((dir / "box.stl") + " --printer 100x100x100 -o " + (dir / "o"));
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.output, Catch::Contains("--force"));
  CHECK(fs::exists(dir / "o/keep.txt"));
  const auto f =
      test::run_chopper((dir / "box.stl") + " --printer 100x100x100 -q --force -o " + (dir / "o"));
  CHECK(f.exit_code == 0);
  CHECK_FALSE(fs::exists(dir / "o/keep.txt"));
  CHECK(fs::exists(dir / "o/report.json"));
}

TEST_CASE("cli: SIGINT and SIGTERM stop the run cleanly, leaving nothing behind", "[e2e]") {
  test::TempDir dir;
  const std::string sample = std::string(CHOPPER_SOURCE_DIR) + "/samples/sculpture.stl";
  for (const auto& [signal, code] :
       std::vector<std::pair<std::string, int>>{{"INT", 130}, {"TERM", 143}}) {
    INFO(signal);
    const std::string out = dir / ("o" + signal);
    // The sculpture takes several seconds; the signal comes after 1.5 s, mid-run.
    const auto r = test::run_command(
        "(" + std::string(CHOPPER_EXE) + " " + sample + " -p 150x150x150 -q -o " + out +
        " & pid=$!; sleep 1.5; kill -" + signal + " $pid; wait $pid; echo exit=$?)");
    CHECK_THAT(r.output, Catch::Contains("exit=" + std::to_string(code)));
    CHECK_THAT(r.output, Catch::Contains("stopped by SIG" + signal + "; nothing written"));
    CHECK_FALSE(fs::exists(out));
    for (const auto& e : fs::directory_iterator(dir.path))
      CHECK(e.path().filename().string().find(".partial-") == std::string::npos);
  }
}

TEST_CASE("cli: hostile inputs are refused with one line, exit 2, nothing written", "[e2e]") {
  test::TempDir dir;
  fs::permissions(dir.path, fs::perms::all);  // the unreadable case runs as nobody
  std::string huge_count(80, 'x');
  const uint32_t four_billion = 0xFFFFFFFFu;
  huge_count.append(reinterpret_cast<const char*>(&four_billion), 4);
  huge_count.append(500, '\0');
  const std::string ply_head = "ply\nformat ascii 1.0\nelement vertex ";
  const std::string ply_props =
      "\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list uchar int vertex_indices\n"
      "end_header\n";
  std::string long_line = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3";
  for (int i = 0; i < 600000; ++i) long_line += " 1";  // a 1.2 MB line
  struct Case {
    std::string name, file, contents, expect;
  };
  const std::vector<Case> cases = {
      {"STL header claims 4 billion triangles", "count.stl", huge_count,
       "header says 4294967295 triangles, the file holds 10"},
      {"PLY header lies about its counts", "counts.ply",
       ply_head + "1000000000" + ply_props + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
       "claims 1000000000 vertex elements, more than the file can hold"},
      {"PLY header lies about element sizes", "sizes.ply",
       "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty double x\nproperty "
       "double y\nproperty double z\nelement face 1\nproperty list uchar int "
       "vertex_indices\nend_header\n" +
           std::string(40, '\0'),
       "more than the file can hold"},
      {"PLY property of an unknown type", "type.ply",
       "ply\nformat ascii 1.0\nelement vertex 3\nproperty float128 x\nend_header\n",
       "bad PLY property type"},
      {"megabyte-long OBJ line", "long.obj", long_line, "flat"},
      {"deeply nested OBJ line", "nested.obj", "v " + std::string(100000, '(') + "\n",
       "line 1: bad vertex coordinate"},
      {"OBJ index beyond int32", "overflow.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4294967299\n",
       "face index 4294967299 out of range"},
      {"OFF index beyond int32", "overflow.off",
       "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2147483648\n", "index 2147483648 out of range"},
      {"coordinates of 1e38", "far.obj",
       "v 0 0 0\nv 1e38 0 0\nv 0 1e38 0\nv 0 0 1e38\nf 1 2 3\nf 1 3 4\nf 1 4 2\nf 2 4 3\n",
       "coordinates reach 1.73e+38 mm, too large"},
      {"zero-volume (flat) model", "flat.obj", "v 0 0 0\nv 10 0 0\nv 0 10 0\nf 1 2 3\nf 1 3 2\n",
       "the model is flat"},
  };
  auto refused = [&](const std::string& file, const std::string& expect,
                     const std::string& prefix) {
    const std::string out = dir / "out";
    const auto r = test::run_command(prefix + std::string(CHOPPER_EXE) + " " + file +
                                     " --printer 200x200x200 -q -o " + out);
    INFO(r.output);
    CHECK(r.exit_code == 2);
    CHECK(std::count(r.output.begin(), r.output.end(), '\n') == 1);
    CHECK_THAT(r.output,
               Catch::StartsWith("chopper-vdb: " + file + ": ") && Catch::Contains(expect));
    CHECK_FALSE(fs::exists(out));
    for (const auto& e : fs::directory_iterator(dir.path))
      CHECK_THAT(e.path().filename().string(), !Catch::Contains("partial"));
  };
  for (const auto& c : cases) {
    SECTION(c.name) {
      refused(write_text(dir, c.file, c.contents), c.expect, "");
    }
  }
  SECTION("a 10 GB file is refused by its size before reading") {
    const std::string big = dir / "big.stl";
    { std::ofstream(big) << "solid"; }
    fs::resize_file(big, 10ull << 30);  // sparse: no disk used
    refused(big, "file is 10.0 GiB, over the limit of 4.0 GiB (--max-file-size)", "");
  }
  SECTION("a directory instead of a file") {
    fs::create_directory(dir / "folder.stl");
    refused(dir / "folder.stl", "is a directory, not a mesh file", "");
  }
  SECTION("a file without read permission") {
    const std::string file = write_text(dir, "secret.stl", "solid s\nendsolid s\n");
    fs::permissions(file, fs::perms::none);
    // root reads anything: drop to nobody for this one.
    refused(file, "cannot open: Permission denied",
            geteuid() == 0 ? "setpriv --reuid=nobody --regid=nogroup --clear-groups " : "");
  }
}

TEST_CASE("cli: --time-limit stops cleanly: exit 3 and nothing, or the same result in time",
          "[e2e]") {
  test::TempDir dir;
  chopper::write_stl(dir / "bar.stl", test::box_mesh({0, 0, 0}, {170, 50, 50}));
  const auto late = test::run_chopper((dir / "bar.stl") +
                                      " -p 100x100x100 -q --time-limit 0.001 -o " + (dir / "late"));
  CHECK(late.exit_code == 3);
  CHECK_THAT(late.output, Catch::Matches("chopper-vdb: time limit of 0.001 s reached in stage "
                                         "'[a-z ]+'; nothing written\n"));
  CHECK_FALSE(fs::exists(dir / "late"));
  const auto free_run =
      test::run_chopper((dir / "bar.stl") + " -p 100x100x100 -q -o " + (dir / "a"));
  const auto in_time = test::run_chopper((dir / "bar.stl") +
                                         " -p 100x100x100 -q --time-limit 600 -o " + (dir / "b"));
  REQUIRE(free_run.exit_code == 0);
  REQUIRE(in_time.exit_code == 0);
  CHECK(read_json(dir / "a/report.json")["tree"] == read_json(dir / "b/report.json")["tree"]);
  CHECK(read_json(dir / "b/report.json")["search"]["timed_out"] == false);
  for (const std::string bad : {"-1", "abc"}) {
    const auto r = test::run_chopper((dir / "bar.stl") + " -p 100x100x100 --time-limit " + bad +
                                     " -o " + (dir / "x"));
    CHECK(r.exit_code == 2);
  }
}

TEST_CASE("cli: every command takes the common options under the same names", "[e2e]") {
  test::TempDir dir;
  const std::string box = dir / "box.stl";
  chopper::write_stl(box, test::box_mesh({0, 0, 0}, {30, 20, 10}));
  write_text(dir, "list.txt", "box.stl\n");
  // Each command: its arguments before the common options, and what --config can set for it.
  struct Command {
    std::string name, args, config_line;
    bool writes_folder;
  };
  const std::vector<Command> commands = {
      {"run", box + " -p 100x100x100 -o " + (dir / "run"), "material = petg", true},
      {"batch", "batch " + (dir / "list.txt") + " -p 100x100x100 -o " + (dir / "batch"),
       "material = petg", true},
      {"info", "info " + box, "scale = 2", false},
      {"fit-test", "fit-test -o " + (dir / "ft"), "clearances = 0.1,0.2", false},
  };
  for (const Command& c : commands) {
    SECTION(c.name) {
      const bool fit_test = c.name == "fit-test";
      const auto help =
          test::run_chopper((c.name == "run" ? std::string() : c.name + " ") + "--help");
      INFO(help.output);
      CHECK(help.exit_code == 0);
      for (const char* o : {"--quiet", "--threads", "--json", "--config"})
        CHECK_THAT(help.output, Catch::Contains(o));
      if (c.writes_folder || fit_test) CHECK_THAT(help.output, Catch::Contains("--force"));

      // --quiet prints nothing but the command's result (info's JSON, batch's table).
      const auto quiet = test::run_chopper(c.args + " --quiet --threads 1");
      INFO(quiet.output);
      REQUIRE(quiet.exit_code == 0);
      CHECK(quiet.output.find("[1/") == std::string::npos);
      if (c.name == "run" || fit_test) CHECK(quiet.output.empty());

      // --force replaces the folder the first run wrote (info writes none).
      if (c.name != "info") {
        const auto again = test::run_chopper(c.args + " --quiet");
        CHECK(again.exit_code == 2);
        const auto forced = test::run_chopper(c.args + " --quiet --force");
        INFO(forced.output);
        CHECK(forced.exit_code == 0);
      }

      // --json: stdout is one JSON document.
      const std::string json_out = dir / (c.name + ".json");
      const std::string args_for_json = c.name == "info" ? c.args : c.args + " --force";
      const auto json = test::run_command(std::string(CHOPPER_EXE) + " " + args_for_json +
                                          " --quiet --json > " + json_out);
      REQUIRE(json.exit_code == 0);
      const nlohmann::json j = read_json(json_out);
      CHECK_FALSE(j.empty());

      // --config: a setting from the file takes effect.
      const std::string ini = write_text(dir, c.name + ".ini", c.config_line + "\n");
      const auto configured =
          test::run_command(std::string(CHOPPER_EXE) + " " + args_for_json +
                            " --quiet --json --config " + ini + " > " + json_out);
      REQUIRE(configured.exit_code == 0);
      const nlohmann::json k = read_json(json_out);
      if (c.name == "info")
        CHECK(k["bounding_box_mm"]["max"][0].get<double>() == Approx(60));
      else if (fit_test)
        CHECK(k["pockets"].size() == 2);
      else if (c.name == "run")
        CHECK(k["connectors"]["material"] == "petg");
      else
        CHECK(read_json(dir / "batch/box/report.json")["connectors"]["material"] == "petg");
    }
  }
}
