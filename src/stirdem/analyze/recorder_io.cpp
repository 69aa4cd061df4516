// SPDX-License-Identifier: MIT
// The recorders' sums as bytes, for checkpoints: only what they have summed so far; what they
// are made from (grids, maps, classes) comes again from the case.
#include "stirdem/analyze/fields.hpp"
#include "stirdem/analyze/power_sampler.hpp"
#include "stirdem/analyze/spectra.hpp"
#include "stirdem/analyze/wear_recorder.hpp"

namespace stirdem {

// Cells and sums of doubles only: whole, with no padding.
template <>
struct IsPacked<FieldCell> : std::true_type {};
static_assert(sizeof(FieldCell) % sizeof(double) == 0 && alignof(FieldCell) == alignof(double));
template <>
struct IsPacked<WearSums> : std::true_type {};
static_assert(sizeof(WearSums) % sizeof(double) == 0 && alignof(WearSums) == alignof(double));
template <>
struct IsPacked<SpectrumAnalyzer::Bin> : std::true_type {};
static_assert(sizeof(SpectrumAnalyzer::Bin) == 16);

namespace {

// Reads a vector that must keep the length it was made with.
template <class T>
void get_same_length(ByteReader& in, std::vector<T>& v, const char* what) {
  const std::size_t n = v.size();
  in.get_vector(v);
  if (v.size() != n) in.fail(std::string("another number of ") + what);
}

}  // namespace

void PowerSampler::save(ByteWriter& out) const {
  out.put(interval_start_s_);
  save_ledger(out, interval_start_);
  save_ledger(out, window_start_);
  out.put(torque_sum_);
  out.put(static_cast<std::int64_t>(torque_steps_));
  out.put(static_cast<std::uint64_t>(samples_.size()));
  for (const PowerSample& s : samples_) {
    out.put(s.time_s), out.put(s.torque_N_m), out.put(s.power_W), out.put(s.channel_W.J);
    out.put(s.kinetic_change_W), out.put(s.potential_change_W), out.put(s.elastic_change_W);
    out.put(s.kinetic_J), out.put(s.balance_error_W);
    out.put_vector(s.surface_power_W);
    out.put_vector(s.surface_dissipation_W);
    out.put_vector(s.swirl);
  }
}

void PowerSampler::load(ByteReader& in) {
  in.get(interval_start_s_);
  load_ledger(in, interval_start_);
  load_ledger(in, window_start_);
  in.get(torque_sum_);
  torque_steps_ = static_cast<long>(in.get<std::int64_t>());
  samples_.resize(in.length(sizeof(PowerSample)));
  for (PowerSample& s : samples_) {
    in.get(s.time_s), in.get(s.torque_N_m), in.get(s.power_W), in.get(s.channel_W.J);
    in.get(s.kinetic_change_W), in.get(s.potential_change_W), in.get(s.elastic_change_W);
    in.get(s.kinetic_J), in.get(s.balance_error_W);
    in.get_vector(s.surface_power_W);
    in.get_vector(s.surface_dissipation_W);
    in.get_vector(s.swirl);
  }
}

void SpectrumAnalyzer::Row::save(ByteWriter& out) const {
  out.put(first_);
  out.put_vector(run_);
  out.put(zero_);
  out.put(static_cast<std::uint64_t>(far_.size()));
  for (const auto& [k, bin] : far_) out.put(k), out.put(bin);
}

void SpectrumAnalyzer::Row::load(ByteReader& in) {
  in.get(first_);
  in.get_vector(run_);
  if (run_.size() > kMaxRun) in.fail("a spectrum row longer than its most");
  in.get(zero_);
  far_.clear();
  for (std::uint64_t n = in.length(sizeof(int) + sizeof(Bin)); n > 0; --n) {
    const int k = in.get<int>();
    in.get(far_[k]);
  }
}

void SpectrumAnalyzer::save(ByteWriter& out) const {
  out.put(events_);
  out.put(static_cast<std::uint64_t>(bins_.size()));
  for (const auto& [key, r] : bins_) {
    out.put(static_cast<int>(key.measure)), out.put(static_cast<int>(key.kind));
    out.put(key.species), out.put(key.size_class);
    r.save(out);
  }
  out.put(static_cast<std::uint64_t>(legacy_counts_.size()));
  for (const auto& [k, count] : legacy_counts_) out.put(k), out.put(count);
}

void SpectrumAnalyzer::load(ByteReader& in) {
  in.get(events_);
  bins_.clear();
  std::fill(row_of_.begin(), row_of_.end(), nullptr);
  for (std::uint64_t n = in.length(4 * sizeof(int)); n > 0; --n) {
    Key key{};
    const int measure = in.get<int>();
    const int kind = in.get<int>();
    if (measure < 0 || measure > 2 || kind < 0 || kind >= static_cast<int>(kContactKindCount))
      in.fail("a spectrum row of no known measure or contact kind");
    key.measure = static_cast<SpectrumMeasure>(measure);
    key.kind = static_cast<ContactKind>(kind);
    in.get(key.species), in.get(key.size_class);
    if (key.species < -1 || key.species >= static_cast<int>(species_.size()) ||
        key.size_class < -1 || key.size_class + 1 >= static_cast<int>(size_slots_))
      in.fail("a spectrum row of no known species or size class");
    row(key).load(in);
  }
  legacy_counts_.clear();
  for (std::uint64_t n = in.length(sizeof(int) + sizeof(std::uint64_t)); n > 0; --n) {
    const int k = in.get<int>();
    in.get(legacy_counts_[k]);
  }
}

void FieldRecorder::save(ByteWriter& out) const {
  for (const FieldFrame& f : frames_) out.put_vector(f.cells);
  out.put(start_s_), out.put(end_s_), out.put(next_sample_s_), out.put(samples_);
}

void FieldRecorder::load(ByteReader& in) {
  for (FieldFrame& f : frames_) get_same_length(in, f.cells, "field cells");
  in.get(start_s_), in.get(end_s_), in.get(next_sample_s_), in.get(samples_);
}

void WearRecorder::save(ByteWriter& out) const {
  for (const SurfaceMap& m : maps_) out.put_vector(m.cells());
  out.put_vector(beads_);
  out.put(start_s_), out.put(end_s_);
}

void WearRecorder::load(ByteReader& in) {
  for (SurfaceMap& m : maps_) get_same_length(in, m.cells(), "surface cells");
  get_same_length(in, beads_, "beads");
  in.get(start_s_), in.get(end_s_);
}

}  // namespace stirdem
