// SPDX-License-Identifier: MIT
// The collision energy spectra: events counted in the right classes, in ascending order of
// class whatever order they came in, each bead's view of a pair event with half the energy, and
// energies far from the others (linear classes) kept apart without losing order.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "stirdem/analyze/spectra.hpp"
#include "stirdem/output/mill_files.hpp"

namespace stirdem {
namespace {

namespace fs = std::filesystem;

struct Row {
  std::string measure, kind, species, size;
  double lower_J, upper_J;
  long long events;
  double dissipated_J;
};

std::vector<Row> read_spectra(const fs::path& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);  // header
  std::vector<Row> rows;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::vector<std::string> f;
    for (std::string cell; std::getline(ss, cell, ',');) f.push_back(cell);
    rows.push_back({f[0], f[1], f[2], f[3], std::stod(f[4]), std::stod(f[5]), std::stoll(f[6]),
                    std::stod(f[7])});
  }
  return rows;
}

// The rows of one measure, kind and species, in file order.
std::vector<Row> select(const std::vector<Row>& rows, const std::string& measure,
                        const std::string& kind, const std::string& species) {
  std::vector<Row> out;
  for (const Row& r : rows)
    if (r.measure == measure && r.kind == kind && r.species == species) out.push_back(r);
  return out;
}

Species beads() {
  Species s;
  s.name = "beads";
  s.material = 0;
  s.sizes.listed = true;
  s.sizes.diameters_m = {0.004};
  s.sizes.mass_fractions = {1.0};
  return s;
}

ContactEvent wall_event(double normal_J) {
  ContactEvent e;
  e.kind = ContactKind::bead_wall;
  e.material_i = 0;
  e.material_j = 1;
  e.radius_i_m = 0.002;
  e.energy_J[Channel::normal_damping] = normal_J;
  return e;
}

fs::path scratch(const std::string& name) {
  return fs::path(::testing::TempDir()) / ("stirdem_spectra_" + name + ".csv");
}

TEST(Spectra, LogClassesInAscendingOrderWhateverTheArrivalOrder) {
  SpectrumAnalyzer spectra({true, 5.0, 0.0}, {beads()}, 0.05);
  // Out of order, a zero, and one below all the others after the run has started.
  for (double e : {1e-6, 1e-3, 0.0, 2e-6, 1.1e-6, 1e-9}) spectra.add(wall_event(e));
  const fs::path path = scratch("log");
  write_spectra_csv(path, spectra, 2.0);
  const std::vector<Row> all = select(read_spectra(path), "normal", "bead_wall", "all");
  ASSERT_EQ(all.size(), 5u);       // 1e-6 and 1.1e-6 share a class (10^-6 .. 10^-5.8)
  EXPECT_EQ(all[0].lower_J, 0.0);  // the zero class first
  EXPECT_EQ(all[0].events, 1);
  for (std::size_t k = 1; k < all.size(); ++k) EXPECT_LT(all[k - 1].upper_J, all[k].upper_J);
  EXPECT_NEAR(all[1].lower_J, 1e-9, 1e-21);
  EXPECT_EQ(all[2].events, 2);
  EXPECT_NEAR(all[2].dissipated_J, 2.1e-6, 1e-18);
  long long total = 0;
  for (const Row& r : all) {
    total += r.events;
    if (r.events > 0 && r.lower_J > 0.0) {
      EXPECT_GE(r.dissipated_J / r.events, r.lower_J * (1 - 1e-12));
      EXPECT_LE(r.dissipated_J / r.events, r.upper_J * (1 + 1e-12));
    }
  }
  EXPECT_EQ(total, 6);
  fs::remove(path);
}

TEST(Spectra, EachBeadOfAPairEventTakesHalfItsEnergy) {
  SpectrumAnalyzer spectra({true, 5.0, 0.0}, {beads()}, 0.05);
  ContactEvent e;
  e.kind = ContactKind::bead_bead;
  e.material_i = e.material_j = 0;
  e.radius_i_m = e.radius_j_m = 0.002;
  e.energy_J[Channel::normal_damping] = 3e-6;
  spectra.add(e);
  const fs::path path = scratch("pair");
  write_spectra_csv(path, spectra, 1.0);
  const std::vector<Row> rows = read_spectra(path);
  const std::vector<Row> all = select(rows, "normal", "bead_bead", "all");
  ASSERT_EQ(all.size(), 1u);
  EXPECT_EQ(all[0].events, 1);
  EXPECT_DOUBLE_EQ(all[0].dissipated_J, 3e-6);
  const std::vector<Row> per_bead = select(rows, "normal", "bead_bead", "beads");
  ASSERT_EQ(per_bead.size(), 1u);  // both halves, 1.5e-6 each, in one class
  EXPECT_EQ(per_bead[0].events, 2);
  EXPECT_DOUBLE_EQ(per_bead[0].dissipated_J, 3e-6);
  EXPECT_LE(per_bead[0].lower_J, 1.5e-6);
  EXPECT_GT(per_bead[0].upper_J, 1.5e-6);
  fs::remove(path);
}

TEST(Spectra, FarLinearClassesKeepTheirOrder) {
  // Linear classes of 0.05 J: class k holds (k-1) w < E <= k w. 1e6 J is class 2e7, far beyond
  // the run of the others; the classes that come after it must still come out in order.
  SpectrumAnalyzer spectra({false, 0.0, 0.05}, {beads()}, 0.05);
  for (double e : {0.07, 0.01, 1e6, 0.2, 0.03, -1e6}) spectra.add(wall_event(e));
  const fs::path path = scratch("linear");
  write_spectra_csv(path, spectra, 1.0);
  const std::vector<Row> all = select(read_spectra(path), "normal", "bead_wall", "all");
  // Classes: 0 (E <= 0: -1e6), 1 (0.01, 0.03), 2 (0.07), 4 (0.2), 2e7 (1e6).
  ASSERT_EQ(all.size(), 5u);
  const std::vector<double> upper = {0.0, 0.05, 0.10, 0.20, 1e6};
  const std::vector<long long> events = {1, 2, 1, 1, 1};
  for (std::size_t k = 0; k < all.size(); ++k) {
    EXPECT_NEAR(all[k].upper_J, upper[k], 1e-9 * std::max(1.0, upper[k])) << k;
    EXPECT_EQ(all[k].events, events[k]) << k;
  }
  EXPECT_NEAR(all[1].dissipated_J, 0.04, 1e-15);
  fs::remove(path);
}

}  // namespace
}  // namespace stirdem
