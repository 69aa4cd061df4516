// SPDX-License-Identifier: MIT
// The fields of a sampling window: the grid's cells tile the chamber, a sphere's volume is
// spread without loss, a field fixed in a rotating frame is recovered in that frame, and on
// the small pin mill every dissipation field integrates to its channel in the ledger.

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "stirdem/analyze/fields.hpp"
#include "stirdem/analyze/owned_bins.hpp"
#include "stirdem/app/mill_job.hpp"
#include "stirdem/case/mill_case.hpp"
#include "stirdem/core/constants.hpp"

namespace stirdem {
namespace {

TEST(CylindricalGrid, CellsTileTheCylinder) {
  const CylindricalGrid g({0, 0, 0}, {0, 0, 1}, 0.09, 0.0, 0.224, 0.006, 0.008, 12);
  EXPECT_EQ(g.r_cells(), 15u);
  EXPECT_EQ(g.z_cells(), 28u);
  double v = 0.0;
  for (std::size_t k = 0; k < g.size(); ++k) v += g.volume_m3(k);
  EXPECT_NEAR(v, pi * 0.09 * 0.09 * 0.224, 1e-12);
  // A point's cell: r, theta (from +x, counterclockwise) and z.
  const auto l = g.local({-0.02, 0.02, 0.05});
  EXPECT_NEAR(l.r_m, std::sqrt(8e-4), 1e-15);
  EXPECT_NEAR(l.theta_rad, 0.75 * pi, 1e-15);
  EXPECT_EQ(g.cell_of(l, 0.0), g.index(4, 4, 6));
  // In a frame turned by a quarter turn the same point is a quarter turn back.
  EXPECT_EQ(g.cell_of(l, 0.5 * pi), g.index(4, 1, 6));
}

TEST(CylindricalGrid, SpreadsASphereWithoutLoss) {
  const CylindricalGrid g({0, 0, 0}, {0, 0, 1}, 0.03, 0.0, 0.06, 0.003, 0.003, 24);
  // Centred on a z face: half below, half above (a sphere cut through its centre).
  const auto l = g.local({0.0150, 0.0010, 0.0300});
  double total = 0.0, below = 0.0;
  g.spread(l, 0.0, CylindricalGrid::Kernel::sphere, 0.003, [&](std::size_t cell, double f) {
    EXPECT_GE(f, -1e-15);  // (a rounding below zero where a cell holds almost nothing)
    total += f;
    if (cell / (g.r_cells() * g.theta_cells()) < 10) below += f;
  });
  EXPECT_NEAR(total, 1.0, 1e-14);
  EXPECT_NEAR(below, 0.5, 1e-14);
  // Near the axis and beyond the grid's edges the fractions still add up to 1.
  for (const Vec3& x : {Vec3{0.0005, 0, 0.001}, Vec3{0.0299, 0, 0.0599}, Vec3{0, -0.001, 0.02}}) {
    total = 0.0;
    g.spread(g.local(x), 1.0, CylindricalGrid::Kernel::sphere, 0.004,
             [&](std::size_t, double f) { total += f; });
    EXPECT_NEAR(total, 1.0, 1e-14);
  }
  // The Gaussian's fractions add up to 1 too, and lie symmetric about a cell's centre.
  const auto mid = g.local({0.0165, 0, 0.0315});  // the centre of cell (5, 0, 10)
  std::vector<double> by_r(g.r_cells(), 0.0);
  total = 0.0;
  g.spread(mid, 0.0, CylindricalGrid::Kernel::gaussian, 0.002, [&](std::size_t cell, double f) {
    by_r[cell % g.r_cells()] += f;
    total += f;
  });
  EXPECT_NEAR(total, 1.0, 1e-14);
  EXPECT_NEAR(by_r[4], by_r[6], 1e-14);
  EXPECT_GT(by_r[5], by_r[4]);
  // Its fraction within one width of the centre: erf(1 / sqrt 2) of the cut Gaussian.
  EXPECT_NEAR(detail::gaussian_below(1.0, 1.0) - detail::gaussian_below(-1.0, 1.0),
              std::erf(1.0 / std::sqrt(2.0)) / std::erf(3.0 / std::sqrt(2.0)), 1e-15);
  // The fraction between two parallel planes is the spherical segment's: the slab
  // |x| < R/2 of a sphere of radius R holds 11/16 of its volume.
  EXPECT_NEAR(detail::sphere_below(0.5, 1.0) - detail::sphere_below(-0.5, 1.0), 11.0 / 16.0, 1e-15);
}

// An analytic field fixed in the stirrer's frame, sampled at points that turn with it, comes
// back cell for cell in that frame and is smeared out in the lab frame.
TEST(CylindricalGrid, RecoversAFieldFixedInARotatingFrame) {
  const CylindricalGrid g({0, 0, 0}, {0, 0, 1}, 0.05, 0.0, 0.01, 0.01, 0.01, 8);
  auto field = [](double theta_rotor) { return 1.0 + std::cos(theta_rotor); };
  std::vector<double> rotor(g.size(), 0.0), lab(g.size(), 0.0), count(g.size(), 0.0);
  for (int step = 0; step < 2000; ++step) {
    const double angle = 3.0 * 2.0 * pi * step / 2000.0;  // three turns
    for (int k = 0; k < 8; ++k) {
      const double theta0 = (k + 0.5) * 2.0 * pi / 8.0;  // the middle of rotor cell k
      const double theta = theta0 + angle;
      const auto l = g.local({0.025 * std::cos(theta), 0.025 * std::sin(theta), 0.005});
      rotor[g.cell_of(l, angle)] += field(theta0);
      count[g.cell_of(l, angle)] += 1.0;
      lab[g.cell_of(l, 0.0)] += field(theta0);
    }
  }
  for (int k = 0; k < 8; ++k) {
    const std::size_t c = g.index(2, static_cast<std::size_t>(k), 0);
    EXPECT_NEAR(rotor[c] / count[c], field((k + 0.5) * 2.0 * pi / 8.0), 1e-12) << k;
    EXPECT_NEAR(lab[c] / 2000.0, 1.0, 0.05) << k;  // the turning field's mean
  }
}

// The small pin mill (examples/08) stirred for 1200 steps: each channel's field, integrated
// over the chamber and the window, is the ledger's change of that channel; the kinds add up;
// the solid fraction integrates to the beads' volume; the same for the stirrer's frame.
TEST(FieldRecorder, DissipationFieldsIntegrateToTheLedger) {
  MillCase c = read_mill_case(STIRDEM_SOURCE_DIR "/examples/08_small_pin_mill/case.toml");
  c.fields.record = true;
  c.fields.cell_r_m = 0.004;
  c.fields.cell_z_m = 0.004;
  c.fields.theta_cells = 6;
  Simulation sim(c.setup, c.settings);
  fill_mill(sim, c);
  sim.initialize();
  for (int k = 0; k < 3000; ++k) sim.step();  // the beads fall and start to move
  sim.record_contact_increments(true, 7);
  const double state_interval_s = 25 * c.settings.time_step_s;
  auto frames = [&] {
    auto grid = [&](int theta) {
      return CylindricalGrid({0, 0, 0}, {0, 0, 1}, 0.5 * c.mill.chamber_diameter_m, 0.0,
                             c.mill.chamber_height_m, c.fields.cell_r_m, c.fields.cell_z_m, theta);
    };
    return std::vector<FieldFrame>{{"lab", grid(6), -1, {}},
                                   {"stirrer", grid(12), c.stirrer_group, {}}};
  };
  // Binned, and coarse grained with a Gaussian of 3 mm: both conserve every quantity.
  FieldRecorder rec(sim, frames(), state_interval_s);
  FieldRecorder coarse(sim, frames(), state_interval_s, 0.003);
  const EnergyLedger start = sim.ledger();
  const std::uint64_t builds = sim.neighbor_builds();
  for (int k = 0; k < 1200; ++k) {
    sim.step();
    rec.on_step(sim);
    coarse.on_step(sim);
  }
  ASSERT_GT(sim.neighbor_builds(), builds);  // (the records carried over a rebuild)
  sim.place_open_contacts();
  rec.add_contacts(sim);
  coarse.add_contacts(sim);
  const ChannelEnergies ledger = sim.ledger().channel_J - start.channel_J;
  ASSERT_GT(ledger.losses(), 0.0);
  EXPECT_EQ(rec.state_samples(), 48u);
  double beads_m3 = 0.0;
  for (double r : sim.particles().radius_m) beads_m3 += 4.0 / 3.0 * pi * r * r * r;
  for (const FieldRecorder* r : {&rec, &coarse})
    for (const FieldFrame& f : r->frames()) {
      const std::vector<FieldQuantity> q = field_quantities(*r, f);
      auto integral = [&](const std::string& name, bool per_time = true) {
        for (const FieldQuantity& fq : q)
          if (fq.name == name) {
            double s = 0.0;
            for (std::size_t k = 0; k < fq.values.size(); ++k)
              s += fq.values[k] * f.grid.volume_m3(k);
            return per_time ? s * r->window_s() : s;
          }
        ADD_FAILURE() << "no field " << name;
        return 0.0;
      };
      for (const ChannelInfo& ch : kEventChannels) {
        const double want = ledger[ch.channel];
        EXPECT_NEAR(integral(std::string(ch.name) + "_W_m3"), want, 1e-9 * ledger.losses())
            << f.name << " " << ch.name;
      }
      EXPECT_NEAR(integral("dissipation_W_m3"), ledger.losses(), 1e-9 * ledger.losses());
      double kinds = 0.0;
      for (const ContactKindInfo& k : kContactKinds)
        kinds += integral(std::string(k.name) + "_dissipation_W_m3");
      EXPECT_NEAR(kinds, ledger.losses(), 1e-9 * ledger.losses());
      EXPECT_NEAR(integral("solid_fraction", false), beads_m3, 1e-9 * beads_m3);
      EXPECT_GT(integral("collisions_1_m3_s"), 0.0);
    }
}

}  // namespace
}  // namespace stirdem

