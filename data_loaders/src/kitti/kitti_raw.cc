// KITTI raw text formats (kitti_raw.h): date stamps, OXTS packets, the devkit's OXTS pose.
#include "pgff/loaders/kitti_raw.h"

#include <fmt/format.h>

#include <charconv>
#include <cmath>

#include "kitti/kitti_calib.h"
#include "pgff/common/error.h"
#include "pgff/common/text_table.h"
#include "pgff/lie/so3.h"

namespace pgff::loaders {

namespace fs = std::filesystem;

namespace {

constexpr double kEarthRadiusM = 6378137.0;  // the devkit's er

// Days from 1970-01-01 to y-m-d in the proleptic Gregorian calendar (H. Hinnant's days_from_civil).
std::int64_t DaysFromCivil(std::int64_t y, unsigned m, unsigned d) {
  y -= m <= 2 ? 1 : 0;
  const std::int64_t era = (y >= 0 ? y : y - 399) / 400;
  const auto yoe = static_cast<unsigned>(y - era * 400);
  const unsigned doy = (153 * (m > 2 ? m - 3 : m + 9) + 2) / 5 + d - 1;
  const unsigned doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + static_cast<std::int64_t>(doe) - 719468;
}

// Reads exactly `digits` decimal digits at text[pos].
std::optional<int> Digits(std::string_view text, std::size_t pos, std::size_t digits) {
  if (pos + digits > text.size()) return std::nullopt;
  int value = 0;
  const auto [ptr, ec] = std::from_chars(text.data() + pos, text.data() + pos + digits, value);
  if (ec != std::errc() || ptr != text.data() + pos + digits) return std::nullopt;
  return value;
}

}  // namespace

std::optional<TimeNs> ParseKittiRawStamp(std::string_view text) {
  // YYYY-MM-DD HH:MM:SS  (19 characters), then optionally '.' and 1..9 digits
  if (text.size() < 19 || text[4] != '-' || text[7] != '-' || text[10] != ' ' || text[13] != ':' ||
      text[16] != ':') {
    return std::nullopt;
  }
  const auto y = Digits(text, 0, 4), mo = Digits(text, 5, 2), d = Digits(text, 8, 2);
  const auto h = Digits(text, 11, 2), mi = Digits(text, 14, 2), s = Digits(text, 17, 2);
  if (!y || !mo || !d || !h || !mi || !s || *mo < 1 || *mo > 12 || *d < 1 || *d > 31 || *h > 23 || *mi > 59 ||
      *s > 60) {
    return std::nullopt;
  }
  TimeNs fraction_ns = 0;
  if (text.size() > 19) {
    const std::size_t digits = text.size() - 20;
    if (text[19] != '.' || digits == 0 || digits > 9) return std::nullopt;
    const auto frac = Digits(text, 20, digits);
    if (!frac) return std::nullopt;
    fraction_ns = *frac;
    for (std::size_t i = digits; i < 9; ++i) fraction_ns *= 10;
  }
  const std::int64_t days = DaysFromCivil(*y, static_cast<unsigned>(*mo), static_cast<unsigned>(*d));
  const std::int64_t seconds = days * 86400 + *h * 3600 + *mi * 60 + *s;
  if (std::abs(static_cast<double>(seconds)) > kMaxAbsStampSeconds) return std::nullopt;  // int64 ns overflow
  return seconds * kNsPerSecond + fraction_ns;
}

OxtsPacket ReadOxtsFile(const fs::path& path) {
  TextTable table(path, kOxtsFields,
                  "30 OXTS numbers: lat lon alt roll pitch yaw vn ve vf vl vu ax ay az af al au "
                  "wx wy wz wf wl wu pos_accuracy vel_accuracy navstat numsats posmode velmode orimode");
  if (!table.Next())
    throw InputError(fmt::format("{}: empty, expected one line of 30 OXTS numbers", path.string()));
  OxtsPacket p;
  p.lat_deg = table.Number(0);
  p.lon_deg = table.Number(1);
  p.alt_m = table.Number(2);
  p.roll_rad = table.Number(3);
  p.pitch_rad = table.Number(4);
  p.yaw_rad = table.Number(5);
  p.accel_xyz = {table.Number(11), table.Number(12), table.Number(13)};
  p.accel_flu = {table.Number(14), table.Number(15), table.Number(16)};
  p.gyro_xyz = {table.Number(17), table.Number(18), table.Number(19)};
  p.gyro_flu = {table.Number(20), table.Number(21), table.Number(22)};
  return p;
}

double MercatorScale(double lat0_deg) {
  return std::cos(lat0_deg * M_PI / 180.0);
}

Eigen::Isometry3d OxtsPoseMercator(const OxtsPacket& packet, double scale) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  const double mx = scale * packet.lon_deg * M_PI * kEarthRadiusM / 180.0;
  const double my = scale * kEarthRadiusM * std::log(std::tan((90.0 + packet.lat_deg) * M_PI / 360.0));
  T.translation() = Eigen::Vector3d(mx, my, packet.alt_m);
  T.linear() = lie::RotationFromRollPitchYaw(packet.roll_rad, packet.pitch_rad, packet.yaw_rad);
  return T;
}

Eigen::Isometry3d ReadKittiRigidCalib(const fs::path& path) {
  const auto table = ReadKeyedNumbers(path);
  const auto& R = RequireKey(table, "R", 9, path);
  const auto& t = RequireKey(table, "T", 3, path);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) T.matrix()(r, c) = R[static_cast<std::size_t>(3 * r + c)];
    T.matrix()(r, 3) = t[static_cast<std::size_t>(r)];
  }
  if ((T.linear().transpose() * T.linear() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-4) {
    throw InputError(
        fmt::format("{}: R is not a rotation (R^T R deviates from I by more than 1e-4)", path.string()));
  }
  // The file prints 6 to 9 digits: make the rotation exactly orthonormal so that inverse() is exact.
  T.linear() = Eigen::Quaterniond(T.linear()).normalized().toRotationMatrix();
  return T;
}

}  // namespace pgff::loaders
