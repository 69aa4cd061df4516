// SPDX-License-Identifier: MIT
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

#include "stirdem/analyze/fields.hpp"
#include "stirdem/analyze/power_sampler.hpp"
#include "stirdem/analyze/spectra.hpp"
#include "stirdem/analyze/wear_recorder.hpp"
#include "stirdem/case/mill_case.hpp"
#include "stirdem/engine/simulation.hpp"

namespace stirdem {

// The lab frame's and the stirrer's field grids over a mill's chamber.
std::vector<FieldFrame> mill_field_frames(const MillCase& c);
// A map of every surface of a mill: the floor and lid polar, the wall by height, the pins and
// the shaft along their axes.
std::vector<SurfaceMap> mill_surface_maps(const MillCase& c);

// The steps between two placements of the open contacts' energy (fields.placement_interval_s).
inline std::uint64_t placement_steps(const MillCase& c, double time_step_s) {
  return std::max<std::uint64_t>(1, std::llround(c.fields.placement_interval_s / time_step_s));
}

// What the sampling stage of a mill run records after every step: the power intervals, the
// energy spectra of the contact events, and the fields and the wear sums where the case asks
// for them (they turn on the simulation's contact increments). `stirdem run` and the benchmark
// both step through this.
class SamplingRecorders {
 public:
  // `resumed`: for a simulation loaded from a checkpoint, which keeps its placement records
  // (load() then brings back the sums).
  SamplingRecorders(Simulation& sim, const MillCase& c, bool resumed = false)
      : power_(sim, c.stirrer_group, c.power_interval_s),
        spectra_(
            {c.spectrum_classes == SpectrumClasses::log, c.classes_per_decade, c.class_width_J},
            c.species, c.class_width_J) {
    if (c.fields.record)
      fields_.emplace(sim, mill_field_frames(c), c.fields.state_interval_s,
                      c.fields.gaussian_width_m);
    if (c.wear.record) wear_.emplace(sim, mill_surface_maps(c), c.wear.shear_impact_threshold_J);
    if (!resumed)
      sim.record_contact_increments(fields_ || wear_, placement_steps(c, c.settings.time_step_s));
  }
  void save(ByteWriter& out) const {
    power_.save(out);
    spectra_.save(out);
    if (fields_) fields_->save(out);
    if (wear_) wear_->save(out);
  }
  void load(ByteReader& in) {
    power_.load(in);
    spectra_.load(in);
    if (fields_) fields_->load(in);
    if (wear_) wear_->load(in);
  }
  // Takes out what `earlier` had recorded (these recorders as a power interval closed, saved
  // then and loaded into recorders made for the same case): the window then starts there.
  void drop_before(const SamplingRecorders& earlier) {
    power_.drop_before(earlier.power_);
    spectra_.drop_before(earlier.spectra_);
    if (fields_) fields_->drop_before(*earlier.fields_);
    if (wear_) wear_->drop_before(*earlier.wear_);
  }
  // True when a power interval closed at this step.
  bool on_step(const Simulation& sim) {
    const bool closed = power_.on_step(sim);
    for (const ContactEvent& e : sim.step_events()) spectra_.add(e);
    add_contacts(sim);
    if (fields_) fields_->sample_if_due(sim);
    return closed;
  }
  // Hands the contacts still open at the end of the window to the spectra, and their energy
  // not placed yet to the fields and the wear sums.
  void close(Simulation& sim) {
    sim.close_open_contacts();
    for (const ContactEvent& e : sim.step_events()) spectra_.add(e);
    add_contacts(sim);
  }
  const PowerSampler& power() const { return power_; }
  const SpectrumAnalyzer& spectra() const { return spectra_; }
  const std::optional<FieldRecorder>& fields() const { return fields_; }
  const std::optional<WearRecorder>& wear() const { return wear_; }

 private:
  // The fields' and the wear's sums of the step's increments, side by side on two threads where
  // both are recorded (each sums in increment order, so the sums do not depend on it).
  void add_contacts(const Simulation& sim) {
    const bool both = fields_ && wear_ && sim.settings().threads > 1;
#pragma omp parallel sections num_threads(2) if (both && sim.step_increments().size() > 64)
    {
#pragma omp section
      if (fields_) fields_->add_contacts(sim);
#pragma omp section
      if (wear_) wear_->on_step(sim);
    }
  }

  PowerSampler power_;
  SpectrumAnalyzer spectra_;
  std::optional<FieldRecorder> fields_;
  std::optional<WearRecorder> wear_;
};

}  // namespace stirdem
