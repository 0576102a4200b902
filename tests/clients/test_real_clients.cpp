// The real-client checks (CTest label "clients", one test per line of
// tools/bench/benchmark_models.tsv): the model through chopper-vdb, then every part and pin
// through admesh (0 disconnected, 0 degenerate facets) and PrusaSlicer (--info says manifold =
// yes, and it slices to G-code), and the volume accounting: Σ parts − pegs + pockets equals the
// model's volume (the input's for closed inputs, else the level set's) within 0.5 %.
#include <catch2/catch.hpp>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>

#include "test_common.h"

namespace fs = std::filesystem;

namespace {

/// The first number after "LABEL :" in admesh's report (the count before its own repairs).
long admesh_count(const std::string& report, const std::string& label) {
  std::smatch m;
  if (!std::regex_search(report, m, std::regex(label + R"(\s*:\s*(\d+))"))) return -1;
  return std::stol(m[1]);
}

}  // namespace

TEST_CASE("clients: every part passes admesh and PrusaSlicer, and the volumes add up",
          "[clients]") {
  const char* job = std::getenv("CHOPPER_CLIENT_JOB");
  REQUIRE(job != nullptr);  // set by CTest: name|file|printer|size
  std::vector<std::string> f;
  std::stringstream in(job);
  for (std::string item; std::getline(in, item, '|');) f.push_back(item);
  REQUIRE(f.size() == 4);
  const std::string name = f[0], printer = f[2];
  const std::string path = f[1].rfind("samples/", 0) == 0
                               ? std::string(CHOPPER_SOURCE_DIR) + "/" + f[1]
                               : test::shared_models_dir() + "/" + f[1];
  REQUIRE(fs::exists(path));
  double scale = 1;
  if (f[3] != "-") {
    const auto info = test::run_chopper("info " + path);
    REQUIRE(info.exit_code == 0);
    const auto box = nlohmann::json::parse(info.output)["bounding_box_mm"];
    double longest = 0;
    for (int k = 0; k < 3; ++k)
      longest = std::max(longest, box["max"][k].get<double>() - box["min"][k].get<double>());
    scale = std::stod(f[3]) / longest;
  }
  test::TempDir dir;
  const auto run = test::run_chopper(path + " -p " + printer + " --scale " + std::to_string(scale) +
                                     " -q -o " + (dir / "o"));
  INFO(name << ": " << run.output);
  REQUIRE(run.exit_code == 0);
  std::ifstream report_file(dir / "o/report.json");
  const auto report = nlohmann::json::parse(report_file);

  std::vector<std::string> files;
  for (const auto& p : report["parts"]) files.push_back(p["file"]);
  for (const auto& p : report["connectors"]["pins"]) files.push_back(p["file"]);
  int admesh_ok = 0, manifold = 0, sliced = 0;
  // PrusaSlicer's default bed is smaller than some printers here: give it this printer's.
  double size[3];
  REQUIRE(std::sscanf(printer.c_str(), "%lfx%lfx%lf", &size[0], &size[1], &size[2]) == 3);
  char bed[160];
  std::snprintf(bed, sizeof bed, "--bed-shape 0x0,%gx0,%gx%g,0x%g --max-print-height %g", size[0],
                size[0], size[1], size[1], size[2]);
  for (const std::string& file : files) {
    const std::string stl = dir / ("o/" + file);
    INFO(file);
    const auto a = test::run_command("admesh " + stl);
    REQUIRE(a.exit_code == 0);
    const bool clean = admesh_count(a.output, "Total disconnected facets") == 0 &&
                       admesh_count(a.output, "Degenerate facets") == 0;
    CHECK(clean);
    admesh_ok += clean;
    const auto i = test::run_command("prusa-slicer --info " + stl);
    const bool is_manifold =
        i.exit_code == 0 && i.output.find("manifold = yes") != std::string::npos;
    CHECK(is_manifold);
    manifold += is_manifold;
    const std::string gcode = dir / "part.gcode";
    const auto s = test::run_command("prusa-slicer --export-gcode --dont-arrange " +
                                     std::string(bed) + " -o " + gcode + " " + stl);
    const bool ok = s.exit_code == 0 && fs::exists(gcode) && fs::file_size(gcode) > 1000;
    CHECK(ok);
    sliced += ok;
    fs::remove(gcode);
  }
  const auto& c = report["connectors"];
  const double parts = report["search"]["parts_volume_mm3"].get<double>() -
                       c["pegs_volume_mm3"].get<double>() + c["pockets_volume_mm3"].get<double>();
  const bool closed = report["input"]["closed"].get<bool>();
  // The input's own volume when it has one (closed), else the level set's (the report's input
  // statistics are in scaled millimetres already).
  const double model = closed ? std::abs(report["input"]["signed_volume_mm3"].get<double>())
                              : report["level_set"]["volume_mm3"].get<double>();
  CHECK(parts == Approx(model).epsilon(0.005));
  // One line per model for the benchmark table (ctest -V -L clients | grep CLIENTS).
  std::printf(
      "CLIENTS | %s | %zu files | admesh clean %d | manifold %d | sliced %d | volume "
      "ratio %.4f (%s) |\n",
      name.c_str(), files.size(), admesh_ok, manifold, sliced, parts / model,
      closed ? "input" : "level set");
}
