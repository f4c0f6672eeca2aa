// PLY reader: header parse, then the vertex rows, decoded by property type (binary) or parsed as text
// (ascii).
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cerrno>
#include <cstdint>
#include <cstdlib>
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

static_assert(std::endian::native == std::endian::little,
              "the PLY reader decodes little-endian in place (and swaps big-endian)");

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
  bool big_endian = false;  ///< binary_big_endian (decoded by swapping bytes)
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

/// Where one property's values go: dst[i * stride] for row i (nullptr: not kept).
template <typename Dst>
struct ColumnTarget {
  Dst* dst = nullptr;
  std::size_t stride = 1;
};

/// target.dst[i * stride] = row i's value at offset, for count rows of `row` bytes, byte-swapped from a
/// big-endian file: one tight loop per property and type.
template <typename T, typename Dst>
void DecodeColumn(const char* rows, std::size_t row, std::size_t offset, std::size_t count, bool swap,
                  ColumnTarget<Dst> target) {
  for (std::size_t i = 0; i < count; ++i) {
    char bytes[sizeof(T)];
    std::memcpy(bytes, rows + i * row + offset, sizeof(T));
    if (swap) std::reverse(bytes, bytes + sizeof(T));
    T v;
    std::memcpy(&v, bytes, sizeof(T));
    target.dst[i * target.stride] = static_cast<Dst>(v);
  }
}

template <typename Dst>
void DecodeColumn(PlyType type, const char* rows, std::size_t row, std::size_t offset, std::size_t count,
                  bool swap, ColumnTarget<Dst> target) {
  switch (type) {
    case PlyType::kInt8:
      return DecodeColumn<std::int8_t>(rows, row, offset, count, swap, target);
    case PlyType::kUInt8:
      return DecodeColumn<std::uint8_t>(rows, row, offset, count, swap, target);
    case PlyType::kInt16:
      return DecodeColumn<std::int16_t>(rows, row, offset, count, swap, target);
    case PlyType::kUInt16:
      return DecodeColumn<std::uint16_t>(rows, row, offset, count, swap, target);
    case PlyType::kInt32:
      return DecodeColumn<std::int32_t>(rows, row, offset, count, swap, target);
    case PlyType::kUInt32:
      return DecodeColumn<std::uint32_t>(rows, row, offset, count, swap, target);
    case PlyType::kFloat32:
      return DecodeColumn<float>(rows, row, offset, count, swap, target);
    case PlyType::kFloat64:
      return DecodeColumn<double>(rows, row, offset, count, swap, target);
  }
}

