// SPDX-License-Identifier: MIT
// Bad input: one clear line naming the file, line and field, exit status 2, and no run
// directory left behind. Interrupted runs keep what they had.

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "support/cli.hpp"

namespace stirdem {
namespace {

const char* good_case = R"(
[run]
duration_s = 1e-4

[[material]]
name = "bead"
density_kg_m3 = 4000

[contact]
normal_stiffness_N_m = 1e7

[[shape]]
kind = "plane"
point_m = [0, 0, 0]
normal = [0, 0, 1]
material = "bead"

[[particle]]
position_m = [0, 0, 0.003]
radius_m = 0.0025
material = "bead"
)";

TEST(BadInput, TheGoodCaseRuns) {
  const auto dir = test::scratch_dir("good");
  std::ofstream(dir / "case.toml") << good_case;
  const auto r =
      test::run_stirdem("run " + (dir / "case.toml").string() + " --out " + (dir / "run").string());
  EXPECT_EQ(r.exit_status, 0) << r.output;
}

TEST(BadInput, EachMistakeGetsOneLineAndStatusTwo) {
  test::expect_run_refused(
      "unknown_key", test::with(good_case, "density_kg_m3", "densty_kg_m3"),
      "case.toml:7:1: material[0].densty_kg_m3: unknown key (did you mean \"density_kg_m3\"?)");
  test::expect_run_refused("unknown_table", test::with(good_case, "[contact]", "[contacts]"),
                           "unknown table \"contacts\" (did you mean \"contact\"?)");
  test::expect_run_refused("wrong_type",
                           test::with(good_case, "radius_m = 0.0025", "radius_m = \"big\""),
                           "particle[0].radius_m: expected a number > 0, got \"big\"");
  test::expect_run_refused("negative_density", test::with(good_case, "4000", "-4000"),
                           "material[0].density_kg_m3: expected a number > 0, got -4000");
  test::expect_run_refused("restitution_range",
                           test::with(good_case, "normal_stiffness_N_m = 1e7", "restitution = 1.5"),
                           "contact.restitution: expected a number in [0, 1], got 1.5");
  test::expect_run_refused("missing_material",
                           test::with(good_case, "radius_m = 0.0025\nmaterial = \"bead\"",
                                      "radius_m = 0.0025\nmaterial = \"glass\""),
                           "particle[0].material: no material named \"glass\"");
  test::expect_run_refused("missing_key", test::with(good_case, "radius_m = 0.0025\n", ""),
                           "missing required key \"radius_m\"");
  test::expect_run_refused(
      "time_step",
      test::with(good_case, "duration_s = 1e-4", "duration_s = 1e-4\ntime_step_s = 1e-5"),
      "run.time_step_s: 1e-05 s gives");
  test::expect_run_refused("inside_wall", test::with(good_case, "[0, 0, 0.003]", "[0, 0, 0.001]"),
                           "particle[0] starts 60 % of its radius inside shape");
  test::expect_run_refused("not_toml", test::with(good_case, "[run]", "[run"), "not valid TOML");
  test::expect_run_refused("shape_keys", test::with(good_case, "normal = [0, 0, 1]\n", ""),
                           "a plane needs normal");
}

TEST(BadInput, TheCaseNamesItsRunDirectory) {
  const auto dir = test::scratch_dir("case_directory");
  std::ofstream(dir / "case.toml")
      << test::with(good_case, "[contact]",
                    "[output]\ndirectory = \"" + (dir / "named").string() + "\"\n\n[contact]");
  const auto r = test::run_stirdem("run " + (dir / "case.toml").string());
  EXPECT_EQ(r.exit_status, 0) << r.output;
  EXPECT_TRUE(std::filesystem::exists(dir / "named" / "summary.json"));
}

TEST(BadInput, MissingCaseFileAndExistingRunDirectory) {
  auto r = test::run_stirdem("run /nonexistent/case.toml");
  EXPECT_EQ(r.exit_status, 2);
  EXPECT_NE(r.output.find("/nonexistent/case.toml: cannot open the case file"), std::string::npos);
  const auto dir = test::scratch_dir("exists");
  std::ofstream(dir / "case.toml") << good_case;
  std::filesystem::create_directories(dir / "run");
  r = test::run_stirdem("run " + (dir / "case.toml").string() + " --out " + (dir / "run").string());
  EXPECT_EQ(r.exit_status, 2);
  EXPECT_NE(r.output.find("the run directory exists"), std::string::npos);
}

TEST(BadInput, AnInterruptedRunKeepsWhatItHad) {
  const auto dir = test::scratch_dir("interrupted");
  std::ofstream(dir / "case.toml")
      << test::with(good_case, "duration_s = 1e-4", "duration_s = 1000");
  const auto out = dir / "run";
  const std::string command = "timeout -s INT 1 " + std::string(STIRDEM_EXECUTABLE) + " run " +
                              (dir / "case.toml").string() + " --out " + out.string() +
                              " > /dev/null 2>&1";
  EXPECT_NE(std::system(command.c_str()), 0);
  ASSERT_TRUE(std::filesystem::exists(out / "summary.json"));
  const auto summary = nlohmann::json::parse(test::read_text(out / "summary.json"));
  EXPECT_FALSE(summary["complete"].get<bool>());
  EXPECT_GT(summary["steps"].get<long>(), 0);
  EXPECT_GT(test::read_csv(out / "energy.csv").size(), 1u);
}

}  // namespace
}  // namespace stirdem
