// Chunk decompression for the log containers (ROS 1 bag: bz2, lz4; MCAP: lz4, zstd). One owner of the
// compression libraries (libbz2, liblz4 frame format, libzstd).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "bag/byte_span.h"

namespace pgff::loaders {

enum class Compression { kNone, kBz2, kLz4, kZstd };

/// "none" / "" -> kNone, "bz2", "lz4", "zstd"; nullopt-like failure is an InputError naming `what` and the
/// names that are understood.
Compression ParseCompression(std::string_view name, const std::string& what);

/// Decompresses `compressed` into exactly `uncompressed_size` bytes. Throws InputError naming `what` when
/// the data is corrupt, truncated, or does not have that size; never allocates more than
/// `uncompressed_size` (the caller checks it against its limit first).
std::vector<std::uint8_t> Decompress(Compression compression, ByteSpan compressed,
                                     std::size_t uncompressed_size, const std::string& what);

/// Compresses (for the writers of simulated logs); kNone returns a copy.
std::vector<std::uint8_t> Compress(Compression compression, ByteSpan data);

}  // namespace pgff::loaders
