// SPDX-License-Identifier: MIT
#pragma once

// What the fuzz targets (fuzz/) feed their bytes to, and what tests/unit/fuzz_regression_test
// replays every kept crash input through: each reads the bytes as stirdem reads that kind of
// file and lets only InputError through (the contract's one-line error). Anything else, an
// exception of another type, a crash or a sanitizer report, is a defect.

#include <string>
#include <string_view>

#include "stirdem/case/legacy_input.hpp"
#include "stirdem/case/mill_case.hpp"
#include "stirdem/case/scene_case.hpp"
#include "stirdem/core/error.hpp"
#include "stirdem/lab/mill_log.hpp"
#include "stirdem/lab/sieve.hpp"
#include "stirdem/lab/table.hpp"
#include "stirdem/lab/wear.hpp"

namespace stirdem::fuzz {

template <class F>
void contract(F&& f) {
  try {
    f();
  } catch (const InputError&) {
  }
}

// A case file: a mill case or a scene, read and resolved as `stirdem check` does (without the
// fill).
inline void case_file(std::string_view text) {
  contract([&] {
    if (is_mill_case(text, "fuzz.toml")) {
      const MillCase c = parse_mill_case(text, "fuzz.toml");
      (void)resolved_case_toml(c);
      (void)describe_mill_case(c);
    } else {
      (void)resolved_case_toml(parse_scene_case(text, "fuzz.toml"));
    }
  });
}

// A legacy input file, converted (`stirdem convert`).
inline void legacy_input(std::string_view text) {
  contract([&] { (void)convert_legacy_input(text, "fuzz.dat"); });
}

// A lab table read as each lab command reads it.
inline void mill_log(std::string_view text) {
  contract([&] {
    const lab::MillLogAnalysis a = lab::analyse_mill_log(lab::parse_table(text, "fuzz.tsv"), {});
    (void)lab::mill_log_json(a);
  });
}
inline void sieve_table(std::string_view text) {
  contract([&] {
    std::vector<lab::SieveResult> results;
    for (const lab::SieveTest& t : lab::read_sieve_tests(lab::parse_table(text, "fuzz.tsv")))
      results.push_back(lab::analyse_sieve_test(t, lab::Interpolation::log));
    (void)lab::sieve_json(results, lab::Interpolation::log);
  });
}
inline void wear_table(std::string_view text) {
  contract([&] {
    const lab::WearAnalysis a =
        lab::analyse_wear(lab::read_wear_runs(lab::parse_table(text, "fuzz.tsv")), 0.85);
    (void)lab::wear_json(a);
  });
}

}  // namespace stirdem::fuzz
