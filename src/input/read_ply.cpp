#include <array>
#include <cstdio>
#include <cstring>

#include "mesh_reader.h"
#include "src/errors.h"
#include "text_scanner.h"

namespace chopper {
namespace {

enum class Type { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64, Invalid };

Type parse_type(std::string_view s) {
  if (s == "char" || s == "int8") return Type::Int8;
  if (s == "uchar" || s == "uint8") return Type::UInt8;
  if (s == "short" || s == "int16") return Type::Int16;
  if (s == "ushort" || s == "uint16") return Type::UInt16;
  if (s == "int" || s == "int32") return Type::Int32;
  if (s == "uint" || s == "uint32") return Type::UInt32;
  if (s == "float" || s == "float32") return Type::Float32;
  if (s == "double" || s == "float64") return Type::Float64;
  return Type::Invalid;
}

size_t type_size(Type t) {
  switch (t) {
    case Type::Int8:
    case Type::UInt8:
      return 1;
    case Type::Int16:
    case Type::UInt16:
      return 2;
    case Type::Int32:
    case Type::UInt32:
    case Type::Float32:
      return 4;
    case Type::Float64:
      return 8;
    default:
      return 0;
  }
}

struct Property {
  std::string name;
  Type type = Type::Invalid;
  bool list = false;
  Type count_type = Type::Invalid;
};

struct Element {
  std::string name;
  uint64_t count = 0;
  std::vector<Property> props;
};

/// Reads values of any PLY type from ASCII or binary (either endianness) data.
class ValueReader {
 public:
  ValueReader(const std::string& bytes, size_t pos, int format, const std::string& name)
      : bytes_(bytes), pos_(pos), format_(format), name_(name), text_(bytes) {
    if (format_ == 0) {
      // Move the text scanner to the body.
      while (text_.position() < pos_ && !text_.at_end()) text_.skip_line();
    }
  }

  double read(Type t) {
    if (format_ == 0) {
      double v = 0;
      const std::string_view tok = text_.any_token();
      if (!parse_number(tok, v))
        throw InputError(name_ + ": PLY body ended early or has a bad number");
      return v;
    }
    const size_t n = type_size(t);
    if (pos_ + n > bytes_.size()) throw InputError(name_ + ": PLY body is truncated");
    unsigned char b[8];
    std::memcpy(b, bytes_.data() + pos_, n);
    pos_ += n;
    if (format_ == 2) std::reverse(b, b + n);  // big endian
    switch (t) {
      case Type::Int8:
        return double(int8_t(b[0]));
      case Type::UInt8:
        return double(b[0]);
      case Type::Int16: {
        int16_t v;
        std::memcpy(&v, b, 2);
        return v;
      }
      case Type::UInt16: {
        uint16_t v;
        std::memcpy(&v, b, 2);
        return v;
      }
      case Type::Int32: {
        int32_t v;
        std::memcpy(&v, b, 4);
        return v;
      }
      case Type::UInt32: {
        uint32_t v;
        std::memcpy(&v, b, 4);
        return v;
      }
      case Type::Float32: {
        float v;
        std::memcpy(&v, b, 4);
        return v;
      }
      case Type::Float64: {
        double v;
        std::memcpy(&v, b, 8);
        return v;
      }
      default:
        return 0;
    }
  }
  size_t remaining() const {
    return format_ == 0 ? bytes_.size() - text_.position() : bytes_.size() - pos_;
  }

