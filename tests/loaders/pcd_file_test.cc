// pgff's PCD reader against Open3D's writer (ascii, binary, binary_compressed) and hand-made files.
#include "cloud_folder/pcd_file.h"

#include <gtest/gtest.h>
#include <open3d/t/geometry/PointCloud.h>
#include <open3d/t/io/PointCloudIO.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>

#include "pgff/common/error.h"
#include "shared_data.h"

namespace pgff::loaders {
namespace {

namespace fs = std::filesystem;
namespace core = open3d::core;

void WriteBytes(const fs::path& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

std::string ErrorOf(const fs::path& path) {
  try {
    ReadPcd(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

const std::vector<double>& Column(const PcdColumns& c, const std::string& name) {
  for (std::size_t k = 0; k < c.names.size(); ++k) {
    if (c.names[k] == name) return c.values[k];
  }
  throw std::runtime_error("no column " + name);
}

// 2000 points with float positions (one NaN point), float intensity, uint16 ring and double stamps: long
// constant and repeating runs, so that binary_compressed uses LZF back references, overlapping ones too.
open3d::t::geometry::PointCloud SampleCloud() {
  const int n = 2000;
  std::vector<float> xyz, intensity;
  std::vector<std::uint16_t> ring;
  std::vector<double> stamp;
  for (int i = 0; i < n; ++i) {
    xyz.insert(xyz.end(), {0.01f * static_cast<float>(i), -3.5f, static_cast<float>(i % 7)});
    intensity.push_back(static_cast<float>(i % 4) * 0.5f);
    ring.push_back(static_cast<std::uint16_t>(i % 32));
    stamp.push_back(1700000000.0 + 1e-5 * i);
  }
  xyz[3 * 17] = xyz[3 * 17 + 1] = xyz[3 * 17 + 2] = std::numeric_limits<float>::quiet_NaN();
  open3d::t::geometry::PointCloud cloud(core::Tensor(xyz, {n, 3}, core::Float32));
  cloud.SetPointAttr("intensity", core::Tensor(intensity, {n, 1}, core::Float32));
  cloud.SetPointAttr("ring", core::Tensor(ring, {n, 1}, core::UInt16));
  cloud.SetPointAttr("timestamp", core::Tensor(stamp, {n, 1}, core::Float64));
  return cloud;
}

TEST(PcdFile, ReadsWhatOpen3dWritesInAllThreeDataFormats) {
  const fs::path dir = test::MakeTempDir("pcd_open3d");
  const open3d::t::geometry::PointCloud cloud = SampleCloud();
  using Option = open3d::io::WritePointCloudOption;
  const std::pair<const char*, Option> formats[] = {
      {"ascii.pcd", Option(Option::IsAscii::Ascii, Option::Compressed::Uncompressed)},
      {"binary.pcd", Option(Option::IsAscii::Binary, Option::Compressed::Uncompressed)},
      {"compressed.pcd", Option(Option::IsAscii::Binary, Option::Compressed::Compressed)}};
  const auto xyz = cloud.GetPointPositions().Contiguous();
  const float* p = xyz.GetDataPtr<float>();
  for (const auto& [name, option] : formats) {
    ASSERT_TRUE(open3d::t::io::WritePointCloud((dir / name).string(), cloud, option)) << name;
    const PcdColumns c = ReadPcd(dir / name);
    ASSERT_EQ(c.points, 2000u) << name;
    EXPECT_TRUE(c.skipped.empty()) << name;
    for (std::size_t i = 0; i < c.points; ++i) {
      for (int a = 0; a < 3; ++a) {
        const double got = Column(c, std::string(1, "xyz"[a]))[i],
                     want = p[3 * i + static_cast<std::size_t>(a)];
        if (std::isnan(want)) {
          ASSERT_TRUE(std::isnan(got)) << name << " point " << i;  // NaN points are kept
        } else if (std::string(name) == "ascii.pcd") {
          ASSERT_NEAR(got, want, 1e-6 * (1 + std::abs(want))) << name << " point " << i;  // printed decimals
        } else {
          ASSERT_EQ(got, want) << name << " point " << i;
        }
      }
      ASSERT_EQ(Column(c, "ring")[i], static_cast<double>(i % 32)) << name << " point " << i;
      ASSERT_EQ(Column(c, "intensity")[i], static_cast<double>(i % 4) * 0.5) << name << " point " << i;
      // Open3D prints 10 significant digits in ascii: the stamps lose their fraction there, not here.
      const double stamp_tolerance = std::string(name) == "ascii.pcd" ? 0.5 : 1e-6;
      ASSERT_NEAR(Column(c, "timestamp")[i], 1700000000.0 + 1e-5 * static_cast<double>(i), stamp_tolerance)
          << name;
    }
  }
}

TEST(PcdFile, PacksMixedTypesAndSkipsFieldsOfCountAboveOne) {
  const fs::path dir = test::MakeTempDir("pcd_types");
  // Two points: x y z as F4, a padding field of COUNT 3 (U1), ring I1, t U4 and s F8, packed rows.
  std::string body;
  const auto put = [&](auto v) { body.append(reinterpret_cast<const char*>(&v), sizeof v); };
  for (int i = 0; i < 2; ++i) {
    put(1.0f + i), put(2.0f), put(3.0f), put(std::uint8_t{9}), put(std::uint8_t{9}), put(std::uint8_t{9});
    put(static_cast<std::int8_t>(-1 - i)), put(static_cast<std::uint32_t>(4000000000u + i)), put(0.25 * i);
  }
  WriteBytes(
      dir / "b.pcd",
      "VERSION .7\nFIELDS x y z _ ring t s\nSIZE 4 4 4 1 1 4 8\nTYPE F F F U I U F\nCOUNT 1 1 1 3 1 1 1\n"
      "WIDTH 2\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\nDATA binary\n" +
          body);
  const PcdColumns c = ReadPcd(dir / "b.pcd");
  ASSERT_EQ(c.points, 2u);
  EXPECT_EQ(c.names, (std::vector<std::string>{"x", "y", "z", "ring", "t", "s"}));
  EXPECT_EQ(c.skipped, std::vector<std::string>{"_"});
  EXPECT_EQ(Column(c, "x"), (std::vector<double>{1, 2}));
  EXPECT_EQ(Column(c, "ring"), (std::vector<double>{-1, -2}));
  EXPECT_EQ(Column(c, "t"), (std::vector<double>{4000000000.0, 4000000001.0}));
  EXPECT_EQ(Column(c, "s"), (std::vector<double>{0, 0.25}));
  // The same points in ascii, the padding's three values on the line too.
  WriteBytes(dir / "a.pcd",
             "FIELDS x y z _ ring t s\nSIZE 4 4 4 1 1 4 8\nTYPE F F F U I U F\nCOUNT 1 1 1 3 1 1 1\nWIDTH 2\n"
             "DATA ascii\n1 2 3 9 9 9 -1 4000000000 0\n2 2 3 9 9 9 -2 4000000001 0.25\n");
  const PcdColumns a = ReadPcd(dir / "a.pcd");
  EXPECT_EQ(a.names, c.names);
  EXPECT_EQ(a.values, c.values);
  // One byte short.
  WriteBytes(dir / "short.pcd", std::string("FIELDS x y z\nPOINTS 2\nDATA binary\n") + std::string(23, '\0'));
  EXPECT_NE(ErrorOf(dir / "short.pcd").find("short.pcd: truncated PCD: 2 points of 12 bytes need 24 bytes"),
            std::string::npos)
      << ErrorOf(dir / "short.pcd");
  // An ascii point short of a value, and one with a word that is not a number.
  WriteBytes(dir / "few.pcd", "FIELDS x y z\nPOINTS 2\nDATA ascii\n1 2 3\n4 5\n");
  EXPECT_NE(ErrorOf(dir / "few.pcd").find("few.pcd:5: point 1: expected 3 numbers"), std::string::npos)
      << ErrorOf(dir / "few.pcd");
  WriteBytes(dir / "word.pcd", "FIELDS x y z\nPOINTS 1\nDATA ascii\n1 2 3x\n");
  EXPECT_NE(ErrorOf(dir / "word.pcd").find("word.pcd:4: point 0: expected 3 numbers"), std::string::npos)
      << ErrorOf(dir / "word.pcd");
  WriteBytes(dir / "float1.pcd", "FIELDS x y z\nSIZE 4 4 1\nTYPE F F F\nPOINTS 1\nDATA ascii\n1 2 3\n");
  EXPECT_NE(ErrorOf(dir / "float1.pcd").find("field 'z' of TYPE F has SIZE 1"), std::string::npos)
      << ErrorOf(dir / "float1.pcd");
  WriteBytes(dir / "noz.pcd", "FIELDS x y\nPOINTS 1\nDATA ascii\n1 2\n");
  EXPECT_NE(ErrorOf(dir / "noz.pcd").find("without x, y and z"), std::string::npos)
      << ErrorOf(dir / "noz.pcd");
}

TEST(PcdFile, LzfDataThatReachesOutsideItsBuffersIsAnInputError) {
  const fs::path dir = test::MakeTempDir("pcd_lzf");
  const auto file = [&](const std::string& name, const std::string& lzf, std::uint32_t uncompressed) {
    std::string sizes(8, '\0');
    const auto compressed = static_cast<std::uint32_t>(lzf.size());
    std::memcpy(sizes.data(), &compressed, 4);
    std::memcpy(sizes.data() + 4, &uncompressed, 4);
    WriteBytes(dir / name,
               "FIELDS x y z\nSIZE 1 1 1\nTYPE U U U\nPOINTS 4\nDATA binary_compressed\n" + sizes + lzf);
    return dir / name;
  };
  // 12 bytes: a literal run of 3 (ctrl 2) then a back reference of length 9 (ctrl (7 << 5), 9 - 2 - 7 = 0)
  // at distance 3 (low bits 0, next byte 2), which overlaps the bytes it writes. Fields one after the
  // other: x = 1 2 3 1, y = 2 3 1 2, z = 3 1 2 3.
  const PcdColumns c = ReadPcd(file("ok.pcd", std::string("\x02\x01\x02\x03\xe0\x00\x02", 7), 12));
  EXPECT_EQ(Column(c, "x"), (std::vector<double>{1, 2, 3, 1}));
  EXPECT_EQ(Column(c, "z"), (std::vector<double>{3, 1, 2, 3}));
  // A back reference before the start of the output, one past its end, a literal run past the input.
  EXPECT_NE(ErrorOf(file("before.pcd", std::string("\x02\x01\x02\x03\xe0\x00\x05", 7), 12))
                .find("does not decompress"),
            std::string::npos);
  EXPECT_NE(ErrorOf(file("past.pcd", std::string("\x02\x01\x02\x03\xe0\x01\x02", 7), 12))
                .find("does not decompress"),
            std::string::npos);
  EXPECT_NE(ErrorOf(file("run.pcd", std::string("\x0b\x01\x02\x03", 4), 12)).find("does not decompress"),
            std::string::npos);
  // Points x point size beyond the 32-bit size field (a 64-bit product of 2^32 - 1 points of 8 MB rows
  // would wrap): refused before anything is decompressed.
  std::string sizes(8, '\0');
  WriteBytes(dir / "wrap.pcd",
             "FIELDS x y z d\nSIZE 4 4 4 8\nTYPE F F F F\nCOUNT 1 1 1 1048576\nPOINTS 4294967295\n"
             "DATA binary_compressed\n" +
                 sizes + "abcd");
  EXPECT_NE(ErrorOf(dir / "wrap.pcd").find("more than its 32-bit size field can describe"), std::string::npos)
      << ErrorOf(dir / "wrap.pcd");
  // Fewer bytes than the points need.
  EXPECT_NE(ErrorOf(file("less.pcd", std::string("\x02\x01\x02\x03", 4), 12)).find("does not decompress"),
            std::string::npos);
}

TEST(PcdFile, RealNebulaVlp16CloudReads) {
  PGFF_REQUIRE_SHARED_DATA(path, "bags/ros2_velodyne/nebula_velodyne_vlp16/1673400472138016708.pcd");
  const PcdColumns c = ReadPcd(path);
  EXPECT_EQ(c.points, 14831u);
  EXPECT_EQ(c.names, (std::vector<std::string>{"x", "y", "z", "intensity", "return_type", "channel",
                                               "azimuth", "elevation", "distance", "time_stamp"}));
  // Every distance is the norm of its point (nebula writes both, as floats).
  double worst = 0.0;
  for (std::size_t i = 0; i < c.points; ++i) {
    const double norm =
        std::sqrt(Column(c, "x")[i] * Column(c, "x")[i] + Column(c, "y")[i] * Column(c, "y")[i] +
                  Column(c, "z")[i] * Column(c, "z")[i]);
    worst = std::max(worst, std::abs(norm - Column(c, "distance")[i]));
  }
  EXPECT_LT(worst, 1e-3);
  EXPECT_LE(*std::max_element(Column(c, "channel").begin(), Column(c, "channel").end()), 15.0);
}

}  // namespace
}  // namespace pgff::loaders
