// Container detection and dispatch (log_reader.h).
#include "bag/log_reader.h"

#include <fmt/format.h>

#include <array>
#include <cstring>
#include <fstream>

#include "bag/mcap_reader.h"
#include "bag/ros2_sqlite_reader.h"
#include "bag/rosbag1_reader.h"
#include "pgff/common/error.h"

namespace pgff::loaders {

namespace fs = std::filesystem;

namespace {

constexpr std::string_view kRosbag1Magic = "#ROSBAG V2.0\n";
constexpr std::array<unsigned char, 8> kMcapMagic = {0x89, 'M', 'C', 'A', 'P', 0x30, '\r', '\n'};
constexpr std::string_view kSqliteMagic = std::string_view("SQLite format 3\0", 16);

std::string FileStart(const fs::path& path, std::size_t n) {
  std::ifstream in(path, std::ios::binary);
  std::string bytes(n, '\0');
  in.read(bytes.data(), static_cast<std::streamsize>(n));
  bytes.resize(static_cast<std::size_t>(in.gcount()));
  return bytes;
}

}  // namespace

std::string DetectLogFormat(const fs::path& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    if (!fs::exists(path / "metadata.yaml", ec)) return "";
    for (fs::directory_iterator it(path, ec), end; !ec && it != end; it.increment(ec)) {
      if (it->path().extension() == ".db3") return "ros2-sqlite";
      if (it->path().extension() == ".mcap") return "mcap";  // a ROS 2 bag folder in MCAP storage
    }
    return "";
  }
  if (!fs::is_regular_file(path, ec)) return "";
  const std::string start = FileStart(path, 16);
  if (start.rfind(kRosbag1Magic.substr(0, 12), 0) == 0) return "ros1";
  if (start.size() >= kMcapMagic.size() &&
      std::memcmp(start.data(), kMcapMagic.data(), kMcapMagic.size()) == 0) {
    return "mcap";
  }
  if (start == kSqliteMagic) return "ros2-sqlite";
  return "";
}

std::unique_ptr<LogReader> OpenLogReader(const fs::path& path) {
  const std::string format = DetectLogFormat(path);
  if (format == "ros1") return OpenRosbag1(path);
  if (format == "ros2-sqlite") return OpenRos2Sqlite(path);
  if (format == "mcap") {
    std::error_code ec;
    if (!fs::is_directory(path, ec)) return OpenMcap(path);
    for (fs::directory_iterator it(path, ec), end; !ec && it != end; it.increment(ec)) {
      if (it->path().extension() == ".mcap") return OpenMcap(it->path());
    }
  }
  throw InputError(
      fmt::format("{}: not a log pgff reads (expected a ROS 1 bag starting '#ROSBAG V2.0', an MCAP "
                  "file, or a ROS 2 bag folder with metadata.yaml and .db3 files)",
                  path.string()));
}

}  // namespace pgff::loaders
