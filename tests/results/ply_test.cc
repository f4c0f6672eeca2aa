#include "pgff/results/ply.h"

#include <gtest/gtest.h>
#include <open3d/t/geometry/PointCloud.h>
#include <open3d/t/io/PointCloudIO.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "pgff/common/error.h"
#include "shared_data.h"

namespace pgff::results {
namespace {

AttributedCloud SampleCloud() {
  AttributedCloud cloud;
  const std::vector<std::string> names = {"intensity", "time", "weight", "surprise", "consensus"};
  for (const std::string& n : names) cloud.attributes.push_back(PointAttribute{n, {}});
  for (int i = 0; i < 1000; ++i) {
    cloud.points.emplace_back(0.1f * i, -0.37f * i, 1e3f + 0.001f * i);
    for (std::size_t a = 0; a < names.size(); ++a) {
      cloud.attributes[a].values.push_back(static_cast<float>(i) * 0.25f + static_cast<float>(a));
    }
  }
  cloud.attributes[2].values[7] = std::numeric_limits<float>::quiet_NaN();  // "weight unknown"
  return cloud;
}

TEST(Ply, RoundTripKeepsPointsAndAttributesExactly) {
  const auto dir = test::MakeTempDir("ply_roundtrip");
  const std::string path = (dir / "map.ply").string();
  const AttributedCloud cloud = SampleCloud();
  WritePly(path, cloud);
  const AttributedCloud back = ReadPly(path);
  ASSERT_EQ(back.Size(), cloud.Size());
  ASSERT_EQ(back.attributes.size(), cloud.attributes.size());
  for (std::size_t i = 0; i < cloud.Size(); ++i) ASSERT_EQ(back.points[i], cloud.points[i]) << i;
  for (std::size_t a = 0; a < cloud.attributes.size(); ++a) {
    EXPECT_EQ(back.attributes[a].name, cloud.attributes[a].name);
    for (std::size_t i = 0; i < cloud.Size(); ++i) {
      const float x = cloud.attributes[a].values[i], y = back.attributes[a].values[i];
      ASSERT_TRUE(x == y || (std::isnan(x) && std::isnan(y))) << cloud.attributes[a].name << " " << i;
    }
  }
  // 15 + ... header plus exactly 8 floats per point.
  EXPECT_GT(std::filesystem::file_size(path), cloud.Size() * 8 * sizeof(float));
  std::filesystem::remove_all(dir);
}

TEST(Ply, Open3dReadsOurFileWithItsAttributes) {
  const auto dir = test::MakeTempDir("ply_open3d");
  const std::string path = (dir / "map.ply").string();
  const AttributedCloud cloud = SampleCloud();
  WritePly(path, cloud);
  open3d::t::geometry::PointCloud pcd;
  ASSERT_TRUE(open3d::t::io::ReadPointCloud(path, pcd));
  const auto positions = pcd.GetPointPositions().To(open3d::core::Float32).Contiguous();
  ASSERT_EQ(positions.GetShape(0), static_cast<int64_t>(cloud.Size()));
  const float* p = positions.GetDataPtr<float>();
  for (std::size_t i = 0; i < cloud.Size(); i += 97) {
    EXPECT_EQ(p[3 * i + 0], cloud.points[i].x());
    EXPECT_EQ(p[3 * i + 2], cloud.points[i].z());
  }
  for (const char* name : {"intensity", "weight", "time", "surprise", "consensus"}) {
    ASSERT_TRUE(pcd.HasPointAttr(name)) << name;
    const auto values = pcd.GetPointAttr(name).To(open3d::core::Float32).Contiguous();
    ASSERT_EQ(values.NumElements(), static_cast<int64_t>(cloud.Size())) << name;
    EXPECT_EQ(values.GetDataPtr<float>()[500], (*cloud.Find(name))[500]) << name;
  }
  std::filesystem::remove_all(dir);
}

// The exact bytes of map.ply (DESIGN.md 5): the header pgff has always written, then little-endian float
// rows x y z attributes... Other tools and old folders depend on them.
TEST(Ply, WritesTheDocumentedBinaryLayout) {
  const auto dir = test::MakeTempDir("ply_bytes");
  AttributedCloud cloud;
  cloud.points = {{1.0f, 2.0f, 3.0f}, {-0.5f, 0.25f, 1e6f}};
  cloud.attributes = {{"intensity", {7.0f, 8.0f}}, {"weight", {0.5f, 0.125f}}};
  WritePly(dir / "map.ply", cloud);
  std::ifstream in(dir / "map.ply", std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string header =
      "ply\nformat binary_little_endian 1.0\ncomment written by pgff\nelement vertex 2\n"
      "property float x\nproperty float y\nproperty float z\nproperty float intensity\n"
      "property float weight\nend_header\n";
  const float rows[10] = {1.0f, 2.0f, 3.0f, 7.0f, 0.5f, -0.5f, 0.25f, 1e6f, 8.0f, 0.125f};
  std::string expected = header;
  expected.append(reinterpret_cast<const char*>(rows), sizeof(rows));
  EXPECT_EQ(bytes, expected);
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), std::filesystem::directory_iterator()), 1)
      << "the temporary file was left behind";
  std::filesystem::remove_all(dir);
}

