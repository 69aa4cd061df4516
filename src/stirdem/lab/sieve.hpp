// SPDX-License-Identifier: MIT
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "stirdem/lab/fit.hpp"
#include "stirdem/lab/table.hpp"

namespace stirdem::lab {

// One sieve test: grams retained on each sieve (coarsest first) and in the pan.
struct SieveTest {
  std::string label;
  std::string feed;
  std::optional<double> energy_kWh_t;
  std::vector<double> sizes_um;
  std::vector<double> retained_g;
  double pan_g = 0.0;
};

enum class Interpolation { linear, log };

struct SieveResult {
  SieveTest test;
  double total_g = 0.0;
  std::vector<double> retained_pct;  // per sieve, then the pan last
  std::vector<double> passing_pct;   // cumulative % passing each sieve
  std::optional<double> d10_um, d50_um, d80_um;
  // Rosin-Rammler P = 100 (1 - exp(-(x/x')^n)); Gates-Gaudin-Schuhmann P = 100 (x/k)^m; both
  // fitted as straight lines of their linearised forms (R^2 of those).
  double rr_size_um = 0.0, rr_exponent = 0.0, rr_r_squared = 0.0;
  double ggs_size_um = 0.0, ggs_exponent = 0.0, ggs_r_squared = 0.0;
};

// Reads a sieve table: a row per test, a column per sieve (sizes in um in the header,
// coarsest first) with the pan last ("Under 38um" or "Pan"), optional test, feed and energy
// (kWh/t) columns; or one test as two columns (size, mass retained) with the pan last.
std::vector<SieveTest> read_sieve_tests(const Table& t);

// The size at which `percent` passes, interpolated between the adjacent sieves (linear in
// size, or in log size); empty when it lies below the finest sieve.
std::optional<double> size_at_passing(const std::vector<double>& sizes_um,
                                      const std::vector<double>& passing_pct, double percent,
                                      Interpolation interpolation);

SieveResult analyse_sieve_test(const SieveTest& test, Interpolation interpolation);

std::string sieve_json(const std::vector<SieveResult>& results, Interpolation interpolation);

}  // namespace stirdem::lab
