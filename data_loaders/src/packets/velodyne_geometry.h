// The firing timing tables and the point geometry of the Velodyne legacy sensors, as VeloView computes
// them (its vtkVelodynePacketInterpreter, which follows the manuals' timing sections).
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "packets/velodyne_calibration.h"
#include "packets/velodyne_packet.h"

namespace pgff::loaders {

/// Time of the firing of `channel` (0..31) in `block` (0..11; larger values extrapolate, used for the
/// next firing group) relative to the packet timestamp, microseconds:
///  VLP-16 (manual 9.5): 110.592 us per block of two 55.296 us firing sequences, 2.304 us per channel;
///  VLP-32C (manual 9.5): 55.296 us per block, laser pairs fire together every 2.304 us;
///  HDL-32E (manual, appendix A): 46.08 us per block, 1.152 us per channel;
///  HDL-64E S3 (manual, appendix D): the stamp is the last firing, so times are negative: 48 us per
///  upper/lower block pair (57.6 us per four blocks in dual mode), lasers in groups of four.
/// In dual-return mode two (HDL-64E: four) consecutive blocks share one firing.
double FiringTimeUs(VelodyneModel model, int block, int channel, bool dual);

/// Consecutive blocks that belong to one firing: 1, or 2 for dual mode or the HDL-64E's upper/lower
/// banks, 4 for the HDL-64E in dual mode.
int BlocksPerFiring(VelodyneModel model, bool dual);

/// Rounds half away from zero, as vtkMath::Round.
inline int RoundHalfAway(double value) { return static_cast<int>(value + (value >= 0.0 ? 0.5 : -0.5)); }

/// The azimuth advance per firing group used to interpolate within a packet (VeloView): the median of
/// the 11 differences between consecutive blocks (HDL-64E: the largest, since most of its differences
/// are the zeros between blocks of one firing), in 0.01 degree.
int PacketAzimuthStep(const std::uint16_t (&azimuth)[12], VelodyneModel model);

/// A return's position in the sensor frame of VeloView: x right, y forward at azimuth 0, z up; the
/// azimuth grows clockwise seen from above. With d = distance + dist_correction and the laser's
/// elevation e and azimuth a = azimuth - rot_correction:
///   xy = d cos e - vert_offset sin e,  x = xy sin a - horiz_offset cos a,  y = xy cos a + horiz_offset sin a,
///   z = d sin e + vert_offset.
/// `distance_m` is the raw distance times the resolution.
Eigen::Vector3d VelodynePoint(double distance_m, int azimuth_centideg, const VelodyneLaserCalibration& laser);

}  // namespace pgff::loaders
