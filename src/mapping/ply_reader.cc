// Binary little-endian PLY reader: header parse, then the vertex rows decoded by property type.
#include <algorithm>
#include <bit>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>
#include <vector>

#include "pgff/common/error.h"
#include "pgff/mapping/ply_io.h"

namespace pgff {
namespace {

static_assert(std::endian::native == std::endian::little, "the PLY reader decodes little-endian in place");

enum class PlyType { kInt8, kUInt8, kInt16, kUInt16, kInt32, kUInt32, kFloat32, kFloat64 };

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::kFloat32;
  bool is_list = false;
};

struct PlyElement {
  std::string name;
  std::size_t count = 0;
  std::vector<PlyProperty> properties;
};

[[noreturn]] void Fail(const std::string& path, const std::string& what) {
  throw InputError(fmt::format("{}: {}", path, what));
}

bool ParseType(const std::string& word, PlyType& type) {
  static const std::pair<const char*, PlyType> kTypes[] = {
      {"char", PlyType::kInt8},      {"int8", PlyType::kInt8},       {"uchar", PlyType::kUInt8},
      {"uint8", PlyType::kUInt8},    {"short", PlyType::kInt16},     {"int16", PlyType::kInt16},
      {"ushort", PlyType::kUInt16},  {"uint16", PlyType::kUInt16},   {"int", PlyType::kInt32},
      {"int32", PlyType::kInt32},    {"uint", PlyType::kUInt32},     {"uint32", PlyType::kUInt32},
      {"float", PlyType::kFloat32},  {"float32", PlyType::kFloat32}, {"double", PlyType::kFloat64},
      {"float64", PlyType::kFloat64}};
  for (const auto& [name, t] : kTypes) {
    if (word == name) {
      type = t;
      return true;
    }
  }
  return false;
}

std::size_t TypeSize(PlyType type) {
  switch (type) {
    case PlyType::kInt8:
    case PlyType::kUInt8:
      return 1;
    case PlyType::kInt16:
    case PlyType::kUInt16:
      return 2;
    case PlyType::kInt32:
    case PlyType::kUInt32:
    case PlyType::kFloat32:
      return 4;
    case PlyType::kFloat64:
      return 8;
  }
  return 0;
}

/// dst[i] = row i's value at offset, for count rows of row bytes: one tight loop per property and type.
template <typename T>
void DecodeColumn(const char* rows, std::size_t row, std::size_t offset, std::size_t count, float* dst,
                  std::size_t dst_stride) {
  for (std::size_t i = 0; i < count; ++i) {
    T v;
    std::memcpy(&v, rows + i * row + offset, sizeof(T));
    dst[i * dst_stride] = static_cast<float>(v);
  }
}

void DecodeColumn(PlyType type, const char* rows, std::size_t row, std::size_t offset, std::size_t count,
                  float* dst, std::size_t dst_stride) {
  switch (type) {
    case PlyType::kInt8:
      return DecodeColumn<std::int8_t>(rows, row, offset, count, dst, dst_stride);
    case PlyType::kUInt8:
      return DecodeColumn<std::uint8_t>(rows, row, offset, count, dst, dst_stride);
    case PlyType::kInt16:
      return DecodeColumn<std::int16_t>(rows, row, offset, count, dst, dst_stride);
    case PlyType::kUInt16:
      return DecodeColumn<std::uint16_t>(rows, row, offset, count, dst, dst_stride);
    case PlyType::kInt32:
      return DecodeColumn<std::int32_t>(rows, row, offset, count, dst, dst_stride);
    case PlyType::kUInt32:
      return DecodeColumn<std::uint32_t>(rows, row, offset, count, dst, dst_stride);
    case PlyType::kFloat32:
      return DecodeColumn<float>(rows, row, offset, count, dst, dst_stride);
    case PlyType::kFloat64:
      return DecodeColumn<double>(rows, row, offset, count, dst, dst_stride);
  }
}

void ParseProperty(const std::string& path, std::istringstream& words, std::vector<PlyElement>& elements) {
  if (elements.empty()) Fail(path, "PLY header: 'property' before any 'element'");
  PlyProperty property;
  std::string type_word;
  words >> type_word;
  if (type_word == "list") {
    property.is_list = true;
    std::string count_type, item_type;
    words >> count_type >> item_type;
  } else if (!ParseType(type_word, property.type)) {
    Fail(path, fmt::format("PLY header: unknown property type '{}' (expected char..double)", type_word));
  }
  words >> property.name;
  elements.back().properties.push_back(property);
}

/// Reads the header up to end_header; the stream is left at the first data byte.
std::vector<PlyElement> ReadHeader(const std::string& path, std::ifstream& in) {
  std::string line;
  if (!std::getline(in, line) || (line != "ply" && line != "ply\r")) {
    Fail(path, "not a PLY file (expected the first line 'ply')");
  }
  std::vector<PlyElement> elements;
  bool format_seen = false;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream words(line);
    std::string keyword;
    words >> keyword;
    if (keyword == "end_header") {
      if (!format_seen) Fail(path, "PLY header without a 'format' line");
      return elements;
    }
    if (keyword == "format") {
      std::string format;
      words >> format;
      if (format != "binary_little_endian") {
        Fail(path, fmt::format("PLY format '{}' is not supported (expected binary_little_endian)", format));
      }
      format_seen = true;
    } else if (keyword == "element") {
      PlyElement element;
      long long count = -1;
      words >> element.name >> count;
      if (!words || count < 0) Fail(path, fmt::format("PLY header: bad element line '{}'", line));
      element.count = static_cast<std::size_t>(count);
      elements.push_back(element);
    } else if (keyword == "property") {
      ParseProperty(path, words, elements);
    } else if (keyword != "comment" && keyword != "obj_info" && !keyword.empty()) {
      Fail(path, fmt::format("PLY header: unknown line '{}'", line));
    }
  }
  Fail(path, "PLY header has no 'end_header' (truncated file?)");
}

