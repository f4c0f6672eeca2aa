// Ouster packets -> sweeps + IMU (ouster_decoder.h).
#include "packets/ouster_decoder.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "pgff/common/error.h"

namespace pgff::loaders {

namespace {

constexpr double kMmToM = 1e-3;

Eigen::Isometry3d MillimetresToIsometry(const Eigen::Matrix4d& T_mm) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = T_mm.topLeftCorner<3, 3>();
  T.translation() = T_mm.topRightCorner<3, 1>() * kMmToM;
  return T;
}

}  // namespace

OusterDecoder::OusterDecoder(OusterMetadata metadata) : metadata_(std::move(metadata)), format_(metadata_) {
  range_field_ = format_.Find(OusterField::kRange);
  intensity_field_ = format_.Find(OusterField::kSignal);
  if (!intensity_field_) intensity_field_ = format_.Find(OusterField::kReflectivity);
  BuildLut();
}

OusterDecoder::OusterDecoder(std::string_view metadata_json, const std::string& source)
    : OusterDecoder(ParseOusterMetadata(metadata_json, source)) {}

// ouster-sdk make_xyz_lut with an identity transform: the LIDAR frame (header comment).
void OusterDecoder::BuildLut() {
  const std::size_t rows = format_.PixelsPerColumn();
  const std::size_t columns = static_cast<std::size_t>(metadata_.columns_per_frame);
  direction_.resize(rows * columns);
  offset_m_.resize(rows * columns);
  const double beam_x_mm = metadata_.T_lidar_beam_mm(0, 3), beam_z_mm = metadata_.T_lidar_beam_mm(2, 3);
  const double beam_offset_mm = std::hypot(beam_x_mm, beam_z_mm);
  for (std::size_t u = 0; u < rows; ++u) {
    const double theta_a = -metadata_.beam_azimuth_deg[u] * M_PI / 180.0;
    const double phi = metadata_.beam_altitude_deg[u] * M_PI / 180.0;
    for (std::size_t m = 0; m < columns; ++m) {
      const double theta_e = 2.0 * M_PI * (1.0 - static_cast<double>(m) / static_cast<double>(columns));
      const Eigen::Vector3d d(std::cos(theta_e + theta_a) * std::cos(phi),
                              std::sin(theta_e + theta_a) * std::cos(phi), std::sin(phi));
      const Eigen::Vector3d o(std::cos(theta_e) * beam_x_mm - d.x() * beam_offset_mm,
                              std::sin(theta_e) * beam_x_mm - d.y() * beam_offset_mm,
                              beam_z_mm - d.z() * beam_offset_mm);
      direction_[u * columns + m] = (d * kMmToM).cast<float>();
      offset_m_[u * columns + m] = (o * kMmToM).cast<float>();
    }
  }
}

void OusterDecoder::AddPacket(PacketKind kind, ByteSpan payload, TimeNs host_stamp_ns,
                              const std::string& what, std::vector<Scan>& sweeps, ImuSamples& imu) {
  // ouster_example's ROS 1 driver (ouster_ros < 0.10) sized PacketMsg.buf one byte past the packet.
  const std::size_t expected =
      kind == PacketKind::kLidar ? format_.LidarPacketBytes() : format_.ImuPacketBytes();
  if (payload.size() == expected + 1) payload = payload.first(expected);
  if (kind == PacketKind::kLidar)
    AddLidar(payload, host_stamp_ns, what, sweeps);
  else
    AddImu(payload, host_stamp_ns, what, imu);
}

namespace {

// 2^62 ns is 146 years: beyond it no sensor clock (uptime or PTP UNIX time) reaches, and below it the host
// offset arithmetic (host stamps < 2^32 s) cannot overflow int64.
constexpr std::uint64_t kMaxSensorNs = std::uint64_t{1} << 62;

void CheckSensorStamp(std::uint64_t sensor_ns, const std::string& what) {
  if (sensor_ns >= kMaxSensorNs) {
    throw InputError(fmt::format("{}: sensor timestamp {} ns, expected below 2^62 ns", what, sensor_ns));
  }
}

}  // namespace

void OusterDecoder::AnchorClock(std::uint64_t sensor_ns, TimeNs host_stamp_ns, const std::string& what) {
  // Column 0's stamp anchors the clock before the columns are checked one by one: check it here too
  // (found by fuzz_ouster_packets: a stamp near 2^63 ns overflowed the offset).
  CheckSensorStamp(sensor_ns, what);
  if (!sensor_to_host_ns_ && sensor_ns != 0)
    sensor_to_host_ns_ = host_stamp_ns - static_cast<std::int64_t>(sensor_ns);
}

void OusterDecoder::AddLidar(ByteSpan packet, TimeNs host_stamp_ns, const std::string& what,
                             std::vector<Scan>& sweeps) {
  format_.CheckLidarPacket(packet, what);
  ++lidar_packets_;
  const std::uint32_t frame_id = format_.FrameId(packet);
  const std::uint32_t init_id = format_.InitId(packet);
  if (metadata_.initialization_id && metadata_.lidar_profile != OusterLidarProfile::kLegacy &&
      init_id != *metadata_.initialization_id)
    ++foreign_init_packets_;
  if ((frame_id_ && *frame_id_ != frame_id) || (init_id_ && *init_id_ != init_id)) {
    if (std::optional<Scan> done = CloseSweep()) sweeps.push_back(std::move(*done));
  }
  frame_id_ = frame_id;
  init_id_ = init_id;
  AnchorClock(format_.Column(packet, 0).timestamp_ns, host_stamp_ns, what);
  for (std::size_t c = 0; c < format_.ColumnsPerPacket(); ++c) AddColumn(packet, c, what);
  const std::size_t frame_pixels =
      format_.PixelsPerColumn() * static_cast<std::size_t>(metadata_.columns_per_frame);
  if (sweep_.Size() > frame_pixels) {  // one return per pixel: more means repeated packets
    ++overfull_sweeps_;
    if (std::optional<Scan> done = CloseSweep()) sweeps.push_back(std::move(*done));
  }
}

