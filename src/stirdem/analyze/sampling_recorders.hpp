// SPDX-License-Identifier: MIT
#pragma once

#include "stirdem/analyze/power_sampler.hpp"
#include "stirdem/analyze/spectra.hpp"
#include "stirdem/case/mill_case.hpp"
#include "stirdem/engine/simulation.hpp"

namespace stirdem {

// What the sampling stage of a mill run records after every step: the power intervals and the
// energy spectra of the contact events. `stirdem run` and the benchmark both step through this.
class SamplingRecorders {
 public:
  SamplingRecorders(const Simulation& sim, const MillCase& c)
      : power_(sim, c.stirrer_group, c.power_interval_s),
        spectra_(
            {c.spectrum_classes == SpectrumClasses::log, c.classes_per_decade, c.class_width_J},
            c.species, c.class_width_J) {}
  void on_step(const Simulation& sim) {
    power_.on_step(sim);
    for (const ContactEvent& e : sim.step_events()) spectra_.add(e);
  }
  // Hands the contacts still open at the end of the window to the spectra.
  void close(Simulation& sim) {
    sim.close_open_contacts();
    for (const ContactEvent& e : sim.step_events()) spectra_.add(e);
  }
  const PowerSampler& power() const { return power_; }
  const SpectrumAnalyzer& spectra() const { return spectra_; }

 private:
  PowerSampler power_;
  SpectrumAnalyzer spectra_;
};

}  // namespace stirdem