namespace stirdem {
namespace {

// Many items into bins on 1 and 2 threads: every bin's sum is the same to the last bit, since
// each bin is summed by one thread in item order.
TEST(OwnedBins, SumsDoNotDependOnTheThreadCount) {
  const std::size_t items = 50000, bins = 777;
  std::vector<double> value(items);
  std::vector<std::uint32_t> bin_of(items);
  for (std::size_t k = 0; k < items; ++k) value[k] = std::sin(0.37 * k) * 1e-3 + 1.0 / (k + 1);
  auto sums = [&](int threads) {
    std::vector<double> sum(bins, 0.0);
    place_then_add(
        threads, items,
        [&](std::size_t k) { bin_of[k] = static_cast<std::uint32_t>((k * 7919) % bins); },
        [&](auto&& owns) {
          for (std::size_t k = 0; k < items; ++k)
            if (owns(bin_of[k])) sum[bin_of[k]] += value[k];
        });
    return sum;
  };
  const std::vector<double> one = sums(1), two = sums(2);
  double total = 0.0;
  for (std::size_t b = 0; b < bins; ++b) {
    EXPECT_EQ(std::memcmp(&one[b], &two[b], sizeof(double)), 0) << b;
    total += one[b];
  }
  double want = 0.0;
  for (double v : value) want += v;
  EXPECT_NEAR(total, want, 1e-9 * want);
}

}  // namespace
}  // namespace stirdem

