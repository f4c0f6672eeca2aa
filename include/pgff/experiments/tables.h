// The paper's tables from the folders of a bench run (issue 9): a pure function of OUT/suite.json and
// OUT/runs/*/*/run*/, so that two runs of a suite give identical tables except for the timing columns.
//
//  Table 3  odometry accuracy per method: ATE (m), RPE translation (%) and rotation (deg/100 m), mean ±
//           std over runs (std of the per-run means over the sequences), with the Wilcoxon p against PGFF
//           (the paper's Table 4) over paired (sequence, run) ATE values; procedural and KITTI-trajectory
//           sequences as two datasets.
//  Table 5  ATE per sequence (mean over runs), grouped by environment type, with the type means and
//           p-values.
//  Table 6  loop closure on the campus: TP/FP/FN, precision, recall, F1, mean active hypotheses, mean time
//           to commitment, ATE before/after loop closure, for immediate vs deferred commitment.
//  Table 7  ablation: ATE, ΔATE and RPE of each variant against full PGFF; the loop-closure row compares
//           immediate with deferred commitment on the campus.
//  Table 8  per-module runtime: median ms per frame (imu, preprocess, weights, update, map, total) per
//           method over all frames of all runs, with IEKF iterations and the condition number.
//  Table 9  mean pose NEES per environment type (ideal 6 for a 6-DoF pose).
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "pgff/experiments/run_record.h"
#include "pgff/experiments/suite.h"
#include "pgff/experiments/table.h"

namespace pgff::experiments {

/// Whether a deterministic method's repeat (run1 on its first sequence) equals its run0.
struct RepeatCheck {
  enum class Result { kNotPlanned, kPending, kIdentical, kDifferent };
  Result result = Result::kNotPlanned;
  std::string sequence;
};

struct BenchData {
  SuiteSpec suite;
  std::map<std::string, RunRecord> records;    ///< RunSpec::Key() -> record, every planned run
  std::map<std::string, RepeatCheck> repeats;  ///< method name -> its repeat check
};

/// Reads OUT/suite.json and the run folders of every planned run. Throws InputError when suite.json is
/// missing or broken.
BenchData LoadBench(const std::filesystem::path& out_dir);

/// The repeat checks of the suite's deterministic methods, from the records.
std::map<std::string, RepeatCheck> CheckRepeats(const SuiteSpec& suite,
                                                const std::map<std::string, RunRecord>& records);

/// The record that stands for run r of (sequence, method): a deterministic method's run0 stands for every
/// run unless its repeat differed. nullptr when not planned.
const RunRecord* RecordOf(const BenchData& data, const std::string& sequence, const std::string& method,
                          int run);

/// Tables 3, 5, 6, 7, 8, 9 (those the suite has data for).
std::vector<Table> BuildTables(const BenchData& data);

/// OUT/tables.md (a header, then every table) and OUT/tables/<id>.csv + <id>.json. `header_lines` go at the
/// top of tables.md (suite, wall time, report link).
void WriteTables(const std::filesystem::path& out_dir, const std::vector<Table>& tables,
                 const std::vector<std::string>& header_lines);

}  // namespace pgff::experiments
