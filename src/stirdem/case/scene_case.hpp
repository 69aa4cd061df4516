// SPDX-License-Identifier: MIT
#pragma once

#include <cmath>

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "stirdem/case/option_table.hpp"
#include "stirdem/case/slurry_options.hpp"
#include "stirdem/dynamics/time_step.hpp"
#include "stirdem/geometry/surface_mesh.hpp"
#include "stirdem/particles/particle_store.hpp"
#include "stirdem/scene/scene.hpp"

namespace stirdem {

// A scene case: explicit particles and shapes, run for a duration. Validated, in SI units,
// every default resolved.
struct SceneCase {
  std::string source;  // file name, for messages
  SceneSetup setup;
  std::vector<ParticleInit> particles;
  SimulationSettings settings;
  double duration_s = 0.0;
  double trajectory_interval_s = 0.0;
  double energy_interval_s = 0.0;
  std::string output_directory;  // empty: the program chooses
  TimeStepLimit time_step_limit;
  double steps_per_contact = 0.0;
  // The box the particles must stay in (run.bounds_min_m, bounds_max_m), when given.
  std::optional<std::pair<Vec3, Vec3>> bounds_m;
  std::optional<CaseSlurry> slurry;  // [slurry]; none: dry
  // The option tables as read (defaults filled), in file order, for the resolved case.
  std::vector<OptionValues> tables;
};

// The step a case asks for, checked against the least steps per contact, or the recommended
// one (fallback when the limit is unknown: no particles, no contacts).
double resolve_time_step(const TimeStepLimit& limit, const OptionValues& run, double fallback_s);

// The steps per contact the scheme's correction is made at: the case's to 9 digits, so that a
// case read back from its resolved file (the step written to 17 digits) gets the same one.
inline double correction_steps(double steps_per_contact) {
  const double scale = std::pow(10.0, 8 - std::floor(std::log10(steps_per_contact)));
  return std::round(steps_per_contact * scale) / scale;
}

// Refuses a stage of `duration_s` (the option `key` of `run`) that is not a finite number of
// steps of `time_step_s`, more than kMaxSteps of them, or (with `at_least_one`) none.
inline constexpr double kMaxSteps = 1e12;
void check_step_count(double duration_s, double time_step_s, const OptionValues& run,
                      const std::string& key, bool at_least_one = false);

SceneCase parse_scene_case(std::string_view toml_text, const std::string& source);
SceneCase read_scene_case(const std::string& path);

// The box a scene is drawn or exported in: its bounds when given, else around the particles,
// ten of the largest radii beyond them.
ViewBox scene_box(const SceneCase& c);

// The case as TOML with every option as used (what `case.resolved.toml` holds).
std::string resolved_case_toml(const SceneCase& c);

}  // namespace stirdem
