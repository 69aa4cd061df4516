// SPDX-License-Identifier: MIT
#pragma once

#include <cmath>
#include <limits>
#include <vector>

#include "stirdem/core/byte_stream.hpp"
#include "stirdem/engine/simulation.hpp"

namespace stirdem {

// Each bead's contact losses since the last time they were taken, from the contact increments
// (the simulation must record them): a bead-bead contact's half to each bead, a wall's or the
// stirrer's all to the bead, so that the beads' sum is the contacts' whole dissipation.
class BeadLosses {
 public:
  explicit BeadLosses(double start_s) : since_s_(start_s) {}
  void on_step(const Simulation& sim) {
    for (const ContactIncrement& inc : sim.step_increments()) {
      const double loss_J = inc.energy_J.losses();
      const bool pair = inc.kind == ContactKind::bead_bead;
      add(inc.particle_id, pair ? 0.5 * loss_J : loss_J);
      if (pair) add(inc.partner, 0.5 * loss_J);
    }
  }
  // The mean dissipated power of each bead (by index) since the last call (or the start), and
  // a fresh start; NaN where no time has passed.
  std::vector<double> take_power_W(const Simulation& sim) {
    const ParticleStore& p = sim.particles();
    const double span_s = sim.time_s() - since_s_;
    std::vector<double> power(p.size(), std::numeric_limits<double>::quiet_NaN());
    if (span_s > 0.0)
      for (std::size_t i = 0; i < p.size(); ++i)
        power[i] = (p.id[i] < loss_J_.size() ? loss_J_[p.id[i]] : 0.0) / span_s;
    loss_J_.assign(loss_J_.size(), 0.0);
    since_s_ = sim.time_s();
    return power;
  }
  void save(ByteWriter& out) const {
    out.put(since_s_);
    out.put_vector(loss_J_);
  }
  void load(ByteReader& in) {
    in.get(since_s_);
    in.get_vector(loss_J_);
  }

 private:
  void add(std::uint32_t id, double J) {
    if (id >= loss_J_.size()) loss_J_.resize(id + 1, 0.0);
    loss_J_[id] += J;
  }
  double since_s_;
  std::vector<double> loss_J_;  // by particle id
};

}  // namespace stirdem
