#include "pgff/common/csv.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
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
    EXPECT_EQ(std::string(e.what()),
              fmt::format("{}:3: column x is 'abc', expected a number", path.string()));
  }
  EXPECT_THROW(t.Number(2, 1), InputError);  // trailing characters are not a number either
  EXPECT_THROW(t.Number(0, 5), InputError);  // an empty field is not a number
  fs::remove(path);
  EXPECT_THROW(ReadCsvTable(path), InputError);  // cannot open
  const fs::path empty = WriteFile("empty.csv", "");
  EXPECT_THROW(ReadCsvTable(empty), InputError);
  fs::remove(empty);
}

// Returns the InputError message of f, or "" when it throws nothing.
template <class F>
std::string ErrorOf(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(CsvReaderTest, StreamsTypedRowsWithLineNumbers) {
  const fs::path path = WriteFile("stream.csv", "stamp_ns,x,index\r\n100,-1.25e-3,7\r\n\n200,+2,0\n");
  CsvReader csv(path, {"stamp_ns", "x", "index"});
  ASSERT_TRUE(csv.NextRow());
  EXPECT_EQ(csv.line(), 2u);
  EXPECT_EQ(csv.Int64(0), 100);
  EXPECT_EQ(csv.Double(1), -1.25e-3);
  EXPECT_EQ(csv.Index(2), 7u);
  ASSERT_TRUE(csv.NextRow());
  EXPECT_EQ(csv.line(), 4u);  // the empty line 3 is skipped
  EXPECT_EQ(csv.Int64(0), 200);
  EXPECT_EQ(csv.Double(1), 2.0);
  EXPECT_FALSE(csv.NextRow());
  fs::remove(path);
}

TEST(CsvReaderTest, ErrorsNameFileLineColumnAndWhatWasExpected) {
  const fs::path path = WriteFile("strict.csv", "t,v\n1,abc\n-2,1\n1.5,2\n3,inf\n4\n");
  CsvReader csv(path, {"t", "v"});
  ASSERT_TRUE(csv.NextRow());
  EXPECT_EQ(ErrorOf([&] { csv.Double(1); }),
            fmt::format("{}:2: column 'v': expected a finite number, found 'abc'", path.string()));
  ASSERT_TRUE(csv.NextRow());
  EXPECT_EQ(csv.Int64(0), -2);
  EXPECT_EQ(ErrorOf([&] { csv.Index(0); }),
            fmt::format("{}:3: column 't': expected a non-negative integer, found '-2'", path.string()));
  ASSERT_TRUE(csv.NextRow());
  EXPECT_EQ(ErrorOf([&] { csv.Int64(0); }),
            fmt::format("{}:4: column 't': expected an integer, found '1.5'", path.string()));
  ASSERT_TRUE(csv.NextRow());
  EXPECT_NE(ErrorOf([&] { csv.Double(1); }), "");  // infinity is not a finite number
  EXPECT_EQ(ErrorOf([&] { csv.NextRow(); }),
            fmt::format("{}:6: expected 2 comma-separated fields (t,v), found 1", path.string()));
  fs::remove(path);
}

TEST(CsvReaderTest, HeaderMustMatchUnlessThereIsNone) {
  const fs::path path = WriteFile("header.csv", "a,c\n1,nan\n");
  EXPECT_EQ(ErrorOf([&] {
              CsvReader reader(path, {"a", "b"});
            }),
            fmt::format("{}:1: expected the header 'a,b', found 'a,c'", path.string()));
  CsvReader none(path, {"a", "b"}, CsvHeader::kNone);
  ASSERT_TRUE(none.NextRow());  // the header line is data here
  EXPECT_EQ(none.line(), 1u);
  ASSERT_TRUE(none.NextRow());
  EXPECT_TRUE(std::isnan(none.DoubleOrNan(1)));
  EXPECT_NE(ErrorOf([&] { none.Double(1); }), "");
  fs::remove(path);
  EXPECT_EQ(ErrorOf([&] { CsvReader reader(path, {"a"}); }), fmt::format("{}: cannot open", path.string()));
  const fs::path empty = WriteFile("empty_stream.csv", "");
  EXPECT_EQ(ErrorOf([&] { CsvReader reader(empty, {"a"}); }),
            fmt::format("{}:1: empty file, expected a header", empty.string()));
  fs::remove(empty);
}

}  // namespace
}  // namespace pgff
