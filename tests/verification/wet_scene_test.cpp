// SPDX-License-Identifier: MIT
// The slurry, through scene cases (issue 14's verification): a bead settling in a viscous
// fluid reaches the Stokes and the Schiller-Naumann terminal velocity; a bead pressed onto a
// wall through a squeeze film thins it as h0 exp(-F t / (6 pi mu R^2)); under the
// wet-restitution closure a bead rebounds from a wall with e_dry exp(-St_c / St); the ledger
// balances with every fluid channel on, in a stirred box under a turning flow.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

#include "stirdem/case/scene_case.hpp"
#include "stirdem/core/constants.hpp"
#include "stirdem/engine/simulation.hpp"
#include "support/scenes.hpp"

namespace stirdem {
namespace {

// A scene of one bead of radius r and density rho_p at height z0 (a floor at z = 0), at rest or
// moving along x at v0, under gravity or not, the given [slurry] table, run for `duration` s at
// `dt`.
SceneCase one_bead(double r, double rho_p, double z0, double duration, double dt,
                   const std::string& slurry, double v0 = 0.0, bool gravity = true) {
  const std::string text =
      fmt::format(R"(
[run]
duration_s = {}
time_step_s = {}
gravity_m_s2 = [0, 0, {}]

[[material]]
name = "bead"
density_kg_m3 = {}

[[material]]
name = "steel"
density_kg_m3 = 7800

[contact]
normal_stiffness_N_m = 1e2

[[shape]]
kind = "plane"
point_m = [0, 0, 0]
normal = [0, 0, 1]
material = "steel"

[[particle]]
position_m = [0, 0, {}]
velocity_m_s = [{}, 0, 0]
radius_m = {}
material = "bead"

[slurry]
{}
)",
                  duration, dt, gravity ? -9.81 : 0.0, rho_p, z0, v0, r, slurry);
  return parse_scene_case(text, "slurry_scene.toml");
}

Simulation simulation_of(const SceneCase& c) {
  Simulation sim(c.setup, c.settings);
  for (const ParticleInit& p : c.particles) sim.add_particle(p);
  sim.initialize();
  return sim;
}

TEST(Slurry, ABeadSettlesAtTheStokesVelocity) {
  // 1 mm glass in a viscous syrup: Re ~ 1e-8, so Schiller-Naumann is Stokes to 1e-6; the
  // velocity relaxes in 2 rho_p R^2 / (9 mu) = 14 us, and 0.3 ms are 21 relaxation times.
  const double r = 5e-4, rho_p = 2500, rho_f = 1400, mu = 10.0, g = 9.81;
  const SceneCase c =
      one_bead(r, rho_p, 0.05, 3e-4, 1e-7,
               fmt::format("density_kg_m3 = {}\nviscosity_Pa_s = {}\ndrag = \"schiller_naumann\"\n"
                           "closure = \"none\"",
                           rho_f, mu));
  Simulation sim = simulation_of(c);
  const EnergyLedger start = sim.ledger();
  while (sim.time_s() < c.duration_s) sim.step();
  const double stokes = 2.0 * (rho_p - rho_f) * g * r * r / (9.0 * mu);  // Stokes 1851
  EXPECT_NEAR(-sim.particles().velocity_m_s[0].z / stokes, 1.0, 1e-3);
  // What the buoyant weight gave up went into the drag, to the integrator's error.
  const BalanceTerms b = balance_terms(start, sim.ledger());
  EXPECT_GT(b.dissipated_J, 0.0);
  EXPECT_NEAR(sim.ledger().channel_J[Channel::drag], b.dissipated_J, 0.0);
  EXPECT_LT(std::abs(b.residual_J), 1e-6 * b.dissipated_J);
  EXPECT_EQ(sim.ledger().channel_J[Channel::fluid_work], 0.0);  // the fluid is at rest
}

// The terminal velocity where the buoyant weight meets Schiller and Naumann's drag,
// (rho_p - rho_f) V g = 1/2 rho_f C_d pi R^2 v^2 with C_d = 24/Re (1 + 0.15 Re^0.687), by
// bisection.
double schiller_naumann_terminal(double r, double rho_p, double rho_f, double mu, double g) {
  const double weight = (rho_p - rho_f) * 4.0 / 3.0 * pi * r * r * r * g;
  double lo = 0.0, hi = 10.0;
  for (int k = 0; k < 200; ++k) {
    const double v = 0.5 * (lo + hi);
    const double re = rho_f * 2 * r * v / mu;
    const double drag =
        0.5 * rho_f * 24.0 / re * (1 + 0.15 * std::pow(re, 0.687)) * pi * r * r * v * v;
    (drag < weight ? lo : hi) = v;
  }
  return 0.5 * (lo + hi);
}

TEST(Slurry, ABeadSettlesAtTheSchillerNaumannVelocityNearRe100) {
  // 1 mm glass in water: v_t ~ 0.15 m/s, Re ~ 150, where the Stokes velocity (0.82 m/s) is
  // five times too fast.
  const double r = 5e-4, rho_p = 2500, rho_f = 998.2, mu = 1.002e-3, g = 9.81;
  const SceneCase c =
      one_bead(r, rho_p, 1.0, 0.3, 1e-5,
               fmt::format("density_kg_m3 = {}\nviscosity_Pa_s = {}\ndrag = \"schiller_naumann\"\n"
                           "drag_refresh_steps = 1",
                           rho_f, mu));
  Simulation sim = simulation_of(c);
  while (sim.time_s() < c.duration_s) sim.step();
  const double v_t = schiller_naumann_terminal(r, rho_p, rho_f, mu, g);
  const double re = rho_f * 2 * r * v_t / mu;
  EXPECT_GT(re, 80.0);
  EXPECT_LT(re, 200.0);
  EXPECT_NEAR(-sim.particles().velocity_m_s[0].z / v_t, 1.0, 1e-3);
}

TEST(Slurry, ASqueezeFilmThinsExponentially) {
  // A 2 mm steel bead on a steel floor under its buoyant weight F, through a film of an oil:
  // 6 pi mu R^2 dh/dt = -F h, so h = h0 exp(-F t / (6 pi mu R^2)) (Reynolds' film; the bead's
  // inertia, m h / (6 pi mu R^2) = 0.17 ms at h0, against 34 ms).
  const double r = 1e-3, rho_p = 7800, rho_f = 960, mu = 0.5, g = 9.81, h0 = 5e-5;
  const double duration = 0.1;
  const SceneCase c = one_bead(
      r, rho_p, r + h0, duration, 1e-6,
      fmt::format("density_kg_m3 = {}\nviscosity_Pa_s = {}\ndrag = \"none\"\nfilm_gap_m = {}\n"
                  "roughness_m = 1e-6",
                  rho_f, mu, 2 * h0));
  Simulation sim = simulation_of(c);
  const double weight = (rho_p - rho_f) * 4.0 / 3.0 * pi * r * r * r * g;
  const double rate = weight / (6 * pi * mu * r * r);
  double worst = 0.0;
  int checked = 0;
  const EnergyLedger start = sim.ledger();
  while (sim.time_s() < duration) {
    sim.step();
    if (sim.step_count() % 10000 == 0) {
      const double h = sim.particles().position_m[0].z - r;
      worst = std::max(worst, std::abs(h / (h0 * std::exp(-rate * sim.time_s())) - 1.0));
      ++checked;
    }
  }
  EXPECT_GE(checked, 9);
  EXPECT_GT(rate * duration, 2.5);  // the film thinned more than tenfold
  EXPECT_LT(worst, 0.02);
  EXPECT_TRUE(sim.touching_shapes().empty());
  // The weight's work went into the film (and the floor's share of it is all of it).
  const BalanceTerms b = balance_terms(start, sim.ledger());
  EXPECT_NEAR(sim.ledger().channel_J[Channel::lubrication], b.dissipated_J, 0.0);
  EXPECT_NEAR(sim.ledger().surface_channel_J[0][Channel::lubrication], b.dissipated_J,
              1e-12 * b.dissipated_J);
  EXPECT_LT(std::abs(b.residual_J), 1e-3 * b.dissipated_J);
}

// A bead sliding at v0 along a floor at the gap h, no gravity (the squeeze film has nothing
// to do), through a film with or without its shear part.
SceneCase sliding_bead(double r, double h, double v0, double mu, double duration, bool shear) {
  return one_bead(r, 4000, r + h, duration, 1e-6,
                  fmt::format("density_kg_m3 = 1000\nviscosity_Pa_s = {}\ndrag = \"none\"\n"
                              "film_gap_m = {}\nroughness_m = 1e-6\ntangential_films = {}",
                              mu, 2 * h, shear),
                  v0, false);
}

TEST(Slurry, AShearFilmBringsASlidingBeadToRolling) {
  // The film's shear, -c s on the slip s = v - R w at the gap, and its torque R c s give
  // ds/dt = -c (1/m + R^2/I) s = -3.5 (c/m) s: v = v0 (1 - (1 - exp(-k t)) / 3.5), k = 3.5 c/m,
  // toward rolling at 5/7 v0, the film taking 2/7 of the kinetic energy, with
  // c = 6 pi mu R (8/15) ln(R/h) (Goldman, Cox and Brenner 1967).
  const double r = 2.5e-3, h = 5e-5, v0 = 0.2, mu = 0.1;
  const double m = 4000 * 4.0 / 3.0 * pi * r * r * r;
  const double c = 6 * pi * mu * r * 8.0 / 15.0 * std::log(r / h);
  const double k = 3.5 * c / m;
  const double duration = 8.0 / k;
  Simulation sim = simulation_of(sliding_bead(r, h, v0, mu, duration, true));
  const EnergyLedger start = sim.ledger();
  double worst = 0.0;
  while (sim.time_s() < duration) {
    sim.step();
    if (sim.step_count() % 2000 == 0) {
      const double expected = v0 * (1.0 - (1.0 - std::exp(-k * sim.time_s())) / 3.5);
      worst = std::max(worst, std::abs(sim.particles().velocity_m_s[0].x / expected - 1.0));
    }
  }
  EXPECT_LT(worst, 1e-3);
  const ParticleStore& p = sim.particles();
  EXPECT_NEAR(p.velocity_m_s[0].x, 5.0 / 7.0 * v0, 1e-3 * v0);
  EXPECT_NEAR(p.angular_velocity_rad_s[0].y * r, p.velocity_m_s[0].x, 1e-3 * v0);  // rolling
  EXPECT_NEAR(p.position_m[0].z, r + h, 1e-12);                                    // the gap held
  const double kinetic0 = 0.5 * m * v0 * v0;
  const double lost = sim.ledger().channel_J[Channel::lubrication];
  EXPECT_NEAR(lost / kinetic0, 2.0 / 7.0, 2e-3);
  const BalanceTerms b = balance_terms(start, sim.ledger());
  // (The film is held for each step against the velocity predicted for it: the ledger's error
  // is of the order of k dt = 1.3e-4 of what it dissipates.)
  EXPECT_LT(std::abs(b.residual_J), 1e-3 * lost);
  // Without the shear part, nothing slows it.
  Simulation squeeze = simulation_of(sliding_bead(r, h, v0, mu, 0.01, false));
  while (squeeze.time_s() < 0.01) squeeze.step();
  EXPECT_EQ(squeeze.particles().velocity_m_s[0].x, v0);
  EXPECT_EQ(squeeze.ledger().channel_J[Channel::lubrication], 0.0);
}

// Beads stirred by a paddle in a slurry that moves with it: drag (Di Felice, the voidage of
// cells), rotational drag, squeeze films, contacts with friction. Over windows of 2000 steps,
// the stirrer's and the flow's work is the change of stored energy and the losses to 0.5 % of
// the work.
void expect_balanced_under(FluidFlow flow) {
  ContactSpec spec;
  spec.restitution = 0.5;
  spec.sliding_friction = 0.3;
  spec.normal_stiffness_N_m = 2e4;
  Simulation dry = test::stirred_box(300, spec, 2);
  SimulationSettings s = dry.settings();
  s.slurry.present = true;
  s.slurry.density_kg_m3 = 1400;
  s.slurry.viscosity_Pa_s = 0.05;
  s.slurry.drag = DragLaw::di_felice;
  s.slurry.voidage_cell_m = 0.008;
  s.slurry.drag_refresh_steps = 10;
  s.slurry.rotational_drag = true;
  s.slurry.flow = flow;
  s.slurry.lubrication = {s.slurry.viscosity_Pa_s, 1e-4, 1e-6};
  Simulation sim(dry.setup(), s);
  for (std::size_t i = 0; i < dry.particles().size(); ++i)
    sim.add_particle({dry.particles().position_m[i],
                      dry.particles().velocity_m_s[i],
                      {},
                      dry.particles().radius_m[i],
                      dry.particles().material[i]});
  sim.initialize();
  for (int k = 0; k < 4000; ++k) sim.step();  // the flow and the beads get going
  for (int window = 0; window < 5; ++window) {
    const EnergyLedger a = sim.ledger();
    for (int k = 0; k < 2000; ++k) sim.step();
    const BalanceTerms b = balance_terms(a, sim.ledger());
    const ChannelEnergies lost = sim.ledger().channel_J - a.channel_J;
    EXPECT_GT(lost[Channel::drag], 0.0);
    EXPECT_GT(lost[Channel::rotational_drag], 0.0);
    EXPECT_GT(lost[Channel::lubrication], 0.0);
    EXPECT_GT(lost[Channel::fluid_work], 0.0);
    EXPECT_LT(std::abs(b.residual_J), 5e-3 * b.work_in_J) << "window " << window;
  }
}

TEST(Slurry, TheLedgerBalancesInAStirredBoxUnderATurningFlow) {
  expect_balanced_under(
      test::flow_about(FluidFlow::Kind::solid_body, 0.5, {0.0225, 0.0225, 0}, {0, 0, 1}));
}

TEST(Slurry, TheLedgerBalancesInAStirredBoxUnderASwirlFromATable) {
  // A swirl that no solid body has: fastest halfway out, still at the axis and at 45 mm, its
  // rotation (half the vorticity), push and drag varying across the box.
  FluidFlow flow = test::flow_about(FluidFlow::Kind::table, 1.0, {0.0225, 0.0225, 0}, {0, 0, 1});
  const double omega0 = 30.0;  // (the stirred box's paddle, rad/s)
  std::vector<double> rs, zs{0.0, 0.05}, u;
  for (int i = 0; i <= 9; ++i) rs.push_back(0.005 * i);
  for (double r : rs)
    for (double z : zs) u.push_back(omega0 * r * (1.0 - r / 0.045) * (1.0 + 4.0 * z));
  flow.swirl = std::make_shared<const SwirlTable>(rs, zs, u);
  flow.reference_speed_rad_s = omega0;
  expect_balanced_under(flow);
}

// A bead thrown at a wall (no gravity, no drag): its rebound speed over its impact speed.
double rebound_ratio(double speed_m_s, double r, double rho_p, const std::string& law,
                     double restitution, const std::string& slurry, EnergyLedger* start = nullptr,
                     EnergyLedger* end = nullptr) {
  const std::string text = fmt::format(R"(
[run]
duration_s = 1
time_step_s = 1e-7
gravity_m_s2 = [0, 0, 0]

[[material]]
name = "bead"
density_kg_m3 = {}
youngs_modulus_Pa = 2e11
poisson_ratio = 0.3

[contact]
{}
restitution = {}
sliding_friction = 0

[[shape]]
kind = "plane"
point_m = [0, 0, 0]
normal = [0, 0, 1]
material = "bead"

[[particle]]
position_m = [0, 0, {}]
velocity_m_s = [0, 0, {}]
radius_m = {}
material = "bead"

{}
)",
                                       rho_p, law, restitution, 1.001 * r, -speed_m_s, r, slurry);
  const SceneCase c = parse_scene_case(text, "wet_impact.toml");
  Simulation sim = simulation_of(c);
  if (start) *start = sim.ledger();
  for (int k = 0; k < 2000000 && !(sim.particles().velocity_m_s[0].z > 0.0 &&
                                   sim.particles().position_m[0].z > 1.01 * r);
       ++k)
    sim.step();
  if (end) *end = sim.ledger();
  return sim.particles().velocity_m_s[0].z / speed_m_s;
}

