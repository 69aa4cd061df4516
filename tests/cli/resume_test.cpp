// SPDX-License-Identifier: MIT
// Checkpoints and `stirdem run --resume`: a run killed with SIGKILL, or stopped by SIGINT, and
// resumed ends bitwise equal to a run that was never stopped (power.csv, spectra, the fields,
// the wear files, the frames, every number of the summary but the wall times; on 2 threads and
// wet in resume_threads_test.cpp); a checkpoint that is truncated, corrupt or of another
// version is refused in one line with nothing overwritten; a new run does not remove a killed
// run's checkpoint.

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "support/resume.hpp"

namespace stirdem {
namespace {

namespace fs = std::filesystem;
using test::expect_killed_and_resumed_as_whole;
using test::expect_same_results;
using test::resumable_case;
using test::staging_of;
using test::start_stirdem;
using test::stop_in_sampling;

// (On two threads: resume_threads_test.cpp.)
TEST(Resume, AKilledRunResumedEndsAsOneNeverStopped) {
  expect_killed_and_resumed_as_whole(test::scratch_dir("resume-1"), resumable_case(), 1);
}

// Killed in a spin-up that ends on the settled power, whose recorders run from its start for a
// window that may begin inside it (and keep their states where it may): the same.
TEST(Resume, AKilledRunWhoseWindowMayBeginInTheSpinUpEndsAsOneNeverStopped) {
  std::string text = test::with(resumable_case(), "spin_up_revolutions = 1",
                                "min_spin_up_revolutions = 0.5\nmax_spin_up_revolutions = 4");
  text = test::with(text, "sampling_revolutions = 2",
                    "target_sem_rel = 0.1\nmax_sampling_revolutions = 4");
  // (Frames from the spin-up on: the kill waits for the first.)
  text = test::with(text, "frame_interval_s = 0.05",
                    "frame_interval_s = 0.05\nframe_stages = [\"spin_up\", \"sampling\"]");
  const fs::path dir = test::scratch_dir("resume-window");
  expect_killed_and_resumed_as_whole(dir, text, 1);
  const auto s = nlohmann::json::parse(test::read_text(dir / "run" / "summary.json"));
  EXPECT_EQ(s["spin_up_ended_by"], "settled power (MSER-5)");
  EXPECT_GT(s["sampling_window_in_spin_up_s"].get<double>(), 0.0);
}

TEST(Resume, AnInterruptedRunKeepsWhatItHadAndGoesOn) {
  const fs::path dir = test::scratch_dir("resume-sigint");
  std::ofstream(dir / "case.toml") << resumable_case();
  ASSERT_EQ(test::run_stirdem("run case.toml --out whole", dir).exit_status, 0);
  const pid_t stopped = start_stirdem(dir, {"run", "case.toml", "--out", "run"});
  EXPECT_EQ(stop_in_sampling(dir, stopped, SIGINT), 130);
  // Committed, incomplete, with its checkpoint.
  const auto partial = nlohmann::json::parse(test::read_text(dir / "run" / "summary.json"));
  EXPECT_FALSE(partial["complete"].get<bool>());
  EXPECT_EQ(partial["stopped_by"], "signal");
  ASSERT_TRUE(fs::exists(dir / "run" / "checkpoint.bin"));
  const test::CommandResult resumed = test::run_stirdem("run --resume run", dir);
  ASSERT_EQ(resumed.exit_status, 0) << resumed.output;
  expect_same_results(dir / "whole", dir / "run");
  // A finished run has nothing to resume.
  const test::CommandResult done = test::run_stirdem("run --resume run", dir);
  EXPECT_EQ(done.exit_status, 2);
  EXPECT_NE(done.output.find("complete"), std::string::npos) << done.output;
}

TEST(Resume, AFinishedRunSampledFurtherEndsAsALongerRun) {
  // 2 revolutions sampled, then 0.4 s (2 more) with --extend-s, against 4 at once.
  const fs::path dir = test::scratch_dir("extend");
  // (At 20 steps per contact 2 + 2 revolutions come to the steps of 4: the sum of two windows'
  // rounded steps need not be the rounded steps of their sum.)
  const std::string text = test::with(resumable_case(), "[run]", "[run]\nsteps_per_contact = 20");
  std::ofstream(dir / "short.toml") << text;
  std::ofstream(dir / "long.toml")
      << test::with(text, "sampling_revolutions = 2", "sampling_revolutions = 4");
  ASSERT_EQ(test::run_stirdem("run long.toml --out long", dir).exit_status, 0);
  ASSERT_EQ(test::run_stirdem("run short.toml --out run", dir).exit_status, 0);
  const test::CommandResult extended = test::run_stirdem("run --extend-s 0.4 run", dir);
  ASSERT_EQ(extended.exit_status, 0) << extended.output;
  expect_same_results(dir / "long", dir / "run", {"sampling_ended_by", "case"});
  const auto s = nlohmann::json::parse(test::read_text(dir / "run" / "summary.json"));
  EXPECT_EQ(s["sampling_ended_by"], "extended by 0.4 s");
  // A run that did not finish cannot be extended.
  const pid_t stopped = start_stirdem(dir, {"run", "short.toml", "--out", "cut"});
  ASSERT_EQ(stop_in_sampling(dir, stopped, SIGINT, "cut"), 130);
  const test::CommandResult refused = test::run_stirdem("run --extend-s 0.4 cut", dir);
  EXPECT_EQ(refused.exit_status, 2);
  EXPECT_NE(refused.output.find("did not finish"), std::string::npos) << refused.output;
}

TEST(Resume, ACaseStartsFromAnotherRunsBed) {
  const fs::path dir = test::scratch_dir("from");
  const std::string text = resumable_case();
  std::ofstream(dir / "base.toml") << text;
  ASSERT_EQ(test::run_stirdem("run base.toml --out base", dir).exit_status, 0);
  ASSERT_TRUE(fs::exists(dir / "base" / "settled.checkpoint"));
  // Another friction from the settled bed: no fill, no settling; the soft stages go on.
  std::ofstream(dir / "slippery.toml")
      << test::with(text, "sliding_friction = 0.4", "sliding_friction = 0.2");
  const test::CommandResult settled =
      test::run_stirdem("run slippery.toml --out slippery --from base --stage settled", dir);
  ASSERT_EQ(settled.exit_status, 0) << settled.output;
  auto s = nlohmann::json::parse(test::read_text(dir / "slippery" / "summary.json"));
  EXPECT_NE(s["started_from"].get<std::string>().find("settled.checkpoint"), std::string::npos);
  EXPECT_EQ(s["stages"][0]["name"], "soft spin-up");
  EXPECT_TRUE(s["settled"].get<bool>());
  EXPECT_EQ(s["particles"], 400);
  // Another speed from the stirred bed: straight to the spin-up.
  std::ofstream(dir / "slow.toml") << test::with(text, "speed_rpm = 300", "speed_rpm = 200");
  const test::CommandResult stirred =
      test::run_stirdem("run slow.toml --out slow --from base", dir);
  ASSERT_EQ(stirred.exit_status, 0) << stirred.output;
  s = nlohmann::json::parse(test::read_text(dir / "slow" / "summary.json"));
  EXPECT_EQ(s["stages"][0]["name"], "spin-up");
  EXPECT_EQ(s["stages"].size(), 2u);
  EXPECT_GT(s["power_mean_W"].get<double>(), 0.0);
  // What may not change: the charge, the geometry.
  std::ofstream(dir / "fewer.toml") << test::with(text, "count = 400", "count = 300");
  const test::CommandResult fewer =
      test::run_stirdem("run fewer.toml --out fewer --from base", dir);
  EXPECT_EQ(fewer.exit_status, 2);
  EXPECT_NE(fewer.output.find("another charge"), std::string::npos) << fewer.output;
  std::ofstream(dir / "wider.toml") << test::with(text, "diameter_m = 0.060", "diameter_m = 0.070");
  const test::CommandResult wider =
      test::run_stirdem("run wider.toml --out wider --from base", dir);
  EXPECT_EQ(wider.exit_status, 2);
  EXPECT_NE(wider.output.find("another geometry"), std::string::npos) << wider.output;
  EXPECT_FALSE(fs::exists(dir / "fewer"));
  EXPECT_FALSE(fs::exists(dir / "wider"));
}

TEST(Resume, ABadCheckpointIsRefusedAndNothingIsOverwritten) {
  const fs::path dir = test::scratch_dir("resume-bad");
  std::ofstream(dir / "case.toml") << resumable_case();
  const pid_t stopped = start_stirdem(dir, {"run", "case.toml", "--out", "run"});
  ASSERT_EQ(stop_in_sampling(dir, stopped, SIGINT), 130);
  const fs::path checkpoint = dir / "run" / "checkpoint.bin";
  const std::string good = test::read_text(checkpoint);
  const std::string summary = test::read_text(dir / "run" / "summary.json");
  auto refused = [&](const std::string& bytes, const std::string& says) {
    std::ofstream(checkpoint, std::ios::binary) << bytes;
    const test::CommandResult r = test::run_stirdem("run --resume run", dir);
    EXPECT_EQ(r.exit_status, 2) << says;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
    EXPECT_NE(r.output.find(says), std::string::npos) << r.output;
    EXPECT_EQ(test::read_text(checkpoint), bytes);
    EXPECT_EQ(test::read_text(dir / "run" / "summary.json"), summary);
  };
  refused(good.substr(0, good.size() / 2), "truncated");
  std::string corrupt = good;
  corrupt[corrupt.size() / 2] ^= 0x10;
  refused(corrupt, "corrupt");
  std::string other_version = good;
  const std::size_t v = other_version.find(STIRDEM_VERSION_TEXT);
  ASSERT_NE(v, std::string::npos);
  other_version[v] = '9';
  refused(other_version, "a checkpoint of stirdem 9");
  refused("not a checkpoint at all", "not a stirdem checkpoint");
  refused(good.substr(0, 10), "truncated");
  std::ofstream(checkpoint, std::ios::binary) << good;
  EXPECT_EQ(test::run_stirdem("run --resume run", dir).exit_status, 0);
  // No run to resume.
  const test::CommandResult none = test::run_stirdem("run --resume nothing", dir);
  EXPECT_EQ(none.exit_status, 2);
  EXPECT_NE(none.output.find("nothing: no checkpoint to resume from"), std::string::npos)
      << none.output;
}

}  // namespace
}  // namespace stirdem
