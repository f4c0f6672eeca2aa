#include "pgff/results/pose_covariance_csv.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "pgff/common/error.h"

namespace pgff::results {
namespace {

TEST(PoseCovariancesCsv, RoundTripsAndNamesABrokenLine) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "pgff_pose_cov_csv_test";
  std::filesystem::create_directories(dir);
  StampedPoseCovariances c;
  for (int k = 0; k < 3; ++k) {
    Eigen::Matrix<double, 6, 6> A = Eigen::Matrix<double, 6, 6>::Random();
    c.stamps_ns.push_back(1'600'000'000'123'456'789LL + k);
    c.covariances.push_back(A * A.transpose() * 1e-4);
  }
  WritePoseCovariancesCsv(dir / "cov.csv", c);
  const StampedPoseCovariances back = ReadPoseCovariancesCsv(dir / "cov.csv");
  ASSERT_EQ(back.stamps_ns, c.stamps_ns);
  for (int k = 0; k < 3; ++k) EXPECT_TRUE(back.covariances[k].isApprox(c.covariances[k], 1e-8));
  { std::ofstream(dir / "cov.csv", std::ios::app) << "5,1,2,3\n"; }
  try {
    ReadPoseCovariancesCsv(dir / "cov.csv");
    FAIL() << "a short row was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cov.csv:5"), std::string::npos) << e.what();
  }
  std::ofstream(dir / "other.csv") << "1,2,3\n";
  try {
    ReadPoseCovariancesCsv(dir / "other.csv");
    FAIL() << "a file without the header was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("other.csv:1: expected the header stamp_ns"), std::string::npos)
        << e.what();
  }
  std::filesystem::remove_all(dir);
}

TEST(PoseCovariancesCsv, WritesTheDocumentedBytes) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "pgff_pose_cov_bytes_test";
  std::filesystem::create_directories(dir);
  StampedPoseCovariances c;
  c.stamps_ns = {1'600'000'000'123'456'789LL};
  c.covariances = {eval::PoseCovariance6::Identity() * 0.25};
  c.covariances[0](0, 5) = c.covariances[0](5, 0) = 1.0 / 3.0;
  WritePoseCovariancesCsv(dir / "cov.csv", c);
  std::ifstream in(dir / "cov.csv");
  std::string header, row;
  std::getline(in, header);
  std::getline(in, row);
  EXPECT_EQ(header.substr(0, 34), "stamp_ns,c_0_0,c_0_1,c_0_2,c_0_3,c");
  EXPECT_EQ(header.substr(header.size() - 11), "c_4_5,c_5_5");
  EXPECT_EQ(row, "1600000000123456789,0.25,0,0,0,0,0.333333333,0.25,0,0,0,0,0.25,0,0,0,0.25,0,0,0.25,0,0.25");
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace pgff::results
