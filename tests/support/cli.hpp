// SPDX-License-Identifier: MIT
#pragma once

// Running the stirdem program from a test, and reading what it wrote.

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace stirdem::test {

struct CommandResult {
  int exit_status = -1;
  std::string output;  // stdout and stderr together
};

// Runs a shell command; its output is what it writes to stdout.
inline CommandResult run_shell(const std::string& command) {
  CommandResult r;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return r;
  std::array<char, 4096> buffer{};
  while (fgets(buffer.data(), buffer.size(), pipe) != nullptr) r.output += buffer.data();
  const int status = pclose(pipe);
  r.exit_status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

// Runs stirdem with `arguments` in `directory` (default: where the test runs), after the shell
// commands of `before` (a limit, say).
inline CommandResult run_stirdem(const std::string& arguments,
                                 const std::filesystem::path& directory = {},
                                 const std::string& before = "") {
  return run_shell((directory.empty() ? "" : "cd '" + directory.string() + "' && ") + before +
                   std::string(STIRDEM_EXECUTABLE) + " " + arguments + " 2>&1");
}

// A fresh scratch folder for one test.
inline std::filesystem::path scratch_dir(const std::string& name) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("stirdem-test-" + std::to_string(getpid())) / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

inline std::string example(const std::string& name) {
  return std::string(STIRDEM_SOURCE_DIR) + "/examples/" + name + "/case.toml";
}

// A CSV file as rows of named text fields.
inline std::vector<std::map<std::string, std::string>> read_csv(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::vector<std::map<std::string, std::string>> rows;
  std::string line;
  std::vector<std::string> header;
  auto split = [](const std::string& s) {
    std::vector<std::string> fields;
    std::stringstream ss(s);
    std::string f;
    while (std::getline(ss, f, ',')) fields.push_back(f);
    return fields;
  };
  if (std::getline(in, line)) header = split(line);
  while (std::getline(in, line)) {
    const auto fields = split(line);
    std::map<std::string, std::string> row;
    for (std::size_t k = 0; k < header.size() && k < fields.size(); ++k) row[header[k]] = fields[k];
    rows.push_back(row);
  }
  return rows;
}

inline double num(const std::map<std::string, std::string>& row, const std::string& key) {
  return std::stod(row.at(key));
}

inline std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A scene case that runs in a moment: one bead resting on a plane (the bad-input tests break it
// one key at a time).
inline const std::string good_scene_case = R"(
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

// `text` with the first `from` replaced by `to` (a failure when `from` is not there).
inline std::string with(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at == std::string::npos) return text;
  return text.replace(at, from.size(), to);
}

// The small mill's chamber and charge (examples/08_small_pin_mill) with two discs, three kidney
// slots through each, instead of its pins.
inline std::string small_disc_mill() {
  const std::string small = read_text(example("08_small_pin_mill"));
  const std::size_t from = small.find("[stirrer]");
  const std::size_t to = small.find("[[species]]");
  return small.substr(0, from) +
         "[stirrer]\nkind = \"discs\"\nshaft_diameter_m = 0.010\nshaft_length_m = 0.055\n"
         "disc_count = 2\ndisc_diameter_m = 0.044\ndisc_thickness_m = 0.004\n"
         "first_disc_from_top_m = 0.024\ndisc_spacing_m = 0.018\ndisc_holes = 3\n"
         "hole_inner_diameter_m = 0.016\nhole_outer_diameter_m = 0.036\nhole_angle_deg = 60\n"
         "segments = 48\nspeed_rpm = 300\n\n" +
         small.substr(to);
}

// Runs `stirdem run` on a case written from `text` and expects it refused: exit status 2, one
// line of output holding `message`, and no run directory (nor a staging folder) left behind.
inline void expect_run_refused(const std::string& name, const std::string& text,
                               const std::string& message) {
  SCOPED_TRACE(name);
  const auto dir = scratch_dir("refused_" + name);
  std::ofstream(dir / "case.toml") << text;
  const auto r =
      run_stirdem("run " + (dir / "case.toml").string() + " --out " + (dir / "run").string());
  EXPECT_EQ(r.exit_status, 2) << r.output;
  EXPECT_NE(r.output.find(message), std::string::npos) << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "run"));
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    EXPECT_EQ(entry.path().filename().string().find(".partial"), std::string::npos);
}

}  // namespace stirdem::test
