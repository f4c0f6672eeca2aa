#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <vector>

#include "pgff/common/error.h"
#include "pgff/results/atomic_file.h"
#include "pgff/results/ply.h"

namespace pgff::results {
namespace {

namespace fs = std::filesystem;

static_assert(std::endian::native == std::endian::little,
              "the PLY writer stores floats as they are in memory");

bool IsPlyWord(const std::string& name) {
  if (name.empty()) return false;
  for (char c : name) {
    if (c <= ' ' || c > '~') return false;
  }
  return true;
}

std::string Header(const AttributedCloud& cloud) {
  std::string h = "ply\nformat binary_little_endian 1.0\ncomment written by pgff\n";
  h += fmt::format("element vertex {}\n", cloud.Size());
  h += "property float x\nproperty float y\nproperty float z\n";
  for (const PointAttribute& a : cloud.attributes) h += fmt::format("property float {}\n", a.name);
  h += "end_header\n";
  return h;
}

void WriteRows(const fs::path& path, const fs::path& temporary, const AttributedCloud& cloud) {
  std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
  if (!out)
    throw RuntimeError(fmt::format("{}: cannot open for writing ({})", path.string(), std::strerror(errno)));
  const std::string header = Header(cloud);
  out.write(header.data(), static_cast<std::streamsize>(header.size()));
  // Interleaved rows, written in blocks so that a large map never needs a second full copy.
  const std::size_t row_floats = 3 + cloud.attributes.size();
  constexpr std::size_t kBlockRows = 1 << 16;
  std::vector<float> block;
  block.reserve(kBlockRows * row_floats);
  for (std::size_t begin = 0; begin < cloud.Size(); begin += kBlockRows) {
    const std::size_t end = std::min(cloud.Size(), begin + kBlockRows);
    block.clear();
    for (std::size_t i = begin; i < end; ++i) {
      block.insert(block.end(), {cloud.points[i].x(), cloud.points[i].y(), cloud.points[i].z()});
      for (const PointAttribute& a : cloud.attributes) block.push_back(a.values[i]);
    }
    out.write(reinterpret_cast<const char*>(block.data()),
              static_cast<std::streamsize>(block.size() * sizeof(float)));
  }
  out.close();
  if (!out) throw RuntimeError(fmt::format("{}: write failed ({})", path.string(), std::strerror(errno)));
}

}  // namespace

void WritePly(const fs::path& path, const AttributedCloud& cloud) {
  const std::string problem = cloud.CheckConsistent();
  PGFF_CHECK(problem.empty(), "WritePly({}): {}", path.string(), problem);
  for (const PointAttribute& a : cloud.attributes) {
    PGFF_CHECK(IsPlyWord(a.name) && a.name != "x" && a.name != "y" && a.name != "z",
               "WritePly({}): attribute name '{}' is not a PLY property name", path.string(), a.name);
  }
  CommitAtomically(path, [&](const fs::path& temporary) { WriteRows(path, temporary, cloud); });
}

}  // namespace pgff::results
