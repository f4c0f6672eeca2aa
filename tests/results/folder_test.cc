// A small results folder written by ResultsWriter (every file of DESIGN.md 5) and read back through the
// one reader: what the writer puts in is what the figures, `pgff eval run` and the bench tables get.
#include "pgff/results/folder.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <numbers>

#include "pgff/common/error.h"
#include "pgff/loop/hypothesis_manager.h"
#include "pgff/results/atomic_file.h"
#include "pgff/results/layout.h"
#include "pgff/results/loops_csv.h"
#include "pgff/results/ply.h"
#include "pgff/results/results_writer.h"
#include "shared_data.h"

namespace pgff::results {
namespace {

namespace fs = std::filesystem;

constexpr TimeNs kT0 = 1'600'000'000'123'456'789LL;  // beyond a double's exact integers

Trajectory Line(double step_m) {
  Trajectory t;
  for (int k = 0; k < 4; ++k) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = Eigen::Vector3d(step_m * k, 0.0, 0.0);
    t.Add(kT0 + k * 100'000'000LL, T);
  }
  return t;
}

AttributedCloud Cloud(int n) {
  AttributedCloud c;
  c.attributes = {{"intensity", {}}, {"weight", {}}};
  for (int i = 0; i < n; ++i) {
    c.points.emplace_back(static_cast<float>(i), 0.5f * static_cast<float>(i), 1.0f);
    c.attributes[0].values.push_back(static_cast<float>(10 * i));
    c.attributes[1].values.push_back(0.25f * static_cast<float>(i));
  }
  return c;
}

LoopEdgeRecord Edge() {
  LoopEdgeRecord e;
  e.hypothesis_id = 3;
  e.query_keyframe = 9;
  e.match_keyframe = 1;
  e.query_frame = 3;
  e.match_frame = 0;
  e.commit_frame = 3;
  e.T_match_query.translation() = Eigen::Vector3d(0.5, -0.25, 0.125);
  e.T_match_query.linear() = Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return e;
}

// Writes every file of a folder the way `pgff run` does.
fs::path WriteFolder(const std::string& name) {
  const fs::path dir = test::MakeTempDir(name) / "results";
  ResultsWriter writer(dir, "run:\n  method: pgff\n  seed: 7\nodometry:\n  max_iterations: 5 # note\n");
  for (std::size_t k = 0; k < 4; ++k) {
    FrameDiagnostics f;
    f.index = k;
    f.stamp_ns = kT0 + static_cast<TimeNs>(k) * 100'000'000LL;
    f.iterations = k == 0 ? 0 : 3;
    f.ms.total = 1.5 * static_cast<double>(k);
    f.note = k == 0 ? "init" : "";
    writer.WriteFrame(f);
  }
  writer.WriteTrajectories(Line(1.0), Line(1.1));
  writer.WriteLoopsCsv(nullptr);
  writer.WriteLoopEdgesCsv({Edge()});
  StampedPoseCovariances c;
  c.stamps_ns = Line(1.1).stamps_ns;
  c.covariances.assign(4, eval::PoseCovariance6::Identity() * 0.01);
  writer.WriteOdometryCovariances(c);
  writer.WriteMap(Cloud(5));
  writer.WriteSnapshot(2, Cloud(3));
  writer.WriteRunJson({{"method", "pgff"}, {"input", {{"path", "/nowhere"}}}});
  WriteEvalJson(dir, {{"loops", {{"committed", 1}}}});
  return dir;
}

TEST(ResultsFolder, ReadsBackEveryFileTheWriterWrote) {
  const fs::path dir = WriteFolder("folder_all");
  for (const char* name :
       {kTrajectoryTum, kTrajectoryKitti, kOdometryTum, kFramesCsv, kLoopsCsv, kLoopEdgesCsv,
        kOdometryCovarianceCsv, kRunJson, kEvalJson, kMapPly, kConfigResolved}) {
    EXPECT_TRUE(fs::is_regular_file(dir / name)) << name;
  }
  const ResultsFolder f = LoadResultsFolder(dir);
  EXPECT_EQ(f.name, "pgff (" + dir.parent_path().filename().string() + "/results)");
  ASSERT_TRUE(f.frames);
  EXPECT_EQ(f.frames->rows, 4u);
  EXPECT_EQ(f.frames->Column("iterations"), (std::vector<double>{0, 3, 3, 3}));
  EXPECT_EQ(f.frames->Column("ms_total")[3], 4.5);
  EXPECT_EQ(f.frames->notes, (std::vector<std::string>{"init", "", "", ""}));
  EXPECT_EQ(ReadFrameStamps(dir), (std::vector<TimeNs>{kT0, kT0 + 100'000'000, kT0 + 200'000'000,
                                                       kT0 + 300'000'000}));  // exact, unlike a double
  ASSERT_EQ(f.trajectory.Size(), 4u);
  EXPECT_EQ(f.trajectory.stamps_ns, Line(1.0).stamps_ns);
  EXPECT_DOUBLE_EQ(f.trajectory.Position(3).x(), 3.0);
  EXPECT_DOUBLE_EQ(f.odometry.Position(3).x(), 3.3);
  ASSERT_TRUE(f.loops);
  EXPECT_TRUE(f.loops->empty());  // loop closure off: the header only
  EXPECT_EQ(f.map_ply, dir / kMapPly);
  ASSERT_EQ(f.snapshots.size(), 1u);
  EXPECT_EQ(f.snapshots[0], dir / kSnapshotsDir / "frame_000002.ply");
  EXPECT_EQ(ReadPly(f.snapshots[0]).Size(), 3u);
  EXPECT_EQ(*ReadPly(f.map_ply).Find("weight"), Cloud(5).attributes[1].values);
  EXPECT_EQ(f.ConfigNumber("run", "seed"), 7.0);
  EXPECT_EQ(f.ConfigNumber("odometry", "max_iterations"), 5.0);
  EXPECT_EQ(f.config.at("run").at("method"), "pgff");
  EXPECT_EQ(f.run.value("method", ""), "pgff");
  EXPECT_FALSE(f.ground_truth);  // run.json names an input without ground truth
  EXPECT_TRUE(f.warnings.empty());
  ASSERT_TRUE(f.FramePosition(2));
  EXPECT_DOUBLE_EQ(f.FramePosition(2)->x(), 2.0);

  const std::vector<LoopEdgeRecord> edges = ReadLoopEdgesCsv(dir / kLoopEdgesCsv);
  ASSERT_EQ(edges.size(), 1u);
  EXPECT_EQ(edges[0].hypothesis_id, 3);
  EXPECT_EQ(edges[0].query_keyframe, 9);
  EXPECT_EQ(edges[0].commit_frame, 3);
  EXPECT_TRUE(edges[0].T_match_query.isApprox(Edge().T_match_query, 1e-8));
  const OdometryWithCovariance o = ReadOdometryWithCovariance(dir);
  ASSERT_EQ(o.covariances.size(), 4u);
  EXPECT_DOUBLE_EQ(o.covariances[2](4, 4), 0.01);
  EXPECT_EQ(ReadJsonFile(dir / kEvalJson)["loops"]["committed"], 1);
  EXPECT_TRUE(ReadJsonFile(dir / kBenchRunJson).is_null());  // absent
  // Nothing but the documented files: no temporary file was left behind.
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 12);
  fs::remove_all(dir.parent_path());
}

