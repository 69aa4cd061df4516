// SPDX-License-Identifier: MIT
#pragma once

#include <functional>
#include <string>

namespace stirdem {

// How far a job is, for the command line to print.
struct RunProgress {
  std::string stage;
  double time_s = 0.0;
  double end_time_s = 0.0;
  double steps_per_second = 0.0;
  double remaining_wall_s = 0.0;  // to end_time_s
  // What ends the stage before end_time_s, if anything may ("the settled power"): then
  // end_time_s and remaining_wall_s are the most it will take.
  std::string ends_on{};
};
using ProgressCallback = std::function<void(const RunProgress&)>;

}  // namespace stirdem
