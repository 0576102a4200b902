#include <cstring>

#include "mesh_reader.h"
#include "src/errors.h"
#include "text_scanner.h"

namespace chopper {
namespace {

/// Binary when the size matches the header's triangle count exactly (binary files may also
/// start with "solid"); otherwise ASCII when it starts with "solid".
bool looks_ascii(const std::string& bytes) {
  if (bytes.size() >= 84) {
    uint32_t count = 0;
    std::memcpy(&count, bytes.data() + 80, 4);
    if (84 + 50 * uint64_t(count) == bytes.size()) return false;
  }
  return bytes.compare(0, 5, "solid") == 0;
}

ReadResult parse_ascii(const std::string& bytes, const std::string& name) {
  ReadResult r;
  r.format = "stl-ascii";
  TextScanner s(bytes);
  auto fail = [&](const std::string& what) -> InputError {
    return InputError(name + ": line " + std::to_string(s.line()) + ": " + what);
  };
  std::string_view tok = s.any_token();  // "solid"
  s.skip_line();
  while (true) {
    tok = s.any_token();
    if (tok.empty() || tok == "endsolid") break;
    if (tok == "solid") {  // several solids in one file
      s.skip_line();
      continue;
    }
    if (tok != "facet")
      throw fail("expected 'facet', found '" + std::string(tok.substr(0, 40)) + "'");
    s.skip_line();
    if (s.any_token() != "outer" || s.token() != "loop") throw fail("expected 'outer loop'");
    uint32_t idx[3];
    for (int k = 0; k < 3; ++k) {
      if (s.any_token() != "vertex") throw fail("expected 'vertex'");
      vdbops::Vec3 p;
      for (int c = 0; c < 3; ++c)
        if (!parse_number(s.token(), p[c])) throw fail("bad vertex coordinate");
      idx[k] = static_cast<uint32_t>(r.mesh.vertices.size());
      r.mesh.vertices.push_back(p);
    }
    if (s.any_token() != "endloop") throw fail("expected 'endloop' (only triangles are allowed)");
    if (s.any_token() != "endfacet") throw fail("expected 'endfacet'");
    r.mesh.triangles.push_back({idx[0], idx[1], idx[2]});
  }
  return r;
}

}  // namespace

ReadResult parse_stl(const std::string& bytes, const std::string& name) {
  if (looks_ascii(bytes)) return parse_ascii(bytes, name);
  if (bytes.size() < 84)
    throw InputError(name + ": not an STL file (too short for a binary header, no ASCII 'solid')");
  uint32_t count = 0;
  std::memcpy(&count, bytes.data() + 80, 4);
  const uint64_t room = (bytes.size() - 84) / 50;
  if (uint64_t(count) > room) {
    bool text = true;
    for (size_t i = 0; i < std::min<size_t>(bytes.size(), 512); ++i) {
      const unsigned char c = static_cast<unsigned char>(bytes[i]);
      if (c < 9 || (c > 13 && c < 32) || c > 126) text = false;
    }
    if (text) throw InputError(name + ": not an STL file (text without 'solid ... facet')");
    throw InputError(name + ": truncated binary STL: header says " + std::to_string(count) +
                     " triangles, the file holds " + std::to_string(room));
  }
  if (count == 0) throw InputError(name + ": binary STL with zero triangles");
  ReadResult r;
  r.format = "stl-binary";
  r.mesh.vertices.reserve(size_t(count) * 3);
  r.mesh.triangles.reserve(count);
  const char* p = bytes.data() + 84;
  for (uint32_t t = 0; t < count; ++t, p += 50) {
    float v[9];
    std::memcpy(v, p + 12, sizeof v);
    const auto base = static_cast<uint32_t>(r.mesh.vertices.size());
    for (int k = 0; k < 3; ++k) r.mesh.vertices.emplace_back(v[3 * k], v[3 * k + 1], v[3 * k + 2]);
    r.mesh.triangles.push_back({base, base + 1, base + 2});
  }
  return r;
}

}  // namespace chopper