std::size_t RowBytes(const std::string& path, const PlyElement& element) {
  std::size_t bytes = 0;
  for (const PlyProperty& p : element.properties) {
    if (p.is_list) {
      Fail(path, fmt::format("PLY element '{}' has list property '{}' (expected scalar properties)",
                             element.name, p.name));
    }
    bytes += TypeSize(p.type);
  }
  return bytes;
}

/// Decodes the vertex rows from the stream (positioned at the first row), one block of rows at a time: no
/// copy of the whole file in memory, and the block stays in cache while each property column is decoded.
AttributedCloud DecodeVertices(const std::string& path, const PlyElement& vertex, std::istream& in) {
  const std::size_t row = RowBytes(path, vertex);
  AttributedCloud cloud;
  cloud.points.resize(vertex.count);
  int xyz_slot[3] = {-1, -1, -1};
  std::vector<std::size_t> offsets;
  std::vector<int> attribute_of;  // per property: index into cloud.attributes, or -1 for x/y/z
  std::size_t offset = 0;
  for (const PlyProperty& p : vertex.properties) {
    offsets.push_back(offset);
    offset += TypeSize(p.type);
    const int axis = p.name == "x" ? 0 : p.name == "y" ? 1 : p.name == "z" ? 2 : -1;
    if (axis >= 0) {
      xyz_slot[axis] = static_cast<int>(attribute_of.size());
      attribute_of.push_back(-1);
    } else {
      attribute_of.push_back(static_cast<int>(cloud.attributes.size()));
      cloud.attributes.push_back(PointAttribute{p.name, std::vector<float>(vertex.count)});
    }
  }
  if (xyz_slot[0] < 0 || xyz_slot[1] < 0 || xyz_slot[2] < 0)
    Fail(path, "PLY vertex element without x, y and z");
  constexpr std::size_t kBlock = 4096;
  std::vector<char> block(kBlock * row);
  for (std::size_t begin = 0; begin < vertex.count; begin += kBlock) {
    const std::size_t n = std::min(kBlock, vertex.count - begin);
    in.read(block.data(), static_cast<std::streamsize>(n * row));
    if (static_cast<std::size_t>(in.gcount()) != n * row) Fail(path, "read error in the vertex data");
    const char* rows = block.data();
    for (int a = 0; a < 3; ++a) {
      const auto k = static_cast<std::size_t>(xyz_slot[a]);
      DecodeColumn(vertex.properties[k].type, rows, row, offsets[k], n, cloud.points[begin].data() + a, 3);
    }
    for (std::size_t k = 0; k < vertex.properties.size(); ++k) {
      if (attribute_of[k] < 0) continue;
      float* dst = cloud.attributes[static_cast<std::size_t>(attribute_of[k])].values.data() + begin;
      DecodeColumn(vertex.properties[k].type, rows, row, offsets[k], n, dst, 1);
    }
  }
  return cloud;
}

}  // namespace

AttributedCloud ReadPly(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) Fail(path, fmt::format("cannot open ({})", std::strerror(errno)));
  const std::vector<PlyElement> elements = ReadHeader(path, in);
  for (const PlyElement& element : elements) {
    const std::size_t row = RowBytes(path, element);
    if (element.name != "vertex") {
      in.seekg(static_cast<std::streamoff>(row * element.count), std::ios::cur);  // skip what precedes
      continue;
    }
    // Checked before anything is allocated, so that a corrupt count cannot ask for terabytes.
    const std::streamoff here = in.tellg();
    in.seekg(0, std::ios::end);
    const std::streamoff available = in.tellg() - here;
    in.seekg(here);
    if (available < 0 || static_cast<std::size_t>(available) < row * element.count) {
      Fail(path, fmt::format("truncated PLY: expected {} vertices of {} bytes ({} bytes), found {}",
                             element.count, row, row * element.count, available));
    }
    return DecodeVertices(path, element, in);
  }
  Fail(path, "PLY without a 'vertex' element");
}

}  // namespace pgff