TEST(ResultsFolder, RunJsonCarriesTheFormatVersion) {
  const fs::path dir = WriteFolder("folder_version");
  const nlohmann::json run = ReadJsonFile(dir / kRunJson);
  ASSERT_TRUE(run.contains(kFormatVersionKey));
  EXPECT_EQ(run[kFormatVersionKey], 1);
  EXPECT_EQ(run[kFormatVersionKey], kFormatVersion);
  EXPECT_EQ(run["input"]["path"], "/nowhere");
  fs::remove_all(dir.parent_path());
}

TEST(ResultsFolder, LoopEdgesCsvHasTheDocumentedBytes) {
  EXPECT_EQ(
      LoopEdgesCsv({Edge()}),
      "hypothesis_id,query_frame,match_frame,query_keyframe,match_keyframe,commit_frame,tx,ty,tz,qx,qy,qz,"
      "qw\n3,3,0,9,1,3,0.500000,-0.250000,0.125000,0.000000000,0.000000000,0.049979169,0.998750260\n");
}

TEST(ResultsFolder, LoopsCsvHasTheDocumentedBytes) {
  HypothesisManager manager{HypothesisParams{}};
  const Hypothesis& h = manager.Add(4, 120, 12, 2, Eigen::Isometry3d::Identity(), 0.3);
  LoopCandidateRecord unverified;
  unverified.id = 3;
  unverified.query_keyframe = 11;
  unverified.match_keyframe = 1;
  unverified.query_frame = 110;
  unverified.match_frame = 10;
  unverified.created_frame = 110;
  unverified.descriptor_score = 0.61234;
  unverified.yaw_guess_rad = std::numbers::pi / 2;
  unverified.status = "unverified";
  unverified.reason = "fitness 0.2 < 0.5, \"weak\"";  // quoted: a comma and quotes
  LoopCandidateRecord with_hypothesis;
  with_hypothesis.id = 4;
  with_hypothesis.query_keyframe = 12;
  with_hypothesis.match_keyframe = 2;
  with_hypothesis.query_frame = 120;
  with_hypothesis.match_frame = 20;
  with_hypothesis.created_frame = 120;
  with_hypothesis.descriptor_score = 0.7;
  with_hypothesis.yaw_guess_rad = -0.01;
  with_hypothesis.fitness = 0.81;
  with_hypothesis.rmse_m = 0.12345;
  with_hypothesis.has_hypothesis = true;
  ASSERT_EQ(h.history.size(), 1u);
  const std::string history = fmt::format("120:{:.6g}", h.history[0].posterior);
  EXPECT_EQ(
      LoopsCsv({unverified, with_hypothesis}, manager),
      "id,query_frame,match_frame,query_keyframe,match_keyframe,created_frame,descriptor_score,yaw_guess_deg,"
      "fitness,rmse_m,status,reason,resolved_frame,posterior_history\n"
      "3,110,10,11,1,110,0.6123,90.00,0.0000,0.0000,unverified,\"fitness 0.2 < 0.5, \"\"weak\"\"\",110,\n"
      "4,120,20,12,2,120,0.7000,-0.57,0.8100,0.1235,pending,,-1," +
          history + "\n");
  // And read back as the figures see it.
  const fs::path dir = test::MakeTempDir("loops_bytes");
  WriteFileAtomic(dir / kLoopsCsv, LoopsCsv({unverified, with_hypothesis}, manager));
  const std::vector<LoopRecord> back = ReadLoopsCsv(dir / kLoopsCsv);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].reason, "fitness 0.2 < 0.5, weak");  // the CSV reader drops quotes
  EXPECT_EQ(back[0].status, "unverified");
  EXPECT_DOUBLE_EQ(back[0].yaw_guess_deg, 90.0);
  EXPECT_EQ(back[1].resolved_frame, -1);
  ASSERT_EQ(back[1].posterior_history.size(), 1u);
  EXPECT_EQ(back[1].posterior_history[0].first, 120);
  fs::remove_all(dir);
}

TEST(ResultsFolder, BrokenFilesAreErrorsNamingFileAndLine) {
  const fs::path dir = WriteFolder("folder_broken");
  { std::ofstream(dir / kFramesCsv, std::ios::app) << "4,notastamp\n"; }
  try {
    ReadFrameStamps(dir);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("frames.csv:6: column stamp_ns is 'notastamp'"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(LoadResultsFolder(dir), InputError);  // 2 fields for 29 columns
  std::ofstream(dir / kLoopsCsv) << "id,foo\n1,2\n";
  EXPECT_THROW(ReadLoopsCsv(dir / kLoopsCsv), InputError);
  std::ofstream(dir / kRunJson) << "{ not json";
  std::string error;
  EXPECT_TRUE(ReadJsonFile(dir / kRunJson, &error).is_null());
  EXPECT_FALSE(error.empty());
  EXPECT_THROW(ReadFrameStamps(dir / "absent"), InputError);
  EXPECT_THROW(LoadResultsFolder(dir / "absent"), InputError);
  fs::remove_all(dir.parent_path());
}

}  // namespace
}  // namespace pgff::results
