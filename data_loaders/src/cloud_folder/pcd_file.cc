// PCD reader (pcd_file.h): the header, line by line and strictly; then the ascii, binary or
// binary_compressed body into one double column per field of COUNT 1.
#include "cloud_folder/pcd_file.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <optional>

#include "common/binary_io.h"
#include "pgff/common/error.h"
#include "pgff/common/input_file.h"

namespace pgff::loaders {

namespace {

namespace fs = std::filesystem;

constexpr int kMaxHeaderLines = 64;  // DATA must come within them (comment lines count)
constexpr std::size_t kMaxHeaderLineBytes = 65536;
constexpr std::size_t kMaxFields = 1024;
constexpr std::size_t kMaxCount = 1 << 20;  // values of one field per point (descriptors: tens to hundreds)
// LZF encodes at most 264 bytes with one 3-byte back reference, so its data never shrinks below 1/88 of
// what it decompresses to: an uncompressed size above this ratio cannot be the file's.
constexpr std::uint64_t kMaxLzfRatio = 100;

enum class DataFormat { kAscii, kBinary, kBinaryCompressed };

struct Field {
  std::string name;
  std::size_t size = 0;   ///< bytes per value: 1, 2, 4 or 8
  ScalarKind kind = ScalarKind::kFloat;  ///< TYPE I, U or F (F when the header has no TYPE line)
  std::size_t count = 1;  ///< values per point
};

struct Header {
  std::vector<Field> fields;
  std::size_t points = 0;
  DataFormat data = DataFormat::kAscii;
  int lines = 0;  ///< header lines, DATA's included: the first point line of an ascii file is lines + 1

