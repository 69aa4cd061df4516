// SPDX-License-Identifier: MIT
#pragma once

// What the resume tests share: the small mill made resumable, a stirdem started in the
// background and stopped in its sampling, and two run directories compared file by file.

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "support/cli.hpp"

namespace stirdem::test {

namespace fs = std::filesystem;

// The small mill, shorter, with the fields, the wear sums and frames recorded, and a
// checkpoint every 60 ms of wall time (no figures: they are not results to resume).
inline std::string resumable_case() {
  std::string text = read_text(example("08_small_pin_mill"));
  text = with(text, "spin_up_revolutions = 2", "spin_up_revolutions = 1");
  text = with(text, "sampling_revolutions = 4", "sampling_revolutions = 2");
  return text +
         "\n[output]\nfigures = false\ncheckpoint_interval_min = 0.001\nframe_interval_s = "
         "0.05\n\n[fields]\n"
         "record = true\n\n[wear]\nrecord = true\n";
}

// Starts stirdem in the background; returns its process id.
inline pid_t start_stirdem(const fs::path& dir, const std::vector<std::string>& args) {
  const pid_t pid = fork();
  if (pid == 0) {
    if (chdir(dir.c_str()) != 0) _exit(127);
    std::freopen("/dev/null", "w", stdout);
    std::freopen("/dev/null", "w", stderr);
    std::vector<char*> argv{const_cast<char*>(STIRDEM_EXECUTABLE)};
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(STIRDEM_EXECUTABLE, argv.data());
    _exit(127);
  }
  return pid;
}

// The run's staging folder while it lives.
inline fs::path staging_of(const fs::path& dir, pid_t pid, const std::string& name = "run") {
  return dir / ("." + name + ".partial-" + std::to_string(pid));
}

// Waits until the process has written `count` checkpoints into its staging folder after its
// spin-up (the sampling's), then signals it; returns its exit status (-signal when killed).
inline int stop_in_sampling(const fs::path& dir, pid_t pid, int signal_number,
                            const std::string& name = "run") {
  const fs::path checkpoint = staging_of(dir, pid, name) / "checkpoint.bin";
  const fs::path sampling_started = staging_of(dir, pid, name) / "frames" / "beads_000000.vtu";
  int seen = 0;
  fs::file_time_type last{};
  for (int k = 0; k < 20000 && seen < 3; ++k) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    std::error_code ec;
    if (!fs::exists(sampling_started, ec)) continue;
    const auto t = fs::last_write_time(checkpoint, ec);
    if (!ec && t != last) {
      last = t;
      ++seen;
    }
  }
  kill(pid, signal_number);
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFSIGNALED(status) ? -WTERMSIG(status) : WEXITSTATUS(status);
}

// Every file the two run directories should share, byte for byte, and the summaries but for
// what the wall clock says (and the keys in `differ`).
inline void expect_same_results(const fs::path& a, const fs::path& b,
                                const std::vector<std::string>& differ = {}) {
  int files = 0;
  for (const auto& entry : fs::recursive_directory_iterator(a)) {
    const fs::path rel = fs::relative(entry.path(), a);
    const std::string ext = rel.extension().string();
    if (!entry.is_regular_file() || rel == "summary.json" || ext == ".bin" ||
        ext == ".checkpoint" || rel == "case.resolved.toml" || ext == ".png" ||
        ext == ".svg")  // (figures carry their date)
      continue;
    ASSERT_TRUE(fs::exists(b / rel)) << rel;
    EXPECT_EQ(read_text(entry.path()), read_text(b / rel)) << rel;
    ++files;
  }
  EXPECT_GT(files, 20);  // power, spectra, legacy, fields, surfaces, wear, frames
  using nlohmann::json;
  json sa = json::parse(read_text(a / "summary.json"));
  json sb = json::parse(read_text(b / "summary.json"));
  for (json* s : {&sa, &sb}) {
    for (const char* wall :
         {"wall_time_s", "sampling_wall_time_s", "particle_steps_per_second", "phase_share"})
      s->erase(wall);
    for (json& st : (*s)["stages"]) st.erase("wall_s");
    for (const std::string& key : differ) s->erase(key);
  }
  for (const auto& [key, value] : sa.items()) EXPECT_EQ(value, sb[key]) << key;
  EXPECT_TRUE(sb["complete"].get<bool>());
}

// Runs `text` whole, and again killed in its sampling and resumed; the two end the same.
inline void expect_killed_and_resumed_as_whole(const fs::path& dir, const std::string& text,
                                               int threads) {
  std::ofstream(dir / "case.toml") << text;
  const std::string t = std::to_string(threads);
  ASSERT_EQ(run_stirdem("run case.toml --out whole --threads " + t, dir).exit_status, 0);

  const pid_t killed = start_stirdem(dir, {"run", "case.toml", "--out", "run", "--threads", t});
  EXPECT_EQ(stop_in_sampling(dir, killed, SIGKILL), -SIGKILL);
  ASSERT_TRUE(fs::exists(staging_of(dir, killed) / "checkpoint.bin"));
  ASSERT_FALSE(fs::exists(dir / "run"));
  // A new run into the same place does not remove what the killed one left.
  const CommandResult again = run_stirdem("run case.toml --out run", dir);
  EXPECT_EQ(again.exit_status, 2) << again.output;
  EXPECT_NE(again.output.find("stirdem run --resume run"), std::string::npos) << again.output;
  ASSERT_TRUE(fs::exists(staging_of(dir, killed) / "checkpoint.bin"));

  const CommandResult resumed = run_stirdem("run --resume run --threads " + t, dir);
  ASSERT_EQ(resumed.exit_status, 0) << resumed.output;
  expect_same_results(dir / "whole", dir / "run");
  // Nothing left beside the run directory.
  for (const auto& entry : fs::directory_iterator(dir))
    EXPECT_NE(entry.path().filename().string()[0], '.') << entry.path();
}

}  // namespace stirdem::test
