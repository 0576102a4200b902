/// @file fit_test.h
/// @brief `chopper-vdb fit-test`: a small printable coupon to calibrate --clearance — one male
/// (a tab with one peg, or a dowel pin) and a bar of pockets at a range of clearances, each
/// labelled with its clearance. The tightest pocket the peg enters by hand is the printer's value.
#pragma once

#include <string>
#include <vector>

#include "progress.h"
#include "src/connectors/connector.h"

namespace chopper {

struct FitTestOptions {
  std::string output_dir;
  bool overwrite = false;
  ConnectorSpec spec;  ///< type prism or dowel, radius, depth ratio
  std::vector<double> clearances{0.10, 0.15, 0.20, 0.25, 0.30, 0.35, 0.40};
  double voxel_size = 0;  ///< 0 = radius / 25, at most 0.15 mm
};

struct FitTestResult {
  std::vector<std::string> files;   ///< relative to the output folder
  std::vector<double> pocket_x_mm;  ///< centre of each pocket along the bar
  std::string json;                 ///< what fit_test.json holds
};

/// Writes female.stl, male.stl (or pin.stl), fit_test.json and preview.png into the folder.
/// @throws InputError for bad options or an existing folder without overwrite
FitTestResult write_fit_test(const FitTestOptions& options, Progress& progress);

/// "0.1,0.15,0.2" → values. @throws InputError naming @p option.
std::vector<double> parse_clearances(const std::string& text,
                                     const std::string& option = "--clearances");

}  // namespace chopper
