// Fake bench folders with known values (tables_test.cc): suite.json and run folders holding only what the
// tables read (bench_run.json, run.json, frames.csv, eval.json, the trajectory files).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "pgff/experiments/suite.h"

namespace pgff::test {

struct FakeFrame {
  int iterations = 3;
  double ms_imu = 0.5, ms_preprocess = 2.0, ms_weights = 1.0, ms_update = 10.0, ms_map = 3.0, ms_total = 16.5;
  double condition_number = 1000.0;
};

struct FakeRun {
  double ate_m = 1.0, ate_final_m = -1.0;  ///< ate_final_m < 0: same as ate_m
  double drift_percent = 1.0, rpe_rotation_deg = 0.5, rpe_delta_m = 20.0, nees = 6.0, nees_world = 6.5, path_length_m = 80.0;
  std::vector<FakeFrame> frames = {FakeFrame{}};
  std::string trajectory = "1 0 0 0 0 0 0 1\n";  ///< content of both trajectory files
  bool loops = false;                            ///< write eval.json and the loop summary
  int tp = 0, fp = 0, events = 0, found = 0;
  double active_hypotheses = 0.0, seconds_to_commit = 0.0, loop_ms = 0.5;
  std::string failure;  ///< non-empty: a failed marker and nothing else
};

/// Writes OUT/suite.json.
void WriteSuite(const std::filesystem::path& out, const experiments::SuiteSpec& suite);

/// Writes OUT/runs/<sequence>/<method>/run<r>/.
void WriteFakeRun(const std::filesystem::path& out, const std::string& sequence, const std::string& method,
                  int run, const FakeRun& values);

experiments::SequenceSpec FakeSequence(const std::string& name, const std::string& type);

}  // namespace pgff::test
