// eval's names of the TUM / KITTI trajectory files. The readers and writers live in common
// (pgff/common/trajectory_io.h), below both eval and the simulator, which reads its poses files with them.
#pragma once

#include "pgff/common/trajectory_io.h"

namespace pgff::eval {

using pgff::AttachTimes;
using pgff::FormatName;
using pgff::GuessFormat;
using pgff::kMaxRepairableDeviation;
using pgff::kOrthonormalTolerance;
using pgff::ParseFormat;
using pgff::ReadKitti;
using pgff::ReadReport;
using pgff::ReadTimes;
using pgff::ReadTrajectory;
using pgff::ReadTum;
using pgff::TrajectoryFormat;
using pgff::WriteKitti;
using pgff::WriteTum;

}  // namespace pgff::eval
