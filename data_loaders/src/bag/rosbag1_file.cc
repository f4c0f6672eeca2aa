#include "bag/rosbag1_file.h"

#include <fmt/format.h>

#include <cstring>

namespace pgff::loaders::rosbag1 {

BagFile::BagFile(const std::filesystem::path& path) : name_(path.string()) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error))
    throw InputError(fmt::format("{}: not a regular file (expected a ROS 1 bag)", name_));
  size_ = std::filesystem::file_size(path, error);
  in_.open(path, std::ios::binary);
  if (error || !in_) throw InputError(fmt::format("{}: cannot open for reading", name_));
  char magic[kMagic.size()] = {};
  if (size_ < kMagic.size() || !in_.read(magic, sizeof magic) ||
      std::string_view(magic, sizeof magic) != kMagic)
    throw InputError(
        fmt::format("{}: not a ROS 1 bag v2.0 (expected the line '#ROSBAG V2.0' at byte 0)", name_));
}

void BagFile::ReadAt(std::uint64_t offset, std::uint8_t* out, std::size_t size) {
  in_.clear();
  in_.seekg(static_cast<std::streamoff>(offset));
  if (!in_.read(reinterpret_cast<char*>(out), static_cast<std::streamsize>(size)))
    throw InputError(fmt::format("{}: read of {} bytes at byte {} failed", name_, size, offset));
}

std::uint32_t BagFile::ReadU32At(std::uint64_t offset) {
  std::uint8_t bytes[4];
  ReadAt(offset, bytes, 4);
  std::uint32_t value;
  std::memcpy(&value, bytes, 4);
  return value;
}

std::optional<FileRecord> BagFile::ReadRecord(std::uint64_t offset) {
  if (offset == size_) return std::nullopt;
  const auto cut = [&](std::string_view what) {
    return TruncatedBag(
        fmt::format("{}: record at byte {}: the file ends at byte {} inside the record's {} "
                    "(bag cut short)",
                    name_, offset, size_, what));
  };
  if (offset > size_ || size_ - offset < 4) throw cut("header length");
  FileRecord record;
  record.offset = offset;
  const std::uint32_t header_size = ReadU32At(offset);
  if (size_ - offset - 4 < header_size) throw cut("header");
  record.header_bytes.resize(header_size);
  ReadAt(offset + 4, record.header_bytes.data(), header_size);
  const std::uint64_t data_size_at = offset + 4 + header_size;
  if (size_ - data_size_at < 4) throw cut("data length");
  record.data_size = ReadU32At(data_size_at);
  record.data_offset = data_size_at + 4;
  if (size_ - record.data_offset < record.data_size) {
    const RecordHeader header(record.header_bytes, name_, fmt::format("at byte {}", offset));
    throw TruncatedBag(
        fmt::format("{}: its data of {} bytes runs past the end of the file at byte {} "
                    "(bag cut short)",
                    header.What(), record.data_size, size_));
  }
  return record;
}

void BagFile::ReadData(const FileRecord& record, std::vector<std::uint8_t>& out) {
  out.resize(record.data_size);
  if (record.data_size > 0) ReadAt(record.data_offset, out.data(), record.data_size);
}

}  // namespace pgff::loaders::rosbag1
