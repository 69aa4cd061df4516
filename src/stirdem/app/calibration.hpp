// SPDX-License-Identifier: MIT
#pragma once

// Calibration: the value of one case option (`--vary KEY=LO:HI`) whose run gives a summary key
// its measured value (`--target KEY=VALUE+-TOL`). Each evaluation is a run with sampling long
// enough for its standard error to be well below the tolerance; the search brackets the target
// with LO and HI, then takes regula falsi steps (the Illinois variant, Dowell & Jarratt 1971,
// BIT 11:168) on the noisy means, and stops when a run lands within the tolerance, when the
// bracket's two ends differ by less than their noise, or after the most runs allowed.

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace stirdem {

struct CalibrationTarget {
  std::string key;  // a number of summary.json
  double value = 0.0;
  double tolerance = 0.0;  // absolute
};

// "KEY=VALUE", "KEY=VALUE+-TOL" or "KEY=VALUE+-P%" (default tolerance: 2 % of the value).
CalibrationTarget parse_calibration_target(const std::string& arg);

struct CalibrationRange {
  std::string key;  // the case option, dotted
  double low = 0.0, high = 0.0;
};
// "KEY=LO:HI", LO < HI.
CalibrationRange parse_calibration_range(const std::string& arg);

struct Evaluation {
  double x = 0.0;      // the option's value
  double value = 0.0;  // the summary key's
  double standard_error = 0.0;
  bool complete = false;
};

struct CalibrationResult {
  std::vector<Evaluation> evaluations;
  std::optional<double> x;  // the calibrated value, when there is one
  std::string ended_by;     // converged, ... in words
};

// The search; `evaluate(x, k)` runs evaluation k at x (an incomplete run stops the search).
CalibrationResult calibrate(const CalibrationRange& range, const CalibrationTarget& target,
                            int most_runs,
                            const std::function<Evaluation(double x, std::size_t k)>& evaluate);

}  // namespace stirdem
