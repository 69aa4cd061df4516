// SPDX-License-Identifier: MIT
// The regression tier: the small cases (the scene examples and the small pin mill) run and their
// summaries and key CSV columns compared with golden values (tests/regression/golden/), so that
// a change that moves a result is seen. Results are bitwise reproducible for a build, so the
// tolerance is tight (relative 1e-9); a change that moves results on purpose updates the golden
// files with `bash scripts/update-golden.sh`, and the diff shows what moved.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>

#include "support/cli.hpp"

namespace stirdem {
namespace {

using nlohmann::json;

constexpr double kRelativeTolerance = 1e-9;

struct GoldenCase {
  std::string example;
  int threads;
  std::vector<std::string> summary_prefixes;  // flattened summary.json keys starting with these
  std::vector<std::pair<std::string, std::string>> columns;  // (file, column)
};

void PrintTo(const GoldenCase& c, std::ostream* os) {
  *os << c.example << " on " << c.threads << " thread(s)";
}

const std::vector<GoldenCase>& cases() {
  static const std::vector<GoldenCase> all = {
      {"01_hertz_sphere_pair",
       1,
       {"energy.", "events.", "steps"},
       {{"contacts.csv", "max_normal_force_N"},
        {"contacts.csv", "max_overlap_m"},
        {"contacts.csv", "duration_s"}}},
      {"02_restitution_on_plane",
       1,
       {"energy.", "events.", "steps"},
       {{"contacts.csv", "rebound_speed_m_s"}, {"contacts.csv", "normal_damping_J"}}},
      {"03_oblique_sliding",
       1,
       {"energy.", "events.", "surfaces."},
       {{"trajectory.csv", "vx_m_s"}, {"trajectory.csv", "wy_rad_s"}}},
      {"04_stirred_box",
       2,
       {"energy.", "events.", "surfaces.", "dissipation_by_kind_J."},
       {{"energy.csv", "work_in_J"}, {"energy.csv", "balance_residual_J"}}},
      {"08_small_pin_mill",
       1,
       {"power_", "torque_mean_N_m", "dissipation_W.", "energy_balance_W.", "events_per_s.",
        "dissipation_by_kind_W.", "surfaces.", "settle_s", "steps"},
       {{"power.csv", "power_W"},
        {"power.csv", "dissipation_W"},
        {"power.csv", "sliding_W"},
        {"spectra.csv", "events"}}},
  };
  return all;
}

// "a.b.c" -> number, for the numbers of a summary; arrays of named objects by their name.
void flatten(const json& j, const std::string& prefix, std::map<std::string, double>& out) {
  if (j.is_object()) {
    for (const auto& [k, v] : j.items()) flatten(v, prefix + k + ".", out);
  } else if (j.is_array()) {
    for (std::size_t k = 0; k < j.size(); ++k)
      flatten(j[k],
              prefix +
                  (j[k].contains("name") ? j[k]["name"].get<std::string>() : std::to_string(k)) +
                  ".",
              out);
  } else if (j.is_number()) {
    out[prefix.substr(0, prefix.size() - 1)] = j.get<double>();
  }
}

json measure(const GoldenCase& c) {
  const auto out = test::scratch_dir("regression_" + c.example) / "run";
  const auto r = test::run_stirdem("run " + test::example(c.example) + " --threads " +
                                   std::to_string(c.threads) + " --out " + out.string());
  EXPECT_EQ(r.exit_status, 0) << r.output;
  std::map<std::string, double> flat;
  flatten(json::parse(test::read_text(out / "summary.json")), "", flat);
  json values = json::object();
  for (const auto& [key, v] : flat)
    for (const std::string& p : c.summary_prefixes)
      if (key.rfind(p, 0) == 0) values[key] = v;
  json columns = json::object();
  for (const auto& [file, column] : c.columns) {
    json list = json::array();
    for (const auto& row : test::read_csv(out / file)) list.push_back(test::num(row, column));
    columns[file + ":" + column] = list;
  }
  return {
      {"example", c.example}, {"threads", c.threads}, {"summary", values}, {"columns", columns}};
}

std::filesystem::path golden_path(const GoldenCase& c) {
  return std::filesystem::path(STIRDEM_SOURCE_DIR) / "tests/regression/golden" /
         (c.example + ".json");
}

bool close(double a, double b) {
  return std::abs(a - b) <= kRelativeTolerance * std::max(std::abs(a), std::abs(b)) + 1e-300;
}

class Regression : public testing::TestWithParam<GoldenCase> {};

TEST_P(Regression, MatchesTheGoldenValues) {
  const GoldenCase& c = GetParam();
  const json now = measure(c);
  if (std::getenv("STIRDEM_UPDATE_GOLDEN") != nullptr) {
    std::ofstream(golden_path(c)) << now.dump(1) << "\n";
    GTEST_SKIP() << "golden values written to " << golden_path(c);
  }
  ASSERT_TRUE(std::filesystem::exists(golden_path(c)))
      << "no golden values: bash scripts/update-golden.sh";
  const json golden = json::parse(test::read_text(golden_path(c)));
  int differ = 0;
  for (const auto& [key, v] : golden["summary"].items()) {
    ASSERT_TRUE(now["summary"].contains(key)) << key << " is no longer in summary.json";
    const double a = v.get<double>(), b = now["summary"][key].get<double>();
    if (!close(a, b) && ++differ <= 20)
      ADD_FAILURE() << c.example << ": " << key << " was " << a << ", is " << b;
  }
  for (const auto& [key, v] : golden["columns"].items()) {
    ASSERT_TRUE(now["columns"].contains(key)) << key;
    const json& column = now["columns"][key];
    ASSERT_EQ(column.size(), v.size()) << key << ": rows";
    for (std::size_t k = 0; k < v.size(); ++k)
      if (!close(v[k].get<double>(), column[k].get<double>()) && ++differ <= 20)
        ADD_FAILURE() << c.example << ": " << key << " row " << k << " was " << v[k] << ", is "
                      << column[k];
  }
  EXPECT_EQ(differ, 0) << "values moved; if on purpose: bash scripts/update-golden.sh";
}

INSTANTIATE_TEST_SUITE_P(SmallCases, Regression, testing::ValuesIn(cases()),
                         [](const auto& test_case) { return test_case.param.example.substr(3); });

}  // namespace
}  // namespace stirdem
