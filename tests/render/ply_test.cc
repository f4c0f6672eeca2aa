#include "pgff/render/ply.h"

#include <gtest/gtest.h>

#include <fstream>

#include "pgff/common/error.h"
#include "synthetic_results.h"

namespace pgff::render {
namespace {

TEST(Ply, BinaryRoundTripKeepsPositionsAndAttributes) {
  const auto dir = testing::FreshDir("ply_roundtrip");
  PlyCloud cloud;
  cloud.positions = {{1.5f, -2.0f, 3.25f}, {0.0f, 0.0f, 0.0f}, {-1e4f, 7.0f, 1e-3f}};
  cloud.attributes = {{"intensity", {10.f, 20.f, 30.f}}, {"weight", {0.5f, 1.0f, 2.5f}}};
  WritePly(dir / "c.ply", cloud);
  const PlyCloud back = ReadPly(dir / "c.ply");
  ASSERT_EQ(back.Size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(back.positions[i], cloud.positions[i]);
  ASSERT_NE(back.Attribute("weight"), nullptr);
  EXPECT_EQ(*back.Attribute("weight"), cloud.attributes[1].second);
  EXPECT_EQ(*back.Attribute("intensity"), cloud.attributes[0].second);
  EXPECT_EQ(back.Attribute("surprise"), nullptr);
}

TEST(Ply, ReadsMixedTypesAsciiAndSkipsLaterElements) {
  const auto dir = testing::FreshDir("ply_ascii");
  std::ofstream(dir / "a.ply")
      << "ply\nformat ascii 1.0\nelement vertex 2\nproperty double x\nproperty double y\n"
         "property double z\nproperty uchar red\nelement face 0\n"
         "property list uchar int vertex_indices\nend_header\n1 2 3 255\n4 5 6 7\n";
  const PlyCloud cloud = ReadPly(dir / "a.ply");
  ASSERT_EQ(cloud.Size(), 2u);
  EXPECT_EQ(cloud.positions[1], Eigen::Vector3f(4, 5, 6));
  EXPECT_EQ((*cloud.Attribute("red"))[0], 255.f);
}

TEST(Ply, BadFilesNameTheProblem) {
  const auto dir = testing::FreshDir("ply_bad");
  std::ofstream(dir / "noxyz.ply")
      << "ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty float a\n"
         "end_header\n";
  try {
    ReadPly(dir / "noxyz.ply");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no x, y, z"), std::string::npos) << e.what();
  }
  std::ofstream(dir / "short.ply")
      << "ply\nformat binary_little_endian 1.0\nelement vertex 10\nproperty float x\n"
         "property float y\nproperty float z\nend_header\n0123";
  EXPECT_THROW(ReadPly(dir / "short.ply"), InputError);
  std::ofstream(dir / "big.ply") << "ply\nformat binary_big_endian 1.0\nelement vertex 0\nend_header\n";
  EXPECT_THROW(ReadPly(dir / "big.ply"), InputError);
  EXPECT_THROW(ReadPly(dir / "missing.ply"), InputError);
}

}  // namespace
}  // namespace pgff::render