TEST(Slurry, WetRestitutionFollowsTheStokesNumberOfEachImpact) {
  // A 1 mm steel bead: St = m v / (6 pi mu R^2) = 2 rho_p R v / (9 mu).
  const double r = 5e-4, rho_p = 7800, mu = 0.01;
  for (const std::string law :
       {"law = \"linear\"\nnormal_stiffness_N_m = 1e5", "law = \"hertz_mindlin\""}) {
    SCOPED_TRACE(law);
    for (const double st : {30.0, 100.0, 1000.0}) {
      SCOPED_TRACE(st);
      const double v = st * 9.0 * mu / (2.0 * rho_p * r);
      const double dry = rebound_ratio(v, r, rho_p, law, 0.9, "");
      EnergyLedger a, b;
      const double wet = rebound_ratio(
          v, r, rho_p, law, 0.9,
          fmt::format("[slurry]\ndensity_kg_m3 = 1e-6\nviscosity_Pa_s = {}\ndrag = \"none\"\n"
                      "closure = \"restitution\"",
                      mu),
          &a, &b);
      EXPECT_NEAR(dry, 0.9, 0.02);  // (the scheme's own e at its steps per contact)
      const double ratio = std::exp(-35.0 / st);
      EXPECT_NEAR(wet / dry, ratio, 0.02 * ratio);
      // The dashpot's loss split by its damping: the dry one's share in normal_damping, the
      // rest the slurry's.
      const BalanceTerms t = balance_terms(a, b);
      const double lost_J =
          b.channel_J[Channel::normal_damping] + b.channel_J[Channel::lubrication];
      EXPECT_NEAR(lost_J / t.dissipated_J, 1.0, 1e-12);
      EXPECT_NEAR(b.channel_J[Channel::normal_damping] / lost_J,
                  damping_ratio_for_restitution(0.9) / damping_ratio_for_restitution(0.9 * ratio),
                  1e-9);
      // The balance closes as well as a dry impact's of the same restitution (the error of the
      // first and last steps, which grows with the damping).
      EnergyLedger dry_start, dry_end;
      rebound_ratio(v, r, rho_p, law, 0.9 * ratio, "", &dry_start, &dry_end);
      const double kinetic_J = 0.5 * rho_p * 4.0 / 3.0 * pi * r * r * r * v * v;
      const double dry_error_J = std::abs(balance_terms(dry_start, dry_end).residual_J);
      EXPECT_LT(dry_error_J, 2e-3 * kinetic_J);
      EXPECT_LT(std::abs(t.residual_J), 1.5 * dry_error_J + 1e-6 * kinetic_J);
    }
  }
}

}  // namespace
}  // namespace stirdem
