// eval's name of the ground-truth loop record, which lives in common (the simulator writes it too).
#pragma once

#include "pgff/common/loop_truth.h"

namespace pgff::eval {

using LoopTruth = pgff::LoopTruth;

}  // namespace pgff::eval
