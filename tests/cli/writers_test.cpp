// The CSV and JSON writers and the run folder's never-overwrite / atomic-rename rules.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include "imubench/app/csv.hpp"
#include "imubench/app/errors.hpp"
#include "imubench/app/format.hpp"
#include "imubench/app/json.hpp"
#include "imubench/app/run_folder.hpp"

namespace fs = std::filesystem;

namespace imubench::app {
namespace {

fs::path scratch(const std::string& name) {
  fs::path p = fs::temp_directory_path() / ("imubench_writers_" + std::to_string(::getpid())) / name;
  fs::remove_all(p);
  fs::create_directories(p.parent_path());
  return p;
}

TEST(Format, ShortestRoundTrip) {
  EXPECT_EQ(formatDouble(0.1), "0.1");
  EXPECT_EQ(formatDouble(-2.0), "-2");
  const double third = 1.0 / 3.0;
  double back = 0.0;
  ASSERT_TRUE(parseDouble(formatDouble(third), back));
  EXPECT_EQ(back, third);
  EXPECT_EQ(formatDouble(std::numeric_limits<double>::quiet_NaN()), "nan");
  EXPECT_FALSE(parseDouble("1.5x", back));
  EXPECT_TRUE(parseDouble("+2e3", back));
  EXPECT_EQ(back, 2000.0);
}

TEST(Csv, WritesAndReadsBackExactly) {
  const fs::path path = scratch("a.csv");
  {
    CsvWriter csv(path, {"t", "x", "phase"});
    csv << 0.01 << 1.0 / 7.0 << "pause";
    csv.endRow();
    csv << 0.02 << std::numeric_limits<double>::quiet_NaN() << "rest";
    csv.endRow();
    csv.close();
  }
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "t,x,phase");
  const CsvTable table = readCsv(path);
  ASSERT_EQ(table.rows.size(), 2u);
  const auto x = table.numbers("x");
  EXPECT_EQ(x[0], 1.0 / 7.0);
  EXPECT_TRUE(std::isnan(x[1]));
  EXPECT_EQ(table.texts("phase")[1], "rest");
}

TEST(Csv, RowWithWrongCellCountIsABug) {
  CsvWriter csv(scratch("b.csv"), {"a", "b"});
  csv << 1.0;
  EXPECT_THROW(csv.endRow(), std::logic_error);
}

TEST(Json, NestedObjectsNumbersAndNull) {
  JsonWriter json;
  json.beginObject();
  json.key("name").string("a\"b");
  json.key("x").number(0.1);
  json.key("bad").number(std::numeric_limits<double>::quiet_NaN());
  json.key("inner").beginObject();
  json.key("n").integer(3);
  json.endObject();
  json.key("list").beginArray();
  json.number(1);
  json.number(2);
  json.endArray();
  json.endObject();
  EXPECT_EQ(json.text(),
            "{\n  \"name\": \"a\\\"b\",\n  \"x\": 0.1,\n  \"bad\": null,\n  \"inner\": {\n    \"n\": 3\n  },\n"
            "  \"list\": [\n    1,\n    2\n  ]\n}\n");
}

TEST(RunFolder, CommitRenamesIntoPlace) {
  const fs::path target = scratch("run1");
  {
    RunFolder folder(target, false);
    EXPECT_FALSE(fs::exists(target));
    std::ofstream(folder.dir() / "f.txt") << "x";
    folder.commit();
  }
  EXPECT_TRUE(fs::exists(target / "f.txt"));
  // no temporary left beside it
  int entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(target.parent_path())) {
    if (e.path().filename().string().rfind("run1", 0) == 0) ++entries;
  }
  EXPECT_EQ(entries, 1);
}

TEST(RunFolder, FailedRunLeavesNothing) {
  const fs::path target = scratch("run2");
  fs::path temp;
  {
    RunFolder folder(target, false);
    temp = folder.dir();
    std::ofstream(folder.dir() / "f.txt") << "x";
  }
  EXPECT_FALSE(fs::exists(target));
  EXPECT_FALSE(fs::exists(temp));
}

TEST(RunFolder, ExistingTargetNeedsForceAndIsReplacedOnlyOnCommit) {
  const fs::path target = scratch("run3");
  fs::create_directories(target);
  std::ofstream(target / "old.txt") << "old";
  try {
    RunFolder folder(target, false);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("already exists"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("--force"), std::string::npos);
  }
  {
    RunFolder folder(target, true);
    std::ofstream(folder.dir() / "new.txt") << "new";
    EXPECT_TRUE(fs::exists(target / "old.txt"));  // still the old run until commit
    folder.commit();
  }
  EXPECT_FALSE(fs::exists(target / "old.txt"));
  EXPECT_TRUE(fs::exists(target / "new.txt"));
}

TEST(RunFolder, ParentIsARegularFile) {
  const fs::path file = scratch("plain_file");
  std::ofstream(file) << "x";
  try {
    RunFolder folder(file / "run", false);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot create the parent folder"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(fs::is_regular_file(file));
}

}  // namespace
}  // namespace imubench::app
