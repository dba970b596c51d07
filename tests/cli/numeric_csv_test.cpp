// The strict reader of user CSV streams: what it accepts, and that every kind of bad input is
// refused with the file, the line and the column in the message.

#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "imubench/app/errors.hpp"
#include "imubench/app/numeric_csv.hpp"
#include "test_support.hpp"

namespace imubench::app {
namespace {

test::fs::path writeFile(const std::string& text) {
  const test::fs::path path = test::scratchDir() / "stream.csv";
  std::ofstream(path) << text;
  return path;
}

/// The message of the InputError that reading `text` throws (empty if none is thrown).
std::string refusal(const std::string& text, const std::vector<std::string>& columns) {
  try {
    readNumericColumns(writeFile(text), columns);
  } catch (const InputError& e) {
    return e.what();
  }
  return {};
}

TEST(NumericCsv, ReadsTheRequestedColumnsInTheirOrderAndSkipsEmptyLines) {
  const NumericColumns c = readNumericColumns(writeFile("t,a,b\n0,1,2\n\n0.5,3,-4e-1\n"), {"b", "a"});
  EXPECT_EQ(c.t_s, (std::vector<double>{0.0, 0.5}));
  ASSERT_EQ(c.values.size(), 2u);
  EXPECT_EQ(c.values[0], (std::vector<double>{2.0, -0.4}));
  EXPECT_EQ(c.values[1], (std::vector<double>{1.0, 3.0}));
  EXPECT_EQ(c.line_of, (std::vector<std::size_t>{2, 4}));
}

TEST(NumericCsv, EachProblemNamesItsLineAndColumn) {
  const std::vector<std::string> a{"a"};
  EXPECT_NE(refusal("t,a\n0,1\n0.1,nan\n", a).find("stream.csv:3: column 'a' = 'nan': expected a finite number"),
            std::string::npos);
  EXPECT_NE(refusal("t,a\n0,1\n0.1,x\n", a).find(":3: column 'a' = 'x'"), std::string::npos);
  EXPECT_NE(refusal("t,a\n0,1\n0,2\n", a).find(":3: t = 0 s is not after the previous t = 0 s"), std::string::npos);
  EXPECT_NE(refusal("t,a\n0,1\n0.1\n", a).find(":3: 1 cells, the header has 2"), std::string::npos);
  EXPECT_NE(refusal("t,b\n0,1\n", a).find(":1: no column 'a' in the header"), std::string::npos);
  EXPECT_NE(refusal("", a).find(":1: empty file"), std::string::npos);
}

TEST(NumericCsv, AMissingFileIsAnInputError) {
  EXPECT_THROW(readNumericColumns(test::scratchDir() / "absent.csv", {"a"}), InputError);
}

TEST(NumericCsv, SplitKeepsATrailingEmptyCell) {
  EXPECT_EQ(splitCells("1,,2,", ','), (std::vector<std::string>{"1", "", "2", ""}));
}

}  // namespace
}  // namespace imubench::app
