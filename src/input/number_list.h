/// @file number_list.h
/// @brief "X,Y,Z"-style option values: a fixed count of finite numbers separated by commas.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "src/errors.h"
#include "text_scanner.h"

namespace chopper {

/// @throws InputError "WHAT 'TEXT': expected COUNT comma-separated numbers (FORMAT)"
inline std::vector<double> parse_number_list(const std::string& text, size_t count,
                                             const std::string& what, const std::string& format) {
  std::vector<double> out;
  size_t at = 0;
  while (true) {
    const size_t end = std::min(text.find(',', at), text.size());
    std::string_view item(text.data() + at, end - at);
    while (!item.empty() && item.front() == ' ') item.remove_prefix(1);
    while (!item.empty() && item.back() == ' ') item.remove_suffix(1);
    double v = 0;
    if (!parse_number(item, v) || !std::isfinite(v)) break;
    out.push_back(v);
    if (end == text.size()) {
      if (out.size() == count) return out;
      break;
    }
    at = end + 1;
  }
  throw InputError(what + " '" + text + "': expected " + std::to_string(count) +
                   " comma-separated numbers (" + format + ")");
}

}  // namespace chopper
