#include "cloud_folder/cloud_file.h"

#include <fmt/format.h>
#include <open3d/t/geometry/PointCloud.h>
#include <open3d/t/io/PointCloudIO.h>

#include <cstdlib>
#include <fstream>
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

// The point count of a PLY ("element vertex N") or PCD ("POINTS N", else WIDTH x HEIGHT) header, times a
// PCD's values per point (the sum of its COUNT line), checked against the file's size before Open3D
// allocates from them: every value takes at least one byte in every encoding but PCD's binary_compressed,
// whose compressed size does not bound the count (Open3D checks that one itself). A COUNT item that is not
// a whole number made Open3D allocate 13.7 GB for a 225-byte file (found by the CI fuzz smoke run).
void CheckHeaderCount(const std::filesystem::path& path, std::uintmax_t file_size) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  unsigned long long count = 0, width = 0, height = 1, values_per_point = 1;
  bool ply = false, vertex_element = false, points_line = false;
  const auto whole_number = [&](const std::string& word, const char* key) {
    if (word.empty() || word.size() > 18 || word.find_first_not_of("0123456789") != std::string::npos)
      throw InputError(fmt::format("{}: PCD {} item '{}' is not a whole number", path.string(), key, word));
    return std::stoull(word);
  };
  for (int lines = 0; lines < 64 && std::getline(in, line); ++lines) {
    if (lines == 0) ply = line == "ply" || line == "ply\r";
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream fields(line);
    std::string key, value;
    fields >> key >> value;
    if (key == "element" && value == "vertex") {
      vertex_element = true;
      fields >> count;
    } else if (key == "POINTS") {
      count = std::strtoull(value.c_str(), nullptr, 10);
      points_line = true;
    } else if (key == "WIDTH") {
      width = whole_number(value, "WIDTH");
    } else if (key == "HEIGHT") {
      height = whole_number(value, "HEIGHT");
    } else if (key == "COUNT") {
      values_per_point = 0;
      for (std::string word = value; !word.empty(); word.clear(), fields >> word) {
        values_per_point += whole_number(word, "COUNT");
        if (values_per_point > file_size)
          throw InputError(fmt::format("{}: the PCD COUNT line asks for {} values per point, more than the "
                                       "file's {} bytes can hold",
                                       path.string(), values_per_point, file_size));
      }
    } else if (key == "DATA") {
      if (value == "binary_compressed") return;
      break;
    } else if (key == "end_header") {
      break;
    }
  }
  // Open3D's PLY reader leaks its header when the vertex element is missing (found by fuzz_cloud_file):
  // such a file is refused here, before Open3D sees it.
  if (ply && !vertex_element) {
    throw InputError(fmt::format("{}: a PLY header without an 'element vertex' line (in its first 64 lines)",
                                 path.string()));
  }
  if (!ply && !points_line && width > 0) {
    if (height > 0 && width > file_size / height)
      throw InputError(fmt::format("{}: the PCD header claims {} x {} points, more than the file's {} bytes can hold",
                                   path.string(), width, height, file_size));
    count = width * height;
  }
  if (count > file_size || (!ply && values_per_point > 0 && count > file_size / values_per_point)) {
    throw InputError(fmt::format("{}: the header claims {} points{}, more than the file's {} bytes can hold",
                                 path.string(), count,
                                 ply || values_per_point == 1 ? "" : fmt::format(" of {} values", values_per_point),
                                 file_size));
  }
}

}  // namespace

CloudFile ReadCloudFile(const std::filesystem::path& path) {
  CheckHeaderCount(path, RegularFileSize(path));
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
