/// @file png_image.h
/// @brief Writing an 8-bit RGB image as PNG (libpng).
#pragma once

#include <string>
#include <vector>

namespace chopper {

/// @p rgb holds w × h pixels, rows top to bottom. @throws std::runtime_error on failure.
void write_png(const std::string& path, int w, int h, const std::vector<unsigned char>& rgb);

}  // namespace chopper
