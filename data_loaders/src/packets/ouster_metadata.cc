// Ouster metadata JSON, flat and nested layouts (ouster_metadata.h).
#include "packets/ouster_metadata.h"

#include <fmt/format.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <utility>

#include "pgff/common/error.h"

namespace pgff::loaders {

namespace {

using Json = nlohmann::json;

constexpr std::pair<std::string_view, OusterLidarProfile> kLidarProfiles[] = {
    {"LEGACY", OusterLidarProfile::kLegacy},
    {"RNG19_RFL8_SIG16_NIR16", OusterLidarProfile::kRng19Rfl8Sig16Nir16},
    {"RNG19_RFL8_SIG16_NIR16_DUAL", OusterLidarProfile::kRng19Rfl8Sig16Nir16Dual},
    {"RNG15_RFL8_NIR8", OusterLidarProfile::kRng15Rfl8Nir8},
    {"RNG15_RFL8_NIR8_DUAL", OusterLidarProfile::kRng15Rfl8Nir8Dual},
    {"FUSA_RNG15_RFL8_NIR8_DUAL", OusterLidarProfile::kFusaRng15Rfl8Nir8Dual},
    {"FIVE_WORD_PIXEL", OusterLidarProfile::kFiveWordPixel},
    {"RNG19_RFL8_SIG16_NIR16_ZONE16", OusterLidarProfile::kRng19Rfl8Sig16Nir16Zone16},
    {"RNG15_RFL8_NIR8_ZONE16", OusterLidarProfile::kRng15Rfl8Nir8Zone16},
    {"OFF", OusterLidarProfile::kOff},
};

// ouster-sdk's defaults for metadata of fw 1.x that lacks these keys (sensor_info.cpp default_sensor_info).
constexpr double kDefaultBeamOriginMm = 12.163;
const double kDefaultLidarToSensor[16] = {-1, 0, 0, 0, 0, -1, 0, 0, 0, 0, 1, 36.180, 0, 0, 0, 1};
const double kDefaultImuToSensor[16] = {1, 0, 0, 6.253, 0, 1, 0, -11.775, 0, 0, 1, 7.645, 0, 0, 0, 1};

// Typed access to keys by dotted path, every failure naming the source and the path.
class Keys {
 public:
  Keys(const Json& root, std::string source) : root_(root), source_(std::move(source)) {}

  const Json* Find(std::string_view path) const {
    const Json* node = &root_;
    std::size_t start = 0;
    while (start <= path.size()) {
      const std::size_t dot = std::min(path.find('.', start), path.size());
      const std::string key(path.substr(start, dot - start));
      if (!node->is_object() || !node->contains(key)) return nullptr;
      node = &(*node)[key];
      start = dot + 1;
    }
    return node;
  }
  const Json& Need(std::string_view path) const {
    const Json* node = Find(path);
    if (!node) Fail(path, "missing");
    return *node;
  }
  [[noreturn]] void Fail(std::string_view path, std::string_view what) const {
    throw InputError(fmt::format("{}: Ouster metadata key '{}': {}", source_, path, what));
  }
  int Int(std::string_view path) const {
    const Json& v = Need(path);
    if (!v.is_number_integer()) Fail(path, fmt::format("expected an integer, found {}", v.type_name()));
    return v.get<int>();
  }
  double Number(std::string_view path) const {
    const Json& v = Need(path);
    if (!v.is_number()) Fail(path, fmt::format("expected a number, found {}", v.type_name()));
    return v.get<double>();
  }
  std::string String(std::string_view path) const {
    const Json& v = Need(path);
    if (!v.is_string()) Fail(path, fmt::format("expected a string, found {}", v.type_name()));
    return v.get<std::string>();
  }
  std::string StringOr(std::string_view path, std::string fallback) const {
    return Find(path) ? String(path) : std::move(fallback);
  }
  template <typename T>
  std::vector<T> Array(std::string_view path, std::size_t min_size = 0) const {
    const Json& v = Need(path);
    if (!v.is_array()) Fail(path, fmt::format("expected an array, found {}", v.type_name()));
    std::vector<T> out;
    out.reserve(v.size());
    for (const Json& e : v) {
      if (!e.is_number()) Fail(path, "expected an array of numbers");
      if (std::is_integral_v<T> && !e.is_number_integer()) Fail(path, "expected an array of integers");
      out.push_back(e.get<T>());
    }
    if (out.size() < min_size)
      Fail(path, fmt::format("expected at least {} numbers, found {}", min_size, out.size()));
    return out;
  }
  Eigen::Matrix4d Matrix(std::string_view path) const {
    const std::vector<double> v = Array<double>(path, 16);
    if (v.size() != 16) Fail(path, fmt::format("expected 16 numbers (4x4 row-major), found {}", v.size()));
    return Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(v.data());
  }
  const std::string& Source() const { return source_; }

