#include "mesh_reader.h"
#include "src/errors.h"
#include "text_scanner.h"

namespace chopper {

ReadResult parse_off(const std::string& bytes, const std::string& name) {
  ReadResult r;
  r.format = "off";
  TextScanner s(bytes);
  auto fail = [&](const std::string& what) -> InputError {
    return InputError(name + ": line " + std::to_string(s.line()) + ": " + what);
  };
  std::string_view magic = s.any_token();
  // "OFF", "COFF", "NOFF", "CNOFF"...; the counts may follow on the same line.
  const bool colours = magic.find('C') != std::string_view::npos;
  const bool normals = magic.find('N') != std::string_view::npos;
  std::string_view first = magic;
  if (magic.size() >= 3 && magic.substr(magic.size() - 3) == "OFF") {
    first = s.any_token();
  } else if (magic.find("OFF") != std::string_view::npos) {
    throw fail("unsupported OFF variant '" + std::string(magic.substr(0, 10)) + "'");
  }
  uint64_t nv = 0, nf = 0, ne = 0;
  if (!parse_number(first, nv) || !parse_number(s.any_token(), nf) ||
      !parse_number(s.any_token(), ne))
    throw fail("expected vertex, face and edge counts");
  // Every vertex takes at least 6 bytes of text ("0 0 0\n"), every face at least 8.
  if (nv > bytes.size() / 6 || nf > bytes.size() / 8)
    throw fail("header claims " + std::to_string(nv) + " vertices and " + std::to_string(nf) +
               " faces, more than the file can hold");
  if (nv >= UINT32_MAX) throw fail("too many vertices");
  r.mesh.vertices.resize(nv);
  for (uint64_t i = 0; i < nv; ++i) {
    for (int c = 0; c < 3; ++c)
      if (!parse_number(s.any_token(), r.mesh.vertices[i][c]))
        throw fail("bad or missing coordinate of vertex " + std::to_string(i));
    if (normals || colours) s.skip_line();  // extra per-vertex fields
  }
  for (uint64_t f = 0; f < nf; ++f) {
    uint64_t n = 0;
    if (!parse_number(s.any_token(), n) || n < 3 || n > 1000000)
      throw fail("bad or missing vertex count of face " + std::to_string(f));
    std::vector<uint32_t> idx;
    for (uint64_t c = 0; c < n; ++c) {
      uint64_t k = 0;
      const std::string_view tok = s.token();
      if (!parse_number(tok, k)) {
        // A face that claims more corners than it lists (colour values follow early): keep
        // the corners it does list, if they make a polygon.
        if (c >= 3 && !tok.empty()) {
          ++r.repaired_faces;
          break;
        }
        throw fail("bad index in face " + std::to_string(f));
      }
      if (k >= nv)
        throw fail("face " + std::to_string(f) + " index " + std::to_string(k) + " out of range (" +
                   std::to_string(nv) + " vertices)");
      idx.push_back(uint32_t(k));
    }
    for (size_t k = 1; k + 1 < idx.size(); ++k)
      r.mesh.triangles.push_back({idx[0], idx[k], idx[k + 1]});
    s.skip_line();  // optional face colour
  }
  return r;
}

}  // namespace chopper
