// SPDX-License-Identifier: MIT
// Bad input: one clear line naming the file, line and field, exit status 2, and no run
// directory left behind. Interrupted runs keep what they had.

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>

#include "stirdem/output/run_directory.hpp"
#include "support/cli.hpp"

namespace stirdem {
namespace {

const std::string good_case = test::good_scene_case;

TEST(BadInput, TheGoodCaseRuns) {
  const auto dir = test::scratch_dir("good");
  std::ofstream(dir / "case.toml") << good_case;
  const auto r =
      test::run_stirdem("run " + (dir / "case.toml").string() + " --out " + (dir / "run").string());
  EXPECT_EQ(r.exit_status, 0) << r.output;
}

TEST(BadInput, ABlownUpRunStopsWithItsParticleNamed) {
  // Gravity of 1e300 m/s2 sends the bead's velocity past the largest double in one step.
  const auto dir = test::scratch_dir("blow_up");
  std::ofstream(dir / "case.toml") << test::with(
      good_case, "duration_s = 1e-4", "duration_s = 1e-4\ngravity_m_s2 = [0, 0, -1e300]");
  const auto r =
      test::run_stirdem("run " + (dir / "case.toml").string() + " --out " + (dir / "run").string());
  EXPECT_EQ(r.exit_status, 3) << r.output;
  EXPECT_NE(r.output.find("stirdem: watchdog: blew up at step 1, t = "), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("particle 0 (bead) has a non-finite "), std::string::npos);
  const auto summary = nlohmann::json::parse(test::read_text(dir / "run" / "summary.json"));
  EXPECT_FALSE(summary["complete"].get<bool>());
  EXPECT_EQ(summary["stopped_by"].get<std::string>().rfind("watchdog: blew up at step 1", 0), 0u);
}

TEST(BadInput, ABeadTooFastForTheTimeStepStopsTheRun) {
  // Fired at 1e8 m/s, the bead would cross 40 km of the plane's side in a step.
  const auto dir = test::scratch_dir("too_fast");
  std::ofstream(dir / "case.toml")
      << test::with(test::with(good_case, "duration_s = 1e-4", "duration_s = 1e-2"),
                    "radius_m = 0.0025\nmaterial = \"bead\"",
                    "radius_m = 0.0025\nmaterial = \"bead\"\nvelocity_m_s = [1e8, 0, 0]");
  const auto r =
      test::run_stirdem("run " + (dir / "case.toml").string() + " --out " + (dir / "run").string());
  EXPECT_EQ(r.exit_status, 3) << r.output;
  EXPECT_NE(r.output.find("particle 0 (bead) moves "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("of its radius in a step (1e+08 m/s"), std::string::npos) << r.output;
}

TEST(BadInput, AParticleLeavingTheScenesBoundsStopsTheRun) {
  // At 1 m/s along the floor, the bead leaves a box 1 cm either side of the start in 10 ms.
  const auto dir = test::scratch_dir("out_of_bounds");
  std::ofstream(dir / "case.toml")
      << test::with(test::with(good_case, "duration_s = 1e-4",
                               "duration_s = 0.05\nbounds_min_m = [-0.01, -0.01, -0.01]\n"
                               "bounds_max_m = [0.01, 0.01, 0.02]"),
                    "radius_m = 0.0025\nmaterial = \"bead\"",
                    "radius_m = 0.0025\nmaterial = \"bead\"\nvelocity_m_s = [1, 0, 0]");
  const auto r =
      test::run_stirdem("run " + (dir / "case.toml").string() + " --out " + (dir / "run").string());
  EXPECT_EQ(r.exit_status, 3) << r.output;
  EXPECT_NE(r.output.find("particle 0 (bead) left the bounds (run.bounds_min_m, bounds_max_m), at "
                          "(0.01"),
            std::string::npos)
      << r.output;
  const auto summary = nlohmann::json::parse(test::read_text(dir / "run" / "summary.json"));
  EXPECT_FALSE(summary["complete"].get<bool>());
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

namespace stirdem {
namespace {

// One line, exit status 2, and every file where it was.
void expect_refused(const test::CommandResult& r, const std::string& message) {
  EXPECT_EQ(r.exit_status, 2) << r.output;
  EXPECT_NE(r.output.find(message), std::string::npos) << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
}

TEST(RunDirectorySafety, OverwriteReplacesOnlyARunDirectory) {
  const auto dir = test::scratch_dir("overwrite");
  std::filesystem::copy_file(test::example("02_restitution_on_plane"), dir / "case.toml");
  // Not the current directory (which holds the case), nor one above it.
  expect_refused(test::run_stirdem("run case.toml --out . --overwrite", dir), "current directory");
  expect_refused(test::run_stirdem("run case.toml --out .. --overwrite", dir / "."),
                 "current directory");
  EXPECT_TRUE(std::filesystem::exists(dir / "case.toml"));
  // Not a directory of other files, nor a file.
  std::filesystem::create_directories(dir / "mine");
  std::ofstream(dir / "mine" / "notes.txt") << "keep me";
  expect_refused(test::run_stirdem("run case.toml --out mine --overwrite", dir),
                 "mine: not a stirdem run directory");
  std::ofstream(dir / "a_file") << "keep me too";
  expect_refused(test::run_stirdem("run case.toml --out a_file --overwrite", dir),
                 "a_file: not a stirdem run directory");
  EXPECT_EQ(test::read_text(dir / "mine" / "notes.txt"), "keep me");
  EXPECT_EQ(test::read_text(dir / "a_file"), "keep me too");
  // Not a run directory that holds the case file.
  ASSERT_EQ(test::run_stirdem("run case.toml --out held", dir).exit_status, 0);
  std::filesystem::copy_file(dir / "case.toml", dir / "held" / "case.toml");
  expect_refused(test::run_stirdem("run held/case.toml --out held --overwrite", dir),
                 "held: holds held/case.toml");
  // A run directory of an earlier stirdem (no marker, its case.resolved.toml and summary.json)
  // is one too.
  std::filesystem::create_directories(dir / "older");
  std::ofstream(dir / "older" / "case.resolved.toml") << "# a resolved case\n";
  std::ofstream(dir / "older" / "summary.json") << "{}\n";
  ASSERT_EQ(test::run_stirdem("run case.toml --out older --overwrite", dir).exit_status, 0);
  EXPECT_TRUE(std::filesystem::exists(dir / "older" / RunDirectory::kMarker));
  // An earlier run directory is replaced, whole, and nothing else is left beside it.
  ASSERT_EQ(test::run_stirdem("run case.toml --out run", dir).exit_status, 0);
  std::ofstream(dir / "run" / "stale.txt") << "from before";
  ASSERT_EQ(test::run_stirdem("run case.toml --out run/ --overwrite", dir).exit_status, 0);
  EXPECT_TRUE(std::filesystem::exists(dir / "run" / "summary.json"));
  EXPECT_TRUE(std::filesystem::exists(dir / "run" / RunDirectory::kMarker));
  EXPECT_FALSE(std::filesystem::exists(dir / "run" / "stale.txt"));
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    EXPECT_NE(entry.path().filename().string()[0], '.') << entry.path();
}

TEST(RunDirectorySafety, AFailedRunLeavesNoFoldersItMade) {
  const auto dir = test::scratch_dir("no_leftovers");
  std::ofstream(dir / "case.toml") << test::with(good_case, "[0, 0, 0.003]", "[0, 0, 0.001]");
  expect_refused(test::run_stirdem("run case.toml --out runs/deep/run", dir), "inside shape");
  EXPECT_FALSE(std::filesystem::exists(dir / "runs"));
  std::filesystem::create_directories(dir / "mine");  // (a folder of the user's stays)
  expect_refused(test::run_stirdem("run case.toml --out mine/run", dir), "inside shape");
  EXPECT_TRUE(std::filesystem::exists(dir / "mine"));
  // A directory where a file is expected.
  expect_refused(test::run_stirdem("run " + dir.string()),
                 dir.string() + ": a directory, expected the case file (a file)");
  expect_refused(test::run_stirdem("lab wear " + dir.string()), ": a directory, expected the");
}

TEST(RunDirectorySafety, ALockRefusesASecondRunAndStaleStagingGoes) {
  const auto dir = test::scratch_dir("lock");
  std::filesystem::copy_file(test::example("02_restitution_on_plane"), dir / "case.toml");
  // A lock held by a live process (this test's): refused, naming it.
  std::ofstream(dir / ".run.lock") << getpid() << "\n";
  expect_refused(test::run_stirdem("run case.toml --out run", dir),
                 "run: another run (process " + std::to_string(getpid()) + ")");
  EXPECT_FALSE(std::filesystem::exists(dir / "run"));
  // A lock of a dead process and its staging folder (a run killed with SIGKILL) are cleared.
  const pid_t dead = fork();
  if (dead == 0) _exit(0);
  waitpid(dead, nullptr, 0);
  std::ofstream(dir / ".run.lock") << dead << "\n";
  std::filesystem::create_directories(dir / (".run.partial-" + std::to_string(dead)));
  ASSERT_EQ(test::run_stirdem("run case.toml --out run", dir).exit_status, 0);
  EXPECT_TRUE(std::filesystem::exists(dir / "run" / "summary.json"));
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    EXPECT_NE(entry.path().filename().string()[0], '.') << entry.path();
}

}  // namespace
}  // namespace stirdem