void ParseProperty(const fs::path& path, int line_no, std::istringstream& words, PlyHeader& header) {
  if (header.elements.empty())
    Fail(path, fmt::format("PLY header line {}: 'property' before any 'element'", line_no));
  PlyProperty property;
  words >> property.type_word;
  if (property.type_word == "list") {
    std::string count_type, item_type;
    words >> count_type >> item_type >> property.name;
    if (!ParseType(count_type) || !ParseType(item_type) || property.name.empty())
      Fail(path, fmt::format("PLY header line {}: expected 'property list TYPE TYPE NAME'", line_no));
  } else {
    property.type = ParseType(property.type_word);
    words >> property.name;
    if (!property.type || property.name.empty())
      Fail(path,
           fmt::format("PLY header line {}: expected 'property TYPE NAME' with a PLY type (char..double)",
                       line_no));
  }
  std::string extra;
  if (words >> extra)
    Fail(path, fmt::format("PLY header line {}: more words than a property line has", line_no));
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
      } else if (format == "binary_big_endian") {
        header.big_endian = true;
      } else if (format != "binary_little_endian") {
        Fail(path, fmt::format(
                       "PLY header line {}: format '{}' is not a PLY format (expected binary_little_endian, "
                       "binary_big_endian or ascii)",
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

/// Decodes the vertex rows from the stream (positioned at the first row) into one target per property,
/// one block of rows at a time: no copy of the whole file in memory, and the block stays in cache while
/// each property column is decoded.
template <typename Dst>
void DecodeBinaryVertices(const fs::path& path, const PlyHeader& header, const PlyElement& vertex,
                          std::istream& in, const std::vector<ColumnTarget<Dst>>& targets) {
  const std::size_t row = RowBytes(path, vertex);
  std::vector<std::size_t> offsets;
  std::size_t offset = 0;
  for (const PlyProperty& p : vertex.properties) {
    offsets.push_back(offset);
    offset += TypeSize(*p.type);
  }
  // Rows a block: at most what the file holds (a row of many properties may be large; CheckBinarySize has
  // checked that count x row fit the file).
  const std::size_t block_rows = std::min<std::size_t>(4096, vertex.count);
  std::vector<char> block(block_rows * row);
  for (std::size_t begin = 0; begin < vertex.count; begin += block_rows) {
    const std::size_t n = std::min(block_rows, vertex.count - begin);
    in.read(block.data(), static_cast<std::streamsize>(n * row));
    if (static_cast<std::size_t>(in.gcount()) != n * row) Fail(path, "read error in the vertex data");
    for (std::size_t k = 0; k < vertex.properties.size(); ++k) {
      ColumnTarget<Dst> t = targets[k];
      if (t.dst == nullptr) continue;
      t.dst += begin * t.stride;
      DecodeColumn(*vertex.properties[k].type, block.data(), row, offsets[k], n, header.big_endian, t);
    }
  }
}

/// An ASCII vertex row of P values takes at least P bytes (one digit, then a space or line end, for each
/// but the last): the count is checked against the bytes left before anything is allocated from it (a row
/// short of numbers is reported by the parser, naming the vertex).
void CheckAsciiSize(const fs::path& path, const PlyElement& vertex, std::istream& in) {
  const std::streamoff here = in.tellg();
  in.seekg(0, std::ios::end);
  const std::streamoff available = in.tellg() - here;
  in.seekg(here);
  const std::size_t min_row = std::max<std::size_t>(1, vertex.properties.size());
  if (here < 0 || available < 0 || vertex.count > static_cast<std::size_t>(available) / min_row + 1) {
    Fail(path,
         fmt::format("truncated PLY: the header claims {} ASCII vertices of {} values, the {} bytes "
                     "after it hold at most {}",
                     vertex.count, vertex.properties.size(), std::max<std::streamoff>(available, 0),
                     std::max<std::streamoff>(available, 0) / static_cast<std::streamoff>(min_row) + 1));
  }
}

/// The next whitespace-separated word as a number (strtod: also nan and inf, which NaN points are
/// written as), or nothing.
std::optional<double> NextNumber(std::istream& in, std::string& word) {
  if (!(in >> word)) return std::nullopt;
  char* end = nullptr;
  const double v = std::strtod(word.c_str(), &end);
  if (end == word.c_str() || *end != '\0') return std::nullopt;
  return v;
}

template <typename Dst>
void ParseAsciiVertices(const fs::path& path, const PlyElement& vertex, std::istream& in,
                        const std::vector<ColumnTarget<Dst>>& targets) {
  std::string word;
  for (std::size_t i = 0; i < vertex.count; ++i) {
    for (std::size_t k = 0; k < vertex.properties.size(); ++k) {
      const std::optional<double> v = NextNumber(in, word);
      if (!v) {
        Fail(path, fmt::format("vertex {}: expected {} numbers (truncated file or not a number)", i,
                               vertex.properties.size()));
      }
      if (targets[k].dst != nullptr) targets[k].dst[i * targets[k].stride] = static_cast<Dst>(*v);
    }
  }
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
  // also with 0 vertices, fourth round); the caller then names the missing x, y and z.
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

/// The property index of each of x, y and z.
std::array<std::size_t, 3> FindXyz(const fs::path& path, const PlyElement& vertex) {
  std::array<std::size_t, 3> xyz{};
  const char* axes[3] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    const auto at = std::find_if(vertex.properties.begin(), vertex.properties.end(),
                                 [&](const PlyProperty& p) { return p.name == axes[a]; });
    if (at == vertex.properties.end()) Fail(path, "PLY vertex element without x, y and z");
    xyz[static_cast<std::size_t>(a)] = static_cast<std::size_t>(at - vertex.properties.begin());
  }
  return xyz;
}

/// Opens the file, reads its header, skips the elements before the vertices and checks their size against
/// the file: the stream is left at the first vertex row. `make_targets(vertex)` allocates (the count is
/// safe by then) and says where each property goes; the rows are then decoded into them.
template <typename Dst, typename MakeTargets>
void ReadVertices(const fs::path& path, MakeTargets make_targets) {
  RequireRegularFile(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) Fail(path, fmt::format("cannot open ({})", std::strerror(errno)));
  const PlyHeader header = ReadHeader(path, in);
  for (const PlyElement& element : header.elements) {
    if (element.name != "vertex") {
      SkipElement(path, header, element, in);
      continue;
    }
    RowBytes(path, element);  // scalar properties only, in ascii files too
    if (header.binary) {
      CheckBinarySize(path, element, in);
    } else {
      CheckAsciiSize(path, element, in);
    }
    FindXyz(path, element);
    const std::vector<ColumnTarget<Dst>> targets = make_targets(element);
    if (header.binary) return DecodeBinaryVertices(path, header, element, in, targets);
    return ParseAsciiVertices(path, element, in, targets);
  }
  Fail(path, "a PLY header without an 'element vertex' line");
}

}  // namespace

AttributedCloud ReadPly(const fs::path& path) {
  AttributedCloud cloud;
  ReadVertices<float>(path, [&](const PlyElement& vertex) {
    const std::array<std::size_t, 3> xyz = FindXyz(path, vertex);
    cloud.points.resize(vertex.count);
    std::vector<ColumnTarget<float>> targets(vertex.properties.size());
    for (std::size_t k = 0; k < vertex.properties.size(); ++k) {
      if (k != xyz[0] && k != xyz[1] && k != xyz[2])
        cloud.attributes.push_back(
            PointAttribute{vertex.properties[k].name, std::vector<float>(vertex.count)});
    }
    std::size_t attribute = 0;
    for (std::size_t k = 0; k < vertex.properties.size(); ++k) {
      const auto axis = static_cast<std::size_t>(std::find(xyz.begin(), xyz.end(), k) - xyz.begin());
      if (axis < 3) {
        targets[k] = {cloud.points.empty() ? nullptr : cloud.points[0].data() + axis, 3};
      } else {
        std::vector<float>& values = cloud.attributes[attribute++].values;
        targets[k] = {values.empty() ? nullptr : values.data(), 1};
      }
    }
    return targets;
  });
  return cloud;
}

PlyColumns ReadPlyColumns(const fs::path& path) {
  PlyColumns columns;
  ReadVertices<double>(path, [&](const PlyElement& vertex) {
    std::vector<ColumnTarget<double>> targets;
    columns.rows = vertex.count;
    columns.names.reserve(vertex.properties.size());
    columns.values.reserve(vertex.properties.size());
    for (const PlyProperty& p : vertex.properties) {
      columns.names.push_back(p.name);
      columns.values.emplace_back(vertex.count);
    }
    for (std::vector<double>& values : columns.values)
      targets.push_back({values.empty() ? nullptr : values.data(), 1});
    return targets;
  });
  return columns;
}

}  // namespace pgff::results
