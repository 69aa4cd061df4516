// SPDX-License-Identifier: MIT
#pragma once

#include <fmt/format.h>

#include <cmath>
#include <optional>
#include <string>

#include "stirdem/engine/simulation.hpp"

namespace stirdem {

// A run that blew up stops: the kinetic energy, summed every step anyway, turns non-finite with
// the first particle that does, so the check costs nothing until then. The message names the
// particle, its material, the step and the time.
inline std::optional<std::string> blow_up(const Simulation& sim) {
  if (std::isfinite(sim.ledger().kinetic_J())) return std::nullopt;
  const auto b = sim.find_non_finite();
  const std::string who =
      b ? fmt::format("particle {} ({}) has a non-finite {}", b->particle_id,
                      sim.setup().materials[static_cast<std::size_t>(b->material)].name, b->what)
        : std::string("the kinetic energy is not finite");
  return fmt::format(
      "blew up at step {}, t = {:.6g} s: {} (a time step too long for the contacts, or a force "
      "without bound)",
      sim.step_count(), sim.time_s(), who);
}

// Exit status of a run stopped by the watchdog (a signal gives 130).
inline constexpr int kBlowUpExitStatus = 3;

}  // namespace stirdem
