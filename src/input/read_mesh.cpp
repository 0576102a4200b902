#include <sys/stat.h>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>

#include "mesh_reader.h"
#include "src/errors.h"

namespace chopper {
namespace {

std::string lower_extension(const std::string& path) {
  const size_t dot = path.find_last_of('.');
  const size_t slash = path.find_last_of('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string ext = path.substr(dot + 1);
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

}  // namespace

bool has_mesh_extension(const std::string& path) {
  const std::string ext = lower_extension(path);
  return ext == "stl" || ext == "obj" || ext == "ply" || ext == "off";
}

std::string read_file_bytes(const std::string& path, uint64_t max_bytes, const std::string& kind,
                            const std::string& limit_option) {
  struct stat st {};
  if (stat(path.c_str(), &st) != 0)
    throw InputError(path + ": cannot open: " + std::strerror(errno));
  if (S_ISDIR(st.st_mode)) throw InputError(path + ": is a directory, not a " + kind);
  if (!S_ISREG(st.st_mode)) throw InputError(path + ": is not a regular file");
  if (uint64_t(st.st_size) > max_bytes) {
    auto size = [](double b) {
      char text[32];
      const char* unit = b >= (1 << 30) ? "GiB" : b >= (1 << 20) ? "MiB" : "KiB";
      const double scale = b >= (1 << 30) ? (1 << 30) : b >= (1 << 20) ? (1 << 20) : (1 << 10);
      std::snprintf(text, sizeof text, "%.1f %s", b / scale, unit);
      return std::string(text);
    };
    throw InputError(path + ": file is " + size(double(st.st_size)) + ", over the limit of " +
                     size(double(max_bytes)) +
                     (limit_option.empty() ? "" : " (" + limit_option + ")"));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open: " + std::strerror(errno));
  std::string bytes(size_t(st.st_size), '\0');
  in.read(bytes.data(), std::streamsize(bytes.size()));
  if (in.gcount() != std::streamsize(bytes.size()))
    throw InputError(path + ": read error after " + std::to_string(in.gcount()) + " bytes");
  return bytes;
}

ReadResult read_mesh(const std::string& path, const ReadOptions& options) {
  const std::string bytes =
      read_file_bytes(path, options.max_file_bytes, "mesh file", "--max-file-size");
  if (bytes.empty()) throw InputError(path + ": file is empty");
  std::string ext = lower_extension(path);
  if (!has_mesh_extension(path)) {
    // Unknown extension: sniff the content.
    if (bytes.compare(0, 3, "ply") == 0)
      ext = "ply";
    else if (bytes.compare(0, 3, "OFF") == 0 || bytes.compare(0, 4, "COFF") == 0)
      ext = "off";
    else if (bytes.compare(0, 5, "solid") == 0 || bytes.size() >= 84)
      ext = "stl";
    else
      ext = "obj";
  }
  ReadResult r = ext == "stl"   ? parse_stl(bytes, path)
                 : ext == "obj" ? parse_obj(bytes, path)
                 : ext == "ply" ? parse_ply(bytes, path)
                                : parse_off(bytes, path);
  if (r.mesh.triangles.empty()) throw InputError(path + ": no triangles in the file");
  for (size_t i = 0; i < r.mesh.vertices.size(); ++i) {
    if (!vdbops::is_finite(r.mesh.vertices[i]))
      throw InputError(path + ": vertex " + std::to_string(i + 1) +
                       " has a NaN or infinite coordinate");
  }
  const size_t nv = r.mesh.vertices.size();
  for (size_t i = 0; i < r.mesh.triangles.size(); ++i)
    for (uint32_t v : r.mesh.triangles[i])
      if (v >= nv)
        throw InputError(path + ": face " + std::to_string(i + 1) + " refers to vertex " +
                         std::to_string(uint64_t(v) + 1) + " of " + std::to_string(nv));
  return r;
}

}  // namespace chopper
