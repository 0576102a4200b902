/// @file stress_image.h
/// @brief stress.png: the von Mises stress under self-weight seen from the side — for each
/// pixel the highest stress of the interior samples behind it (a maximum-intensity projection
/// along a horizontal axis), blue (none) to red (the model's 99th percentile and above), seams
/// in black, the up direction upwards; a caption and a colour bar labelled in MPa.
#pragma once

#include <string>
#include <vector>

#include "fem/voxel_fem.h"
#include "vdb_ops/geometry.h"
#include "vdb_ops/sdf_sampling.h"

namespace chopper {

/// @param stress   per interior sample, MPa
/// @param on_seam  per interior sample: lies on a cut
/// @param up       unit vector drawn upwards
void render_stress_image(const vdbops::SolidSamples& samples,
                         const std::vector<fem::Stress>& stress, const std::vector<char>& on_seam,
                         const vdbops::Vec3& up, double voxel, const std::string& path);

/// A stress in MPa as the colour bar writes it: three significant digits, no exponent.
std::string mpa_text(double mpa);

}  // namespace chopper
