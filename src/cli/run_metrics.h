// The run metrics moved to the eval module (pgff/eval/run_metrics.h); this keeps cmd_eval_run.cc's
// unqualified names until it moves too.
#pragma once

#include "pgff/eval/run_metrics.h"

namespace pgff::cli {

using eval::ComputeRunMetrics;
using eval::MatchByStamp;
using eval::MatchedPoses;

}  // namespace pgff::cli
