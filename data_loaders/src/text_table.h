// Whitespace-separated text tables (KITTI raw OXTS and timestamps, the simulator's imu.txt, calib files):
// one record per line, blank and '#' lines skipped, every error "file:line: expected ..., found ...".
#pragma once

#include <cstddef>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace pgff::loaders {

class TextTable {
 public:
  /// Opens `path`; every data line must have `columns` fields described by `layout` (for messages, e.g.
  /// "t wx wy wz ax ay az"). columns = 0 accepts any count.
  TextTable(const std::filesystem::path& path, std::size_t columns, std::string layout);

  /// Advances to the next data line; false at the end. Throws when the field count is wrong.
  bool Next();
  std::size_t Size() const { return fields_.size(); }
  std::string_view Field(std::size_t i) const { return fields_[i]; }
  /// Field i as a finite number; throws naming the line, the field and the token otherwise.
  double Number(std::size_t i) const;
  /// The whole current line (without the line break).
  const std::string& Line() const { return line_text_; }
  std::size_t line() const { return line_; }
  const std::filesystem::path& path() const { return path_; }
  /// Throws InputError "<file>:<line>: <what>".
  [[noreturn]] void Fail(std::string_view what) const;

 private:
  std::filesystem::path path_;
  std::ifstream in_;
  std::size_t columns_;
  std::string layout_;
  std::string line_text_;
  std::vector<std::string_view> fields_;
  std::size_t line_ = 0;
};

/// "key: n1 n2 ..." lines (KITTI calib.txt, calib_imu_to_velo.txt): the numbers of every key whose values
/// all parse as numbers (other keys, e.g. calib_time, are left out).
std::map<std::string, std::vector<double>> ReadKeyedNumbers(const std::filesystem::path& path);

/// The numbers of `key` in a ReadKeyedNumbers result, which must hold exactly `count` of them; throws
/// InputError naming `path`, the key and what was expected.
const std::vector<double>& RequireKey(const std::map<std::string, std::vector<double>>& table,
                                      const std::string& key, std::size_t count,
                                      const std::filesystem::path& path);

}  // namespace pgff::loaders
