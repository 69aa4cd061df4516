// SPDX-License-Identifier: MIT
#pragma once

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>

#include "stirdem/engine/simulation.hpp"
#include "stirdem/geometry/stirred_mill.hpp"

namespace stirdem {

// The particle, of lowest id, for which `bad(i)` holds, if any.
template <class Bad>
std::optional<std::size_t> first_by_id(const ParticleStore& p, Bad&& bad) {
  std::optional<std::size_t> first;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (bad(i) && (!first || p.id[i] < p.id[*first])) first = i;
  return first;
}

inline const std::string& material_of(const Simulation& sim, std::uint32_t particle_id) {
  const ParticleStore& p = sim.particles();
  std::size_t i = 0;
  while (i + 1 < p.size() && p.id[i] != particle_id) ++i;
  return sim.setup().materials[static_cast<std::size_t>(p.material[i])].name;
}

// A run that blew up stops: the kinetic energy, summed every step anyway, turns non-finite with
// the first particle that does, so the check costs nothing until then. The message names the
// particle, its material, the step and the time.
inline std::optional<std::string> blow_up(const Simulation& sim) {
  if (std::isfinite(sim.ledger().kinetic_J())) return std::nullopt;
  const auto b = sim.find_non_finite();
  const std::string who = b ? fmt::format("particle {} ({}) has a non-finite {}", b->particle_id,
                                          material_of(sim, b->particle_id), b->what)
                            : std::string("the kinetic energy is not finite");
  return fmt::format(
      "blew up at step {}, t = {:.6g} s: {} (a time step too long for the contacts, or a force "
      "without bound)",
      sim.step_count(), sim.time_s(), who);
}

// Every kDeepCheckSteps steps, a look at the contacts: an overlap deeper than
// kMaxOverlapFraction of the smaller radius means contacts far too soft for their load (beads
// sink through each other and through walls).
inline constexpr std::uint64_t kDeepCheckSteps = 200;
inline constexpr double kMaxOverlapFraction = 0.5;
inline std::optional<std::string> too_deep(const Simulation& sim) {
  if (sim.step_count() % kDeepCheckSteps != 0) return std::nullopt;
  const Simulation::Overlap o = sim.deepest_overlap();
  if (!(o.fraction > kMaxOverlapFraction)) return std::nullopt;
  const std::string partner = o.with_shape ? "shape \"" + sim.setup().shapes[o.partner].name + "\""
                                           : fmt::format("particle {}", o.partner);
  return fmt::format(
      "blew up at step {}, t = {:.6g} s: particle {} ({}) is {:.0f} % of its radius inside {} "
      "(more than {:.0f} %: the contacts are far too soft for their load)",
      sim.step_count(), sim.time_s(), o.particle_id, material_of(sim, o.particle_id),
      100 * o.fraction, partner, 100 * kMaxOverlapFraction);
}

// A mill's particles stay in its chamber: within a radius of the wall, the floor and the lid
// (a chamber without a lid: a chamber diameter above the top). Checked every kDeepCheckSteps
// steps; a particle that passed through a wall in one step is caught here.
inline std::optional<std::string> outside_chamber(const Simulation& sim, const StirredMill& mill) {
  if (sim.step_count() % kDeepCheckSteps != 0) return std::nullopt;
  const ParticleStore& p = sim.particles();
  const double top_m = mill.chamber_height_m + (mill.lid ? 0.0 : mill.chamber_diameter_m);
  const auto first = first_by_id(p, [&](std::size_t i) {
    const Vec3 x = mill.to_mill(p.position_m[i]);
    const double r = p.radius_m[i];
    return !(std::hypot(x.x, x.y) <= 0.5 * mill.chamber_diameter_m + r && x.z >= -r &&
             x.z <= top_m + r);
  });
  if (!first) return std::nullopt;
  const Vec3& x = p.position_m[*first];
  return fmt::format(
      "blew up at step {}, t = {:.6g} s: particle {} ({}) left the chamber, at ({:.4g}, {:.4g}, "
      "{:.4g}) m (it passed through a wall: contacts too soft, or too fast for the time step)",
      sim.step_count(), sim.time_s(), p.id[*first], material_of(sim, p.id[*first]), x.x, x.y, x.z);
}

// Every kDeepCheckSteps steps, the particles' speeds: one that moves more than
// kMaxStepFraction of its radius in a step passes through what it should hit (a bead fired at
// 1e8 m/s flew 500 km through the floor).
inline constexpr double kMaxStepFraction = 0.5;
inline std::optional<std::string> too_fast(const Simulation& sim) {
  if (sim.step_count() % kDeepCheckSteps != 0) return std::nullopt;
  const ParticleStore& p = sim.particles();
  const double dt = sim.settings().time_step_s;
  const auto first = first_by_id(p, [&](std::size_t i) {
    return norm(p.velocity_m_s[i]) * dt > kMaxStepFraction * p.radius_m[i];
  });
  if (!first) return std::nullopt;
  const double speed = norm(p.velocity_m_s[*first]);
  return fmt::format(
      "blew up at step {}, t = {:.6g} s: particle {} ({}) moves {:.3g} of its radius in a step "
      "({:.4g} m/s; more than {:g}: it passes through what it should hit, a time step too long "
      "for the speeds)",
      sim.step_count(), sim.time_s(), p.id[*first], material_of(sim, p.id[*first]),
      speed * dt / p.radius_m[*first], speed, kMaxStepFraction);
}

// Over each window of kEnergyBalanceWindowSteps steps, the energy balance (work in = change of
// stored + losses): a residual above kMaxBalanceError of the window's largest flow (the work in,
// the losses, the change of stored energy, the kinetic and elastic energy at either end) means
// the integration has lost the physics (gravity of 1e6 m/s2 gave a balance error of 2700 %). A
// sound run's residual is 1e-3 of that or less, so the limit leaves a wide margin. (Not
// ChunkSchedule::kBalanceSteps, the threads' rebalancing.)
inline constexpr std::uint64_t kEnergyBalanceWindowSteps = 2000;
inline constexpr double kMaxBalanceError = 0.5;
class BalanceWatch {
 public:
  explicit BalanceWatch(const Simulation& sim)
      : from_(sim.ledger()), from_step_(sim.step_count()) {}
  std::optional<std::string> check(const Simulation& sim) {
    if (sim.step_count() < from_step_ + kEnergyBalanceWindowSteps) return std::nullopt;
    const EnergyLedger& to = sim.ledger();
    const BalanceTerms b = balance_terms(from_, to);
    const double scale =
        std::max({std::abs(b.work_in_J), std::abs(b.dissipated_J), std::abs(b.stored_change_J),
                  from_.kinetic_J(), to.kinetic_J(), from_.elastic_J(), to.elastic_J()});
    const double error = std::abs(b.residual_J) / scale;
    const std::uint64_t from_step = from_step_;
    from_ = to;
    from_step_ = sim.step_count();
    if (!(scale > 0.0) || error <= kMaxBalanceError) return std::nullopt;
    return fmt::format(
        "blew up at step {}, t = {:.6g} s: the energy balance over steps {} to {} is off by "
        "{:.3g} J, {:.0f} % of its largest flow (more than {:.0f} %: a time step too long for "
        "the forces)",
        sim.step_count(), sim.time_s(), from_step, sim.step_count(), b.residual_J, 100 * error,
        100 * kMaxBalanceError);
  }

