#include "cloud_folder/cloud_file.h"

#include <fmt/format.h>
#include <open3d/t/geometry/PointCloud.h>
#include <open3d/t/io/PointCloudIO.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>
#include <string_view>

#include "pgff/common/error.h"
#include "pgff/common/input_file.h"

namespace pgff::loaders {

namespace {

namespace core = open3d::core;

// The usual names of each attribute, in order of preference (ecosystem.md 4.5, the per-point time zoo).
const std::vector<std::string> kTimeNames = {"time", "t", "timestamp", "time_stamp"};
const std::vector<std::string> kIntensityNames = {"intensity", "reflectance", "remission"};
const std::vector<std::string> kRingNames = {"ring", "channel", "laser_id"};

const core::Tensor* FindAttr(const open3d::t::geometry::PointCloud& cloud,
                             const std::vector<std::string>& names, std::string* found = nullptr) {
  for (const std::string& name : names) {
    if (cloud.HasPointAttr(name)) {
      if (found != nullptr) *found = name;
      return &cloud.GetPointAttr(name);
    }
  }
  return nullptr;
}

template <typename T>
std::vector<T> Column(const core::Tensor& tensor, const core::Dtype& dtype) {
  const core::Tensor flat = tensor.To(dtype).Contiguous();
  const T* data = flat.GetDataPtr<T>();
  return std::vector<T>(data, data + flat.GetShape(0));
}

// Open3D's message without its terminal colour codes (ESC [ ... m).
std::string StripAnsi(std::string_view text) {
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '\x1b' && i + 1 < text.size() && text[i + 1] == '[') {
      while (i < text.size() && text[i] != 'm') ++i;
      continue;
    }
    out += text[i];
  }
  return out;
}

// Open3D reads these files with its own header parsers, which allocate from what they parsed: a header that
// claims more than the file holds, or one Open3D parses into an uninitialised count, costs gigabytes
// before any error (found by fuzz_cloud_file and the CI fuzz smoke run). So the header is checked here
// first, by the file's extension as Open3D dispatches on it, and only a header whose counts pgff and
// Open3D read alike and the file's bytes can hold reaches Open3D.

std::string LowerExtension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

// One header line as Open3D's readers see it (1024-byte fgets chunks, C strings): at most 1000 bytes and no
// NUL byte, else an InputError naming the file and line. Drops a trailing '\r'.
void CheckHeaderLine(const std::filesystem::path& path, int number, const char* format, std::string& line) {
  if (line.size() > 1000)
    throw InputError(
        fmt::format("{}:{}: a {} header line of more than 1000 bytes", path.string(), number, format));
  if (line.find('\0') != std::string::npos)
    throw InputError(fmt::format("{}:{}: a NUL byte in the {} header", path.string(), number, format));
  if (!line.empty() && line.back() == '\r') line.pop_back();
}

