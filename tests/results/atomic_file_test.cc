#include "pgff/results/atomic_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include "pgff/common/error.h"
#include "shared_data.h"

namespace pgff::results {
namespace {

namespace fs = std::filesystem;

std::string Slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::size_t FilesIn(const fs::path& dir) {
  return static_cast<std::size_t>(std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
}

TEST(AtomicFile, ReplacesTheContentAndLeavesNoTemporaryFile) {
  const fs::path dir = test::MakeTempDir("atomic_replace");
  const fs::path path = dir / "run.json";
  std::ofstream(path) << "old content that is longer than the new one\n";
  WriteFileAtomic(path, std::string("new\0bytes", 9));
  EXPECT_EQ(Slurp(path), std::string("new\0bytes", 9));
  EXPECT_EQ(FilesIn(dir), 1u);
  EXPECT_FALSE(fs::exists(TemporaryPathFor(path)));
  fs::remove_all(dir);
}

TEST(AtomicFile, TemporaryNameIsInTheSameFolder) {
  const fs::path path = fs::path("/some/folder") / "map.ply";
  const fs::path temporary = TemporaryPathFor(path);
  EXPECT_EQ(temporary.parent_path(), path.parent_path());
  EXPECT_EQ(temporary.filename().string().rfind("map.ply.tmp-", 0), 0u) << temporary;
}

TEST(AtomicFile, AFailedWriteKeepsTheOldFileAndRemovesTheTemporary) {
  const fs::path dir = test::MakeTempDir("atomic_fail");
  const fs::path path = dir / "loops.csv";
  std::ofstream(path) << "old\n";
  EXPECT_THROW(CommitAtomically(path,
                                [](const fs::path& temporary) {
                                  std::ofstream(temporary) << "half";
                                  throw std::runtime_error("disk full");
                                }),
               std::runtime_error);
  EXPECT_EQ(Slurp(path), "old\n");
  EXPECT_EQ(FilesIn(dir), 1u);
  fs::remove_all(dir);
}

TEST(AtomicFile, AMissingFolderIsARuntimeErrorNamingThePath) {
  try {
    WriteFileAtomic("/nonexistent_dir_pgff/run.json", "x");
    FAIL() << "no error";
  } catch (const RuntimeError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent_dir_pgff/run.json"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace pgff::results