 private:
  const Json& root_;
  std::string source_;
};

void ReadProfiles(const Keys& keys, const std::string& format, OusterMetadata& m) {
  m.lidar_profile_name = keys.StringOr(format + ".udp_profile_lidar", "LEGACY");
  m.imu_profile_name = keys.StringOr(format + ".udp_profile_imu", "LEGACY");
  const auto lidar = ParseOusterLidarProfile(m.lidar_profile_name);
  if (!lidar)
    keys.Fail(format + ".udp_profile_lidar", fmt::format("unknown profile '{}'", m.lidar_profile_name));
  const auto imu = ParseOusterImuProfile(m.imu_profile_name);
  if (!imu) keys.Fail(format + ".udp_profile_imu", fmt::format("unknown profile '{}'", m.imu_profile_name));
  m.lidar_profile = *lidar;
  m.imu_profile = *imu;
  // The FuSa profile predates header_type and always has the FuSa header (ouster-sdk parsing.cpp).
  const std::string header = keys.StringOr(format + ".header_type", "");
  if (header == "FUSA" || (header.empty() && m.lidar_profile == OusterLidarProfile::kFusaRng15Rfl8Nir8Dual))
    m.header_type = OusterHeaderType::kFusa;
  else if (!header.empty() && header != "STANDARD")
    keys.Fail(format + ".header_type", fmt::format("unknown header type '{}'", header));
  if (m.imu_profile == OusterImuProfile::kAccel32Gyro32Nmea)
    m.imu_measurements_per_packet = keys.Int("imu_data_format.imu_measurements_per_packet");
}

void ReadDataFormat(const Keys& keys, const std::string& format, OusterMetadata& m) {
  m.columns_per_frame = keys.Int(format + ".columns_per_frame");
  m.pixels_per_column = keys.Int(format + ".pixels_per_column");
  m.columns_per_packet = keys.Int(format + ".columns_per_packet");
  const std::vector<int> window = keys.Array<int>(format + ".column_window", 2);
  m.column_window = {window[0], window[1]};
  m.pixel_shift_by_row = keys.Array<int>(format + ".pixel_shift_by_row");
  ReadProfiles(keys, format, m);
}

// fw 1.x: no data_format; the mode ("1024x10") gives the columns, the beam count the pixels.
void DeriveDataFormat(const Keys& keys, OusterMetadata& m) {
  int columns = 0, rate = 0;
  if (std::sscanf(m.lidar_mode.c_str(), "%dx%d", &columns, &rate) != 2 || columns <= 0)
    keys.Fail("lidar_mode", fmt::format("expected <columns>x<rate>, found '{}'", m.lidar_mode));
  m.columns_per_frame = columns;
  m.pixels_per_column = static_cast<int>(m.beam_altitude_deg.size());
  m.columns_per_packet = 16;
  m.column_window = {0, columns - 1};
  m.pixel_shift_by_row.assign(m.pixels_per_column, 0);
  m.defaults_used.push_back(
      "data_format absent (fw 1.x): LEGACY packets of 16 columns, columns from lidar_mode");
}

void ReadFlatCalibration(const Keys& keys, OusterMetadata& m) {
  auto matrix_or_default = [&](const char* key, const double* fallback) -> Eigen::Matrix4d {
    if (keys.Find(key)) return keys.Matrix(key);
    m.defaults_used.push_back(fmt::format("{} absent: the SDK default", key));
    return Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(fallback);
  };
  if (keys.Find("lidar_origin_to_beam_origin_mm")) {
    m.lidar_origin_to_beam_origin_mm = keys.Number("lidar_origin_to_beam_origin_mm");
  } else {
    m.lidar_origin_to_beam_origin_mm = kDefaultBeamOriginMm;
    m.defaults_used.push_back(
        fmt::format("lidar_origin_to_beam_origin_mm absent: {} mm", kDefaultBeamOriginMm));
  }
  // The flat layout has no beam_to_lidar_transform: the SDK puts the beam origin on the lidar x axis.
  m.T_lidar_beam_mm(0, 3) = m.lidar_origin_to_beam_origin_mm;
  m.T_sensor_lidar_mm = matrix_or_default("lidar_to_sensor_transform", kDefaultLidarToSensor);
  m.T_sensor_imu_mm = matrix_or_default("imu_to_sensor_transform", kDefaultImuToSensor);
}

void ReadFlat(const Keys& keys, OusterMetadata& m) {
  m.prod_line = keys.StringOr("prod_line", "OS-unknown");
  m.prod_sn = keys.StringOr("prod_sn", "");
  m.firmware = keys.StringOr("build_rev", keys.StringOr("image_rev", ""));
  m.lidar_mode = keys.String("lidar_mode");
  m.beam_altitude_deg = keys.Array<double>("beam_altitude_angles", 1);
  m.beam_azimuth_deg = keys.Array<double>("beam_azimuth_angles", 1);
  if (keys.Find("data_format"))
    ReadDataFormat(keys, "data_format", m);
  else
    DeriveDataFormat(keys, m);
  ReadFlatCalibration(keys, m);
  if (keys.Find("initialization_id"))
    m.initialization_id = static_cast<std::uint32_t>(keys.Int("initialization_id"));
  if (keys.Find("udp_port_lidar")) m.udp_port_lidar = keys.Int("udp_port_lidar");
  if (keys.Find("udp_port_imu")) m.udp_port_imu = keys.Int("udp_port_imu");
}

void ReadNested(const Keys& keys, OusterMetadata& m) {
  m.nested_layout = true;
  m.prod_line = keys.String("sensor_info.prod_line");
  m.prod_sn = keys.StringOr("sensor_info.prod_sn", "");
  m.firmware = keys.StringOr("sensor_info.image_rev", keys.StringOr("sensor_info.build_rev", ""));
  m.initialization_id = static_cast<std::uint32_t>(keys.Int("sensor_info.initialization_id"));
  m.lidar_mode = keys.String("config_params.lidar_mode");
  ReadDataFormat(keys, "lidar_data_format", m);
  m.beam_altitude_deg = keys.Array<double>("beam_intrinsics.beam_altitude_angles", 1);
  m.beam_azimuth_deg = keys.Array<double>("beam_intrinsics.beam_azimuth_angles", 1);
  m.lidar_origin_to_beam_origin_mm = keys.Number("beam_intrinsics.lidar_origin_to_beam_origin_mm");
  m.T_lidar_beam_mm = keys.Matrix("beam_intrinsics.beam_to_lidar_transform");
  m.T_sensor_lidar_mm = keys.Matrix("lidar_intrinsics.lidar_to_sensor_transform");
  m.T_sensor_imu_mm = keys.Matrix("imu_intrinsics.imu_to_sensor_transform");
  m.udp_port_lidar = keys.Int("config_params.udp_port_lidar");
  m.udp_port_imu = keys.Int("config_params.udp_port_imu");
}

void CheckConsistent(const Keys& keys, const OusterMetadata& m) {
  const std::string format = m.nested_layout ? "lidar_data_format" : "data_format";
  const std::string beams = m.nested_layout ? "beam_intrinsics." : "";
  if (m.pixels_per_column <= 0 || m.pixels_per_column > 512)
    keys.Fail(format + ".pixels_per_column", "expected 1..512");
  if (m.columns_per_packet <= 0 || m.columns_per_packet > 64)
    keys.Fail(format + ".columns_per_packet", "expected 1..64");
  if (m.columns_per_frame <= 0 || m.columns_per_frame > 8192 ||
      m.columns_per_frame % m.columns_per_packet != 0)
    keys.Fail(format + ".columns_per_frame", "expected 1..8192, a multiple of columns_per_packet");
  const auto expect_beams = [&](std::size_t n, const std::string& key) {
    if (n != static_cast<std::size_t>(m.pixels_per_column))
      keys.Fail(key, fmt::format("{} values for {} pixels per column", n, m.pixels_per_column));
  };
  expect_beams(m.beam_altitude_deg.size(), beams + "beam_altitude_angles");
  expect_beams(m.beam_azimuth_deg.size(), beams + "beam_azimuth_angles");
  expect_beams(m.pixel_shift_by_row.size(), format + ".pixel_shift_by_row");
  if (m.imu_measurements_per_packet <= 0 || m.imu_measurements_per_packet > 1000)
    keys.Fail("imu_data_format.imu_measurements_per_packet", "expected 1..1000");
}

}  // namespace

std::optional<OusterLidarProfile> ParseOusterLidarProfile(std::string_view name) {
  for (const auto& [text, profile] : kLidarProfiles)
    if (text == name) return profile;
  return std::nullopt;
}

std::optional<OusterImuProfile> ParseOusterImuProfile(std::string_view name) {
  if (name == "LEGACY") return OusterImuProfile::kLegacy;
  if (name == "ACCEL32_GYRO32_NMEA") return OusterImuProfile::kAccel32Gyro32Nmea;
  if (name == "OFF") return OusterImuProfile::kOff;
  return std::nullopt;
}

std::string ToString(OusterLidarProfile profile) {
  for (const auto& [text, p] : kLidarProfiles)
    if (p == profile) return std::string(text);
  return "unknown";
}

OusterMetadata ParseOusterMetadata(std::string_view json_text, const std::string& source) {
  Json root;
  try {
    root = Json::parse(json_text);
  } catch (const Json::exception& e) {  // parse_error, and out_of_range for a number beyond a double
    throw InputError(fmt::format("{}: Ouster metadata is not valid JSON: {}", source, e.what()));
  }
  if (!root.is_object()) throw InputError(fmt::format("{}: Ouster metadata: expected a JSON object", source));
  const Keys keys(root, source);
  OusterMetadata m;
  m.source = source;
  if (keys.Find("sensor_info"))
    ReadNested(keys, m);
  else
    ReadFlat(keys, m);
  CheckConsistent(keys, m);
  return m;
}

OusterMetadata ReadOusterMetadata(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(fmt::format("{}: cannot open the Ouster metadata JSON", path.string()));
  std::ostringstream text;
  text << in.rdbuf();
  return ParseOusterMetadata(text.str(), path.string());
}

}  // namespace pgff::loaders
