#include "cloud_folder/cloud_file.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>

#include "cloud_folder/pcd_file.h"
#include "pgff/common/error.h"
#include "pgff/results/ply.h"

namespace pgff::loaders {

namespace {

// pgff reads these files with its own readers (results/ply.h, pcd_file.h), not Open3D's: Open3D's PCD and
// PLY readers allocated from unchecked header counts and read through null pointers on headers they did
// not expect (six defects found by fuzz_cloud_file and the CI fuzz smoke run, 2026-12-23/24; RESULTS.md).

// The usual names of each attribute, in order of preference (ecosystem.md 4.5, the per-point time zoo).
const std::vector<std::string> kTimeNames = {"time", "t", "timestamp", "time_stamp"};
const std::vector<std::string> kIntensityNames = {"intensity", "reflectance", "remission"};
const std::vector<std::string> kRingNames = {"ring", "channel", "laser_id"};

std::string LowerExtension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

/// The column of the first of `preferred` among the names (its name in `found`), or nullptr.
std::vector<double>* FindColumn(const std::vector<std::string>& names,
                                std::vector<std::vector<double>>& values,
                                const std::vector<std::string>& preferred, std::string* found = nullptr) {
  for (const std::string& name : preferred) {
    const auto at = std::find(names.begin(), names.end(), name);
    if (at == names.end()) continue;
    if (found != nullptr) *found = name;
    return &values[static_cast<std::size_t>(at - names.begin())];
  }
  return nullptr;
}

/// A point-cloud file's columns (x y z among them: both readers check) as a scan.
CloudFile ToCloudFile(const std::filesystem::path& path, const std::vector<std::string>& names,
                      std::vector<std::vector<double>>& values, std::size_t points) {
  CloudFile out;
  const std::vector<double>* const xyz[3] = {
      FindColumn(names, values, {"x"}), FindColumn(names, values, {"y"}), FindColumn(names, values, {"z"})};
  if (xyz[0] == nullptr || xyz[1] == nullptr || xyz[2] == nullptr)
    throw InputError(fmt::format("{}: expected x y z per point, found none", path.string()));
  out.scan.points_lidar.resize(points);
  for (std::size_t i = 0; i < points; ++i) {  // NaN points kept: `pgff inspect` counts them
    out.scan.points_lidar[i] = Eigen::Vector3f(
        static_cast<float>((*xyz[0])[i]), static_cast<float>((*xyz[1])[i]), static_cast<float>((*xyz[2])[i]));
  }
  if (const std::vector<double>* intensity = FindColumn(names, values, kIntensityNames))
    out.scan.intensity.assign(intensity->begin(), intensity->end());
  std::string ring_field;
  if (const std::vector<double>* ring = FindColumn(names, values, kRingNames, &ring_field)) {
    out.scan.ring.resize(points);
    for (std::size_t i = 0; i < points; ++i) {
      const double r = (*ring)[i];
      if (!(r >= 0.0 && r <= 65535.0) || r != std::floor(r))  // NaN fails the first test
        throw InputError(
            fmt::format("{}: point {}: ring field '{}' is {} (expected a whole number 0 to 65535)",
                        path.string(), i, ring_field, r));
      out.scan.ring[i] = static_cast<std::uint16_t>(r);
    }
  }
  std::string time_field;
  if (std::vector<double>* times = FindColumn(names, values, kTimeNames, &time_field)) {
    out.times = std::move(*times);
    out.time_field = time_field;
  }
  return out;
}

}  // namespace

CloudFile ReadCloudFile(const std::filesystem::path& path) {
  const std::string ext = LowerExtension(path);
  if (ext == ".ply") {
    results::PlyColumns ply = results::ReadPlyColumns(path);
    return ToCloudFile(path, ply.names, ply.values, ply.rows);
  }
  if (ext == ".pcd") {
    PcdColumns pcd = ReadPcd(path);
    return ToCloudFile(path, pcd.names, pcd.values, pcd.points);
  }
  throw InputError(fmt::format("{}: not a point-cloud file pgff reads (.ply or .pcd)", path.string()));
}

}  // namespace pgff::loaders
