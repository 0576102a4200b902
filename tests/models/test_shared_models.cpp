// Every model of ../shared/models through the real executable: it must come out as a closed,
// manifold, outward-oriented mesh. CTest runs one test per model (CHOPPER_MODEL names it);
// without ../shared the suite says so and runs nothing.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "src/input/mesh_reader.h"
#include "test_common.h"

TEST_CASE("shared model: level set and remesh give a closed manifold part", "[models]") {
  const char* model = std::getenv("CHOPPER_MODEL");
  if (!model) {
    WARN("CHOPPER_MODEL not set: no ../shared/models here, or not run through ctest -L models");
    return;
  }
  // Inputs with nothing to print are refused with a clear one-line message instead.
  const std::map<std::string, std::string> refused = {
      {"alligator.obj", "flat"},  // a planar open sheet (z = 0 everywhere)
      {"woody.obj", "flat"},
      {"bunny_rangescan_bun000_rawgrid.ply", "range_grid"},  // no face element at all
  };
  const std::string name = std::filesystem::path(model).filename().string();
  if (refused.count(name)) {
    const auto r = test::run_chopper(std::string(model) + " --printer 100x100x100 -q -o " +
                                     (test::TempDir() / "out"));
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.output, Catch::StartsWith("chopper-vdb: ") && Catch::Contains(refused.at(name)));
    return;
  }
  auto mesh = chopper::read_mesh(model).mesh;
  vdbops::remove_unreferenced_vertices(mesh);
  const double longest = vdbops::bounds(mesh).max_side();
  test::TempDir dir;
  const std::string out = dir / "out";
  // Longest side 200 mm, voxel 1 mm: the level-set and remesh path at a coarse, fast setting.
  std::ostringstream scale;
  scale.precision(17);
  scale << 200.0 / longest;
  const auto r = test::run_chopper(std::string(model) + " --scale " + scale.str() +
                                   " --printer 1000x1000x1000 --voxel-size 1 -q -o " + out);
  INFO(model << "\n" << r.output);
  REQUIRE(r.exit_code == 0);
  std::ifstream in(out + "/report.json");
  const auto report = nlohmann::json::parse(in);
  REQUIRE(report["parts"].size() == 1);
  const auto part = chopper::read_mesh(out + "/" + report["parts"][0]["file"].get<std::string>());
  const auto topo = vdbops::analyze_topology(part.mesh);
  CHECK(topo.closed_manifold_oriented());
  CHECK(topo.signed_volume > 0);
  // The level set keeps the solid: a closed single-shell input's own volume (unless it is a
  // sliver under 5 % of its box, which a 1 mm voxel must inflate, or a broken/ file, whose
  // overlapping bodies make its signed volume no reference), or for the merged range
  // scans (199 overlapping open shells, where a lost inside leaves a one-voxel shell) the
  // volume of the hole-free remesh of the same bunny at the same size; within 15 %, as the
  // scans' open base is capped flat at the bounding box, which fills in under the belly.
  const double level_set = report["level_set"]["volume_mm3"];
  const auto& input = report["input"];
  const double input_volume = std::abs(input["signed_volume_mm3"].get<double>());
  double box_volume = 1;
  for (int a = 0; a < 3; ++a)
    box_volume *= input["bounding_box_mm"]["max"][a].get<double>() -
                  input["bounding_box_mm"]["min"][a].get<double>();
  const bool broken = std::filesystem::path(model).parent_path().filename() == "broken";
  if (input["closed"].get<bool>() && input["shells"] == 1 && input_volume > 0.05 * box_volume &&
      !broken)
    CHECK(level_set == Approx(input_volume).epsilon(0.1));
  if (name == "bunny_rangescans_merged.ply") {
    auto closed = chopper::read_mesh(std::filesystem::path(model).parent_path().parent_path() /
                                     "classic" / "bunny_closed.obj")
                      .mesh;
    const double s = 200.0 / vdbops::bounds(closed).max_side();
    CHECK(level_set ==
          Approx(vdbops::analyze_topology(closed).signed_volume * s * s * s).epsilon(0.15));
  }
}
