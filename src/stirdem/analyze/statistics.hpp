// SPDX-License-Identifier: MIT
#pragma once

#include <vector>

namespace stirdem {

struct SeriesStatistics {
  double mean = 0.0;
  double standard_deviation = 0.0;
  double standard_error = 0.0;  // of the mean, by block averaging
  double max = 0.0;
  int blocking_levels = 0;
};

// Mean, standard deviation and maximum of a correlated series, and the standard error of its
// mean by block averaging (Flyvbjerg & Petersen 1989, J. Chem. Phys. 91:461): the series is
// halved by averaging neighbours until fewer than 4 blocks remain, and the largest error
// estimate over the levels is taken (the plateau, or the best lower bound when there is none).
SeriesStatistics series_statistics(const std::vector<double>& values);

}  // namespace stirdem
