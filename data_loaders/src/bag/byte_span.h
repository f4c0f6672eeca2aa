// A read-only view of bytes and a bounds-checked little-endian cursor over it: the one way the log readers
// (bag/, msgs/, packets/) take values out of a buffer. Every read past the end throws InputError with the
// context the caller gave (file, record, byte offset), never reads out of bounds.
#pragma once

#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <string_view>

#include "pgff/common/error.h"

namespace pgff::loaders {

static_assert(std::endian::native == std::endian::little, "the log formats read here are little-endian");

using ByteSpan = std::span<const std::uint8_t>;

/// Sequential reader of a byte buffer. `what` names the buffer in errors ("bag.bag: chunk at byte 4711").
class ByteCursor {
 public:
  ByteCursor(ByteSpan bytes, std::string what) : bytes_(bytes), what_(std::move(what)) {}

  std::size_t Position() const { return pos_; }
  std::size_t Remaining() const { return bytes_.size() - pos_; }
  bool AtEnd() const { return pos_ == bytes_.size(); }
  const std::string& What() const { return what_; }

  /// The next `n` bytes; throws when fewer remain, naming `field`.
  ByteSpan Take(std::size_t n, std::string_view field) {
    Need(n, field);
    ByteSpan out = bytes_.subspan(pos_, n);
    pos_ += n;
    return out;
  }
  template <typename T>
  T Read(std::string_view field) {
    static_assert(std::is_trivially_copyable_v<T>);
    Need(sizeof(T), field);
    T value;
    std::memcpy(&value, bytes_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return value;
  }
  /// Moves to `offset` from the buffer start (CDR alignment, skipping). Throws past the end.
  void Seek(std::size_t offset, std::string_view field) {
    if (offset > bytes_.size()) Fail(offset - pos_, field);
    pos_ = offset;
  }
  void Skip(std::size_t n, std::string_view field) { Take(n, field); }

  [[noreturn]] void Fail(std::size_t wanted, std::string_view field) const {
    throw InputError(fmt::format("{}: truncated at byte {} of {}: {} needs {} more bytes", what_, pos_,
                                 bytes_.size(), field, wanted));
  }

 private:
  void Need(std::size_t n, std::string_view field) const {
    if (n > bytes_.size() - pos_) Fail(n, field);
  }

  ByteSpan bytes_;
  std::size_t pos_ = 0;
  std::string what_;
};

}  // namespace pgff::loaders
