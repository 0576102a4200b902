/// @file run_options.h
/// @brief What the user asked for: the command line (or a --config file) as plain values, in
/// INPUT's units where they are coordinates. run_settings.h turns them into stage parameters.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "fem/voxel_fem.h"
#include "src/connectors/annealing.h"
#include "src/connectors/connector.h"
#include "src/input/guidance.h"
#include "src/input/printer.h"
#include "src/search/beam_search.h"
#include "src/search/objectives.h"
#include "src/search/search_stage.h"

namespace chopper {

struct RunOptions {
  std::string input;
  std::string output_dir;
  std::string command_line;  ///< this run's, without its output folder (the runner-ups' reruns)
  PrinterBox printer;
  std::string units = "mm";
  double scale = 1.0;
  double voxel_size = 0;        ///< 0 = automatic (see resolution.h)
  double max_memory_bytes = 0;  ///< 0 = half the physical memory
  double max_file_bytes = 4.0 * (1ULL << 30);
  double interior_band_mm = 0;  ///< mm of true distance inside (0 = 3 voxels)
  double adaptivity = 0.001;    ///< remesh: flat cut faces merge (normals within 2.6°)
  /// mm: parts' outer surfaces put onto the input's (closed, oriented inputs) and simplified
  /// within this distance; 0 = the level set's surface as meshed
  double surface_tolerance = 0.01;
  bool close_holes = true;  ///< patch a scan's few small holes (vdbops::close_holes)
  bool rotate = true;       ///< parts may be turned to fit the printer
  bool overwrite = false;
  int threads = 0;
  double time_limit_s = 0;  ///< 0 = none; see stop_request.h and the README
  // search (Section 3 of the paper)
  int beam_width = 4;
  IndependentMode search_mode = IndependentMode::automatic;  ///< --search-mode
  double plane_spacing = 5.0;                                ///< mm
  double diversity = 0.1;                                    ///< × printer diagonal
  double search_voxels = 160;  ///< search-grid voxels along the model's longest side
  Weights weights;
  // connectors (Section 3.3); radius 0 = from the printer, clearance < 0 = from the material
  ConnectorSpec connector{ConnectorType::prism, 0.0, 1.5, 2.0, -1.0, 1.2};
  double connector_depth = 0;  ///< mm into each part; 0 = 2 × radius
  std::string material = "pla";
  AnnealParams anneal;
  // user guidance (Figure 11), in INPUT's coordinates and units
  std::vector<SeamRegion> avoid, prefer;  ///< --avoid / --prefer
  std::vector<std::string> paint;         ///< --paint PLYs (red = avoid, green = prefer)
  std::vector<FixedCut> cuts;             ///< --cut: fixed planes, applied first
  int max_parts = 0;                      ///< 0 = no limit
  // output
  bool pack = false;         ///< --pack: plates/plate_NN.3mf
  double plate_spacing = 5;  ///< mm between parts on a plate
  bool labels = true;        ///< deboss "N-M" on every cut face
  double label_depth = 0.6;  ///< mm
  double hollow_wall = 0;    ///< --hollow: mm of wall; 0 = solid parts
  // structure (Section 3.2.3): the FEM runs when `up` is given, unless `fem` is false
  std::optional<vdbops::Vec3> up;
  bool fem = true;
  fem::Support support = fem::Support::lowest;
  size_t fem_max_voxels = 1000000;  ///< above this the FEM grid is coarsened 2× per axis
  bool verify_fem = false;          ///< --verify-fem: check the voxel FEM against TetGen's
  double structure_weight = -1;     ///< α_structure; < 0 = 0.25 with FEM, else 0
};

}  // namespace chopper
