// MD5 (RFC 1321), for reproducing the ouster-sdk test digests (md5 of field arrays). Test code only: MD5
// is not a security function here.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

namespace pgff::test {

class Md5 {
 public:
  Md5();
  void Update(const void* data, std::size_t size);
  template <typename T>
  void UpdateValue(T value) {
    Update(&value, sizeof(T));  // little-endian host, as numpy's tobytes() on the SDK's arrays
  }
  /// The lowercase hex digest; the object must not be updated afterwards.
  std::string HexDigest();

 private:
  void Block(const std::uint8_t* block);

  std::array<std::uint32_t, 4> state_;
  std::array<std::uint8_t, 64> buffer_{};
  std::size_t buffered_ = 0;
  std::uint64_t total_bytes_ = 0;
};

}  // namespace pgff::test
