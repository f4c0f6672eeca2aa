// VelodyneDecoder (velodyne_decoder.h) with nebula rules: nebula's sweep cut, the points carried from
// one cloud into the next, and the sweep output (nebula velodyne_scan_decoder.hpp and the decoders'
// get_pointcloud / reset_overflow).
#include <algorithm>
#include <limits>
#include <utility>

#include "packets/velodyne_decoder.h"
#include "packets/velodyne_nebula.h"

namespace pgff::loaders {

namespace {

// reset_overflow: carried points older than this before the next packet mean packets were dropped.
constexpr TimeNs kNebulaCarryGapNs = 50'000'000;

// check_and_handle_scan_complete: a packet ends the sweep when its last block is back before its first
// (the phase lies inside it) or its first block is back before the previous packet's first.
bool PassesPhase(const VelodyneDataPacket& packet, NebulaState& state) {
  const std::uint32_t turn = kAzimuthUnitsPerTurn, phase = state.unpacker.PhaseCentideg();
  const std::uint32_t first = (turn + packet.blocks[0].azimuth - phase) % turn;
  const std::uint32_t last = (turn + packet.blocks[kVelodyneBlocks - 1].azimuth - phase) % turn;
  const bool passes =
      state.processed_packets > 1 && (last < first || first < state.prev_first_azimuth_phased);
  state.prev_first_azimuth_phased = first;
  return passes;
}

void AppendPoint(const NebulaPoint& point, TimeNs start_ns, Scan& scan, NebulaPointFields& fields) {
  const TimeNs after_start_ns = std::max<TimeNs>(0, point.stamp_ns - start_ns);  // nebula clamps at 0
  scan.points_lidar.push_back(point.xyz_ros);
  scan.intensity.push_back(point.intensity);
  scan.ring.push_back(point.channel);
  scan.time_offset_s.push_back(static_cast<float>(NsToSeconds(after_start_ns)));
  scan.duration_s = std::max(scan.duration_s, NsToSeconds(after_start_ns));
  fields.return_type.push_back(point.return_type);
  fields.azimuth_rad.push_back(point.azimuth_rad);
  fields.elevation.push_back(point.elevation);
  fields.distance_m.push_back(point.distance_m);
  fields.time_stamp_ns.push_back(static_cast<std::uint32_t>(
      std::min<TimeNs>(after_start_ns, std::numeric_limits<std::uint32_t>::max())));
}

}  // namespace

VelodyneDecoder::~VelodyneDecoder() = default;

void VelodyneDecoder::AddNebulaPacket(const VelodyneDataPacket& packet, TimeNs packet_ns,
                                      std::vector<Scan>& sweeps) {
  if (!nebula_) nebula_ = std::make_unique<NebulaState>(NebulaUnpacker(*calibration_, model_, options_));
  NebulaState& state = *nebula_;
  if (state.reset_pending) {
    state.processed_packets = 0;
    ResetNebulaCloud(packet_ns);
  }
  ++state.processed_packets;
  const bool cut = options_.nebula.cut == NebulaSweepCut::kScanPhase && PassesPhase(packet, state);
  const std::size_t before = state.cloud.size();
  const bool stamped = state.unpacker.Unpack(packet, packet_ns, state.cloud);
  if (stamped && !state.cloud_start_ns) state.cloud_start_ns = packet_ns;
  if (state.cloud.size() > before) state.last_point_packet_ns = packet_ns;
  // nebula returns the cloud after unpacking the packet that passed the phase.
  if (cut) EmitNebulaSweep(true, sweeps);
}

void VelodyneDecoder::ResetNebulaCloud(TimeNs packet_ns) {
  NebulaState& state = *nebula_;
  state.reset_pending = false;
  state.cloud.clear();
  state.cloud_start_ns.reset();
  if (state.carry.empty()) return;
  if (packet_ns - state.carry.front().stamp_ns > kNebulaCarryGapNs) {
    state.carry.clear();
    return;
  }
  // With carried points the cloud's stamp is the packet they came from (reset_overflow).
  state.cloud = std::move(state.carry);
  state.carry.clear();
  state.cloud_start_ns = state.last_point_packet_ns;
}

void VelodyneDecoder::EmitNebulaSweep(bool carry_trailing, std::vector<Scan>& sweeps) {
  NebulaState& state = *nebula_;
  std::size_t keep = state.cloud.size();
  while (carry_trailing && keep > 0 && state.unpacker.BelongsToNextSweep(state.cloud[keep - 1].azimuth_rad))
    --keep;
  state.carry.assign(state.cloud.begin() + static_cast<std::ptrdiff_t>(keep), state.cloud.end());
  state.cloud.resize(keep);
  state.reset_pending = true;
  if (state.cloud.empty()) return;
  Scan scan;
  NebulaPointFields fields;
  scan.start_stamp_ns = state.cloud_start_ns.value_or(state.cloud.front().stamp_ns);
  scan.Reserve(keep);
  for (const NebulaPoint& point : state.cloud) AppendPoint(point, scan.start_stamp_ns, scan, fields);
  state.cloud.clear();
  sweeps.push_back(std::move(scan));
  state.fields.push_back(std::move(fields));
}

void VelodyneDecoder::EndOfScanMessage(std::vector<Scan>& sweeps) {
  if (nebula_ && options_.nebula.cut == NebulaSweepCut::kPerMessage) EmitNebulaSweep(true, sweeps);
}

std::vector<NebulaPointFields> VelodyneDecoder::TakeNebulaFields() {
  if (!nebula_) return {};
  return std::exchange(nebula_->fields, {});
}

std::optional<Scan> VelodyneDecoder::FinishNebula() {
  if (!nebula_) return std::nullopt;
  if (nebula_->reset_pending) ResetNebulaCloud(nebula_->last_point_packet_ns);
  std::vector<Scan> sweeps;
  EmitNebulaSweep(false, sweeps);
  if (sweeps.empty()) return std::nullopt;
  return std::move(sweeps.front());
}

}  // namespace pgff::loaders
