// CRC-32 (ISO-HDLC / zlib: reflected polynomial 0xEDB88320, init and final xor 0xFFFFFFFF), the checksum
// MCAP uses for chunks, the data section and the summary (mcap.dev/spec, "CRC").
#pragma once

#include <cstdint>

#include "bag/byte_span.h"

namespace pgff::loaders {

/// Continues a CRC over `bytes`: Crc32(b, Crc32(a)) == Crc32(a followed by b). Start with 0.
std::uint32_t Crc32(ByteSpan bytes, std::uint32_t crc = 0);

}  // namespace pgff::loaders
