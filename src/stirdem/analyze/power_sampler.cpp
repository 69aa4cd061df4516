// SPDX-License-Identifier: MIT
#include "stirdem/analyze/power_sampler.hpp"

namespace stirdem {

PowerSampler::PowerSampler(const Simulation& sim, int group, double interval_s)
    : group_(group),
      interval_s_(interval_s),
      interval_start_s_(sim.time_s()),
      interval_start_(sim.ledger()),
      window_start_(sim.ledger()) {}

bool PowerSampler::on_step(const Simulation& sim) {
  torque_sum_ += sim.group_loads()[static_cast<std::size_t>(group_)].torque_N_m;
  ++torque_steps_;
  const double elapsed = sim.time_s() - interval_start_s_;
  if (elapsed + 1e-9 * interval_s_ < interval_s_) return false;
  const EnergyLedger& a = interval_start_;
  const EnergyLedger& b = sim.ledger();
  const auto g = static_cast<std::size_t>(group_);
  const BalanceTerms t = balance_terms(a, b);
  PowerSample s;
  s.time_s = sim.time_s();
  s.torque_N_m = torque_sum_ / static_cast<double>(torque_steps_);
  s.power_W = (b.group_work_J[g] - a.group_work_J[g]) / elapsed;
  const ChannelEnergies change = b.channel_J - a.channel_J;
  for (std::size_t k = 0; k < kChannelCount; ++k) s.channel_W.J[k] = change.J[k] / elapsed;
  s.kinetic_change_W = t.kinetic_change_J / elapsed;
  s.potential_change_W = t.potential_change_J / elapsed;
  s.elastic_change_W = t.elastic_change_J / elapsed;
  s.kinetic_J = b.kinetic_J();
  s.balance_error_W = t.residual_J / elapsed;
  for (std::size_t k = 0; k < b.surface_work_J.size(); ++k) {
    s.surface_power_W.push_back((b.surface_work_J[k] - a.surface_work_J[k]) / elapsed);
    s.surface_dissipation_W.push_back(
        (b.surface_channel_J[k].losses() - a.surface_channel_J[k].losses()) / elapsed);
  }
  if (const SolvedSlurry* fluid = std::get_if<SolvedSlurry>(&sim.coupling())) {
    const double omega = sim.setup().groups[g].angular_speed_rad_s;
    const AnnulusGrid& grid = fluid->flow().grid();
    for (int k = 0; k < kSwirlRadii; ++k) {
      const double r = swirl_radius_m(grid.r_inner_m(), grid.r_outer_m(), k);
      s.swirl.push_back(omega != 0.0 ? fluid->mean_swirl_m_s(r) / (omega * r) : 0.0);
    }
  }
  samples_.push_back(s);
  interval_start_ = b;
  interval_start_s_ = sim.time_s();
  torque_sum_ = 0.0;
  torque_steps_ = 0;
  return true;
}

}  // namespace stirdem
