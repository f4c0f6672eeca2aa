#include "pgff/render/ply.h"

#include <fmt/format.h>

#include <bit>
#include <cstring>
#include <fstream>
#include <sstream>

#include "pgff/common/error.h"

namespace pgff::render {

namespace fs = std::filesystem;

const std::vector<float>* PlyCloud::Attribute(const std::string& name) const {
  for (const auto& [n, values] : attributes) {
    if (n == name) return &values;
  }
  return nullptr;
}

namespace {

static_assert(std::endian::native == std::endian::little, "the PLY reader assumes a little-endian host");

enum class Kind { kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat32, kFloat64 };

struct Property {
  std::string name;
  Kind kind;
};

bool ParseKind(const std::string& t, Kind& kind) {
  static const std::pair<const char*, Kind> kNames[] = {
      {"char", Kind::kInt8},      {"int8", Kind::kInt8},       {"uchar", Kind::kUint8},
      {"uint8", Kind::kUint8},    {"short", Kind::kInt16},     {"int16", Kind::kInt16},
      {"ushort", Kind::kUint16},  {"uint16", Kind::kUint16},   {"int", Kind::kInt32},
      {"int32", Kind::kInt32},    {"uint", Kind::kUint32},     {"uint32", Kind::kUint32},
      {"float", Kind::kFloat32},  {"float32", Kind::kFloat32}, {"double", Kind::kFloat64},
      {"float64", Kind::kFloat64}};
  for (const auto& [n, k] : kNames) {
    if (t == n) {
      kind = k;
      return true;
    }
  }
  return false;
}

std::size_t SizeOf(Kind kind) {
  switch (kind) {
    case Kind::kInt8:
    case Kind::kUint8:
      return 1;
    case Kind::kInt16:
    case Kind::kUint16:
      return 2;
    case Kind::kInt32:
    case Kind::kUint32:
    case Kind::kFloat32:
      return 4;
    case Kind::kFloat64:
      return 8;
  }
  return 0;
}

template <typename T>
float Load(const char* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  return static_cast<float>(v);
}

float Decode(Kind kind, const char* p) {
  switch (kind) {
    case Kind::kInt8:
      return Load<std::int8_t>(p);
    case Kind::kUint8:
      return Load<std::uint8_t>(p);
    case Kind::kInt16:
      return Load<std::int16_t>(p);
    case Kind::kUint16:
      return Load<std::uint16_t>(p);
    case Kind::kInt32:
      return Load<std::int32_t>(p);
    case Kind::kUint32:
      return Load<std::uint32_t>(p);
    case Kind::kFloat32:
      return Load<float>(p);
    case Kind::kFloat64:
      return Load<double>(p);
  }
  return 0.0f;
}

struct Header {
  bool binary = true;
  std::size_t count = 0;
  std::vector<Property> properties;
};

Header ParseHeader(std::istream& in, const fs::path& path) {
  auto fail = [&path](const std::string& what) {
    return InputError(fmt::format("{}: {}", path.string(), what));
  };
  std::string line;
  if (!std::getline(in, line) || line.substr(0, 3) != "ply") throw fail("not a PLY file (no 'ply' magic)");
  Header header;
  bool in_vertex = false, seen_vertex = false, seen_format = false;
  int line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream words(line);
    std::string keyword;
    words >> keyword;
    if (keyword == "end_header") break;
    if (keyword == "format") {
      std::string format;
      words >> format;
      if (format == "ascii") {
        header.binary = false;
      } else if (format != "binary_little_endian") {
        throw fail(fmt::format("header line {}: format '{}' is not supported (binary_little_endian or ascii)",
                               line_no, format));
      }
      seen_format = true;
    } else if (keyword == "element") {
      std::string name;
      std::size_t count = 0;
      words >> name >> count;
      if (!seen_vertex && name != "vertex") {
        throw fail(
            fmt::format("header line {}: the first element is '{}', expected 'vertex'", line_no, name));
      }
      in_vertex = !seen_vertex;
      if (in_vertex) header.count = count;
      seen_vertex = true;
    } else if (keyword == "property" && in_vertex) {
      std::string type, name;
      words >> type >> name;
      Property property{name, Kind::kFloat32};
      if (type == "list" || !ParseKind(type, property.kind)) {
        throw fail(fmt::format("header line {}: vertex property '{}' of type '{}' is not supported", line_no,
                               name, type));
      }
      header.properties.push_back(property);
    }
  }
  if (!in) throw fail("the header has no end_header line");
  if (!seen_format || !seen_vertex) throw fail("the header has no format or no vertex element");
  return header;
}

}  // namespace