  std::size_t PointBytes() const {
    std::size_t bytes = 0;
    for (const Field& f : fields) bytes += f.size * f.count;
    return bytes;
  }
  std::size_t ValuesPerPoint() const {
    std::size_t values = 0;
    for (const Field& f : fields) values += f.count;
    return values;
  }
};

[[noreturn]] void Fail(const fs::path& path, const std::string& what) {
  throw InputError(fmt::format("{}: {}", path.string(), what));
}

[[noreturn]] void FailLine(const fs::path& path, std::uint64_t line, const std::string& what) {
  throw InputError(fmt::format("{}:{}: {}", path.string(), line, what));
}

/// One line of at most `max_bytes` (without its '\n'; a trailing '\r' dropped); false at the end of the file.
bool ReadLine(const fs::path& path, std::uint64_t number, std::istream& in, std::size_t max_bytes,
              std::string& line) {
  line.clear();
  for (int c = in.get(); c != std::char_traits<char>::eof(); c = in.get()) {
    if (c == '\n') {
      if (!line.empty() && line.back() == '\r') line.pop_back();
      return true;
    }
    if (line.size() == max_bytes)
      FailLine(path, number, fmt::format("a line of more than {} bytes", max_bytes));
    line += static_cast<char>(c);
  }
  if (!line.empty() && line.back() == '\r') line.pop_back();
  return !line.empty();
}

std::vector<std::string> SplitWords(const std::string& line) {
  std::vector<std::string> words;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    const std::size_t begin = i;
    while (i < line.size() && !std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    if (i > begin) words.push_back(line.substr(begin, i - begin));
  }
  return words;
}

std::uint64_t WholeNumber(const fs::path& path, int number, const std::string& key, const std::string& word) {
  if (word.empty() || word.size() > 18 || word.find_first_not_of("0123456789") != std::string::npos)
    FailLine(path, number, fmt::format("PCD {} item '{}' is not a whole number", key, word));
  return std::stoull(word);
}

/// The items after the key: exactly one per field (SIZE, TYPE, COUNT).
void RequirePerField(const fs::path& path, int number, const std::string& key,
                     const std::vector<std::string>& items, const Header& header, bool fields_seen) {
  if (!fields_seen) FailLine(path, number, fmt::format("PCD {} before FIELDS", key));
  if (items.size() != header.fields.size())
    FailLine(path, number,
             fmt::format("PCD {} has {} items for {} fields", key, items.size(), header.fields.size()));
}

std::uint64_t OneNumber(const fs::path& path, int number, const std::string& key,
                        const std::vector<std::string>& items) {
  if (items.size() != 1) FailLine(path, number, fmt::format("PCD {} takes one whole number", key));
  return WholeNumber(path, number, key, items[0]);
}

/// Reads the header up to and including DATA; the stream is left at the first data byte.
Header ReadHeader(const fs::path& path, std::istream& in) {
  static const std::vector<std::string> kKeys = {"VERSION", "FIELDS", "SIZE",      "TYPE",   "COUNT",
                                                 "WIDTH",   "HEIGHT", "VIEWPOINT", "POINTS", "DATA"};
  enum Key : std::size_t {
    kVersion,
    kFields,
    kSize,
    kType,
    kCount,
    kWidth,
    kHeight,
    kViewpoint,
    kPoints,
    kData
  };
  Header header;
  std::vector<bool> seen(kKeys.size(), false);
  std::size_t next_key = 0;  // keys before this index in kKeys have been seen or left out
  std::uint64_t width = 0, height = 1, points = 0;
  std::string line;
  int number = 1;
  for (;; ++number) {
    if (number > kMaxHeaderLines)
      Fail(path, fmt::format("a PCD header without a DATA line in its first {} lines", kMaxHeaderLines));
    if (!ReadLine(path, number, in, kMaxHeaderLineBytes, line))
      Fail(path, "a PCD header without a DATA line (the file ends)");
    if (line.find('\0') != std::string::npos) FailLine(path, number, "a NUL byte in the PCD header");
    std::vector<std::string> items = SplitWords(line);
    if (items.empty() || items[0][0] == '#') continue;
    const std::string key = items[0] == "COLUMNS" ? "FIELDS" : items[0];  // COLUMNS: the old name of FIELDS
    items.erase(items.begin());
    const auto at = std::find(kKeys.begin(), kKeys.end(), key);
    if (at == kKeys.end()) FailLine(path, number, fmt::format("'{}' is not a PCD header key", key));
    const auto index = static_cast<std::size_t>(at - kKeys.begin());
    if (index < next_key)
      FailLine(
          path, number,
          fmt::format("PCD header key {} repeated or out of order (the order is VERSION FIELDS SIZE TYPE "
                      "COUNT WIDTH HEIGHT VIEWPOINT POINTS DATA)",
                      key));
    next_key = index + 1;
    seen[index] = true;
    if (key == "FIELDS") {
      if (items.empty() || items.size() > kMaxFields)
        FailLine(path, number, fmt::format("PCD FIELDS needs 1 to {} names", kMaxFields));
      for (const std::string& name : items) {
        for (const Field& f : header.fields) {
          if (f.name == name) FailLine(path, number, fmt::format("PCD field '{}' twice", name));
        }
        header.fields.push_back(Field{name});
      }
    } else if (key == "SIZE") {
      RequirePerField(path, number, key, items, header, seen[kFields]);
      for (std::size_t f = 0; f < items.size(); ++f) {
        const std::uint64_t size = WholeNumber(path, number, key, items[f]);
        if (size != 1 && size != 2 && size != 4 && size != 8)
          FailLine(path, number, fmt::format("PCD SIZE item {} is not 1, 2, 4 or 8", size));
        header.fields[f].size = static_cast<std::size_t>(size);
      }
    } else if (key == "TYPE") {
      RequirePerField(path, number, key, items, header, seen[kFields]);
      for (std::size_t f = 0; f < items.size(); ++f) {
        if (items[f] != "I" && items[f] != "U" && items[f] != "F")
          FailLine(path, number, fmt::format("PCD TYPE item '{}' is not I, U or F", items[f]));
        header.fields[f].kind = items[f] == "I"   ? ScalarKind::kSigned
                                : items[f] == "U" ? ScalarKind::kUnsigned
                                                  : ScalarKind::kFloat;
      }
    } else if (key == "COUNT") {
      RequirePerField(path, number, key, items, header, seen[kFields]);
      for (std::size_t f = 0; f < items.size(); ++f) {
        const std::uint64_t count = WholeNumber(path, number, key, items[f]);
        if (count == 0 || count > kMaxCount)
          FailLine(path, number, fmt::format("PCD COUNT item {} is not 1 to {}", count, kMaxCount));
        header.fields[f].count = static_cast<std::size_t>(count);
      }
    } else if (key == "WIDTH") {
      width = OneNumber(path, number, key, items);
    } else if (key == "HEIGHT") {
      if (!seen[kWidth]) FailLine(path, number, "PCD HEIGHT without a WIDTH line before it");
      height = OneNumber(path, number, key, items);
    } else if (key == "VIEWPOINT") {
      if (items.size() != 7) FailLine(path, number, "PCD VIEWPOINT takes 7 numbers (tx ty tz qw qx qy qz)");
    } else if (key == "POINTS") {
      points = OneNumber(path, number, key, items);
    } else if (key == "DATA") {
      if (items.size() != 1)
        FailLine(path, number, "PCD DATA takes one word: ascii, binary or binary_compressed");
      if (items[0] == "ascii") {
        header.data = DataFormat::kAscii;
      } else if (items[0] == "binary") {
        header.data = DataFormat::kBinary;
      } else if (items[0] == "binary_compressed") {
        header.data = DataFormat::kBinaryCompressed;
      } else {
        FailLine(path, number,
                 fmt::format("PCD DATA '{}' is not ascii, binary or binary_compressed", items[0]));
      }
      break;
    }
  }
  header.lines = number;
  if (!seen[kFields]) Fail(path, "a PCD header without a FIELDS line");
  for (Field& f : header.fields) {  // without SIZE or TYPE, 4-byte floats (as Open3D reads such a header)
    if (!seen[kSize]) f.size = 4;
  }
  for (const Field& f : header.fields) {
    if (f.kind == ScalarKind::kFloat && f.size != 4 && f.size != 8)
      Fail(path, fmt::format("PCD field '{}' of TYPE F has SIZE {} (expected 4 or 8)", f.name, f.size));
  }
  if (!seen[kWidth] && !seen[kPoints]) Fail(path, "a PCD header with neither WIDTH nor POINTS");
  constexpr std::uint64_t kMax = std::numeric_limits<std::uint32_t>::max();  // PCL's counts are 32-bit
  if (seen[kWidth]) {
    if (width > kMax || height > kMax || width * height > kMax)
      Fail(path, fmt::format("the PCD header claims {} x {} points (at most {})", width, height, kMax));
    if (seen[kPoints] && points != width * height)
      Fail(path, fmt::format("PCD POINTS {} but WIDTH x HEIGHT = {} x {}", points, width, height));
    points = width * height;
  }
  if (points > kMax) Fail(path, fmt::format("the PCD header claims {} points (at most {})", points, kMax));
  header.points = static_cast<std::size_t>(points);
  return header;
}

/// Columns for the fields of COUNT 1 (allocated: the point count has been checked against the file by now),
/// and per field its column, or -1.
std::vector<int> MakeColumns(const Header& header, PcdColumns& out) {
  std::vector<int> column_of;
  out.points = header.points;
  for (const Field& f : header.fields) {
    if (f.count != 1) {
      out.skipped.push_back(f.name);
      column_of.push_back(-1);
      continue;
    }
    column_of.push_back(static_cast<int>(out.names.size()));
    out.names.push_back(f.name);
    out.values.emplace_back(header.points);
  }
  return column_of;
}

void ReadAscii(const fs::path& path, const Header& header, std::istream& in, std::uint64_t available,
               PcdColumns& out) {
  // A line of V values takes at least 2V - 1 bytes ("0 0 0"); at least V is checked, so that a file cut
  // short in its last lines is reported by the parser, naming the point.
  const std::size_t values = header.ValuesPerPoint();
  if (header.points > available / values + 1)
    Fail(path,
         fmt::format("the PCD header claims {} points of {} values, more than the {} bytes after it can hold",
                     header.points, values, available));
  const std::vector<int> column_of = MakeColumns(header, out);
  std::string line;
  const std::size_t max_line = 64 * values + 1024;
  for (std::size_t i = 0; i < header.points; ++i) {
    const std::uint64_t number = static_cast<std::uint64_t>(header.lines) + 1 + i;
    if (!ReadLine(path, number, in, max_line, line))
      Fail(path,
           fmt::format("the file ends after {} of the {} points its PCD header claims", i, header.points));
    if (line.find('\0') != std::string::npos) FailLine(path, number, "a NUL byte in a PCD ascii point");
    const char* p = line.c_str();
    for (std::size_t f = 0; f < header.fields.size(); ++f) {
      for (std::size_t c = 0; c < header.fields[f].count; ++c) {
        char* end = nullptr;
        const double v = std::strtod(p, &end);
        if (end == p || (*end != '\0' && !std::isspace(static_cast<unsigned char>(*end))))
          FailLine(path, number, fmt::format("point {}: expected {} numbers", i, values));
        if (c == 0 && column_of[f] >= 0) out.values[static_cast<std::size_t>(column_of[f])][i] = v;
        p = end;
      }
    }
    while (std::isspace(static_cast<unsigned char>(*p))) ++p;
    if (*p != '\0') FailLine(path, number, fmt::format("point {}: more than {} numbers", i, values));
  }
}

void ReadBinary(const fs::path& path, const Header& header, std::istream& in, std::uint64_t available,
                PcdColumns& out) {
  const std::size_t row = header.PointBytes();
  if (header.points > available / row)
    Fail(path,
         fmt::format("truncated PCD: {} points of {} bytes need {} bytes, the file has {} after its header",
                     header.points, row, static_cast<std::uint64_t>(header.points) * row, available));
  const std::vector<int> column_of = MakeColumns(header, out);
  std::vector<std::size_t> offsets;
  for (std::size_t f = 0, offset = 0; f < header.fields.size(); ++f) {
    offsets.push_back(offset);
    offset += header.fields[f].size * header.fields[f].count;
  }
  // Rows a block: at most what the file holds (a row may be large, points x row fit the file).
  const std::size_t block_rows = std::min<std::size_t>(4096, header.points);
  std::vector<char> block(block_rows * row);
  for (std::size_t begin = 0; begin < header.points; begin += block_rows) {
    const std::size_t n = std::min(block_rows, header.points - begin);
    in.read(block.data(), static_cast<std::streamsize>(n * row));
    if (static_cast<std::size_t>(in.gcount()) != n * row) Fail(path, "read error in the PCD binary data");
    for (std::size_t f = 0; f < header.fields.size(); ++f) {
      if (column_of[f] < 0) continue;
      double* dst = out.values[static_cast<std::size_t>(column_of[f])].data() + begin;
      for (std::size_t i = 0; i < n; ++i)
        dst[i] = LoadScalar(block.data() + i * row + offsets[f], header.fields[f].kind, header.fields[f].size,
                            false);
    }
  }
}

/// LZF decompression (Marc Lehmann's liblzf format, as PCL writes binary_compressed): a control byte below
/// 32 starts a run of ctrl + 1 literal bytes; otherwise its top 3 bits (7: plus the next byte) give a
/// back-reference length - 2 and its low 5 bits with the next byte the distance - 1. Returns the bytes
/// written, or nothing when the data would read or write out of bounds.
std::optional<std::size_t> LzfDecompress(const std::uint8_t* in, std::size_t in_size, std::uint8_t* out,
                                         std::size_t out_size) {
  std::size_t ip = 0, op = 0;
  while (ip < in_size) {
    const std::size_t ctrl = in[ip++];
    if (ctrl < 32) {
      const std::size_t length = ctrl + 1;
      if (length > in_size - ip || length > out_size - op) return std::nullopt;
      std::memcpy(out + op, in + ip, length);
      ip += length;
      op += length;
      continue;
    }
    std::size_t length = ctrl >> 5;
    if (length == 7) {
      if (ip >= in_size) return std::nullopt;
      length += in[ip++];
    }
    if (ip >= in_size) return std::nullopt;
    const std::size_t distance = ((ctrl & 0x1f) << 8) + in[ip++] + 1;
    length += 2;
    if (distance > op || length > out_size - op) return std::nullopt;
    for (std::size_t j = 0; j < length; ++j, ++op) out[op] = out[op - distance];  // may overlap: byte by byte
  }
  return op;
}

void ReadCompressed(const fs::path& path, const Header& header, std::istream& in, std::uint64_t available,
                    PcdColumns& out) {
  std::uint32_t compressed = 0, uncompressed = 0;
  if (available < 8) Fail(path, "binary_compressed PCD without its two sizes");
  in.read(reinterpret_cast<char*>(&compressed), sizeof compressed);
  in.read(reinterpret_cast<char*>(&uncompressed), sizeof uncompressed);
  if (!in) Fail(path, "binary_compressed PCD without its two sizes");
  if (compressed > available - 8)
    Fail(path, fmt::format("truncated PCD: {} compressed bytes announced, {} in the file", compressed,
                           available - 8));
  const std::uint64_t row = header.PointBytes();
  // The points' bytes must fit the 32-bit size field: points (< 2^32) x row (< 2^34) could wrap a 64-bit
  // product to a small number, and the fields would then be read past the decompressed data.
  if (header.points > std::numeric_limits<std::uint32_t>::max() / row)
    Fail(path, fmt::format("binary_compressed PCD of {} points of {} bytes: more than its 32-bit size field "
                           "can describe",
                           header.points, row));
  const std::uint64_t expected = static_cast<std::uint64_t>(header.points) * row;
  if (uncompressed != expected)
    Fail(path, fmt::format(
                   "binary_compressed PCD of {} points of {} bytes says {} bytes uncompressed (expected {})",
                   header.points, row, uncompressed, expected));
  if (expected > kMaxLzfRatio * compressed + 64)
    Fail(path,
         fmt::format("binary_compressed PCD: {} bytes cannot decompress to {} (LZF shrinks at most 88 x)",
                     compressed, expected));
  std::vector<std::uint8_t> packed(compressed), unpacked(static_cast<std::size_t>(expected));
  in.read(reinterpret_cast<char*>(packed.data()), static_cast<std::streamsize>(packed.size()));
  if (static_cast<std::size_t>(in.gcount()) != packed.size())
    Fail(path, "read error in the PCD compressed data");
  const std::optional<std::size_t> written =
      LzfDecompress(packed.data(), packed.size(), unpacked.data(), unpacked.size());
  if (!written || *written != unpacked.size())
    Fail(path,
         fmt::format("binary_compressed PCD: the LZF data does not decompress to the {} bytes of its points",
                     expected));
  // Decompressed, the fields come one after the other: all points' values of field 0, then field 1, ...
  const std::vector<int> column_of = MakeColumns(header, out);
  std::size_t offset = 0;
  for (std::size_t f = 0; f < header.fields.size(); ++f) {
    const Field& field = header.fields[f];
    if (column_of[f] >= 0) {
      double* dst = out.values[static_cast<std::size_t>(column_of[f])].data();
      const char* src = reinterpret_cast<const char*>(unpacked.data()) + offset;
      for (std::size_t i = 0; i < header.points; ++i)
        dst[i] = LoadScalar(src + i * field.size, field.kind, field.size, false);
    }
    offset += header.points * field.size * field.count;
  }
}

}  // namespace

PcdColumns ReadPcd(const fs::path& path) {
  const std::uintmax_t file_size = RegularFileSize(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) Fail(path, fmt::format("cannot open ({})", std::strerror(errno)));
  const Header header = ReadHeader(path, in);
  for (const char* axis : {"x", "y", "z"}) {
    const auto at = std::find_if(header.fields.begin(), header.fields.end(),
                                 [&](const Field& f) { return f.name == axis; });
    if (at == header.fields.end() || at->count != 1)
      Fail(path, "a PCD without x, y and z fields (of COUNT 1)");
  }
  const std::streamoff here = in.tellg();
  if (here < 0 || static_cast<std::uintmax_t>(here) > file_size)
    Fail(path, "cannot tell where the PCD data start");
  const std::uint64_t available = file_size - static_cast<std::uintmax_t>(here);
  PcdColumns out;
  switch (header.data) {
    case DataFormat::kAscii:
      ReadAscii(path, header, in, available, out);
      break;
    case DataFormat::kBinary:
      ReadBinary(path, header, in, available, out);
      break;
    case DataFormat::kBinaryCompressed:
      ReadCompressed(path, header, in, available, out);
      break;
  }
  return out;
}

}  // namespace pgff::loaders
