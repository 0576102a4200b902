/// @file text_scanner.h
/// @brief A cursor over text bytes for the ASCII readers: whitespace-separated tokens, numbers
/// via std::from_chars, line tracking for error messages.
#pragma once

#include <charconv>
#include <cstdint>
#include <string_view>

namespace chopper {

class TextScanner {
 public:
  explicit TextScanner(std::string_view text) : text_(text) {}

  bool at_end() const { return pos_ >= text_.size(); }
  size_t line() const { return line_; }
  size_t position() const { return pos_; }

  /// Skip spaces and tabs (and, if @p newlines, line ends and '#' comments).
  void skip_space(bool newlines) {
    while (pos_ < text_.size()) {
      const char c = text_[pos_];
      if (c == ' ' || c == '\t' || c == '\r') {
        ++pos_;
      } else if (newlines && c == '\n') {
        ++line_;
        ++pos_;
      } else if (newlines && c == '#') {
        skip_line();
      } else {
        break;
      }
    }
  }
  /// Rest of the current line (without its end), and move past it.
  std::string_view rest_of_line() {
    const size_t begin = pos_;
    while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
    std::string_view s = text_.substr(begin, pos_ - begin);
    if (pos_ < text_.size()) {
      ++pos_;
      ++line_;
    }
    if (!s.empty() && s.back() == '\r') s.remove_suffix(1);
    return s;
  }
  void skip_line() { rest_of_line(); }
  /// Next token on the current line (empty at the line's end).
  std::string_view token() {
    skip_space(false);
    const size_t begin = pos_;
    while (pos_ < text_.size()) {
      const char c = text_[pos_];
      if (c == ' ' || c == '\t' || c == '\r' || c == '\n') break;
      ++pos_;
    }
    return text_.substr(begin, pos_ - begin);
  }
  /// Next token across lines (skipping comments); empty at the end of the text.
  std::string_view any_token() {
    skip_space(true);
    return token();
  }

 private:
  std::string_view text_;
  size_t pos_ = 0;
  size_t line_ = 1;
};

/// Parse a whole token as a number; false if it is not one.
template <typename T>
bool parse_number(std::string_view s, T& out) {
  if (s.empty()) return false;
  if (s.front() == '+') s.remove_prefix(1);
  const auto r = std::from_chars(s.data(), s.data() + s.size(), out);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

}  // namespace chopper
