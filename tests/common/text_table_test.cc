#include "pgff/common/text_table.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>

#include "pgff/common/error.h"

namespace pgff {
namespace {

namespace fs = std::filesystem;

fs::path WriteFile(const std::string& name, const std::string& text) {
  const fs::path path =
      fs::temp_directory_path() / fmt::format("pgff_text_table_test_{}_{}", ::getpid(), name);
  std::ofstream(path) << text;
  return path;
}

template <class F>
std::string ErrorOf(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(TextTableTest, SkipsBlankAndCommentLinesAndCountsThem) {
  const fs::path path = WriteFile("ok.txt", "# t x\n\n1.5\t+2e-3  -7\r\n   \n  # indented comment\n3 4 5\n");
  TextTable table(path, 3, "t x y");
  ASSERT_TRUE(table.Next());
  EXPECT_EQ(table.line(), 3u);
  EXPECT_EQ(table.Line(), "1.5\t+2e-3  -7");  // without the '\r'
  ASSERT_EQ(table.Size(), 3u);
  EXPECT_EQ(table.Field(1), "+2e-3");
  EXPECT_EQ(table.Number(0), 1.5);
  EXPECT_EQ(table.Number(1), 2e-3);
  EXPECT_EQ(table.Number(2), -7.0);
  ASSERT_TRUE(table.Next());
  EXPECT_EQ(table.line(), 6u);
  EXPECT_EQ(table.Number(2), 5.0);
  EXPECT_FALSE(table.Next());
  EXPECT_EQ(table.SkippedLines(), 4u);  // lines 1, 2, 4 and 5
  fs::remove(path);
}

TEST(TextTableTest, ErrorsNameFileLineAndWhatWasExpected) {
  const fs::path path = WriteFile("bad.txt", "1 x 3\n1 2\n");
  TextTable with_layout(path, 3, "t x y");
  ASSERT_TRUE(with_layout.Next());
  EXPECT_EQ(ErrorOf([&] { with_layout.Number(1); }),
            fmt::format("{}:1: field 2 of 't x y': expected a finite number, found 'x'", path.string()));
  EXPECT_EQ(ErrorOf([&] { with_layout.Next(); }),
            fmt::format("{}:2: expected 3 fields (t x y), found 2", path.string()));

  TextTable by_position(path);  // no layout: fields are named by position, any count is accepted
  ASSERT_TRUE(by_position.Next());
  EXPECT_EQ(ErrorOf([&] { by_position.Number(1); }),
            fmt::format("{}:1: expected a number in the 2nd field, found 'x'", path.string()));
  ASSERT_TRUE(by_position.Next());
  EXPECT_EQ(by_position.Size(), 2u);
  EXPECT_EQ(ErrorOf([&] { by_position.Fail("expected more"); }),
            fmt::format("{}:2: expected more", path.string()));
  fs::remove(path);
}

TEST(TextTableTest, RefusesMissingFilesAndFoldersByName) {
  const fs::path absent = fs::temp_directory_path() / "pgff_text_table_test_absent.txt";
  EXPECT_EQ(ErrorOf([&] { TextTable t(absent, 7, "t wx wy wz ax ay az"); }),
            fmt::format("{}: cannot open (expected t wx wy wz ax ay az)", absent.string()));
  EXPECT_EQ(ErrorOf([&] { TextTable t(absent); }),
            fmt::format("{}: cannot open the file for reading", absent.string()));
  const fs::path folder = fs::temp_directory_path();
  EXPECT_EQ(ErrorOf([&] { TextTable t(folder); }),
            fmt::format("{}: expected a file, found a folder", folder.string()));
}

TEST(TextTableTest, ParseDoubleAcceptsFiniteNumbersOnly) {
  EXPECT_EQ(ParseDouble("+1.25"), 1.25);
  EXPECT_EQ(ParseDouble("-3e2"), -300.0);
  EXPECT_EQ(ParseDouble("7.215377e+02"), 721.5377);
  EXPECT_FALSE(ParseDouble(""));
  EXPECT_FALSE(ParseDouble("1.5x"));
  EXPECT_FALSE(ParseDouble("nan"));
  EXPECT_FALSE(ParseDouble("inf"));
  EXPECT_FALSE(ParseDouble("1e999"));
  EXPECT_EQ(Ordinal(1), "1st");
  EXPECT_EQ(Ordinal(2), "2nd");
  EXPECT_EQ(Ordinal(3), "3rd");
  EXPECT_EQ(Ordinal(12), "12th");
  EXPECT_EQ(Ordinal(23), "23rd");
}

}  // namespace
}  // namespace pgff
