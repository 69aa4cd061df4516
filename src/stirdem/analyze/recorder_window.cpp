// SPDX-License-Identifier: MIT
// The recorders' windows started later: what an earlier state of the same recorder had summed
// is taken out of the sums, so that a run can start its sampling window where a transient
// detector, looking back, says the power had settled (mill_job.cpp). Every recorded quantity
// is a sum over the window, so the difference is what a recorder started then would hold (to
// round-off), the contact events that close in the window counted whole as always.
#include <stdexcept>

#include "stirdem/analyze/fields.hpp"
#include "stirdem/analyze/power_sampler.hpp"
#include "stirdem/analyze/spectra.hpp"
#include "stirdem/analyze/wear_recorder.hpp"

namespace stirdem {

namespace {

void subtract(FieldCell& a, const FieldCell& b) {
  a.channel_J = a.channel_J - b.channel_J;
  for (std::size_t k = 0; k < kContactKindCount; ++k) a.loss_by_kind_J[k] -= b.loss_by_kind_J[k];
  a.impacts -= b.impacts;
  a.particles -= b.particles;
  a.volume_m3 -= b.volume_m3;
  a.velocity_m_s -= b.velocity_m_s;
  a.relative_theta_velocity_m_s -= b.relative_theta_velocity_m_s;
  a.speed2_m2_s2 -= b.speed2_m2_s2;
}

void subtract(WearSums& a, const WearSums& b) {
  a.channel_J = a.channel_J - b.channel_J;
  a.archard_N_m -= b.archard_N_m;
  a.impact_normal_J -= b.impact_normal_J;
  a.impact_shear_J -= b.impact_shear_J;
  a.impact_shear_above_J -= b.impact_shear_above_J;
  a.impacts -= b.impacts;
}

template <class T>
void subtract_all(std::vector<T>& a, const std::vector<T>& b) {
  if (a.size() != b.size())
    throw std::invalid_argument("a recorder's earlier state of another size");
  for (std::size_t k = 0; k < a.size(); ++k) subtract(a[k], b[k]);
}

}  // namespace

void PowerSampler::drop_before(const PowerSampler& earlier) {
  const std::size_t n = earlier.samples_.size();
  if (n > samples_.size() || earlier.torque_steps_ != 0)
    throw std::invalid_argument("a power sampler's earlier state is not one between intervals");
  samples_.erase(samples_.begin(), samples_.begin() + static_cast<std::ptrdiff_t>(n));
  window_start_ = earlier.interval_start_;
}

void SpectrumAnalyzer::Row::drop(const Row& earlier) {
  earlier.for_each([&](int k, const Bin& b) {
    Bin& mine = (*this)[k];
    mine.events -= b.events;
    mine.energy_J = mine.events == 0 ? 0.0 : mine.energy_J - b.energy_J;
    if (mine.events == 0) far_.erase(k);  // (a run's empty classes are skipped anyway)
  });
}

void SpectrumAnalyzer::drop_before(const SpectrumAnalyzer& earlier) {
  for (std::size_t k = 0; k < events_.size(); ++k) events_[k] -= earlier.events_[k];
  for (const auto& [key, r] : earlier.bins_) row(key).drop(r);
  for (const auto& [k, count] : earlier.legacy_counts_)
    if ((legacy_counts_[k] -= count) == 0) legacy_counts_.erase(k);
}

void FieldRecorder::drop_before(const FieldRecorder& earlier) {
  if (frames_.size() != earlier.frames_.size())
    throw std::invalid_argument("a field recorder's earlier state of other frames");
  for (std::size_t f = 0; f < frames_.size(); ++f)
    subtract_all(frames_[f].cells, earlier.frames_[f].cells);
  samples_ -= earlier.samples_;
  start_s_ = earlier.end_s_;
}

void WearRecorder::drop_before(const WearRecorder& earlier) {
  if (maps_.size() != earlier.maps_.size())
    throw std::invalid_argument("a wear recorder's earlier state of other maps");
  for (std::size_t m = 0; m < maps_.size(); ++m)
    subtract_all(maps_[m].cells(), earlier.maps_[m].cells());
  subtract_all(beads_, earlier.beads_);
  start_s_ = earlier.end_s_;
}

}  // namespace stirdem