void OusterDecoder::AddColumn(ByteSpan packet, std::size_t column, const std::string& what) {
  const OusterColumnHeader header = format_.Column(packet, column);
  if (!header.valid) {
    ++invalid_columns_;
    return;
  }
  CheckSensorStamp(header.timestamp_ns, what);
  const std::size_t columns = static_cast<std::size_t>(metadata_.columns_per_frame);
  if (header.measurement_id >= columns) {
    throw InputError(fmt::format("{}: column {} has measurement id {}; the metadata has {} columns per frame",
                                 what, column, header.measurement_id, columns));
  }
  for (std::size_t row = 0; row < format_.PixelsPerColumn(); ++row) {
    const std::uint64_t range_mm = format_.Pixel(packet, column, row, *range_field_);
    if (range_mm == 0) continue;  // no return
    const std::size_t lut = row * columns + header.measurement_id;
    sweep_.points_lidar.push_back(direction_[lut] * static_cast<float>(range_mm) + offset_m_[lut]);
    sweep_.intensity.push_back(static_cast<float>(format_.Pixel(packet, column, row, *intensity_field_)));
    sweep_.ring.push_back(static_cast<std::uint16_t>(row));
    point_sensor_ns_.push_back(header.timestamp_ns);
  }
}

std::optional<Scan> OusterDecoder::CloseSweep() {
  if (sweep_.Empty()) return std::nullopt;
  const auto [first, last] = std::minmax_element(point_sensor_ns_.begin(), point_sensor_ns_.end());
  const std::uint64_t start_ns = *first;
  Scan done = std::move(sweep_);
  done.time_offset_s.resize(point_sensor_ns_.size());
  for (std::size_t i = 0; i < point_sensor_ns_.size(); ++i)
    done.time_offset_s[i] = static_cast<float>(static_cast<double>(point_sensor_ns_[i] - start_ns) * 1e-9);
  done.start_stamp_ns = static_cast<TimeNs>(start_ns) + sensor_to_host_ns_.value_or(0);
  done.duration_s = static_cast<double>(*last - start_ns) * 1e-9;
  sweep_ = Scan();
  point_sensor_ns_.clear();
  sweep_frame_ids_.push_back(frame_id_.value_or(0));
  return done;
}

std::optional<Scan> OusterDecoder::Finish() {
  return CloseSweep();
}

void OusterDecoder::AddImu(ByteSpan packet, TimeNs host_stamp_ns, const std::string& what, ImuSamples& imu) {
  const std::vector<OusterImuMeasurement> measurements = format_.ParseImu(packet, what);
  ++imu_packets_;
  for (const OusterImuMeasurement& m : measurements) {
    CheckSensorStamp(m.timestamp_ns, what);
    AnchorClock(m.timestamp_ns, host_stamp_ns, what);
    ImuSample sample;
    sample.stamp_ns = static_cast<TimeNs>(m.timestamp_ns) + sensor_to_host_ns_.value_or(0);
    sample.accel_mps2 = m.accel_mps2;
    sample.gyro_rad_s = m.gyro_rad_s;
    imu.push_back(sample);
  }
}

std::optional<Eigen::Isometry3d> OusterDecoder::ExtrinsicImuLidar() const {
  return MillimetresToIsometry(metadata_.T_sensor_imu_mm).inverse() *
         MillimetresToIsometry(metadata_.T_sensor_lidar_mm);
}

std::string OusterDecoder::PointTimeNote() const {
  return fmt::format(
      "Ouster column timestamps (ns, sensor clock, {} profile) relative to the sweep's earliest column; "
      "sensor clock put on the host clock by the offset at the first packet",
      metadata_.lidar_profile_name);
}

std::vector<std::string> OusterDecoder::Warnings() const {
  std::vector<std::string> out = metadata_.defaults_used;
  if (intensity_field_ && intensity_field_->field == OusterField::kReflectivity)
    out.push_back(
        fmt::format("intensity = REFLECTIVITY (the {} profile has no SIGNAL)", metadata_.lidar_profile_name));
  if (invalid_columns_ > 0)
    out.push_back(fmt::format("{} columns marked invalid were dropped", invalid_columns_));
  if (foreign_init_packets_ > 0) {
    out.push_back(
        fmt::format("{} of {} lidar packets carry an init id other than the metadata's {}: the sensor "
                    "was re-initialised since the metadata was taken",
                    foreign_init_packets_, lidar_packets_, *metadata_.initialization_id));
  }
  if (overfull_sweeps_ > 0)
    out.push_back(fmt::format("{} sweeps cut short: one frame id carried more points than a frame holds",
                              overfull_sweeps_));
  if (format_.Find(OusterField::kRange2))
    out.push_back(fmt::format("{}: second returns (RANGE2) are not used", metadata_.lidar_profile_name));
  return out;
}

}  // namespace pgff::loaders
