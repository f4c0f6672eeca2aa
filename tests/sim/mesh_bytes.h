// The bytes of a world mesh as WriteMeshPly writes them, and their FNV-1a hash: the worlds' determinism
// and regression pins (tests/sim/worlds_*_test.cc) compare these.
#pragma once

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "pgff/sim/mesh_builder.h"

namespace pgff::sim::test {

inline std::uint64_t Fnv1a(const std::string& bytes) {
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : bytes) h = (h ^ c) * 1099511628211ULL;
  return h;
}

inline std::string MeshPlyBytes(const TriangleMesh& mesh) {
  const std::string path =
      (std::filesystem::temp_directory_path() / ("pgff_mesh_bytes_" + std::to_string(::getpid()) + ".ply")).string();
  WriteMeshPly(path, mesh);
  std::ifstream in(path, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::remove(path.c_str());
  return bytes;
}

}  // namespace pgff::sim::test
