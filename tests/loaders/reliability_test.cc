// Issue 25's defects as regression tests of the library calls: each failed on lead/logs (fc05e5d).
#include <gtest/gtest.h>
#include <open3d/t/geometry/PointCloud.h>
#include <open3d/t/io/PointCloudIO.h>
#include <sys/stat.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "cloud_folder/cloud_file.h"
#include "pgff/app/config_loader.h"
#include "pgff/app/run_folder.h"
#include "pgff/common/error.h"
#include "pgff/common/input_file.h"
#include "pgff/common/text_table.h"
#include "pgff/common/time.h"
#include "pgff/common/trajectory_io.h"
#include "pgff/loaders/kitti.h"
#include "pgff/results/folder.h"
#include "pgff/results/layout.h"
#include "pgff/results/ply.h"
#include "pgff/results/results_writer.h"
#include "shared_data.h"

namespace pgff {
namespace {

namespace fs = std::filesystem;

fs::path Dir(const std::string& name) {
  const fs::path dir = test::MakeTempDir("reliability_" + name);
  return dir;
}

void WriteText(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

std::string ErrorOf(const std::function<void()>& call) {
  try {
    call();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

TEST(StampRange, StampsBeyondInt64NanosecondsAreNotNumbers) {
  EXPECT_EQ(ParseSecondsToNs("9300000000.5"), std::nullopt);  // 9.3e18 ns > int64 max 9.22e18
  EXPECT_EQ(ParseSecondsToNs("18446744073.709"), std::nullopt);
  EXPECT_EQ(ParseSecondsToNs("1e300"), std::nullopt);
  EXPECT_EQ(ParseSecondsToNs("1305031102.175304"), TimeNs{1305031102175304000});  // real stamps still work
  EXPECT_EQ(CheckedSecondsToNs(1e300), std::nullopt);
  EXPECT_EQ(CheckedSecondsToNs(2.5), TimeNs{2'500'000'000});
  EXPECT_EQ(CheckedMicrosecondsToNs(9'300'000'000'000'000), std::nullopt);
}

TEST(StampRange, KittiTimesBeyondTheRangeNameTheLine) {
  const fs::path dir = Dir("times");
  WriteText(dir / "times.txt", "0.0\n0.1\n9300000000.0\n");
  const std::string error = ErrorOf([&] { ReadTimes(dir / "times.txt"); });
  EXPECT_NE(error.find("times.txt:3"), std::string::npos) << error;
}

TEST(NonRegularFiles, FifoAsTimesFileIsRefusedWithoutBlocking) {
  const fs::path dir = Dir("fifo");
  ASSERT_EQ(::mkfifo((dir / "times.txt").c_str(), 0600), 0);
  // Opening a FIFO for reading blocks until a writer comes: the test would hang on the old code.
  const std::string error = ErrorOf([&] { ReadTimes(dir / "times.txt"); });
  EXPECT_NE(error.find("FIFO"), std::string::npos) << error;
  EXPECT_NE(error.find("times.txt"), std::string::npos) << error;
}

TEST(NonRegularFiles, DevZeroAsScanIsRefusedBeforeReading) {
  const fs::path dir = Dir("devzero");
  fs::create_symlink("/dev/zero", dir / "000000.bin");
  const std::string error = ErrorOf([&] { loaders::ReadKittiBin(dir / "000000.bin"); });
  EXPECT_NE(error.find("character device"), std::string::npos) << error;
  EXPECT_NE(error.find("000000.bin"), std::string::npos) << error;
}

TEST(HeaderCounts, AsciiPlyClaimingMoreVerticesThanItsBytesIsRefusedBeforeAllocating) {
  const fs::path dir = Dir("ply");
  std::string text =
      "ply\nformat ascii 1.0\nelement vertex 150000000\nproperty float x\nproperty float y\n"
      "property float z\nend_header\n";
  for (int i = 0; i < 1000; ++i) text += "1 2 3\n";
  WriteText(dir / "map.ply", text);
  const std::string error = ErrorOf([&] { results::ReadPly(dir / "map.ply"); });
  EXPECT_NE(error.find("150000000"), std::string::npos) << error;
  EXPECT_NE(error.find("map.ply"), std::string::npos) << error;
}

TEST(HeaderCounts, PcdClaimingTwoToTheFortyPointsIsAnInputErrorNamingTheFile) {
  const fs::path dir = Dir("pcd");
  WriteText(dir / "a.pcd",
            "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
            "WIDTH 1099511627776\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 1099511627776\n"
            "DATA binary\n0123456789ab");
  const std::string error = ErrorOf([&] { loaders::ReadCloudFile(dir / "a.pcd"); });
  EXPECT_NE(error.find("a.pcd"), std::string::npos) << error;
  EXPECT_NE(error.find("1099511627776"), std::string::npos) << error;
}

// Found by the CI fuzz smoke run (2026-12-24): a 225-byte PCD without POINTS or DATA whose COUNT line
// ends in bytes that are not a number made Open3D allocate 13.7 GB; COUNT items are now whole numbers
// and points x values per point must fit the file.
TEST(HeaderCounts, PcdCountItemsMustBeWholeNumbersAndTheirValuesFitTheFile) {
  const fs::path dir = Dir("pcd_count");
  WriteText(dir / "c.pcd", std::string("# .PCD v0.7\nVERSION 0.7\nFIELDS x y z intensity t\nSIZE 4 4 4 4 4\n"
                                       "TYPE F F F F F\nCOUNT 0 1 1 \xff\xff\xff\xfd\nWIDTH 3\nHEIGHT 1\n"
                                       "VIEWPOINT 0 0 0 1 0 0 0\n"));
  std::string error = ErrorOf([&] { loaders::ReadCloudFile(dir / "c.pcd"); });
  EXPECT_NE(error.find("c.pcd"), std::string::npos) << error;
  EXPECT_NE(error.find("COUNT"), std::string::npos) << error;
  WriteText(dir / "d.pcd",
            "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 100000000\nWIDTH 3\nHEIGHT 1\n"
            "DATA binary\n0123456789ab");
  error = ErrorOf([&] { loaders::ReadCloudFile(dir / "d.pcd"); });
  EXPECT_NE(error.find("d.pcd"), std::string::npos) << error;
  EXPECT_NE(error.find("PCD COUNT item 100000000 is not 1 to 1048576"), std::string::npos) << error;
  WriteText(dir / "e.pcd",  // 4 values per point fit, 40 points of them do not
            "VERSION 0.7\nFIELDS x y z i\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\nWIDTH 40\nHEIGHT 1\n"
            "DATA ascii\n1 2 3 4\n");
  error = ErrorOf([&] { loaders::ReadCloudFile(dir / "e.pcd"); });
  EXPECT_NE(error.find("40 points of 4 values"), std::string::npos) << error;
}

// Found by the fuzz smoke run (2026-12-24, after the one above): a 734-byte PCD with HEIGHT but no WIDTH
// line made Open3D compute its point count from an uninitialised int (12.9 GB). Headers were then checked
// strictly against the PCD specification before Open3D parsed them; since 2026-12-25 pgff reads PCD and PLY
// scans with its own readers (pcd_file.h, results/ply.h), which keep those rules.
TEST(HeaderCounts, PcdHeadersMustFollowTheSpecification) {
  const fs::path dir = Dir("pcd_strict");
  const std::string fields = "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n";
  const auto error_of = [&](const std::string& name, const std::string& text) {
    WriteText(dir / name, text);
    return ErrorOf([&] { loaders::ReadCloudFile(dir / name); });
  };
  std::string error = error_of("h.pcd", fields + "HEIGHT 1\nDATA ascii\n1 2 3\n");
  EXPECT_NE(error.find("h.pcd:6: PCD HEIGHT without a WIDTH line"), std::string::npos) << error;
  error = error_of("k.pcd", fields + "WIDTHS 1\nHEIGHT 1\nDATA ascii\n1 2 3\n");
  EXPECT_NE(error.find("k.pcd:6: 'WIDTHS' is not a PCD header key"), std::string::npos) << error;
  error = error_of("o.pcd", fields + "POINTS 1\nWIDTH 1\nDATA ascii\n1 2 3\n");
  EXPECT_NE(error.find("o.pcd:7: PCD header key WIDTH repeated or out of order"), std::string::npos) << error;
  error = error_of("n.pcd", fields + "WIDTH 1" + '\0' + "\nHEIGHT 1\nDATA ascii\n1 2 3\n");
  EXPECT_NE(error.find("n.pcd:6: a NUL byte"), std::string::npos) << error;
  error = error_of("d.pcd", fields + "WIDTH 1\nHEIGHT 1\n");
  EXPECT_NE(error.find("d.pcd: a PCD header without a DATA line"), std::string::npos) << error;
  error = error_of("c.pcd", fields + "DATA ascii\n1 2 3\n");
  EXPECT_NE(error.find("c.pcd: a PCD header with neither WIDTH nor POINTS"), std::string::npos) << error;
  error = error_of("wp.pcd", fields + "WIDTH 2\nHEIGHT 1\nPOINTS 3\nDATA ascii\n1 2 3\n4 5 6\n7 8 9\n");
  EXPECT_NE(error.find("wp.pcd: PCD POINTS 3 but WIDTH x HEIGHT = 2 x 1"), std::string::npos) << error;
  error = error_of("p.pcd", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\n1\n");
  EXPECT_NE(error.find("p.pcd:1: 'ply' is not a PCD header key"), std::string::npos)
      << error;  // by extension
  // Found by a 600 s run of fuzz_cloud_file (2026-12-24): COUNT 0 made Open3D's ascii reader read past a
  // line's values (SEGV in strtof).
  error = error_of("z.pcd", "FIELDS x y z\nCOUNT 1 1 0\nPOINTS 3\nDATA ascii\n1 2\n3 4\n5 6\n");
  EXPECT_NE(error.find("z.pcd:2: PCD COUNT item 0"), std::string::npos) << error;
  error = error_of("s.pcd", "FIELDS x y z\nSIZE 4 4 3\nPOINTS 1\nDATA ascii\n1 2 3\n");
  EXPECT_NE(error.find("s.pcd:2: PCD SIZE item 3 is not 1, 2, 4 or 8"), std::string::npos) << error;
  // binary_compressed: the uncompressed size must be exactly points x point size (Open3D read that many
  // bytes from what it decompressed, unchecked).
  std::string sizes(8, '\0');
  const std::uint32_t compressed_bytes = 4, uncompressed_bytes = 8;  // 2 points of 12 bytes need 24
  std::memcpy(sizes.data(), &compressed_bytes, 4);
  std::memcpy(sizes.data() + 4, &uncompressed_bytes, 4);
  error = error_of("lzf.pcd", "FIELDS x y z\nPOINTS 2\nDATA binary_compressed\n" + sizes + "abcd");
  EXPECT_NE(error.find("lzf.pcd: binary_compressed PCD of 2 points of 12 bytes says 8 bytes uncompressed"),
            std::string::npos)
      << error;
  // Found by a 420 s run of fuzz_cloud_file after the fixes above: a PLY vertex element without x, y and z
  // (and a malformed property line) made Open3D's PLY reader SEGV.
  const std::string ply = "ply\nformat binary_little_endian 1.0\nelement vertex 3\n";
  error = error_of("noxyz.ply",
                   ply + "property float xy\nproperty float z\nend_header\n" + std::string(24, '\0'));
  EXPECT_NE(error.find("noxyz.ply: PLY vertex element without x, y and z"), std::string::npos) << error;
  error = error_of("prop.ply", ply + "property \r\nend_header\n" + std::string(24, '\0'));
  EXPECT_NE(error.find("prop.ply: PLY header line 4: expected 'property TYPE NAME'"), std::string::npos)
      << error;
  error = error_of("key.ply", ply + "propertyx float x\nend_header\n");  // an unknown line, ignored
  EXPECT_NE(error.find("key.ply: the vertex element has no properties (expected x, y, z)"), std::string::npos)
      << error;
  // Found by a 540 s run of fuzz_cloud_file after the fixes above: normal_x without normal_y and normal_z
  // made Open3D's PCD reader write through a null pointer. pgff's reader keeps it as a column like any other.
  const loaders::CloudFile normal = loaders::ReadCloudFile(
      (WriteText(dir / "nx.pcd", "FIELDS x y z normal_x\nPOINTS 1\nDATA ascii\n1 2 3 4\n"), dir / "nx.pcd"));
  EXPECT_EQ(normal.scan.points_lidar.at(0), Eigen::Vector3f(1, 2, 3));
  // A repeated field name: which one would be x?
  error = error_of("dup.pcd", "FIELDS x y z _ _\nPOINTS 1\nDATA ascii\n1 2 3 4 5\n");
  EXPECT_NE(error.find("dup.pcd:1: PCD field '_' twice"), std::string::npos) << error;
  error = error_of("x.xyz", "1 2 3\n");
  EXPECT_NE(error.find("x.xyz: not a point-cloud file pgff reads"), std::string::npos) << error;
  // The same points in a header as PCL writes it (comment, every key, in order) and a minimal one read.
  WriteText(dir / "ok.pcd",
            "# .PCD v0.7 - Point Cloud Data file format\n" + fields +
                "WIDTH 2\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\nDATA ascii\n1 2 3\n4 5 6\n");
  WriteText(dir / "min.pcd", "FIELDS x y z\r\nPOINTS 2\r\nDATA ascii\r\n1 2 3\r\n4 5 6\r\n");
  // A valid binary_compressed file, as Open3D (and PCL) write one, passes the size check and reads back.
  open3d::t::geometry::PointCloud written(open3d::core::Tensor::Init<float>({{1, 2, 3}, {4, 5, 6}}));
  open3d::io::WritePointCloudOption compressed_option;
  compressed_option.write_ascii = open3d::io::WritePointCloudOption::IsAscii::Binary;
  compressed_option.compressed = open3d::io::WritePointCloudOption::Compressed::Compressed;
  ASSERT_TRUE(open3d::t::io::WritePointCloud((dir / "lzf_ok.pcd").string(), written, compressed_option));
  std::ifstream lzf_in(dir / "lzf_ok.pcd", std::ios::binary);
  const std::string lzf_text((std::istreambuf_iterator<char>(lzf_in)), std::istreambuf_iterator<char>());
  ASSERT_NE(lzf_text.find("DATA binary_compressed"), std::string::npos);
  for (const char* name : {"ok.pcd", "min.pcd", "lzf_ok.pcd"}) {
    const loaders::CloudFile cloud = loaders::ReadCloudFile(dir / name);
    ASSERT_EQ(cloud.scan.points_lidar.size(), 2u) << name;
    EXPECT_EQ(cloud.scan.points_lidar[1], Eigen::Vector3f(4, 5, 6)) << name;
  }
}

TEST(HeaderCounts, PcdWithAWrongTypeIsAnInputErrorWithoutColourCodes) {
  const fs::path dir = Dir("pcd_type");
  WriteText(dir / "b.pcd",
            "VERSION 0.7\nFIELDS x y z\nSIZE 3 4 4\nTYPE Q F F\nCOUNT 1 1 1\nWIDTH 1\nHEIGHT 1\n"
            "POINTS 1\nDATA binary\n0123456789ab");
  try {
    loaders::ReadCloudFile(dir / "b.pcd");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("b.pcd"), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).find('\x1b'), std::string::npos) << "colour codes: " << e.what();
  }
}

TEST(ConfigFile, DuplicateKeyIsAnErrorNamingItsLine) {
  const fs::path dir = Dir("yaml_dup");
  WriteText(dir / "c.yaml", "run:\n  seed: 3\n  seed: 4\n");
  PgffConfig config;
  const std::string error = ErrorOf([&] { ApplyConfigFile(dir / "c.yaml", config); });
  EXPECT_NE(error.find("c.yaml:3"), std::string::npos) << error;
  EXPECT_NE(error.find("duplicate key 'run.seed'"), std::string::npos) << error;
}

TEST(ConfigFile, SecondDocumentIsAnError) {
  const fs::path dir = Dir("yaml_doc");
  WriteText(dir / "c.yaml", "run:\n  seed: 3\n---\nrun:\n  seed: 4\n");
  PgffConfig config;
  const std::string error = ErrorOf([&] { ApplyConfigFile(dir / "c.yaml", config); });
  EXPECT_NE(error.find("second YAML document"), std::string::npos) << error;
}

TEST(ConfigFile, SixtyMegabyteFileIsRefusedBeforeParsing) {
  const fs::path dir = Dir("yaml_big");
  {
    std::ofstream out(dir / "c.yaml");
    const std::string line = "# " + std::string(97, 'x') + "\n";
    for (int i = 0; i < 600'000; ++i) out << line;
  }
  PgffConfig config;
  const std::string error = ErrorOf([&] { ApplyConfigFile(dir / "c.yaml", config); });
  EXPECT_NE(error.find("60000000 bytes"), std::string::npos) << error;
}

TEST(Trajectories, RepeatedTumStampKeepsTheFirstPoseAsEvoDoes) {
  const fs::path dir = Dir("tum_dup");
  WriteText(dir / "gt.txt", "1.0 0 0 0 0 0 0 1\n2.0 1 0 0 0 0 0 1\n2.0 5 0 0 0 0 0 1\n3.0 2 0 0 0 0 0 1\n");
  ReadReport report;
  const Trajectory t = ReadTum(dir / "gt.txt", &report);
  ASSERT_EQ(t.Size(), 3u);
  EXPECT_DOUBLE_EQ(t.poses[1].translation().x(), 1.0);  // the first of the two 2.0 lines
  EXPECT_EQ(report.repeated_stamps_dropped, 1u);
  EXPECT_EQ(report.first_repeated_line, 3u);
}

// Found by fuzz_trajectory: a bad number in the translation threw inside Eigen's comma initialiser, whose
// destructor then asserted (abort with assertions on; in Release the error came through by luck).
TEST(Trajectories, ABadTranslationNumberIsAnInputErrorNamingTheLine) {
  const fs::path dir = Dir("tum_bad_number");
  WriteText(dir / "gt.txt", "1.0 0 0 0 0 0 0 1\n2.0 1 zz 0 0 0 0 1\n");
  try {
    ReadTum(dir / "gt.txt");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(":2"), std::string::npos) << e.what();
  }
}

TEST(Trajectories, EurocGroundTruthCsvIsRead) {
  const fs::path dir = Dir("euroc");
  WriteText(dir / "data.csv",
            "#timestamp [ns], p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_w [], q_RS_x [], q_RS_y [], "
            "q_RS_z [], v_RS_R_x [m s^-1]\n"
            "1403636579758555392,4.688319,-1.786938,0.783338,0.534108,-0.153029,-0.827383,-0.082152,0.1\n"
            "1403636579763555584,4.688177,-1.786770,0.787005,0.534142,-0.152945,-0.827422,-0.082038,0.1\n");
  EXPECT_EQ(GuessFormat(dir / "data.csv"), TrajectoryFormat::kEuroc);
  const Trajectory t = ReadTrajectory(dir / "data.csv", TrajectoryFormat::kEuroc);
  ASSERT_EQ(t.Size(), 2u);
  EXPECT_EQ(t.stamps_ns[0], TimeNs{1403636579758555392});
  EXPECT_DOUBLE_EQ(t.poses[1].translation().z(), 0.787005);
  const Eigen::Quaterniond q(t.poses[0].linear());
  EXPECT_NEAR(std::abs(q.w()), 0.534108 / 1.0, 2e-6);  // w first in EuRoC
  EXPECT_NEAR(std::abs(q.z()), 0.082152, 2e-6);
}

TEST(KittiOutput, OneRowPerFrameWithTheFirstPoseBeforeIt) {
  Trajectory poses;
  Eigen::Isometry3d a = Eigen::Isometry3d::Identity(), b = a;
  a.translation().x() = 1.0;
  b.translation().x() = 2.0;
  poses.Add(300, a);
  poses.Add(400, b);
  const Trajectory rows = results::KittiRowsPerFrame(poses, {100, 200, 300, 400, 500});
  ASSERT_EQ(rows.Size(), 5u);
  EXPECT_DOUBLE_EQ(rows.poses[0].translation().x(), 1.0);  // frames before the first pose: the first pose
  EXPECT_DOUBLE_EQ(rows.poses[2].translation().x(), 1.0);
  EXPECT_DOUBLE_EQ(rows.poses[3].translation().x(), 2.0);
  EXPECT_DOUBLE_EQ(rows.poses[4].translation().x(), 2.0);  // a frame without a pose keeps the last one
}

TEST(RunJson, NonUtf8StringsAreReplacedNotAZeroByteFile) {
  const fs::path dir = Dir("utf8");
  results::ResultsWriter writer(dir, "run: {}\n");
  nlohmann::json manifest;
  manifest["input"] = {{"path", std::string("seq_\xff\xfe")}};
  writer.WriteRunJson(manifest);
  ASSERT_GT(fs::file_size(dir / results::kRunJson), 10u);
  const nlohmann::json back = results::ReadJsonFile(dir / results::kRunJson);
  EXPECT_EQ(back["input"]["path"].get<std::string>(), "seq_\xEF\xBF\xBD\xEF\xBF\xBD");  // U+FFFD twice
}

TEST(OutputFolder, EarlierRunIsRefusedOrClearedAndTheInputIsProtected) {
  const fs::path root = Dir("out");
  fs::create_directories(root / "input");
  EXPECT_NE(ErrorOf([&] {
              PrepareOutputFolder(root / "input", root / "input", ExistingOutputs::kReplace);
            }).find("inside the input"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] {
              PrepareOutputFolder(root / "input" / ".." / "input" / "out", root / "input",
                                  ExistingOutputs::kReplace);
            }).find("inside the input"),
            std::string::npos);
  fs::create_directories(root / "out" / "snapshots");
  WriteText(root / "out" / "run.json", "{}");
  WriteText(root / "out" / "map.ply.tmp-123", "x");
  WriteText(root / "out" / "notes.txt", "mine");
  EXPECT_NE(ErrorOf([&] {
              PrepareOutputFolder(root / "out", root / "input", ExistingOutputs::kRefuse);
            }).find("--overwrite"),
            std::string::npos);
  EXPECT_TRUE(fs::exists(root / "out" / "run.json"));
  PrepareOutputFolder(root / "out", root / "input", ExistingOutputs::kReplace);
  EXPECT_FALSE(fs::exists(root / "out" / "run.json"));
  EXPECT_FALSE(fs::exists(root / "out" / "snapshots"));
  EXPECT_FALSE(fs::exists(root / "out" / "map.ply.tmp-123"));
  EXPECT_TRUE(fs::exists(root / "out" / "notes.txt"));  // not pgff's: kept
}

TEST(ResultsReaders, FolderWithoutRunJsonIsRefusedAndAnInterruptedOneWarns) {
  const fs::path dir = Dir("readers");
  WriteText(dir / results::kTrajectoryTum, "1.0 0 0 0 0 0 0 1\n");
  EXPECT_NE(ErrorOf([&] { results::LoadResultsFolder(dir); }).find("run.json: missing"), std::string::npos);
  WriteText(dir / results::kRunJson, R"({"status": "interrupted"})");
  const results::ResultsFolder f = results::LoadResultsFolder(dir);
  ASSERT_EQ(f.warnings.size(), 1u);
  EXPECT_NE(f.warnings[0].find("\"interrupted\""), std::string::npos) << f.warnings[0];
}

}  // namespace
}  // namespace pgff
