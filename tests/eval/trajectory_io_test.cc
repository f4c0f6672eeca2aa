#include "pgff/common/trajectory_io.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <numbers>

#include "eval_test_util.h"
#include "pgff/common/error.h"
#include "shared_data.h"

namespace pgff::eval {
namespace {

using ::testing::HasSubstr;

std::filesystem::path WriteFile(const std::filesystem::path& dir, const std::string& name,
                                const std::string& text) {
  const std::filesystem::path path = dir / name;
  std::ofstream(path) << text;
  return path;
}

/// The message of the InputError that `read` throws, or "" when it does not throw one.
template <class Read>
std::string InputErrorOf(Read read) {
  try {
    read();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

constexpr const char* kKittiIdentity = "1 0 0 0 0 1 0 0 0 0 1 0\n";

TEST(TumIo, RoundTripKeepsStampsExactlyAndPosesToTheLastBit) {
  const auto dir = pgff::test::MakeTempDir("eval_io");
  Trajectory trajectory = synthetic::Helix(100);
  // UNIX-epoch stamps at microsecond (TUM's usual) and full nanosecond resolution, and whole seconds.
  for (std::size_t i = 0; i < trajectory.Size(); ++i) {
    trajectory.stamps_ns[i] =
        1305031102'175304000 + static_cast<TimeNs>(i) * (i % 2 == 0 ? 33'333'000 : 33'333'337);
  }
  trajectory.stamps_ns.back() = 1305031200'000000000;
  WriteTum(dir / "t.txt", trajectory);
  const Trajectory back = ReadTum(dir / "t.txt");
  ASSERT_EQ(back.Size(), trajectory.Size());
  EXPECT_EQ(back.stamps_ns, trajectory.stamps_ns);
  for (std::size_t i = 0; i < back.Size(); ++i) {
    EXPECT_EQ(back.Position(i), trajectory.Position(i));
    EXPECT_LT((back.poses[i].linear() - trajectory.poses[i].linear()).norm(), 1e-15) << "pose " << i;
  }
}

TEST(TumIo, WritesSingleSpacedLinesWithTrimmedStamps) {
  const auto dir = pgff::test::MakeTempDir("eval_io");
  Trajectory trajectory;
  trajectory.Add(1305031102'175304000, Eigen::Isometry3d::Identity());
  trajectory.Add(-500'000'000, Eigen::Isometry3d::Identity());
  WriteTum(dir / "t.txt", trajectory);
  std::ifstream in(dir / "t.txt");
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "1305031102.175304 0 0 0 0 0 0 1");
  std::getline(in, line);
  EXPECT_EQ(line, "-0.500000 0 0 0 0 0 0 1");
}

TEST(TumIo, SkipsCommentsAndBlankLinesAndNormalisesQuaternions) {
  const auto dir = pgff::test::MakeTempDir("eval_io");
  const auto path = WriteFile(
      dir, "t.txt", "# timestamp tx ty tz qx qy qz qw\n\n1.0 1 2 3 0 0 0 2\n\t2.5\t4 5 6 0 0 1 1\r\n");
  ReadReport report;
  const Trajectory trajectory = ReadTum(path, &report);
  ASSERT_EQ(trajectory.Size(), 2u);
  EXPECT_EQ(report.skipped_lines, 2u);
  EXPECT_EQ(report.quaternions_renormalised, 2u);
  EXPECT_EQ(trajectory.stamps_ns[1], 2'500'000'000);
  EXPECT_TRUE(trajectory.poses[0].linear().isIdentity(1e-15));
  EXPECT_NEAR(Eigen::AngleAxisd(trajectory.poses[1].linear()).angle(), std::numbers::pi / 2, 1e-12);
}

TEST(TumIo, MalformedLinesNameFileAndLine) {
  const auto dir = pgff::test::MakeTempDir("eval_io");
  const auto few = WriteFile(dir, "few.txt", "# c\n1 0 0 0 0 0 0 1\n2 0 0 0 0 0 1\n");
  EXPECT_THAT(InputErrorOf([&] { ReadTum(few); }), HasSubstr("few.txt:3: expected 8 fields"));
  const auto token = WriteFile(dir, "token.txt", "1 0 0 zero 0 0 0 1\n");
  EXPECT_THAT(InputErrorOf([&] { ReadTum(token); }),
              HasSubstr("token.txt:1: expected a number in the 4th field, found 'zero'"));
  const auto stamp = WriteFile(dir, "stamp.txt", "1.5 0 0 0 0 0 0 1\n1.2 0 0 0 0 0 0 1\n");
  EXPECT_THAT(InputErrorOf([&] { ReadTum(stamp); }),
              HasSubstr("stamp.txt:2: expected a stamp after 1.5 (line 1), found 1.2"));
  const auto bad_stamp = WriteFile(dir, "bad_stamp.txt", "1.5s 0 0 0 0 0 0 1\n");
  EXPECT_THAT(InputErrorOf([&] { ReadTum(bad_stamp); }), HasSubstr("bad_stamp.txt:1: expected a stamp"));
  const auto zero_q = WriteFile(dir, "zero_q.txt", "1 0 0 0 0 0 0 0\n");
  EXPECT_THAT(InputErrorOf([&] { ReadTum(zero_q); }),
              HasSubstr("zero_q.txt:1: expected a non-zero quaternion"));
  const auto nan = WriteFile(dir, "nan.txt", "1 nan 0 0 0 0 0 1\n");
  EXPECT_THAT(InputErrorOf([&] { ReadTum(nan); }),
              HasSubstr("nan.txt:1: expected a number in the 2nd field, found 'nan'"));
}

TEST(KittiIo, RoundTripIsExactForBothVariants) {
  const auto dir = pgff::test::MakeTempDir("eval_io");
  Trajectory trajectory = synthetic::Helix(50);
  trajectory.stamps_ns.clear();
  WriteKitti(dir / "plain.txt", trajectory);
  const Trajectory plain = ReadKitti(dir / "plain.txt");
  ASSERT_EQ(plain.Size(), 50u);
  EXPECT_TRUE(plain.frame_ids.empty());
  for (std::size_t i = 0; i < plain.Size(); ++i)
    EXPECT_EQ(plain.poses[i].matrix(), trajectory.poses[i].matrix());
  trajectory.frame_ids.resize(trajectory.Size());
  for (std::size_t i = 0; i < trajectory.Size(); ++i) trajectory.frame_ids[i] = static_cast<long>(3 * i + 2);
  WriteKitti(dir / "ids.txt", trajectory);
  const Trajectory with_ids = ReadKitti(dir / "ids.txt");
  EXPECT_EQ(with_ids.frame_ids, trajectory.frame_ids);
  EXPECT_EQ(with_ids.poses.back().matrix(), trajectory.poses.back().matrix());
}

TEST(KittiIo, MalformedLinesNameFileAndLine) {
  const auto dir = pgff::test::MakeTempDir("eval_io");
  std::string lines;
  for (int i = 0; i < 16; ++i) lines += kKittiIdentity;
  const auto short_line = WriteFile(dir, "poses.txt", lines + "1 0 0 0 0 1 0 0 0 0 1\n");
  EXPECT_THAT(InputErrorOf([&] { ReadKitti(short_line); }),
              HasSubstr("poses.txt:17: expected 12 or 13 numbers, found 11"));
  const auto mixed = WriteFile(dir, "mixed.txt", std::string("0 ") + kKittiIdentity + kKittiIdentity);
  EXPECT_THAT(InputErrorOf([&] { ReadKitti(mixed); }),
              HasSubstr("mixed.txt:2: expected 13 numbers like line 1, found 12"));
  const auto token = WriteFile(dir, "token.txt", "1 0 0 0 0 1 0 0 0 0 1 x\n");
  EXPECT_THAT(InputErrorOf([&] { ReadKitti(token); }),
              HasSubstr("token.txt:1: expected a number in the 12th field, found 'x'"));
  const auto ids = WriteFile(dir, "ids.txt", std::string("5 ") + kKittiIdentity + "5 " + kKittiIdentity);
  EXPECT_THAT(InputErrorOf([&] { ReadKitti(ids); }),
              HasSubstr("ids.txt:2: expected a frame index above 5, found 5"));
  const auto frac = WriteFile(dir, "frac.txt", std::string("2.5 ") + kKittiIdentity);
  EXPECT_THAT(InputErrorOf([&] { ReadKitti(frac); }), HasSubstr("frac.txt:1: expected a frame index"));
  const auto mirror = WriteFile(dir, "mirror.txt", "1 0 0 0 0 1 0 0 0 0 -1 0\n");
  EXPECT_THAT(InputErrorOf([&] { ReadKitti(mirror); }), HasSubstr("mirror.txt:1: expected a rotation"));
  const auto scaled = WriteFile(dir, "scaled.txt", "2 0 0 0 0 2 0 0 0 0 2 0\n");
  EXPECT_THAT(InputErrorOf([&] { ReadKitti(scaled); }), HasSubstr("scaled.txt:1: expected a rotation"));
  EXPECT_THAT(InputErrorOf([&] { ReadKitti(dir / "absent.txt"); }), HasSubstr("absent.txt: cannot open"));
}

TEST(KittiIo, SlightlyOffRotationIsReorthonormalisedAndCounted) {
  const auto dir = pgff::test::MakeTempDir("eval_io");
  const auto path = WriteFile(
      dir, "p.txt",
      std::string(kKittiIdentity) + "1.01 0 0 5 0 1 0.005 6 0 0 1 7\n" + "1.0000001 0 0 0 0 1 0 0 0 0 1 0\n");
  ReadReport report;
  const Trajectory trajectory = ReadKitti(path, &report);
  EXPECT_EQ(report.rotations_reorthonormalised, 1u);  // the third line is within kOrthonormalTolerance
  const Eigen::Matrix3d R = trajectory.poses[1].linear();
  EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  EXPECT_EQ(trajectory.poses[1].translation(), Eigen::Vector3d(5, 6, 7));
  EXPECT_EQ(trajectory.poses[2].linear()(0, 0), 1.0000001);  // kept as read
}

TEST(TimesIo, AttachesStampsByLineOrFrameId) {
  const auto dir = pgff::test::MakeTempDir("eval_io");
  const auto times = WriteFile(dir, "times.txt", "0.000000e+00\n1.037359e-01\n2.073381e-01\n0.3\n");
  EXPECT_EQ(ReadTimes(times), (std::vector<TimeNs>{0, 103'735'900, 207'338'100, 300'000'000}));
  Trajectory trajectory = synthetic::Line(2, 1.0);
  trajectory.frame_ids = {1, 3};
  AttachTimes(times, trajectory);
  EXPECT_EQ(trajectory.stamps_ns, (std::vector<TimeNs>{103'735'900, 300'000'000}));
  Trajectory too_long = synthetic::Line(5, 1.0);
  EXPECT_THAT(InputErrorOf([&] { AttachTimes(times, too_long); }),
              HasSubstr("times.txt: expected a stamp for frame 4"));
  const auto bad = WriteFile(dir, "bad_times.txt", "0.1\n0.2 0.3\n");
  EXPECT_THAT(InputErrorOf([&] { ReadTimes(bad); }), HasSubstr("bad_times.txt:2: expected 1 stamp"));
}

TEST(FormatGuess, FieldCountOfFirstDataLine) {
  const auto dir = pgff::test::MakeTempDir("eval_io");
  EXPECT_EQ(GuessFormat(WriteFile(dir, "a.txt", "# x\n1 0 0 0 0 0 0 1\n")), TrajectoryFormat::kTum);
  EXPECT_EQ(GuessFormat(WriteFile(dir, "b.txt", kKittiIdentity)), TrajectoryFormat::kKitti);
  EXPECT_EQ(GuessFormat(WriteFile(dir, "c.txt", std::string("7 ") + kKittiIdentity)),
            TrajectoryFormat::kKitti);
  EXPECT_THAT(InputErrorOf([&] { GuessFormat(WriteFile(dir, "d.txt", "\n1 2 3\n")); }),
              HasSubstr("d.txt:2: cannot guess the format"));
  EXPECT_THAT(InputErrorOf([&] { GuessFormat(WriteFile(dir, "e.txt", "# only\n")); }),
              HasSubstr("e.txt: expected pose lines"));
}

TEST(KittiIo, ReadsTheEvoKitti00Files) {
  PGFF_REQUIRE_SHARED_DATA(gt, "trajectories/evo/KITTI_00_gt.txt");
  ReadReport report;
  const Trajectory trajectory = ReadKitti(gt, &report);
  EXPECT_EQ(trajectory.Size(), 4541u);
  EXPECT_EQ(report.rotations_reorthonormalised, 0u);
  EXPECT_NEAR(trajectory.Position(1).z(), 8.586941e-01, 1e-15);
}

}  // namespace
}  // namespace pgff::eval
