// SPDX-License-Identifier: MIT
#include "stirdem/analyze/spectra.hpp"

#include <cmath>

namespace stirdem {

namespace {
// Energies at or below this are "no loss" (an elastic touch): log class of its own.
constexpr double zero_energy_J = 1e-300;
}  // namespace

int EnergyClasses::index_of(double energy_J) const {
  if (log) {
    if (energy_J <= zero_energy_J) return zero_class;
    return static_cast<int>(std::floor(std::log10(energy_J) * classes_per_decade));
  }
  if (energy_J <= 0.0) return 0;
  return static_cast<int>(std::ceil(energy_J / width_J));
}

double EnergyClasses::lower_J(int k) const {
  if (log) return k == zero_class ? 0.0 : std::pow(10.0, k / classes_per_decade);
  return k == 0 ? 0.0 : (k - 1) * width_J;
}

double EnergyClasses::upper_J(int k) const {
  if (log) return k == zero_class ? 0.0 : std::pow(10.0, (k + 1) / classes_per_decade);
  return k * width_J;
}

const char* measure_name(SpectrumMeasure m) {
  switch (m) {
    case SpectrumMeasure::normal:
      return "normal";
    case SpectrumMeasure::tangential:
      return "tangential";
    case SpectrumMeasure::total:
      return "total";
  }
  return "unknown";
}

SpectrumAnalyzer::SpectrumAnalyzer(EnergyClasses classes, std::vector<Species> species,
                                   double legacy_width_J)
    : classes_(classes), species_(std::move(species)), legacy_classes_{false, 0.0, legacy_width_J} {
  for (const Species& sp : species_)
    size_slots_ = std::max(size_slots_, sp.sizes.class_count() + 1);
  row_of_.assign(3 * 3 * (species_.size() + 1) * size_slots_, nullptr);
}

SpectrumAnalyzer::Row& SpectrumAnalyzer::row(const Key& key) {
  const std::size_t slot =
      ((static_cast<std::size_t>(key.measure) * 3 + static_cast<std::size_t>(key.kind)) *
           (species_.size() + 1) +
       static_cast<std::size_t>(key.species + 1)) *
          size_slots_ +
      static_cast<std::size_t>(key.size_class + 1);
  Row*& r = row_of_[slot];
  if (r == nullptr) r = &bins_[key];
  return *r;
}

SpectrumAnalyzer::Bin& SpectrumAnalyzer::Row::operator[](int k) {
  if (k == EnergyClasses::zero_class) return zero_;
  if (run_.empty() && far_.empty()) first_ = k;
  const long offset = static_cast<long>(k) - first_;
  if (offset >= 0 && offset < static_cast<long>(run_.size()))
    return run_[static_cast<std::size_t>(offset)];
  const long low = std::min<long>(offset, 0);
  const long high = std::max<long>(offset + 1, static_cast<long>(run_.size()));
  if (!far_.empty() || static_cast<std::size_t>(high - low) > kMaxRun) return far_[k];
  if (low < 0) {
    run_.insert(run_.begin(), static_cast<std::size_t>(-low), Bin{});
    first_ = k;
  } else {
    run_.resize(static_cast<std::size_t>(high));
  }
  return run_[static_cast<std::size_t>(offset - low)];
}

void SpectrumAnalyzer::add_to(Row& row, int energy_class, double energy_J) {
  Bin& b = row[energy_class];
  ++b.events;
  b.energy_J += energy_J;
}

void SpectrumAnalyzer::add(const ContactEvent& e) {
  ++events_[index_of(e.kind)];
  ++legacy_counts_[legacy_classes_.index_of(e.energy_J[Channel::normal_damping])];
  const double energies[3] = {e.normal_dissipation_J(), e.tangential_dissipation_J(),
                              e.total_dissipation_J()};
  auto species_of = [&](int material) {
    for (std::size_t s = 0; s < species_.size(); ++s)
      if (species_[s].material == material) return static_cast<int>(s);
    return -1;
  };
  const bool pair = e.kind == ContactKind::bead_bead;
  for (int m = 0; m < 3; ++m) {
    const auto measure = static_cast<SpectrumMeasure>(m);
    const int whole_class = classes_.index_of(energies[m]);
    add_to(row({measure, e.kind, -1, -1}), whole_class, energies[m]);
    // Each bead's view: half of a bead-bead event's energy is its own.
    const double share_J = pair ? 0.5 * energies[m] : energies[m];
    const int share_class = pair ? classes_.index_of(share_J) : whole_class;
    const int si = species_of(e.material_i);
    if (si >= 0) {
      const auto size = static_cast<int>(species_[si].sizes.class_of(2.0 * e.radius_i_m));
      add_to(row({measure, e.kind, si, size}), share_class, share_J);
    }
    if (pair) {
      const int sj = species_of(e.material_j);
      if (sj >= 0) {
        const auto size = static_cast<int>(species_[sj].sizes.class_of(2.0 * e.radius_j_m));
        add_to(row({measure, e.kind, sj, size}), share_class, share_J);
      }
    }
  }
}

}  // namespace stirdem