 private:
  EnergyLedger from_;
  std::uint64_t from_step_;
};

// A scene's particles stay in the box of run.bounds_min_m and bounds_max_m, when given (checked
// every kDeepCheckSteps steps).
inline std::optional<std::string> outside_bounds(const Simulation& sim, const Vec3& lo,
                                                 const Vec3& hi) {
  if (sim.step_count() % kDeepCheckSteps != 0) return std::nullopt;
  const ParticleStore& p = sim.particles();
  const auto first =
      first_by_id(p, [&](std::size_t i) { return !inside_box(p.position_m[i], lo, hi); });
  if (!first) return std::nullopt;
  const Vec3& x = p.position_m[*first];
  return fmt::format(
      "blew up at step {}, t = {:.6g} s: particle {} ({}) left the bounds (run.bounds_min_m, "
      "bounds_max_m), at ({:.4g}, {:.4g}, {:.4g}) m",
      sim.step_count(), sim.time_s(), p.id[*first], material_of(sim, p.id[*first]), x.x, x.y, x.z);
}

// A solved slurry whose flow turned non-finite or ran away (its coupling says which cell).
inline std::optional<std::string> fluid_blow_up(const Simulation& sim) {
  const SolvedSlurry* fluid = std::get_if<SolvedSlurry>(&sim.coupling());
  if (fluid == nullptr || fluid->problem().empty()) return std::nullopt;
  return fmt::format("blew up at step {}, t = {:.6g} s: {}", sim.step_count(), sim.time_s(),
                     fluid->problem());
}

// What the watchdog checks after a step, the first problem it finds.
inline std::optional<std::string> watchdog(const Simulation& sim) {
  if (auto why = fluid_blow_up(sim)) return why;
  if (auto why = blow_up(sim)) return why;
  if (auto why = too_deep(sim)) return why;
  return too_fast(sim);
}

// Exit status of a run stopped by the watchdog (a signal gives 130).
inline constexpr int kBlowUpExitStatus = 3;

}  // namespace stirdem
