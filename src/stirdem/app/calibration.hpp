// SPDX-License-Identifier: MIT
#pragma once

// Calibration: the value of one case option (`--vary KEY=LO:HI`) whose run gives a summary key
// its measured value (`--target KEY=VALUE+-TOL`). Each evaluation is a run with sampling long
// enough for its standard error to be well below the tolerance; the search brackets the target
// with LO and HI, then takes regula falsi steps (the Illinois variant, Dowell & Jarratt 1971,
// BIT 11:168) on the noisy means, and stops when a run lands within the tolerance, when the
// bracket's two ends differ by less than their noise, or after the most runs allowed.
// Two options against two targets: Newton steps on the targets' misfits in tolerances, with the
// Jacobian from two runs a quarter of the ranges off the centre and Broyden's update after
// (Broyden 1965, Math. Comp. 19:577), inside the ranges.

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
  std::vector<double> x;               // the options' values
  std::vector<double> value;           // the targets' keys'
  std::vector<double> standard_error;  // of each value
  bool complete = false;
};

struct CalibrationResult {
  std::vector<Evaluation> evaluations;
  std::optional<std::vector<double>> x;  // the calibrated values, when there are
  std::string ended_by;                  // converged, ... in words
};

using Evaluate = std::function<Evaluation(const std::vector<double>& x, std::size_t k)>;

// The search; `evaluate(x, k)` runs evaluation k at x (an incomplete run stops the search).
// One range and one target, or two of each.
CalibrationResult calibrate(const std::vector<CalibrationRange>& ranges,
                            const std::vector<CalibrationTarget>& targets, int most_runs,
                            const Evaluate& evaluate);

}  // namespace stirdem