PlyCloud ReadPly(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(fmt::format("{}: cannot open", path.string()));
  const Header header = ParseHeader(in, path);
  int ix = -1, iy = -1, iz = -1;
  PlyCloud cloud;
  std::vector<int> slot(header.properties.size(), -1);  // attribute index per property, or -1 for x/y/z
  for (std::size_t i = 0; i < header.properties.size(); ++i) {
    const std::string& n = header.properties[i].name;
    if (n == "x")
      ix = static_cast<int>(i);
    else if (n == "y")
      iy = static_cast<int>(i);
    else if (n == "z")
      iz = static_cast<int>(i);
    else {
      slot[i] = static_cast<int>(cloud.attributes.size());
      cloud.attributes.push_back({n, std::vector<float>(header.count)});
    }
  }
  if (ix < 0 || iy < 0 || iz < 0) throw InputError(fmt::format("{}: vertex has no x, y, z", path.string()));
  cloud.positions.resize(header.count);
  std::vector<float> row(header.properties.size());
  auto store = [&](std::size_t k) {
    cloud.positions[k] = {row[ix], row[iy], row[iz]};
    for (std::size_t i = 0; i < row.size(); ++i) {
      if (slot[i] >= 0) cloud.attributes[slot[i]].second[k] = row[i];
    }
  };
  if (header.binary) {
    std::size_t stride = 0;
    std::vector<std::size_t> offsets;
    for (const Property& p : header.properties) {
      offsets.push_back(stride);
      stride += SizeOf(p.kind);
    }
    std::vector<char> data(stride * header.count);
    in.read(data.data(), static_cast<std::streamsize>(data.size()));
    if (static_cast<std::size_t>(in.gcount()) != data.size()) {
      throw InputError(fmt::format("{}: truncated: {} vertices of {} bytes announced, {} bytes present",
                                   path.string(), header.count, stride, in.gcount()));
    }
    for (std::size_t k = 0; k < header.count; ++k) {
      const char* base = data.data() + k * stride;
      for (std::size_t i = 0; i < row.size(); ++i)
        row[i] = Decode(header.properties[i].kind, base + offsets[i]);
      store(k);
    }
  } else {
    for (std::size_t k = 0; k < header.count; ++k) {
      for (float& v : row) {
        double d = 0;
        if (!(in >> d))
          throw InputError(fmt::format("{}: vertex {}: expected {} numbers", path.string(), k, row.size()));
        v = static_cast<float>(d);
      }
      store(k);
    }
  }
  return cloud;
}

void WritePly(const fs::path& path, const PlyCloud& cloud) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw RuntimeError(fmt::format("{}: cannot open for writing", path.string()));
  out << "ply\nformat binary_little_endian 1.0\ncomment written by pgff render\n"
      << "element vertex " << cloud.Size() << "\nproperty float x\nproperty float y\nproperty float z\n";
  for (const auto& [name, values] : cloud.attributes) {
    PGFF_CHECK(values.size() == cloud.Size(), "attribute {} has {} values for {} points", name, values.size(),
               cloud.Size());
    out << "property float " << name << '\n';
  }
  out << "end_header\n";
  std::vector<float> row(3 + cloud.attributes.size());
  for (std::size_t k = 0; k < cloud.Size(); ++k) {
    row[0] = cloud.positions[k].x();
    row[1] = cloud.positions[k].y();
    row[2] = cloud.positions[k].z();
    for (std::size_t a = 0; a < cloud.attributes.size(); ++a) row[3 + a] = cloud.attributes[a].second[k];
    out.write(reinterpret_cast<const char*>(row.data()),
              static_cast<std::streamsize>(row.size() * sizeof(float)));
  }
  if (!out) throw RuntimeError(fmt::format("{}: write failed", path.string()));
}

}  // namespace pgff::render
