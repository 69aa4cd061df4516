// SPDX-License-Identifier: MIT
#include "stirdem/analyze/statistics.hpp"

#include <algorithm>
#include <cmath>

namespace stirdem {

SeriesStatistics series_statistics(const std::vector<double>& values) {
  SeriesStatistics s;
  const std::size_t n = values.size();
  if (n == 0) return s;
  double sum = 0.0;
  s.max = values.front();
  for (double v : values) {
    sum += v;
    s.max = std::max(s.max, v);
  }
  s.mean = sum / static_cast<double>(n);
  double squares = 0.0;
  for (double v : values) squares += (v - s.mean) * (v - s.mean);
  s.standard_deviation = n > 1 ? std::sqrt(squares / static_cast<double>(n - 1)) : 0.0;

  std::vector<double> blocks = values;
  while (blocks.size() >= 4) {
    const std::size_t m = blocks.size();
    double c0 = 0.0;
    for (double v : blocks) c0 += (v - s.mean) * (v - s.mean);
    c0 /= static_cast<double>(m);
    s.standard_error = std::max(s.standard_error, std::sqrt(c0 / static_cast<double>(m - 1)));
    ++s.blocking_levels;
    std::vector<double> halved(m / 2);
    for (std::size_t k = 0; k < m / 2; ++k) halved[k] = 0.5 * (blocks[2 * k] + blocks[2 * k + 1]);
    blocks.swap(halved);
  }
  if (s.blocking_levels == 0 && n > 1)
    s.standard_error = s.standard_deviation / std::sqrt(static_cast<double>(n));
  return s;
}

}  // namespace stirdem
