#include "mesh_writer.h"

#include <cstring>
#include <fstream>
#include <stdexcept>

namespace chopper {

void write_stl(const std::string& path, const vdbops::TriangleMesh& mesh) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error(path + ": cannot create file");
  char header[80] = {};
  std::strncpy(header, "binary STL written by chopper-vdb", sizeof header - 1);
  out.write(header, 80);
  const auto count = static_cast<uint32_t>(mesh.triangles.size());
  out.write(reinterpret_cast<const char*>(&count), 4);
  std::vector<char> buffer(size_t(count) * 50);
  char* p = buffer.data();
  for (const auto& t : mesh.triangles) {
    const vdbops::Vec3 &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
    const vdbops::Vec3 n = vdbops::normalized(vdbops::cross(b - a, c - a));
    const float v[12] = {float(n.x), float(n.y), float(n.z), float(a.x), float(a.y), float(a.z),
                         float(b.x), float(b.y), float(b.z), float(c.x), float(c.y), float(c.z)};
    std::memcpy(p, v, sizeof v);
    std::memset(p + 48, 0, 2);
    p += 50;
  }
  out.write(buffer.data(), std::streamsize(buffer.size()));
  if (!out) throw std::runtime_error(path + ": write failed");
}

void write_obj(const std::string& path, const vdbops::TriangleMesh& mesh) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot create file");
  out.precision(9);
  for (const auto& v : mesh.vertices) out << "v " << v.x << ' ' << v.y << ' ' << v.z << '\n';
  for (const auto& t : mesh.triangles)
    out << "f " << t[0] + 1 << ' ' << t[1] + 1 << ' ' << t[2] + 1 << '\n';
  if (!out) throw std::runtime_error(path + ": write failed");
}

}  // namespace chopper
