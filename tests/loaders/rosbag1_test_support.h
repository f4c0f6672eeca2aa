// Helpers of the ROS 1 bag tests: a sample bag written with Rosbag1Writer (PointCloud2 + Imu messages of
// varied sizes), reading all messages, and byte-level edits of a bag file.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include "bag/log_reader.h"
#include "bag/rosbag1_writer.h"
#include "msgs/ros1_serialization.h"
#include "shared_data.h"

namespace pgff::loaders::test {

using pgff::test::MakeTempDir;

inline std::vector<LogMessage> ReadAll(LogReader& reader) {
  std::vector<LogMessage> messages;
  while (auto message = reader.Next()) messages.push_back(std::move(*message));
  return messages;
}

inline std::vector<std::uint8_t> ReadFileBytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

inline void WriteFileBytes(const std::filesystem::path& path, const std::vector<std::uint8_t>& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

inline std::uint32_t U32At(const std::vector<std::uint8_t>& bytes, std::size_t offset) {
  std::uint32_t value;
  std::memcpy(&value, bytes.data() + offset, 4);
  return value;
}

/// Offset of the first occurrence of `text` at or after `from` (npos if none).
inline std::size_t Find(const std::vector<std::uint8_t>& bytes, const std::string& text,
                        std::size_t from = 0) {
  const auto it =
      std::search(bytes.begin() + static_cast<std::ptrdiff_t>(from), bytes.end(), text.begin(), text.end());
  return it == bytes.end() ? std::string::npos : static_cast<std::size_t>(it - bytes.begin());
}

/// Replaces every occurrence of `from` by `to` (same length); returns how many.
inline std::size_t ReplaceAll(std::vector<std::uint8_t>& bytes, const std::string& from,
                              const std::string& to) {
  std::size_t count = 0;
  for (std::size_t at = Find(bytes, from); at != std::string::npos; at = Find(bytes, from, at + 1), ++count)
    std::copy(to.begin(), to.end(), bytes.begin() + static_cast<std::ptrdiff_t>(at));
  return count;
}

inline std::uint64_t IndexPos(const std::vector<std::uint8_t>& bytes) {
  const std::size_t at = Find(bytes, "index_pos=") + 10;
  std::uint64_t value;
  std::memcpy(&value, bytes.data() + at, 8);
  return value;
}

/// Sets the bag header's index_pos to 0, as in a bag that was never closed.
inline void ZeroIndexPos(std::vector<std::uint8_t>& bytes) {
  const std::size_t at = Find(bytes, "index_pos=") + 10;
  std::fill_n(bytes.begin() + static_cast<std::ptrdiff_t>(at), 8, 0);
}

/// Writes `count` messages alternating irregularly between /points (PointCloud2, 0..3000 bytes of point
/// data) and /imu (Imu), with increasing stamps; returns them as the reader should return them.
inline std::vector<LogMessage> WriteSampleBag(const std::filesystem::path& path, Compression compression,
                                              std::size_t chunk_bytes, std::size_t count) {
  Rosbag1Writer writer(path, compression, chunk_bytes);
  const auto points =
      writer.AddTopic("/points", "sensor_msgs/PointCloud2", msgs::ros1::KnownMd5("sensor_msgs/PointCloud2"),
                      msgs::ros1::Definition("sensor_msgs/PointCloud2"));
  const auto imu = writer.AddTopic("/imu", "sensor_msgs/Imu", msgs::ros1::KnownMd5("sensor_msgs/Imu"),
                                   msgs::ros1::Definition("sensor_msgs/Imu"));
  std::mt19937 rng(7);
  std::vector<LogMessage> written;
  TimeNs stamp_ns = 1'700'000'000'999'999'000;  // crosses a second boundary at once
  for (std::size_t i = 0; i < count; ++i) {
    stamp_ns += 1 + static_cast<TimeNs>(rng() % 5'000'000);
    LogMessage message;
    message.log_stamp_ns = stamp_ns;
    message.topic = rng() % 3 == 0 ? imu : points;
    if (message.topic == points) {
      msgs::PointCloud2 cloud;
      cloud.header.stamp_ns = stamp_ns;
      cloud.data.resize(rng() % 3000);
      for (auto& byte : cloud.data) byte = static_cast<std::uint8_t>(rng() % 16);  // compressible
      message.data = msgs::ros1::Encode(cloud);
    } else {
      msgs::Imu sample;
      sample.header.seq = static_cast<std::uint32_t>(i);
      sample.angular_velocity.x() = static_cast<double>(i);
      message.data = msgs::ros1::Encode(sample);
    }
    writer.Write(static_cast<std::uint32_t>(message.topic), stamp_ns, message.data);
    written.push_back(std::move(message));
  }
  writer.Close();
  return written;
}

}  // namespace pgff::loaders::test