 private:
  const std::string& bytes_;
  size_t pos_;
  int format_;  // 0 ascii, 1 little endian, 2 big endian
  const std::string& name_;
  TextScanner text_;
};

}  // namespace

ReadResult parse_ply(const std::string& bytes, const std::string& name) {
  const size_t header_end = bytes.find("end_header");
  if (bytes.compare(0, 3, "ply") != 0 || header_end == std::string::npos)
    throw InputError(name + ": not a PLY file (no 'ply' ... 'end_header')");
  TextScanner h(std::string_view(bytes).substr(0, header_end));
  int format = -1;
  std::vector<Element> elements;
  h.skip_line();
  while (!h.at_end()) {
    const std::string_view key = h.token();
    if (key == "format") {
      const std::string_view f = h.token();
      format = f == "ascii"                  ? 0
               : f == "binary_little_endian" ? 1
               : f == "binary_big_endian"    ? 2
                                             : -1;
      if (format < 0) throw InputError(name + ": unknown PLY format '" + std::string(f) + "'");
    } else if (key == "element") {
      Element e;
      e.name = std::string(h.token());
      if (!parse_number(h.token(), e.count))
        throw InputError(name + ": bad count for PLY element '" + e.name + "'");
      elements.push_back(e);
    } else if (key == "property") {
      if (elements.empty()) throw InputError(name + ": PLY property before any element");
      Property p;
      std::string_view t = h.token();
      if (t == "list") {
        p.list = true;
        p.count_type = parse_type(h.token());
        t = h.token();
      }
      p.type = parse_type(t);
      p.name = std::string(h.token());
      if (p.type == Type::Invalid || (p.list && p.count_type == Type::Invalid))
        throw InputError(name + ": bad PLY property type for '" + p.name + "'");
      elements.back().props.push_back(p);
    }
    h.skip_line();
  }
  if (format < 0) throw InputError(name + ": PLY header has no format line");
  size_t body = bytes.find('\n', header_end);
  body = body == std::string::npos ? bytes.size() : body + 1;

  // A header that lies: fixed-size elements must fit in the file.
  for (const Element& e : elements) {
    uint64_t per = 0;  // fewest bytes one element can take
    for (const Property& p : e.props) per += p.list ? type_size(p.count_type) : type_size(p.type);
    if (format == 0) per = 2 * e.props.size();  // a digit and a separator each
    if (per && e.count > (bytes.size() - body) / per + 1)
      throw InputError(name + ": PLY header claims " + std::to_string(e.count) + " " + e.name +
                       " elements, more than the file can hold");
  }

  ReadResult r;
  r.format = format == 0 ? "ply-ascii" : format == 1 ? "ply-binary-le" : "ply-binary-be";
  ValueReader in(bytes, body, format, name);
  std::vector<double> list;
  for (const Element& e : elements) {
    const bool is_vertex = e.name == "vertex";
    const bool is_face = e.name == "face";
    const bool is_strip = e.name == "tristrips";
    int ix = -1, iy = -1, iz = -1, ic[3] = {-1, -1, -1};
    for (size_t k = 0; k < e.props.size(); ++k) {
      const std::string& n = e.props[k].name;
      if (n == "x") ix = int(k);
      if (n == "y") iy = int(k);
      if (n == "z") iz = int(k);
      if (e.props[k].list) continue;
      if (n == "red" || n == "diffuse_red") ic[0] = int(k);
      if (n == "green" || n == "diffuse_green") ic[1] = int(k);
      if (n == "blue" || n == "diffuse_blue") ic[2] = int(k);
    }
    if (is_vertex && (ix < 0 || iy < 0 || iz < 0))
      throw InputError(name + ": PLY vertex element lacks x, y or z");
    const bool coloured = is_vertex && ic[0] >= 0 && ic[1] >= 0 && ic[2] >= 0;
    // An element without properties occupies no bytes, whatever its count claims.
    if (e.props.empty()) continue;
    for (uint64_t i = 0; i < e.count; ++i) {
      vdbops::Vec3 p;
      std::array<float, 3> colour{0, 0, 0};
      for (size_t k = 0; k < e.props.size(); ++k) {
        const Property& prop = e.props[k];
        if (!prop.list) {
          const double v = in.read(prop.type);
          if (int(k) == ix)
            p.x = v;
          else if (int(k) == iy)
            p.y = v;
          else if (int(k) == iz)
            p.z = v;
          for (int c = 0; c < 3; ++c)
            if (int(k) == ic[c])
              // Integer channels are 0..255 (or their type's range), float ones 0..1.
              colour[c] = float(prop.type == Type::Float32 || prop.type == Type::Float64 ? v
                                : prop.type == Type::UInt16 ? v / 65535.0
                                                            : v / 255.0);
          continue;
        }
        const double n = in.read(prop.count_type);
        if (!(n >= 0) || n > double(in.remaining()))
          throw InputError(name + ": PLY list of length " + std::to_string(n) + " in element " +
                           e.name + " " + std::to_string(i) + " runs past the end of the file");
        list.resize(size_t(n));
        for (double& v : list) v = in.read(prop.type);
        const bool indices = prop.name == "vertex_indices" || prop.name == "vertex_index";
        if (!indices || (!is_face && !is_strip)) continue;
        auto index = [&](double v) -> uint32_t {
          if (!(v >= 0) || v >= 4294967295.0) {
            char text[64];
            std::snprintf(text, sizeof text, "%.17g", v);
            throw InputError(name + ": PLY face " + std::to_string(i) + " has index " + text +
                             " out of range");
          }
          return uint32_t(v);
        };
        if (is_face) {
          if (list.size() < 3) continue;
          for (size_t t = 1; t + 1 < list.size(); ++t)
            r.mesh.triangles.push_back({index(list[0]), index(list[t]), index(list[t + 1])});
        } else {
          // Triangle strips, -1 restarts; every other triangle flips its winding.
          size_t start = 0;
          for (size_t t = 0; t < list.size(); ++t) {
            if (list[t] < 0) {
              start = t + 1;
              continue;
            }
            if (t - start < 2) continue;
            const uint32_t a = index(list[t - 2]), b = index(list[t - 1]), c = index(list[t]);
            if ((t - start) % 2 == 0)
              r.mesh.triangles.push_back({a, b, c});
            else
              r.mesh.triangles.push_back({b, a, c});
          }
        }
      }
      if (is_vertex) r.mesh.vertices.push_back(p);
      if (coloured) r.vertex_colours.push_back(colour);
    }
  }
  if (r.mesh.triangles.empty())
    for (const Element& e : elements)
      if (e.name == "range_grid")
        throw InputError(name +
                         ": PLY range_grid without faces is not supported (triangulate "
                         "the range scan first)");
  return r;
}

}  // namespace chopper
