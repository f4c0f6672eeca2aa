#include "pgff/common/csv.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>

#include "pgff/common/error.h"

namespace pgff {
namespace {

namespace fs = std::filesystem;

fs::path WriteFile(const std::string& name, const std::string& text) {
  const fs::path path = fs::temp_directory_path() / fmt::format("pgff_csv_test_{}_{}", ::getpid(), name);
  std::ofstream(path) << text;
  return path;
}

TEST(CsvTest, SplitsOutsideQuotesOnly) {
  EXPECT_EQ(SplitCsvLine("a,b,,c"), (std::vector<std::string>{"a", "b", "", "c"}));
  EXPECT_EQ(SplitCsvLine("1,\"x, y\",2\r"), (std::vector<std::string>{"1", "x, y", "2"}));
  EXPECT_EQ(SplitCsvLine(""), (std::vector<std::string>{""}));
  EXPECT_EQ(SplitCsvLine("a,"), (std::vector<std::string>{"a", ""}));
}

TEST(CsvTest, ReadsHeaderRowsAndLineNumbers) {
  const fs::path path = WriteFile("ok.csv", "index,stamp_ns,note\n0,100,\n\n1,200,\"gap, 0.2 s\"\n");
  const CsvTable t = ReadCsvTable(path);
  EXPECT_EQ(t.header, (std::vector<std::string>{"index", "stamp_ns", "note"}));
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.line_numbers, (std::vector<int>{2, 4}));  // the empty line 3 is skipped
  EXPECT_EQ(t.Column("stamp_ns"), 1);
  EXPECT_EQ(t.Column("missing"), -1);
  EXPECT_EQ(t.Number(1, t.Column("stamp_ns")), 200.0);
  EXPECT_EQ(t.Field(1, t.Column("note")), "gap, 0.2 s");
  EXPECT_EQ(t.Field(0, 7), "");   // beyond the row
  EXPECT_EQ(t.Field(0, -1), "");  // an absent column
  fs::remove(path);
}

TEST(CsvTest, ErrorsNameFileLineAndColumn) {
  const fs::path path = WriteFile("bad.csv", "index,x\n0,1.5\n1,abc\n2,3x\n");
  const CsvTable t = ReadCsvTable(path);
  EXPECT_EQ(t.Number(0, 1), 1.5);
  try {
    t.Number(1, 1);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), fmt::format("{}:3: column x is 'abc', expected a number", path.string()));
  }
  EXPECT_THROW(t.Number(2, 1), InputError);  // trailing characters are not a number either
  EXPECT_THROW(t.Number(0, 5), InputError);  // an empty field is not a number
  fs::remove(path);
  EXPECT_THROW(ReadCsvTable(path), InputError);  // cannot open
  const fs::path empty = WriteFile("empty.csv", "");
  EXPECT_THROW(ReadCsvTable(empty), InputError);
  fs::remove(empty);
}

}  // namespace
}  // namespace pgff
