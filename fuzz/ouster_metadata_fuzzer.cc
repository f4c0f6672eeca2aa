// Ouster sensor metadata JSON (legacy and the sensor_info form), then the packet format it implies.
#include <string_view>

#include "fuzz_input.h"
#include "packets/ouster_metadata.h"
#include "packets/ouster_packet.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  pgff::fuzz::ExpectOnlyInputErrors([&] {
    const pgff::loaders::OusterMetadata metadata = pgff::loaders::ParseOusterMetadata(text, "metadata.json");
    pgff::loaders::OusterPacketFormat format(metadata);
  });
  return 0;
}
