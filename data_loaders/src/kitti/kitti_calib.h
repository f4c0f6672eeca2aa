// KITTI calibration files ("key: n1 n2 ..." lines: calib.txt, calib_imu_to_velo.txt), read through the
// common whitespace-table reader.
#pragma once

#include <cstddef>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace pgff::loaders {

/// The numbers of every key whose values all parse as numbers (other keys, e.g. calib_time, are left out).
std::map<std::string, std::vector<double>> ReadKeyedNumbers(const std::filesystem::path& path);

/// The numbers of `key` in a ReadKeyedNumbers result, which must hold exactly `count` of them; throws
/// InputError naming `path`, the key and what was expected.
const std::vector<double>& RequireKey(const std::map<std::string, std::vector<double>>& table,
                                      const std::string& key, std::size_t count,
                                      const std::filesystem::path& path);

}  // namespace pgff::loaders
