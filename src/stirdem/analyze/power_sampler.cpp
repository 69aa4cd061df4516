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
  PowerSample s;
  s.time_s = sim.time_s();
  s.torque_N_m = torque_sum_ / static_cast<double>(torque_steps_);
  s.power_W = (b.group_work_J[g] - a.group_work_J[g]) / elapsed;
  s.normal_damping_W = (b.normal_damping_J - a.normal_damping_J) / elapsed;
  s.tangential_damping_W = (b.tangential_damping_J - a.tangential_damping_J) / elapsed;
  s.sliding_W = (b.sliding_J - a.sliding_J) / elapsed;
  s.rolling_W = (b.rolling_J - a.rolling_J) / elapsed;
  s.kinetic_J = b.kinetic_J();
  s.balance_error_W = balance_residual_J(a, b) / elapsed;
  samples_.push_back(s);
  interval_start_ = b;
  interval_start_s_ = sim.time_s();
  torque_sum_ = 0.0;
  torque_steps_ = 0;
  return true;
}

}  // namespace stirdem
