// PLY reader: header parse, then the vertex rows, decoded by property type (binary) or parsed as text
// (ascii).
#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <optional>
#include <sstream>
#include <vector>

#include "pgff/common/error.h"
#include "pgff/common/input_file.h"
#include "pgff/results/ply.h"

namespace pgff::results {
namespace {

namespace fs = std::filesystem;

static_assert(std::endian::native == std::endian::little, "the PLY reader decodes little-endian in place");

enum class PlyType { kInt8, kUInt8, kInt16, kUInt16, kInt32, kUInt32, kFloat32, kFloat64 };

struct PlyProperty {
  std::string name;
  std::optional<PlyType> type;  ///< nullopt: a list, or a type word we do not know
  std::string type_word;
};

struct PlyElement {
  std::string name;
  std::size_t count = 0;
  std::vector<PlyProperty> properties;
};

struct PlyHeader {
  bool binary = true;
  std::vector<PlyElement> elements;
};

[[noreturn]] void Fail(const fs::path& path, const std::string& what) {
  throw InputError(fmt::format("{}: {}", path.string(), what));
}

std::optional<PlyType> ParseType(const std::string& word) {
  static const std::pair<const char*, PlyType> kTypes[] = {
      {"char", PlyType::kInt8},      {"int8", PlyType::kInt8},       {"uchar", PlyType::kUInt8},
      {"uint8", PlyType::kUInt8},    {"short", PlyType::kInt16},     {"int16", PlyType::kInt16},
      {"ushort", PlyType::kUInt16},  {"uint16", PlyType::kUInt16},   {"int", PlyType::kInt32},
      {"int32", PlyType::kInt32},    {"uint", PlyType::kUInt32},     {"uint32", PlyType::kUInt32},
      {"float", PlyType::kFloat32},  {"float32", PlyType::kFloat32}, {"double", PlyType::kFloat64},
      {"float64", PlyType::kFloat64}};
  for (const auto& [name, t] : kTypes) {
    if (word == name) return t;
  }
  return std::nullopt;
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

/// dst[i * dst_stride] = row i's value at offset, for count rows of `row` bytes: one tight loop per
/// property and type.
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

void ParseProperty(const fs::path& path, int line_no, std::istringstream& words, PlyHeader& header) {
  if (header.elements.empty())
    Fail(path, fmt::format("PLY header line {}: 'property' before any 'element'", line_no));
  PlyProperty property;
  words >> property.type_word;
  if (property.type_word == "list") {
    std::string count_type, item_type;
    words >> count_type >> item_type;
  } else {
    property.type = ParseType(property.type_word);
  }
  words >> property.name;
  header.elements.back().properties.push_back(property);
}

/// Reads the header up to end_header; the stream is left at the first data byte. Unknown keywords are
/// ignored (comment, obj_info and whatever else a tool writes).
PlyHeader ReadHeader(const fs::path& path, std::istream& in) {
  std::string line;
  if (!std::getline(in, line) || line.substr(0, 3) != "ply" ||
      line.find_first_not_of(" \r", 3) != std::string::npos) {
    Fail(path, "not a PLY file (expected the first line 'ply')");
  }
  PlyHeader header;
  bool format_seen = false;
  for (int line_no = 2; std::getline(in, line); ++line_no) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream words(line);
    std::string keyword;
    words >> keyword;
    if (keyword == "end_header") {
      if (!format_seen) Fail(path, "PLY header without a 'format' line");
      return header;
    }
    if (keyword == "format") {
      std::string format;
      words >> format;
      if (format == "ascii") {
        header.binary = false;
      } else if (format != "binary_little_endian") {
        Fail(path,
             fmt::format("PLY header line {}: format '{}' is not supported (expected binary_little_endian "
                         "or ascii)",
                         line_no, format));
      }
      format_seen = true;
    } else if (keyword == "element") {
      PlyElement element;
      long long count = -1;
      words >> element.name >> count;
      if (!words || count < 0)
        Fail(path, fmt::format("PLY header line {}: bad element line '{}'", line_no, line));
      element.count = static_cast<std::size_t>(count);
      for (const PlyElement& other : header.elements) {
        if (element.name == "vertex" && other.name == "vertex")  // which are the points? (fuzz_ply, fourth round)
          Fail(path, fmt::format("PLY header line {}: a second element 'vertex'", line_no));
      }
      header.elements.push_back(element);
    } else if (keyword == "property") {
      ParseProperty(path, line_no, words, header);
    }
  }
  Fail(path, "PLY header has no 'end_header' (truncated file?)");
}

/// Bytes per row of a binary element whose rows must be decoded or skipped.
std::size_t RowBytes(const fs::path& path, const PlyElement& element) {
  std::size_t bytes = 0;
  for (const PlyProperty& p : element.properties) {
    if (!p.type) {
      Fail(path, fmt::format("PLY element '{}' has property '{}' of type '{}' (expected a scalar type: "
                             "char..double)",
                             element.name, p.name, p.type_word));
    }
    bytes += TypeSize(*p.type);
  }
  return bytes;
}

/// The cloud's layout for the vertex element: which property is x/y/z and which attribute the others fill.
struct VertexLayout {
  int xyz_property[3] = {-1, -1, -1};
  std::vector<int> attribute_of;  ///< per property: index into cloud.attributes, or -1 for x/y/z
};

VertexLayout LayoutCloud(const fs::path& path, const PlyElement& vertex, AttributedCloud& cloud) {
  VertexLayout layout;
  for (const PlyProperty& p : vertex.properties) {
    const int axis = p.name == "x" ? 0 : p.name == "y" ? 1 : p.name == "z" ? 2 : -1;
    if (axis >= 0) {
      layout.xyz_property[axis] = static_cast<int>(layout.attribute_of.size());
      layout.attribute_of.push_back(-1);
    } else {
      layout.attribute_of.push_back(static_cast<int>(cloud.attributes.size()));
      cloud.attributes.push_back(PointAttribute{p.name, std::vector<float>(vertex.count)});
    }
  }
  if (layout.xyz_property[0] < 0 || layout.xyz_property[1] < 0 || layout.xyz_property[2] < 0)
    Fail(path, "PLY vertex element without x, y and z");
  cloud.points.resize(vertex.count);
  return layout;
}

/// Decodes the vertex rows from the stream (positioned at the first row), one block of rows at a time: no
/// copy of the whole file in memory, and the block stays in cache while each property column is decoded.
AttributedCloud DecodeBinaryVertices(const fs::path& path, const PlyElement& vertex, std::istream& in) {
  const std::size_t row = RowBytes(path, vertex);
  AttributedCloud cloud;
  const VertexLayout layout = LayoutCloud(path, vertex, cloud);
  std::vector<std::size_t> offsets;
  std::size_t offset = 0;
  for (const PlyProperty& p : vertex.properties) {
    offsets.push_back(offset);
    offset += TypeSize(*p.type);
  }
  constexpr std::size_t kBlock = 4096;
  std::vector<char> block(kBlock * row);
  for (std::size_t begin = 0; begin < vertex.count; begin += kBlock) {
    const std::size_t n = std::min(kBlock, vertex.count - begin);
    in.read(block.data(), static_cast<std::streamsize>(n * row));
    if (static_cast<std::size_t>(in.gcount()) != n * row) Fail(path, "read error in the vertex data");
    const char* rows = block.data();
    for (int a = 0; a < 3; ++a) {
      const auto k = static_cast<std::size_t>(layout.xyz_property[a]);
      DecodeColumn(*vertex.properties[k].type, rows, row, offsets[k], n, cloud.points[begin].data() + a, 3);
    }
    for (std::size_t k = 0; k < vertex.properties.size(); ++k) {
      if (layout.attribute_of[k] < 0) continue;
      float* dst = cloud.attributes[static_cast<std::size_t>(layout.attribute_of[k])].values.data() + begin;
      DecodeColumn(*vertex.properties[k].type, rows, row, offsets[k], n, dst, 1);
    }
  }
  return cloud;
}

/// An ASCII vertex row takes at least one byte: the count is checked against the bytes left before
/// anything is allocated from it (a row short of numbers is reported by the parser, naming the vertex).
void CheckAsciiSize(const fs::path& path, const PlyElement& vertex, std::istream& in) {
  const std::streamoff here = in.tellg();
  in.seekg(0, std::ios::end);
  const std::streamoff available = in.tellg() - here;
  in.seekg(here);
  constexpr std::size_t min_row = 1;
  if (here < 0 || available < 0 || vertex.count > static_cast<std::size_t>(available) / min_row) {
    Fail(path, fmt::format("truncated PLY: the header claims {} ASCII vertices, the {} bytes after it hold "
                           "at most {}",
                           vertex.count, std::max<std::streamoff>(available, 0),
                           std::max<std::streamoff>(available, 0) / static_cast<std::streamoff>(min_row)));
  }
}

AttributedCloud ParseAsciiVertices(const fs::path& path, const PlyElement& vertex, std::istream& in) {
  RowBytes(path, vertex);  // the same scalar-only rule as for binary files
  CheckAsciiSize(path, vertex, in);
  AttributedCloud cloud;
  const VertexLayout layout = LayoutCloud(path, vertex, cloud);
  for (std::size_t i = 0; i < vertex.count; ++i) {
    for (std::size_t k = 0; k < vertex.properties.size(); ++k) {
      double v = 0.0;
      if (!(in >> v)) {
        Fail(path, fmt::format("vertex {}: expected {} numbers (truncated file or not a number)", i,
                               vertex.properties.size()));
      }
      const int a = layout.attribute_of[k];
      if (a >= 0) {
        cloud.attributes[static_cast<std::size_t>(a)].values[i] = static_cast<float>(v);
      } else {
        for (int axis = 0; axis < 3; ++axis) {
          if (layout.xyz_property[axis] == static_cast<int>(k)) cloud.points[i][axis] = static_cast<float>(v);
        }
      }
    }
  }
  return cloud;
}

/// Skips the rows of an element that precedes the vertices.
void SkipElement(const fs::path& path, const PlyHeader& header, const PlyElement& element, std::istream& in) {
  if (header.binary) {
    in.seekg(static_cast<std::streamoff>(RowBytes(path, element) * element.count), std::ios::cur);
    return;
  }
  std::string line;
  for (std::size_t i = 0; i < element.count; ++i) {
    if (!std::getline(in, line))
      Fail(path,
           fmt::format("truncated PLY: element '{}' has fewer than {} rows", element.name, element.count));
  }
}

/// Checked before anything is allocated, so that a corrupt count cannot ask for terabytes.
void CheckBinarySize(const fs::path& path, const PlyElement& vertex, std::istream& in) {
  const std::size_t row = RowBytes(path, vertex);
  // A vertex element without properties has rows of 0 bytes (found by fuzz_ply: division by zero below,
  // also with 0 vertices, fourth round); DecodeBinaryVertices then names the missing x, y and z.
  if (row == 0) {
    if (vertex.count > 0) Fail(path, "the vertex element has no properties (expected x, y, z)");
    return;
  }
  const std::streamoff here = in.tellg();
  in.seekg(0, std::ios::end);
  const std::streamoff available = in.tellg() - here;
  in.seekg(here);
  if (here < 0 || available < 0 || vertex.count > static_cast<std::size_t>(available) / row) {
    Fail(path, fmt::format("truncated PLY: expected {} vertices of {} bytes ({} bytes), found {}",
                           vertex.count, row, row * vertex.count, std::max<std::streamoff>(available, 0)));
  }
}

}  // namespace

AttributedCloud ReadPly(const fs::path& path) {
  RequireRegularFile(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) Fail(path, fmt::format("cannot open ({})", std::strerror(errno)));
  const PlyHeader header = ReadHeader(path, in);
  for (const PlyElement& element : header.elements) {
    if (element.name != "vertex") {
      SkipElement(path, header, element, in);
      continue;
    }
    if (!header.binary) return ParseAsciiVertices(path, element, in);
    CheckBinarySize(path, element, in);
    return DecodeBinaryVertices(path, element, in);
  }
  Fail(path, "PLY without a 'vertex' element");
}

}  // namespace pgff::results
