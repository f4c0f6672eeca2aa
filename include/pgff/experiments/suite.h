// The experiment suites of `pgff bench` (issue 9): which simulated sequences, which methods, how many runs.
// A suite is plain data; `pgff bench` generates its sequences, runs every (sequence, method, run) into
// OUT/runs/<sequence>/<method>/run<r>/, and the tables (tables.h) are computed from those folders alone.
//
// paper-sim, the paper's protocol (section 4.1) on simulated data:
//  - odometry: corridor, open and mixed worlds, seeds 1-4 each (the layout varies with the seed), 60 s
//    walks (600 frames), HDL-32E + 3DM-GX3-25 IMU, per-point time with sweep motion distortion (deskew
//    on); plus two drives along real KITTI ground truth when the KITTI poses are in the shared data folder
//    (skipped with a note when not): 00 from pose 544 for 60 s (457 m) lined with the open world's
//    street, and 07 from pose 664 to its end (43.6 s, 237 m) lined with the mixed world. Both start where
//    the car stands at a traffic light: every KITTI drive starts moving (00 at 8.6 m/s), and the IMU
//    initialisation needs a static start (from pose 0 of 07 it waited 3.5 s for a static window, started
//    with a 12 deg attitude error and diverged to 337 m ATE);
//  - loop closure: the aliased campus (repeated buildings, trees and poles), seeds 1-3, its whole route
//    (`--world campus --trajectory vehicle`, about 360 s), loop commitment immediate vs deferred;
//  - methods: uniform (FAST-LIO2-equivalent), gnc, pgff, pgff-gnc and the Table-7 ablations, all with
//    --loop off; 5 runs each. The loop runs use pgff odometry: Table 6 is the PGFF system's, and Table 7's
//    "w/o multi-hypothesis loop closure" row is full PGFF with immediate commitment.
// quick, a smoke test of the whole chain in a few minutes on 2 cores: 15 s corridor/open/mixed walks,
//   uniform and pgff, 2 runs, one 65 s vehicle-scale campus (`--vehicle`: its first revisit comes after
//   about 52 s, the walking-scale campus's only after 170 s) with uniform odometry for speed.
//
// Runs: run r uses run.seed = r + 1. Methods without random numbers (uniform, gnc, and the loop runs on
// uniform odometry) run once per sequence (run0) plus one repeat with another seed on their first
// sequence, which the tables compare byte for byte to confirm that the repeats are identical (a repeat
// that differs makes `pgff bench` run the method N times).
#pragma once

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace pgff::experiments {

/// One simulated sequence (the arguments of `pgff simulate`).
struct SequenceSpec {
  std::string name;                    ///< unique in a suite; the folder name under sequences/ and runs/
  std::string type;                    ///< table group: corridor | open | mixed | kitti | campus
  std::string purpose = "odometry";    ///< odometry | loops: which methods run on it
  std::string world = "corridor";      ///< corridor | open | mixed | campus
  std::string trajectory = "walking";  ///< walking | vehicle | a KITTI ground-truth / TUM poses file
  int trajectory_first_pose = 0;       ///< poses file: lines before this one are dropped
  bool vehicle_scale = false;          ///< `--vehicle`: the open/campus world at vehicle scale and speed
  std::uint64_t seed = 1;
  double duration_s = 60.0;  ///< 0: the whole route
  std::string sensor = "hdl32";
  std::string imu = "3dm-gx3-25";
};

/// One way of running `pgff run`.
struct MethodSpec {
  std::string name;                  ///< folder name under runs/<sequence>/, e.g. "pgff-no-surprise"
  std::string label;                 ///< row label of the tables
  std::string purpose = "odometry";  ///< odometry | loops
  std::string method = "pgff";       ///< run.method: uniform | gnc | pgff | pgff-gnc
  std::string ablation = "none";     ///< consensus.ablation: none | no-surprise | no-particles | no-coupling
  std::string loop = "off";          ///< hypotheses.mode: off | immediate | deferred
  bool deterministic = false;        ///< draws no random numbers: repeats are identical (checked)
};

struct SuiteSpec {
  std::string name;
  int runs = 5;
  std::vector<SequenceSpec> sequences;
  std::vector<MethodSpec> methods;
  std::string reference_method = "pgff";      ///< the Wilcoxon tests pair every method with this one
  std::string loop_odometry_method = "pgff";  ///< run.method of the loop-closure runs
  std::string report_sequence;                ///< its reference-method run0 gets the figure report
  std::vector<std::string> notes;             ///< e.g. why the KITTI sequences are missing
};

/// One `pgff run` of a suite.
struct RunSpec {
  std::string sequence, method;
  int run = 0;
  int seed = 1;               ///< run.seed = run + 1
  bool repeat_check = false;  ///< the extra repeat of a deterministic method
  std::string Key() const;    ///< "<sequence>/<method>/run<r>", also the folder under runs/
};

/// "paper-sim", "quick".
std::vector<std::string> SuiteNames();
/// Every method `--methods` may name, in table order.
std::vector<MethodSpec> MethodCatalogue(const std::string& loop_odometry_method);

/// The suite with every sequence and its default methods. kitti_gt_dir: folder with the KITTI odometry
/// ground truth (NN.txt); sequences whose file is not there are left out with a note. Throws InputError
/// for an unknown suite name, naming the allowed ones.
SuiteSpec MakeSuite(const std::string& name, const std::filesystem::path& kitti_gt_dir);

/// Keeps the named methods (catalogue names) and sequences (names or types); runs > 0 replaces the
/// suite's count. An empty list keeps everything. Throws InputError naming what is allowed.
void SelectInSuite(SuiteSpec& suite, const std::vector<std::string>& methods,
                   const std::vector<std::string>& sequences, int runs);

/// Every run, sequence by sequence (a sequence's runs are done before the next one is generated).
std::vector<RunSpec> PlanRuns(const SuiteSpec& suite);
/// The methods that run on a sequence (same purpose).
std::vector<const MethodSpec*> MethodsFor(const SuiteSpec& suite, const SequenceSpec& sequence);
const MethodSpec* FindMethod(const SuiteSpec& suite, const std::string& name);
const SequenceSpec* FindSequence(const SuiteSpec& suite, const std::string& name);

nlohmann::json ToJson(const SequenceSpec& s);
nlohmann::json ToJson(const MethodSpec& m);
nlohmann::json ToJson(const SuiteSpec& s);
nlohmann::json ToJson(const RunSpec& r);
/// Throws InputError naming the missing or mistyped key.
SuiteSpec SuiteFromJson(const nlohmann::json& j);

}  // namespace pgff::experiments
