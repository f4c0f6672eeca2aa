// Ouster lidar and IMU packets through the decoder. The input is a metadata JSON (two-byte length prefix)
// followed by records of one kind byte (bit 0: IMU) and a payload of the size the metadata gives (bit 1: of
// the next byte's length instead), each stamped 1 ms after the last.
#include <string_view>

#include "fuzz_input.h"
#include "packets/ouster_decoder.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace pgff::loaders;
  pgff::fuzz::Bytes rest(data, size);
  const pgff::fuzz::Bytes json = pgff::fuzz::TakePrefixed(rest);
  pgff::fuzz::ExpectOnlyInputErrors([&] {
    OusterDecoder decoder(std::string_view(reinterpret_cast<const char*>(json.data()), json.size()), "meta.json");
    std::vector<pgff::Scan> sweeps;
    pgff::ImuSamples imu;
    pgff::TimeNs stamp_ns = 1'600'000'000'000'000'000;
    while (rest.size() >= 2) {
      const std::uint8_t kind = rest[0];
      std::size_t bytes = (kind & 1) ? decoder.Format().ImuPacketBytes() : decoder.Format().LidarPacketBytes();
      if (kind & 2) bytes = rest[1];
      rest = rest.subspan(kind & 2 ? 2 : 1);
      const pgff::fuzz::Bytes payload = rest.first(std::min(bytes, rest.size()));
      rest = rest.subspan(payload.size());
      stamp_ns += 1'000'000;
      decoder.AddPacket((kind & 1) ? PacketKind::kImu : PacketKind::kLidar, payload, stamp_ns, "packet", sweeps,
                        imu);
    }
    decoder.Finish();
    decoder.Warnings();
  });
  return 0;
}