// PLY, strictly (the format of Greg Turk's PLY documentation, as rply reads it): "ply", a format line,
// then only comment / obj_info / element / property lines up to end_header, each property "property TYPE
// NAME" or "property list TYPE TYPE NAME" with known types, no NUL byte, lines of at most 1000 bytes; the
// vertex element once, with x, y and z among its properties, every vertex at least one byte. Open3D's
// PLY reader leaks its header when the vertex element is missing, and read through a null pointer when
// x, y or z was (a SEGV, found by fuzz_cloud_file).
void CheckPlyHeader(const std::filesystem::path& path, std::uintmax_t file_size) {
  static const std::vector<std::string> kTypes = {"char",  "uchar",  "short",   "ushort", "int",   "uint",
                                                  "float", "double", "int8",    "uint8",  "int16", "uint16",
                                                  "int32", "uint32", "float32", "float64"};
  const auto known_type = [&](const std::string& t) {
    return std::find(kTypes.begin(), kTypes.end(), t) != kTypes.end();
  };
  std::ifstream in(path, std::ios::binary);
  std::string line;
  bool vertex_element = false, in_vertex = false, end_header = false;
  bool has_x = false, has_y = false, has_z = false;
  unsigned long long count = 0;
  for (int number = 1; number <= 1000 && !end_header && std::getline(in, line); ++number) {
    CheckHeaderLine(path, number, "PLY", line);
    std::istringstream fields(line);
    std::string key;
    fields >> key;
    if (number == 1) {
      if (line != "ply") throw InputError(fmt::format("{}:1: a PLY file starts with 'ply'", path.string()));
      continue;
    }
    if (key == "format" || key == "comment" || key == "obj_info") continue;
    if (key == "end_header") {
      end_header = true;
    } else if (key == "element") {
      std::string name, n;
      fields >> name >> n;
      if (name.empty() || n.empty() || n.size() > 18 ||
          n.find_first_not_of("0123456789") != std::string::npos)
        throw InputError(fmt::format("{}:{}: expected 'element NAME COUNT'", path.string(), number));
      in_vertex = name == "vertex";
      if (in_vertex) {
        if (vertex_element)
          throw InputError(fmt::format("{}:{}: a second 'element vertex'", path.string(), number));
        vertex_element = true;
        count = std::stoull(n);
      }
    } else if (key == "property") {
      std::string type, name, extra;
      fields >> type;
      if (type == "list") {
        std::string count_type, item_type;
        fields >> count_type >> item_type >> name;
        if (!known_type(count_type) || !known_type(item_type) || name.empty())
          throw InputError(
              fmt::format("{}:{}: expected 'property list TYPE TYPE NAME'", path.string(), number));
      } else {
        fields >> name;
        if (!known_type(type) || name.empty())
          throw InputError(
              fmt::format("{}:{}: expected 'property TYPE NAME' with a PLY type", path.string(), number));
      }
      if (fields >> extra)
        throw InputError(fmt::format("{}:{}: more words than a property line has", path.string(), number));
      if (in_vertex) {
        has_x = has_x || name == "x";
        has_y = has_y || name == "y";
        has_z = has_z || name == "z";
      }
    } else {
      throw InputError(fmt::format("{}:{}: '{}' is not a PLY header line", path.string(), number, key));
    }
  }
  if (!end_header)
    throw InputError(
        fmt::format("{}: a PLY header without end_header (in its first 1000 lines)", path.string()));
  if (!vertex_element)
    throw InputError(fmt::format("{}: a PLY header without an 'element vertex' line", path.string()));
  if (!has_x || !has_y || !has_z)
    throw InputError(fmt::format("{}: the PLY vertex element has no x, y and z properties", path.string()));
  if (count > file_size) {
    throw InputError(fmt::format("{}: the header claims {} points, more than the file's {} bytes can hold",
                                 path.string(), count, file_size));
  }
}

