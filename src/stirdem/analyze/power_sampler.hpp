// SPDX-License-Identifier: MIT
#pragma once

#include <vector>

#include "stirdem/dynamics/energy_ledger.hpp"
#include "stirdem/engine/simulation.hpp"

namespace stirdem {

// One sampling interval of a mill run: the stirrer's mean torque and power and where the
// energy went, as rates in W: power = losses + change of stored - model work + balance error.
struct PowerSample {
  double time_s = 0.0;  // end of the interval
  double torque_N_m = 0.0;
  double power_W = 0.0;       // work of the stirrer over the interval / its length
  ChannelEnergies channel_W;  // every channel's rate
  double kinetic_change_W = 0.0;
  double potential_change_W = 0.0;
  double elastic_change_W = 0.0;
  double kinetic_J = 0.0;        // at the end of the interval
  double balance_error_W = 0.0;  // (work + model work - change of stored - losses) / interval
  std::vector<double> surface_power_W;        // the work of each shape / interval
  std::vector<double> surface_dissipation_W;  // the losses in each shape's contacts / interval
  // A solved slurry's swirl at the end of the interval: u_theta / (omega r) at kSwirlRadii
  // radii (swirl_radius_m), each the mean over theta and the slurry's height; else empty.
  std::vector<double> swirl;

  double dissipation_W() const { return channel_W.losses(); }
};

// The radii a solved slurry's swirl is sampled at: the middles of five equal rings from the
// shaft to the wall.
inline constexpr int kSwirlRadii = 5;
inline double swirl_radius_m(double r_inner_m, double r_outer_m, int k) {
  return r_inner_m + (k + 0.5) / kSwirlRadii * (r_outer_m - r_inner_m);
}

// Cuts the run into intervals of `interval_s` and records a PowerSample for each. The power
// is the stirrer group's work from the energy ledger (the same numbers the balance uses); the
// torque is the mean over the interval's steps of the torque that drives the stirrer.
class PowerSampler {
 public:
  PowerSampler(const Simulation& sim, int group, double interval_s);
  // Returns true when an interval closed at this step.
  bool on_step(const Simulation& sim);
  const std::vector<PowerSample>& samples() const { return samples_; }
  const EnergyLedger& window_start() const { return window_start_; }

  // What it has summed so far, as bytes (a checkpoint), and back into one made for the same
  // case (std::runtime_error when the bytes do not fit it).
  void save(ByteWriter& out) const;
  void load(ByteReader& in);
  // Takes out what `earlier` (this recorder's own state as an interval closed, from save() and
  // load()) had summed: the window then starts where that state ended (recorder_window.cpp).
  void drop_before(const PowerSampler& earlier);

 private:
  int group_;
  double interval_s_;
  double interval_start_s_;
  EnergyLedger interval_start_;
  EnergyLedger window_start_;
  double torque_sum_ = 0.0;
  long torque_steps_ = 0;
  std::vector<PowerSample> samples_;
};

}  // namespace stirdem
