/// @file text_lines.h
/// @brief The lines of a small settings-like text file that say something: a '#' starts a
/// comment, surrounding spaces are trimmed, blank lines are skipped. Region files and batch
/// lists share this reading.
#pragma once

#include <cctype>
#include <string>
#include <vector>

namespace chopper {

struct TextLine {
  int number = 0;  ///< 1-based line number in the file
  std::string text;
};

inline std::vector<TextLine> meaningful_lines(const std::string& text) {
  std::vector<TextLine> out;
  size_t start = 0;
  for (int n = 1; start < text.size(); ++n) {
    size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    std::string line = text.substr(start, end - start);
    start = end + 1;
    line = line.substr(0, line.find('#'));
    size_t a = 0, b = line.size();
    while (a < b && std::isspace(static_cast<unsigned char>(line[a]))) ++a;
    while (b > a && std::isspace(static_cast<unsigned char>(line[b - 1]))) --b;
    if (a < b) out.push_back({n, line.substr(a, b - a)});
  }
  return out;
}

}  // namespace chopper
