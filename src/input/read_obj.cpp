#include "mesh_reader.h"
#include "src/errors.h"
#include "text_scanner.h"

namespace chopper {

ReadResult parse_obj(const std::string& bytes, const std::string& name) {
  ReadResult r;
  r.format = "obj";
  TextScanner s(bytes);
  auto fail = [&](size_t line, const std::string& what) -> InputError {
    return InputError(name + ": line " + std::to_string(line) + ": " + what);
  };
  std::vector<int64_t> poly;
  bool any_directive = false;
  while (!s.at_end()) {
    s.skip_space(false);
    const size_t line = s.line();
    const std::string_view key = s.token();
    if (key == "v") {
      any_directive = true;
      vdbops::Vec3 p;
      for (int c = 0; c < 3; ++c)
        if (!parse_number(s.token(), p[c])) throw fail(line, "bad vertex coordinate");
      r.mesh.vertices.push_back(p);
    } else if (key == "f" || key == "fo") {
      any_directive = true;
      poly.clear();
      for (std::string_view tok = s.token(); !tok.empty(); tok = s.token()) {
        const std::string_view first = tok.substr(0, tok.find('/'));  // v, v/vt, v//vn, v/vt/vn
        int64_t idx = 0;
        if (!parse_number(first, idx) || idx == 0)
          throw fail(line, "bad face index '" + std::string(tok.substr(0, 40)) + "'");
        const int64_t n = int64_t(r.mesh.vertices.size());
        const int64_t resolved = idx < 0 ? n + idx : idx - 1;  // negative: relative to the end
        if (resolved < 0 || resolved >= n)
          throw fail(line, "face index " + std::to_string(idx) + " out of range (" +
                               std::to_string(n) + " vertices so far)");
        poly.push_back(resolved);
      }
      if (poly.size() < 3) throw fail(line, "face with fewer than 3 vertices");
      for (size_t k = 1; k + 1 < poly.size(); ++k)
        r.mesh.triangles.push_back({uint32_t(poly[0]), uint32_t(poly[k]), uint32_t(poly[k + 1])});
    } else if (!key.empty() && key[0] != '#') {
      // vt, vn, g, o, s, usemtl, mtllib, l, p ...: not geometry we use.
      if (key == "vt" || key == "vn" || key == "g" || key == "o" || key == "s" || key == "usemtl" ||
          key == "mtllib" || key == "l" || key == "vp")
        any_directive = true;
      else if (!any_directive)
        throw fail(line,
                   "not an OBJ file (unknown directive '" + std::string(key.substr(0, 20)) + "')");
    }
    s.skip_line();
    if (r.mesh.vertices.size() > UINT32_MAX - 1) throw fail(line, "more than 4 billion vertices");
  }
  return r;
}

}  // namespace chopper
