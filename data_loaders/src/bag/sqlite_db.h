// A thin RAII layer over libsqlite3 for the ROS 2 bag reader: a database opened read-only and immutable
// (so read-only folders and media work and no -wal/-shm files are created) and prepared statements whose
// failures become InputError naming the file.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

#include "bag/byte_span.h"

struct sqlite3;
struct sqlite3_stmt;

namespace pgff::loaders::sqlite {

class Database {
 public:
  explicit Database(const std::filesystem::path& path);
  ~Database();
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;

  const std::filesystem::path& Path() const { return path_; }
  sqlite3* Handle() const { return db_; }
  [[noreturn]] void Fail(const std::string& context) const;

 private:
  std::filesystem::path path_;
  sqlite3* db_ = nullptr;
};

class Statement {
 public:
  Statement(const Database& db, const std::string& sql);
  ~Statement();
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  /// True when a row is ready; false when done. Throws InputError (a corrupt database) otherwise.
  bool Step();
  std::int64_t Int(int column) const;
  std::string Text(int column) const;
  /// Valid until the next Step().
  ByteSpan Blob(int column) const;

 private:
  const Database& db_;
  std::string sql_;
  sqlite3_stmt* statement_ = nullptr;
};

}  // namespace pgff::loaders::sqlite
