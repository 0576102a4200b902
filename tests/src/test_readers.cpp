#include <catch2/catch.hpp>

#include <cstring>
#include <fstream>

#include "src/errors.h"
#include "src/input/mesh_reader.h"
#include "src/kit/mesh_writer.h"
#include "test_common.h"

using chopper::InputError;
using chopper::read_mesh;

namespace {

std::string write_file(const test::TempDir& dir, const std::string& name,
                       const std::string& bytes) {
  const std::string path = dir / name;
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

template <typename T>
void put(std::string& s, T v, bool big_endian = false) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  if (big_endian) std::reverse(b, b + sizeof(T));
  s.append(b, sizeof(T));
}

std::string error_of(const std::string& path) {
  try {
    read_mesh(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("readers: binary STL round trip keeps every face", "[io]") {
  test::TempDir dir;
  const auto box = test::box_mesh({0, 0, 0}, {1, 2, 3});
  chopper::write_stl(dir / "box.stl", box);
  const auto r = read_mesh(dir / "box.stl");
  CHECK(r.format == "stl-binary");
  CHECK(r.mesh.triangles.size() == 12);
  CHECK(vdbops::signed_volume(r.mesh) == Approx(6.0));
}

TEST_CASE("readers: ASCII STL, including a binary file whose header starts with solid", "[io]") {
  test::TempDir dir;
  const std::string ascii =
      "solid t\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n"
      "   vertex 0 1 0\n  endloop\n endfacet\nendsolid t\n";
  const auto r = read_mesh(write_file(dir, "a.stl", ascii));
  CHECK(r.format == "stl-ascii");
  CHECK(r.mesh.triangles.size() == 1);
  std::string bin = "solid but binary";
  bin.resize(80, ' ');
  put<uint32_t>(bin, 1);
  for (float v : {0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f}) put(bin, v);
  bin.append(2, '\0');
  CHECK(read_mesh(write_file(dir, "b.stl", bin)).format == "stl-binary");
}

TEST_CASE("readers: OBJ forms, polygons and negative indices", "[io]") {
  test::TempDir dir;
  const std::string obj =
      "# comment\nmtllib x.mtl\no thing\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\n"
      "f 1/1/1 2/1/1 3/1/1 4/1/1\nf -4//1 -2//1 -1//1\nf 1/1 2/1 3/1\n";
  const auto r = read_mesh(write_file(dir, "q.obj", obj));
  CHECK(r.mesh.vertices.size() == 4);
  REQUIRE(r.mesh.triangles.size() == 4);  // quad fanned into 2, plus 2
  CHECK(r.mesh.triangles[2] == std::array<uint32_t, 3>{0, 2, 3});
  CHECK_THAT(error_of(write_file(dir, "bad.obj", "v 0 0 0\nv 1 0 0\nf 1 2 7\n")),
             Catch::Contains("line 3") && Catch::Contains("out of range"));
  CHECK_THAT(error_of(write_file(dir, "ovf.obj", "v 0 0 0\nf 1 2 99999999999999\n")),
             Catch::Contains("out of range"));
}

TEST_CASE("readers: PLY ascii, binary little and big endian, tristrips", "[io]") {
  test::TempDir dir;
  const std::string header_common =
      "element vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 2\nproperty list uchar int vertex_indices\nend_header\n";
  const std::string ascii =
      "ply\nformat ascii 1.0\n" + header_common + "0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n";
  CHECK(read_mesh(write_file(dir, "a.ply", ascii)).mesh.triangles.size() == 2);
  for (bool big : {false, true}) {
    std::string b = std::string("ply\nformat ") +
                    (big ? "binary_big_endian" : "binary_little_endian") + " 1.0\n" + header_common;
    for (float v : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f}) put(b, v, big);
    for (int f = 0; f < 2; ++f) {
      put<uint8_t>(b, 3);
      for (int32_t i : {0, f == 0 ? 2 : 1, f == 0 ? 1 : 3}) put(b, i, big);
    }
    const auto r = read_mesh(write_file(dir, big ? "be.ply" : "le.ply", b));
    CHECK(r.format == (big ? "ply-binary-be" : "ply-binary-le"));
    CHECK(r.mesh.triangles.size() == 2);
    CHECK(r.mesh.vertices[3].z == 1.0);
  }
  const std::string strips =
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
      "property float z\nelement tristrips 1\nproperty list int int vertex_indices\nend_header\n"
      "0 0 0\n1 0 0\n0 1 0\n1 1 0\n4 0 1 2 3\n";
  const auto s = read_mesh(write_file(dir, "s.ply", strips));
  CHECK(s.mesh.triangles.size() == 2);
  CHECK_THAT(
      error_of(write_file(dir, "lie.ply",
                          "ply\nformat binary_little_endian 1.0\nelement vertex 1000000\n"
                          "property float x\nproperty float y\nproperty float z\nend_header\n")),
      Catch::Contains("more than the file can hold"));
}

TEST_CASE("readers: OFF", "[io]") {
  test::TempDir dir;
  const auto r = read_mesh(write_file(
      dir, "t.off", "OFF\n# c\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n3 0 2 1\n"));
  CHECK(r.mesh.triangles.size() == 3);
  CHECK_THAT(error_of(write_file(dir, "bad.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 5\n")),
             Catch::Contains("out of range"));
}

TEST_CASE("readers: bad input is an InputError naming the file and the problem", "[io]") {
  test::TempDir dir;
  CHECK_THAT(error_of(dir / "missing.stl"),
             Catch::Contains("missing.stl") && Catch::Contains("cannot open"));
  CHECK_THAT(error_of(write_file(dir, "empty.stl", "")), Catch::Contains("empty"));
  CHECK_THAT(error_of(dir.path.string()), Catch::Contains("directory"));
  std::string trunc(80, ' ');
  put<uint32_t>(trunc, 4000000000u);
  trunc.append(100, '\0');
  CHECK_THAT(error_of(write_file(dir, "trunc.stl", trunc)),
             Catch::Contains("truncated binary STL") && Catch::Contains("4000000000"));
  CHECK_THAT(error_of(write_file(dir, "garbage.stl", std::string(300, 'x'))),
             Catch::Contains("not an STL"));
  CHECK_THAT(error_of(write_file(dir, "nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n")),
             Catch::Contains("NaN"));
  CHECK_THAT(error_of(write_file(dir, "inf.obj", "v 0 0 0\nv inf 0 0\nv 0 1 0\nf 1 2 3\n")),
             Catch::Contains("infinite"));
  CHECK_THAT(error_of(write_file(dir, "nofaces.obj", "v 0 0 0\nv 1 0 0\n")),
             Catch::Contains("no triangles"));
  CHECK_THAT(error_of(write_file(dir, "junk.obj", "hello world\n")), Catch::Contains("not an OBJ"));
  chopper::ReadOptions small;
  small.max_file_bytes = 10;
  CHECK_THROWS_WITH(read_mesh(write_file(dir, "big.obj", std::string(100, ' ')), small),
                    Catch::Contains("over the limit"));
}

// Findings of the fuzz targets (tests/fuzz), kept as regression tests.
TEST_CASE("readers: fuzz findings stay fixed", "[io][fuzz]") {
  // fuzz_ply: a face index of 2.2e34 was converted to int64 for the message (undefined).
  const std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0\n1 0 0\n0 1 0\n3 0 1 2.2222e34\n";
  try {
    chopper::parse_ply(ply, "f.ply");
    FAIL("no error");
  } catch (const chopper::InputError& e) {
    CHECK_THAT(e.what(), Catch::Contains("has index 2.2222e+34 out of range"));
  }
  // fuzz_ply: an element without properties claiming 2e9 entries looped 2e9 times (minutes).
  const std::string empty_element =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement junk 2000000009\nelement face 1\n"
      "property list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  CHECK(chopper::parse_ply(empty_element, "e.ply").mesh.triangles.size() == 1);
}