TEST(Ply, ReadsAsciiWithMixedTypesAndSkipsElementsAroundTheVertices) {
  const auto dir = test::MakeTempDir("ply_ascii");
  std::ofstream(dir / "a.ply") << "ply\nformat ascii 1.0\ncomment other tool\nobj_info x\nelement camera 2\n"
                                  "property list uchar int ids\nelement vertex 2\nproperty double x\n"
                                  "property double y\nproperty double z\nproperty uchar red\nelement face 0\n"
                                  "property list uchar int vertex_indices\nend_header\n"
                                  "2 1 2\n0\n1 2 3 255\n4 5 6.5 7\n";
  const AttributedCloud cloud = ReadPly(dir / "a.ply");
  ASSERT_EQ(cloud.Size(), 2u);
  EXPECT_EQ(cloud.points[0], Eigen::Vector3f(1, 2, 3));
  EXPECT_EQ(cloud.points[1], Eigen::Vector3f(4, 5, 6.5f));
  ASSERT_EQ(cloud.attributes.size(), 1u);
  EXPECT_EQ(cloud.attributes[0].name, "red");
  EXPECT_EQ(cloud.attributes[0].values, (std::vector<float>{255.f, 7.f}));
  std::filesystem::remove_all(dir);
}

// Found by fuzz_ply (third round): a binary vertex element without properties (its header lines garbled)
// divided the file size by a row of 0 bytes.
TEST(Ply, ABinaryVertexElementWithoutPropertiesIsAnInputError) {
  const auto dir = test::MakeTempDir("ply_no_properties");
  std::ofstream(dir / "a.ply", std::ios::binary)
      << "ply\nformat binary_little_endian 1.0\nelement vertex 3\nend_header\n" << std::string(12, '\0');
  try {
    ReadPly(dir / "a.ply");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no properties"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}

// Found by fuzz_ply (fourth round, 2026-12-24): two vertex elements, the first with 0 vertices and no
// properties; the 0-byte row divided the file size although the count was 0.
TEST(Ply, ASecondVertexElementAndAnEmptyVertexElementWithoutPropertiesAreInputErrors) {
  const auto dir = test::MakeTempDir("ply_two_vertex_elements");
  std::ofstream(dir / "two.ply", std::ios::binary)
      << "ply\nformat binary_little_endian 1.0\nelement vertex 0\nelement vertex 1\nproperty float x\n"
         "property float y\nproperty float z\nend_header\n"
      << std::string(12, '\0');
  std::ofstream(dir / "empty.ply", std::ios::binary)
      << "ply\nformat binary_little_endian 1.0\nelement vertex 0\nend_header\n";
  const auto message = [](const std::filesystem::path& path) {
    try {
      ReadPly(path);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no InputError");
  };
  EXPECT_NE(message(dir / "two.ply").find("a second element 'vertex'"), std::string::npos) << message(dir / "two.ply");
  EXPECT_NE(message(dir / "empty.ply").find("x, y and z"), std::string::npos) << message(dir / "empty.ply");
  std::filesystem::remove_all(dir);
}

TEST(Ply, ReadsOtherScalarTypesAndSkipsLeadingElements) {
  const auto dir = test::MakeTempDir("ply_types");
  const std::string path = (dir / "typed.ply").string();
  {
    std::ofstream out(path, std::ios::binary);
    out << "ply\nformat binary_little_endian 1.0\ncomment foreign\nelement camera 1\nproperty int id\n"
           "element vertex 2\nproperty double x\nproperty double y\nproperty double z\nproperty uchar red\n"
           "property int label\nend_header\n";
    const std::int32_t camera = 42;
    out.write(reinterpret_cast<const char*>(&camera), 4);
    for (int i = 0; i < 2; ++i) {
      const double xyz[3] = {1.5 + i, -2.0, 3.25};
      out.write(reinterpret_cast<const char*>(xyz), sizeof(xyz));
      const std::uint8_t red = static_cast<std::uint8_t>(200 + i);
      out.write(reinterpret_cast<const char*>(&red), 1);
      const std::int32_t label = -7 * i;
      out.write(reinterpret_cast<const char*>(&label), 4);
    }
  }
  const AttributedCloud cloud = ReadPly(path);
  ASSERT_EQ(cloud.Size(), 2u);
  EXPECT_EQ(cloud.points[1], Eigen::Vector3f(2.5f, -2.0f, 3.25f));
  EXPECT_EQ((*cloud.Find("red"))[1], 201.f);
  EXPECT_EQ((*cloud.Find("label"))[1], -7.f);
  std::filesystem::remove_all(dir);
}

void ExpectInputError(const std::string& path, const std::string& expected_fragment) {
  try {
    ReadPly(path);
    ADD_FAILURE() << "no error for " << path;
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    EXPECT_NE(what.find(expected_fragment), std::string::npos) << what;
  }
}

TEST(Ply, BadFilesGiveInputErrorsNamingFileAndExpectation) {
  const auto dir = test::MakeTempDir("ply_bad");
  const auto write = [&](const std::string& name, const std::string& text) {
    const std::string path = (dir / name).string();
    std::ofstream(path, std::ios::binary) << text;
    return path;
  };
  ExpectInputError((dir / "missing.ply").string(), "cannot open");
  ExpectInputError(write("text.ply", "hello\n"), "expected the first line 'ply'");
  ExpectInputError(
      write("mid.ply",
            "ply\nformat binary_middle_endian 1.0\nelement vertex 0\nproperty float x\nend_header\n"),
      "expected binary_little_endian, binary_big_endian or ascii");
  ExpectInputError(write("list.ply",
                         "ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty float x\n"
                         "property float y\nproperty float z\nproperty list uchar int idx\nend_header\n"),
                   "expected a scalar type");
  ExpectInputError(write("ascii_short.ply",
                         "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
                         "property float z\nend_header\n1 2 3\n4 5\n"),
                   "vertex 1: expected 3 numbers");
  ExpectInputError(write("noz.ply",
                         "ply\nformat binary_little_endian 1.0\nelement vertex 0\nproperty float x\n"
                         "property float y\nend_header\n"),
                   "without x, y and z");
  ExpectInputError(write("short.ply",
                         "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
                         "property float y\nproperty float z\nend_header\n0123456789"),
                   "truncated PLY: expected 3 vertices");
  ExpectInputError(write("noend.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 3\n"),
                   "end_header");
  std::filesystem::remove_all(dir);
}

// ReadPlyColumns (the point-cloud folder's scans): doubles kept exactly, and big-endian files decoded as
// the same values as little-endian ones.
TEST(Ply, ColumnsKeepDoublesAndBigEndianFilesReadLikeLittleEndianOnes) {
  const auto dir = test::MakeTempDir("ply_columns");
  const std::vector<double> stamps = {1700000000.123456789, 1700000000.223456789};
  const auto write = [&](const std::string& name, bool big_endian) {
    std::ofstream out(dir / name, std::ios::binary);
    out << "ply\nformat " << (big_endian ? "binary_big_endian" : "binary_little_endian")
        << " 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\n"
           "property double timestamp\nproperty ushort ring\nend_header\n";
    const auto put = [&](auto value) {
      char bytes[sizeof value];
      std::memcpy(bytes, &value, sizeof value);
      if (big_endian) std::reverse(bytes, bytes + sizeof value);
      out.write(bytes, sizeof value);
    };
    for (int i = 0; i < 2; ++i) {
      put(1.5f + i), put(-2.25f), put(1e3f), put(stamps[static_cast<std::size_t>(i)]);
      put(static_cast<std::uint16_t>(300 + i));
    }
  };
  write("le.ply", false);
  write("be.ply", true);
  for (const char* name : {"le.ply", "be.ply"}) {
    const PlyColumns c = ReadPlyColumns(dir / name);
    ASSERT_EQ(c.rows, 2u) << name;
    ASSERT_EQ(c.names, (std::vector<std::string>{"x", "y", "z", "timestamp", "ring"})) << name;
    EXPECT_EQ(c.values[0], (std::vector<double>{1.5, 2.5})) << name;
    EXPECT_EQ(c.values[1], (std::vector<double>{-2.25, -2.25})) << name;
    EXPECT_EQ(c.values[3], stamps) << name;  // exactly: a float would be 128 s off
    EXPECT_EQ(c.values[4], (std::vector<double>{300, 301})) << name;
    const AttributedCloud cloud = ReadPly(dir / name);
    ASSERT_EQ(cloud.Size(), 2u);
    EXPECT_EQ(cloud.points[1], Eigen::Vector3f(2.5f, -2.25f, 1e3f)) << name;
    EXPECT_EQ(*cloud.Find("ring"), (std::vector<float>{300, 301})) << name;
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace pgff::results
