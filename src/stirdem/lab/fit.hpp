// SPDX-License-Identifier: MIT
#pragma once

#include <vector>

namespace stirdem::lab {

// Least-squares straight line y = slope x + intercept, with the coefficient of
// determination R^2 = 1 - SS_res / SS_tot.
struct LineFit {
  double slope = 0.0;
  double intercept = 0.0;
  double r_squared = 0.0;
  std::size_t points = 0;
};

LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace stirdem::lab
