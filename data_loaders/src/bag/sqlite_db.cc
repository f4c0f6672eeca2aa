#include "bag/sqlite_db.h"

#include <fmt/format.h>
#include <sqlite3.h>

#include "pgff/common/error.h"

namespace pgff::loaders::sqlite {
namespace {

// SQLite URI filenames (sqlite.org/uri.html): '%', '?' and '#' in the path must be percent-encoded.
std::string ReadOnlyUri(const std::filesystem::path& path) {
  std::string uri = "file:";
  for (const char c : std::filesystem::absolute(path).string()) {
    if (c == '%' || c == '?' || c == '#')
      uri += fmt::format("%{:02X}", static_cast<unsigned char>(c));
    else
      uri += c;
  }
  return uri + "?mode=ro&immutable=1";
}

}  // namespace

Database::Database(const std::filesystem::path& path) : path_(path) {
  if (!std::filesystem::is_regular_file(path))
    throw InputError(fmt::format("{}: no such file", path.string()));
  const int rc =
      sqlite3_open_v2(ReadOnlyUri(path).c_str(), &db_, SQLITE_OPEN_READONLY | SQLITE_OPEN_URI, nullptr);
  if (rc != SQLITE_OK) Fail("cannot be opened as an sqlite3 database");
}

Database::~Database() {
  sqlite3_close(db_);
}

void Database::Fail(const std::string& context) const {
  throw InputError(
      fmt::format("{}: {}: {}", path_.string(), context, db_ ? sqlite3_errmsg(db_) : "out of memory"));
}

Statement::Statement(const Database& db, const std::string& sql) : db_(db), sql_(sql) {
  if (sqlite3_prepare_v2(db.Handle(), sql.c_str(), -1, &statement_, nullptr) != SQLITE_OK)
    db.Fail(fmt::format("\"{}\" failed (not a ROS 2 bag, or a corrupt database)", sql));
}

Statement::~Statement() {
  sqlite3_finalize(statement_);
}

bool Statement::Step() {
  const int rc = sqlite3_step(statement_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  db_.Fail(fmt::format("reading \"{}\" failed (corrupt database?)", sql_));
}

std::int64_t Statement::Int(int column) const {
  return sqlite3_column_int64(statement_, column);
}

std::string Statement::Text(int column) const {
  const unsigned char* text = sqlite3_column_text(statement_, column);
  return text ? std::string(reinterpret_cast<const char*>(text)) : std::string();
}

ByteSpan Statement::Blob(int column) const {
  const void* data = sqlite3_column_blob(statement_, column);
  const int size = sqlite3_column_bytes(statement_, column);
  if (data == nullptr || size <= 0) return {};
  return ByteSpan(static_cast<const std::uint8_t*>(data), static_cast<std::size_t>(size));
}

}  // namespace pgff::loaders::sqlite