// PCD, strictly as its specification (pointclouds.org, "The PCD (Point Cloud Data) file format") writes
// it: header lines of at most 1000 bytes without NUL bytes (Open3D reads lines with a 1024-byte fgets
// and C strings), each key exact, once and in the specified order (Open3D matches key prefixes, and
// computes the point count when it meets HEIGHT: a HEIGHT before WIDTH, or no count line at all, left
// it an uninitialised int, 12.9 GB for a 734-byte file), whole-number counts, and a DATA line.
// SIZE items are 1, 2, 4 or 8 and COUNT items at least 1 (a COUNT of 0 made Open3D's ascii reader index
// past a line's values: a SEGV, found by fuzz_cloud_file). Points x values per point (the sum of COUNT)
// must fit the file: every value takes at least one byte in ascii and binary. binary_compressed's two
// sizes are read too: Open3D allocates the uncompressed size it reads and then reads points x point
// size from it unchecked, so it must be exactly that, and at most 128 times the file.
void CheckPcdHeader(const std::filesystem::path& path, std::uintmax_t file_size) {
  static const std::vector<std::string> kKeys = {"VERSION", "FIELDS", "SIZE",      "TYPE",   "COUNT",
                                                 "WIDTH",   "HEIGHT", "VIEWPOINT", "POINTS", "DATA"};
  std::ifstream in(path, std::ios::binary);
  std::string line;
  unsigned long long points = 0, width = 0, height = 0, values_per_point = 1;
  std::size_t fields_count = 0;
  std::vector<std::string> field_names;
  std::vector<unsigned long long> sizes, counts;  // per field; empty: Open3D's defaults (4 bytes, 1 value)
  bool has_points = false, has_width = false, has_height = false, has_data = false, compressed = false;
  std::size_t next_key = 0;  // keys before this index in kKeys have been seen or skipped
  const auto whole_number = [&](const std::string& word, const std::string& key, int line_number) {
    if (word.empty() || word.size() > 18 || word.find_first_not_of("0123456789") != std::string::npos)
      throw InputError(fmt::format("{}:{}: PCD {} item '{}' is not a whole number", path.string(),
                                   line_number, key, word));
    return std::stoull(word);
  };
  for (int number = 1; number <= 64 && !has_data && std::getline(in, line); ++number) {
    CheckHeaderLine(path, number, "PCD", line);
    std::istringstream fields(line);
    std::string key, value;
    fields >> key;
    if (key.empty() || key[0] == '#') continue;
    const std::string name = key == "COLUMNS" ? "FIELDS" : key;  // the old name of FIELDS
    const auto at = std::find(kKeys.begin(), kKeys.end(), name);
    if (at == kKeys.end())
      throw InputError(fmt::format("{}:{}: '{}' is not a PCD header key", path.string(), number, key));
    const auto index = static_cast<std::size_t>(at - kKeys.begin());
    if (index < next_key)
      throw InputError(
          fmt::format("{}:{}: PCD header key {} repeated or out of order (the order is VERSION "
                      "FIELDS SIZE TYPE COUNT WIDTH HEIGHT VIEWPOINT POINTS DATA)",
                      path.string(), number, key));
    next_key = index + 1;
    fields >> value;
    if (name == "FIELDS") {
      for (std::string word = value; !word.empty(); word.clear(), fields >> word) {
        ++fields_count;
        if (std::find(field_names.begin(), field_names.end(), word) != field_names.end())
          throw InputError(
              fmt::format("{}:{}: PCD field '{}' twice (Open3D would write through a freed "
                          "attribute)",
                          path.string(), number, word));
        if (word == "positions" || word == "normals" || word == "colors")
          throw InputError(fmt::format("{}:{}: PCD field name '{}' is one of Open3D's own attributes",
                                       path.string(), number, word));
        field_names.push_back(word);
      }
    } else if (name == "SIZE") {
      for (std::string word = value; !word.empty(); word.clear(), fields >> word) {
        sizes.push_back(whole_number(word, name, number));
        if (sizes.back() != 1 && sizes.back() != 2 && sizes.back() != 4 && sizes.back() != 8)
          throw InputError(fmt::format("{}:{}: PCD SIZE item {} is not 1, 2, 4 or 8", path.string(), number,
                                       sizes.back()));
      }
    } else if (name == "WIDTH") {
      width = whole_number(value, name, number);
      has_width = true;
    } else if (name == "HEIGHT") {
      if (!has_width)
        throw InputError(
            fmt::format("{}:{}: PCD HEIGHT without a WIDTH line before it", path.string(), number));
      height = whole_number(value, name, number);
      has_height = true;
      if (height > 0 && width > file_size / height)
        throw InputError(
            fmt::format("{}: the PCD header claims {} x {} points, more than the file's {} bytes "
                        "can hold",
                        path.string(), width, height, file_size));
      points = width * height;
    } else if (name == "POINTS") {
      points = whole_number(value, name, number);
      has_points = true;
    } else if (name == "COUNT") {
      values_per_point = 0;
      for (std::string word = value; !word.empty(); word.clear(), fields >> word) {
        counts.push_back(whole_number(word, name, number));
        if (counts.back() == 0)
          throw InputError(fmt::format("{}:{}: PCD COUNT item 0 (every field has at least one value)",
                                       path.string(), number));
        values_per_point += counts.back();
        if (values_per_point > file_size)
          throw InputError(fmt::format("{}: the PCD COUNT line asks for {} values per point, more than the "
                                       "file's {} bytes can hold",
                                       path.string(), values_per_point, file_size));
      }
    } else if (name == "DATA") {
      has_data = true;
      compressed = value == "binary_compressed";
    }
  }
  if (!has_data)
    throw InputError(
        fmt::format("{}: a PCD header without a DATA line (in its first 64 lines)", path.string()));
  const auto has_field = [&](const char* f) {
    return std::find(field_names.begin(), field_names.end(), f) != field_names.end();
  };
  const int normals = has_field("normal_x") + has_field("normal_y") + has_field("normal_z");
  if (normals != 0 && normals != 3)  // Open3D then reads a normal_* field through a null pointer
    throw InputError(fmt::format("{}: PCD fields normal_x, normal_y and normal_z come together or not at all",
                                 path.string()));
  if (!has_points && !has_height)
    throw InputError(fmt::format("{}: a PCD header with neither POINTS nor WIDTH and HEIGHT", path.string()));
  if (points > static_cast<unsigned long long>(std::numeric_limits<std::int32_t>::max()))
    throw InputError(fmt::format("{}: the PCD header claims {} points, more than Open3D's int counts",
                                 path.string(), points));
  if (compressed) {
    // Point size in bytes; a SIZE or COUNT line that does not match FIELDS is Open3D's error ("Bad PCD").
    unsigned long long point_bytes = 0;
    for (std::size_t f = 0; f < fields_count; ++f)
      point_bytes += (f < sizes.size() ? sizes[f] : 4) * (f < counts.size() ? counts[f] : 1);
    std::uint32_t compressed_bytes = 0, uncompressed_bytes = 0;
    in.read(reinterpret_cast<char*>(&compressed_bytes), sizeof compressed_bytes);
    in.read(reinterpret_cast<char*>(&uncompressed_bytes), sizeof uncompressed_bytes);
    if (!in) throw InputError(fmt::format("{}: binary_compressed PCD without its two sizes", path.string()));
    const unsigned long long limit = file_size * 128;
    if (point_bytes == 0 || point_bytes > file_size || points > limit / point_bytes ||
        uncompressed_bytes != points * point_bytes) {
      throw InputError(
          fmt::format("{}: binary_compressed PCD of {} points of {} bytes says {} bytes uncompressed "
                      "(expected exactly points x bytes, at most 128 x the file's {} bytes)",
                      path.string(), points, point_bytes, uncompressed_bytes, file_size));
    }
    return;
  }
  if (points > file_size || (values_per_point > 0 && points > file_size / values_per_point)) {
    throw InputError(fmt::format(
        "{}: the header claims {} points{}, more than the file's {} bytes can hold", path.string(), points,
        values_per_point == 1 ? "" : fmt::format(" of {} values", values_per_point), file_size));
  }
}

