// Velodyne data and position packets through the decoder, VeloView and nebula rules. Byte 0 picks the
// options (rules, returns, per-channel azimuth, forced model, nebula sweep cut and angles); then records of
// one kind byte (bit 0: position packet, bit 1: a short payload of the next byte's length) and the
// payload, each stamped 100 us after the last.
#include "fuzz_input.h"
#include "packets/velodyne_decoder.h"
#include "packets/velodyne_packet.h"

namespace {

using namespace pgff::loaders;

VelodyneDecoderOptions OptionsFrom(std::uint8_t bits) {
  VelodyneDecoderOptions options;
  options.rules = (bits & 1) ? VelodyneRules::kNebula : VelodyneRules::kVeloView;
  options.returns = static_cast<VelodyneReturns>((bits >> 1) % 3);
  options.per_channel_azimuth = bits & 8;
  options.model = static_cast<VelodyneModel>((bits >> 4) % 5);
  options.nebula.cut = (bits & 64) ? NebulaSweepCut::kPerMessage : NebulaSweepCut::kScanPhase;
  if (bits & 128) {
    options.nebula.scan_phase_deg = 180.0;
    options.nebula.cloud_min_angle_deg = 300;
    options.nebula.cloud_max_angle_deg = 60;
    options.min_range_m = 0.3;
    options.max_range_m = 300.0;
  }
  return options;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  pgff::fuzz::Bytes rest(data + 1, size - 1);
  pgff::fuzz::ExpectOnlyInputErrors([&] {
    VelodyneDecoder decoder(std::nullopt, OptionsFrom(data[0]));
    std::vector<pgff::Scan> sweeps;
    pgff::ImuSamples imu;
    pgff::TimeNs stamp_ns = 1'600'000'000'000'000'000;
    while (rest.size() >= 2) {
      const std::uint8_t kind = rest[0];
      std::size_t bytes = (kind & 1) ? kVelodynePositionPacketBytes : kVelodyneDataPacketBytes;
      if (kind & 2) bytes = rest[1];
      rest = rest.subspan(kind & 2 ? 2 : 1);
      const pgff::fuzz::Bytes payload = rest.first(std::min(bytes, rest.size()));
      rest = rest.subspan(payload.size());
      stamp_ns += 100'000;
      decoder.AddPacket((kind & 1) ? PacketKind::kImu : PacketKind::kLidar, payload, stamp_ns, "packet", sweeps,
                        imu);
      if (kind & 4) decoder.EndOfScanMessage(sweeps);
    }
    decoder.Finish();
    decoder.TakeNebulaFields();
    decoder.Warnings();
  });
  return 0;
}
