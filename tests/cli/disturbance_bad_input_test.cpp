// Bad `disturbances:` input through the CLI: exit code 2 before anything runs, with the file, line,
// key path and the valid set or rule; and a dipole the module runs into fails the run naming it.

#include <gtest/gtest.h>

#include "test_support.hpp"

namespace imubench::app::test {
namespace {

class DisturbanceBadInput : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = scratchDir(); }

  CliResult run(const std::string& disturbances) {
    text_ = kShortScenario + disturbances;
    file_ = (dir_ / "s.yaml").string();
    writeFile(dir_ / "s.yaml", text_);
    return cli({"run", file_, "--out", (dir_ / "out").string(), "--no-plots"});
  }

  std::string expectBadInput(const std::string& disturbances) {
    const CliResult r = run(disturbances);
    EXPECT_EQ(r.code, kExitBadInput) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;  // nothing ran
    EXPECT_FALSE(fs::exists(dir_ / "out"));
    return r.err;
  }

  std::string at(const std::string& needle) { return file_ + ":" + std::to_string(lineOf(text_, needle)) + ":"; }

  fs::path dir_;
  std::string text_, file_;
};

TEST_F(DisturbanceBadInput, UnknownTypeListsTheValidOnes) {
  const std::string err = expectBadInput("disturbances:\n  - {type: magnet, start_s: 1, end_s: 2}\n");
  EXPECT_NE(err.find(at("type: magnet") + "12: disturbances[0].type = magnet: must be one of: dipole, offset, "
                                          "magnitude, inclination, horizontal_rotation"),
            std::string::npos)
      << err;
}

TEST_F(DisturbanceBadInput, MissingTypeAndUnknownKey) {
  const std::string err =
      expectBadInput("disturbances:\n  - {start_s: 1, end_s: 2}\n  - {type: offset, start_s: 1, end_s: 2, field: 3}\n");
  EXPECT_NE(err.find("disturbances[0].type: missing (one of: dipole, offset"), std::string::npos) << err;
  EXPECT_NE(err.find(at("field: 3") + "42: disturbances[1].field: unknown key (valid keys: end_s, field_uT, ramp_s, "
                                      "start_s, type)"),
            std::string::npos)
      << err;
}

TEST_F(DisturbanceBadInput, EndNotAfterStartAndTooLongARamp) {
  const std::string err = expectBadInput(
      "disturbances:\n  - {type: magnitude, start_s: 8, end_s: 8}\n"
      "  - {type: offset, start_s: 8, end_s: 10, ramp_s: 1.5}\n");
  EXPECT_NE(err.find("disturbances[0].end_s = 8: must be > start_s = 8"), std::string::npos) << err;
  EXPECT_NE(err.find("disturbances[1].ramp_s = 1.5: must be <= (end_s - start_s) / 2 = 1"), std::string::npos) << err;
}

TEST_F(DisturbanceBadInput, OutOfRangeValuesNameTheRange) {
  const std::string err = expectBadInput(
      "disturbances:\n  - {type: magnitude, start_s: 8, end_s: 9, scale: 0}\n"
      "  - {type: inclination, start_s: 8, end_s: 9, delta_deg: 35}\n  - {type: offset, start_s: -1, end_s: 9}\n");
  EXPECT_NE(err.find(at("scale: 0") + "52: disturbances[0].scale = 0: must be (0, 10]"), std::string::npos)
      << err;
  EXPECT_NE(err.find(at("start_s: -1") + "29: disturbances[2].start_s = -1: must be >= 0 (s)"), std::string::npos)
      << err;
  // the cross-field rule runs only on a well-formed list
  EXPECT_EQ(err.find("delta_deg = 35"), std::string::npos) << err;
  const std::string steep = expectBadInput("disturbances:\n  - {type: inclination, start_s: 8, end_s: 9, delta_deg: 35}\n");
  EXPECT_NE(steep.find("disturbances[0].delta_deg = 35: environment.inclination_deg + delta_deg = 94: must stay in "
                       "[-90, 90]"),
            std::string::npos)
      << steep;
}

TEST_F(DisturbanceBadInput, NotAListOfMaps) {
  EXPECT_NE(expectBadInput("disturbances: {type: offset}\n").find("disturbances = {type: offset}: expected a non-empty "
                                                                  "list of {type: ..., ...}"),
            std::string::npos);
  EXPECT_NE(expectBadInput("disturbances: [offset]\n").find("disturbances[0] = offset: expected a map"),
            std::string::npos);
}

TEST_F(DisturbanceBadInput, ADipoleInsideTheModulesPathFailsTheRunNamingIt) {
  const CliResult r =
      run("disturbances:\n  - {type: dipole, start_s: 8, end_s: 9, position_m: [0, 0, 0.76], moment_Am2: [0, 0, 1]}\n");
  EXPECT_EQ(r.code, kExitRunFailed) << r.err;
  EXPECT_NE(r.err.find("disturbances[0] (dipole): the module is"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

}  // namespace
}  // namespace imubench::app::test
