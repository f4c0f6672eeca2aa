// The experiment suites of `pgff bench` (issue 9, rebuilt in issue 20): which simulated sequences, which
// methods, how many runs. A suite is plain data; `pgff bench` generates its sequences, runs every
// (sequence, method, run) into OUT/runs/<sequence>/<method>/run<r>/, and the tables (tables.h) are computed
// from those folders alone.
//
// paper-sim (issue 20), the paper's protocol (section 4.1) on routes of the length and kind of its VBR
// routes (Table 5: ~0.9 km corridors, ~1 km open, ~0.9 km mixed):
//  - odometry: 1 km routes, whole route each: corridor walked (1.4 m/s, ~7300 frames), open driven
//    (`--vehicle`, 8 m/s, ~1400 frames), mixed carried handheld (`--trajectory handheld`: 150 deg/s yaw
//    bursts every 20 m and a 3 cm head-bob, ~7000 frames); training seeds (TrainingSeeds: 1-3) each;
//    the degenerate stretches once each (seed 1; table group "degenerate"): a 250 m tunnel walked and
//    driven, a 200 m ground-only field, 150 m of identical bays; the two KITTI drives of `ideal` (below);
//  - loop closure: the aliased campus at vehicle scale over a 2 km route (~2600 frames; its streets are
//    revisited many times, each after odometry has drifted further), training seeds, immediate vs deferred;
//  - methods and runs as in ideal (5 runs).
//  Realism: the sequences ask for SequenceSpec::realism "realistic", the sensor and platform errors of
//  issue 19 (bench_sequences.cc), and a common elevation error of the LiDAR's beams drawn per seed
//  (UnitElevationBiasDeg, issue 20).
//  Budget, an estimate from figures measured on this machine (2 shared cores, niced, loaded): simulation
//  0.12 s and 1.45 MB per frame (tunnel drive, 62 k points a sweep), uniform odometry 0.11 s per frame,
//  pgff not measured (slower). About 63 k frames of sequences: ~60-90 GB of disk if every sequence is kept,
//  ~2 h of simulation, and 27 odometry runs per sequence (5 methods x 5 runs + 2 deterministic + 1 repeat)
//  plus 10 loop runs per campus: ~1.7 M frame-runs, at 0.1-0.2 s each about 1-2 days with `--jobs 2`.
//  Use --sequences / --methods / --runs for parts of it.
// Held-out seeds: HeldOutSeeds() (101-105) are never used to tune anything (parameters, thresholds,
//   method choices are tuned on TrainingSeeds() only). `--suite paper-sim:held-out` is the same suite on
//   the held-out seeds (every procedural sequence once per held-out seed); run it only to report.
// ideal: the paper-sim suite of issue 9, kept for regression (byte-identical sequences and names):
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
// quick, a smoke test of the whole chain in a few minutes on 2 cores: 15 s corridor/open/mixed walks and
//   a 20 s drive into the tunnel, uniform and pgff, 2 runs, one 65 s vehicle-scale campus (`--vehicle`: its
//   first revisit comes after about 52 s, the walking-scale campus's only after 170 s) with uniform
//   odometry for speed.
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
  std::string type;                    ///< table group: corridor | open | mixed | kitti | degenerate | campus
  std::string purpose = "odometry";    ///< odometry | loops: which methods run on it
  std::string world = "corridor";      ///< corridor | open | mixed | campus | tunnel | field | bays
  std::string trajectory = "walking";  ///< walking | vehicle | handheld | a KITTI ground-truth / TUM poses file
  int trajectory_first_pose = 0;       ///< poses file: lines before this one are dropped
  bool vehicle_scale = false;          ///< `--vehicle`: the open/campus world at vehicle scale and speed
  std::uint64_t seed = 1;
  double duration_s = 60.0;  ///< 0: the whole route
  std::string sensor = "hdl32";
  std::string imu = "3dm-gx3-25";
  // Issue 20 (wip/routes).
  double route_length_m = 0.0;    ///< `--route-length`: minimum route length, m (0: the world's default)
  std::string realism = "ideal";  ///< ideal | realistic: the sensor and platform errors of issue 19
  /// `--lidar-elevation-bias`: one elevation error of every beam, deg (issue 20; realistic sequences of
  /// paper-sim draw it per unit, UnitElevationBiasDeg).
  double lidar_elevation_bias_deg = 0.0;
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

/// "paper-sim", "paper-sim:held-out", "ideal", "quick".
std::vector<std::string> SuiteNames();
/// The common elevation error (deg) of the simulated LiDAR unit of a seed: sign and magnitude (0.05-0.15
/// deg, 0.25-0.75x KITTI's 0.205) drawn from the seed alone, so every sequence of a seed shares its unit.
double UnitElevationBiasDeg(std::uint64_t seed);
/// Seeds of paper-sim's procedural sequences that tuning may use: 1, 2, 3.
std::vector<std::uint64_t> TrainingSeeds();
/// Seeds held out from all tuning, for reporting only (`--suite paper-sim:held-out`): 101-105.
std::vector<std::uint64_t> HeldOutSeeds();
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