void CheckHeader(const std::filesystem::path& path, std::uintmax_t file_size) {
  const std::string ext = LowerExtension(path);
  if (ext == ".ply") return CheckPlyHeader(path, file_size);
  if (ext == ".pcd") return CheckPcdHeader(path, file_size);
  throw InputError(fmt::format("{}: not a point-cloud file pgff reads (.ply or .pcd)", path.string()));
}

}  // namespace

CloudFile ReadCloudFile(const std::filesystem::path& path) {
  CheckHeader(path, RegularFileSize(path));
  open3d::t::geometry::PointCloud cloud;
  open3d::io::ReadPointCloudOption option;  // keeps NaN and inf points: `pgff inspect` counts them
  bool read = false;
  try {
    read = open3d::t::io::ReadPointCloud(path.string(), cloud, option);
  } catch (const std::exception& e) {
    // Open3D throws (fmt-formatted, coloured) on a wrong TYPE/SIZE or an impossible count: one pgff error.
    throw InputError(fmt::format("{}: Open3D could not read it as a point cloud ({})", path.string(),
                                 StripAnsi(e.what())));
  }
  if (!read) {
    throw InputError(fmt::format("{}: Open3D could not read it as a point cloud", path.string()));
  }
  if (!cloud.HasPointPositions() || cloud.GetPointPositions().GetShape().size() != 2 ||
      cloud.GetPointPositions().GetShape(1) != 3) {
    throw InputError(fmt::format("{}: expected x y z per point, found none", path.string()));
  }
  CloudFile out;
  const core::Tensor xyz = cloud.GetPointPositions().To(core::Float32).Contiguous();
  const float* p = xyz.GetDataPtr<float>();
  const auto n = static_cast<std::size_t>(xyz.GetShape(0));
  out.scan.points_lidar.resize(n);
  for (std::size_t i = 0; i < n; ++i)
    out.scan.points_lidar[i] = Eigen::Vector3f(p[3 * i], p[3 * i + 1], p[3 * i + 2]);
  if (const core::Tensor* t = FindAttr(cloud, kIntensityNames))
    out.scan.intensity = Column<float>(*t, core::Float32);
  if (const core::Tensor* t = FindAttr(cloud, kRingNames))
    out.scan.ring = Column<std::uint16_t>(*t, core::UInt16);
  if (const core::Tensor* t = FindAttr(cloud, kTimeNames, &out.time_field))
    out.times = Column<double>(*t, core::Float64);
  return out;
}

}  // namespace pgff::loaders
