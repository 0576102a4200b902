/// @file stress_image.h
/// @brief stress.png: the structural load seen from the side — for each pixel the highest load
/// of the interior samples behind it (a maximum-intensity projection along a horizontal axis),
/// blue (none) to red (the model's 99th percentile and above); seams drawn in black.
#pragma once

#include <string>
#include <vector>

#include "vdb_ops/geometry.h"
#include "vdb_ops/sdf_sampling.h"

namespace chopper {

/// @param load     per interior sample, ≥ 0
/// @param on_seam  per interior sample: lies on a cut
/// @param up       unit vector drawn upwards
void render_stress_image(const vdbops::SolidSamples& samples, const std::vector<double>& load,
                         const std::vector<char>& on_seam, const vdbops::Vec3& up, double voxel,
                         const std::string& path);

}  // namespace chopper