namespace stirdem {
namespace {

// The same stirring of the small pin mill with each contact placed every step and every 10
// steps: the run is the same, the total is the same, and less than 1 % of the dissipation
// falls into another cell of the stirrer's frame (a contact moves little in 10 steps).
TEST(FieldRecorder, PlacingEveryFewStepsMovesLittleEnergy) {
  MillCase c = read_mill_case(STIRDEM_SOURCE_DIR "/examples/08_small_pin_mill/case.toml");
  auto dissipation = [&](std::uint64_t placement_steps) {
    Simulation sim(c.setup, c.settings);
    fill_mill(sim, c);
    sim.initialize();
    for (int k = 0; k < 3000; ++k) sim.step();
    sim.record_contact_increments(true, placement_steps);
    const CylindricalGrid grid({0, 0, 0}, {0, 0, 1}, 0.5 * c.mill.chamber_diameter_m, 0.0,
                               c.mill.chamber_height_m, 0.003, 0.003, 24);
    FieldRecorder rec(sim, {{"stirrer", grid, c.stirrer_group, {}}}, 1.0);
    for (int k = 0; k < 1000; ++k) {
      sim.step();
      rec.add_contacts(sim);
    }
    sim.place_open_contacts();
    rec.add_contacts(sim);
    std::vector<double> watts = field_quantities(rec, rec.frames()[0])[0].values;  // W/m3
    for (std::size_t k = 0; k < watts.size(); ++k) watts[k] *= grid.volume_m3(k);
    return watts;
  };
  const std::vector<double> every = dissipation(1), tenth = dissipation(10);
  double total = 0.0, total_tenth = 0.0, moved = 0.0;
  for (std::size_t k = 0; k < every.size(); ++k) {
    total += every[k];
    total_tenth += tenth[k];
    moved += std::abs(every[k] - tenth[k]);
  }
  ASSERT_GT(total, 0.0);
  EXPECT_NEAR(total_tenth, total, 1e-9 * total);
  EXPECT_GT(moved, 0.0);  // (placed elsewhere at all: the test sees the interval)
  EXPECT_LT(0.5 * moved, 0.01 * total);
}

}  // namespace
}  // namespace stirdem
