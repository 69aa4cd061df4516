// SPDX-License-Identifier: MIT
#pragma once

#include <array>
#include <map>
#include <string>
#include <vector>

#include "stirdem/contact/contact_state.hpp"
#include "stirdem/core/byte_stream.hpp"
#include "stirdem/particles/charge.hpp"

namespace stirdem {

// Energy classes: log classes (a number per decade, edges at 10^(k/n) J) or linear classes
// of a width w, class k holding (k-1) w < E <= k w as the legacy spectrum does (class 0 holds
// E = 0).
struct EnergyClasses {
  bool log = true;
  double classes_per_decade = 5.0;
  double width_J = 0.05;

  static constexpr int zero_class = -100000;  // the log class of a zero energy

  int index_of(double energy_J) const;
  double lower_J(int k) const;
  double upper_J(int k) const;
};

enum class SpectrumMeasure { normal, tangential, total };

// Collision energy spectra of a mill run: for each finished contact event, its normal
// (normal dashpot), tangential (tangential dashpot + sliding) and total dissipated energy,
// counted by energy class, by contact kind, and by species and size class. The "all" rows
// count each event once; the per-species rows take the view of each bead in it, so a
// bead-bead event counts for both beads, each with half its energy.
class SpectrumAnalyzer {
 public:
  // `legacy_width_J`: the class width of the legacy spectrum (below).
  SpectrumAnalyzer(EnergyClasses classes, std::vector<Species> species, double legacy_width_J);
  void add(const ContactEvent& e);
  std::uint64_t events(ContactKind kind) const { return events_[index_of(kind)]; }

  struct Bin {
    std::uint64_t events = 0;
    double energy_J = 0.0;
  };
  struct Key {
    SpectrumMeasure measure;
    ContactKind kind;
    int species;     // -1: all
    int size_class;  // -1: all
    auto operator<=>(const Key&) const = default;
  };
  // The bins of one row by energy class: the classes an event has reached lie close together,
  // so they are kept as one run from the lowest (no tree to search per event), the zero class
  // (EnergyClasses::index_of of a zero energy) apart. A class that would stretch the run beyond
  // kMaxRun classes (an energy far off the others, in linear classes) goes to a map instead,
  // and the run stops growing.
  class Row {
   public:
    Bin& operator[](int k);
    // f(class, bin) for each class with events, in ascending order of class.
    template <class F>
    void for_each(F&& f) const {
      if (zero_.events > 0) f(EnergyClasses::zero_class, zero_);
      auto above = far_.lower_bound(first_);
      for (auto it = far_.begin(); it != above; ++it) f(it->first, it->second);
      for (std::size_t i = 0; i < run_.size(); ++i)
        if (run_[i].events > 0) f(first_ + static_cast<int>(i), run_[i]);
      for (; above != far_.end(); ++above) f(above->first, above->second);
    }
    static constexpr std::size_t kMaxRun = 1 << 14;
    void save(ByteWriter& out) const;
    void load(ByteReader& in);
    void drop(const Row& earlier);  // (its events by class taken out)

   private:
    int first_ = 0;
    std::vector<Bin> run_;
    Bin zero_;
    std::map<int, Bin> far_;
  };
  // f(key, row) for each row, in key order (measure, kind, species, size class).
  template <class F>
  void for_each_row(F&& f) const {
    for (const auto& [key, r] : bins_) f(key, r);
  }
  const EnergyClasses& classes() const { return classes_; }
  const std::vector<Species>& species() const { return species_; }
  // The events by class of their normal (damping) energy in linear classes of the legacy width,
  // as the seed's mill program counted them.
  const EnergyClasses& legacy_classes() const { return legacy_classes_; }
  const std::map<int, std::uint64_t>& legacy_counts() const { return legacy_counts_; }

  // What it has summed so far, as bytes (a checkpoint), and back into one made for the same
  // case (std::runtime_error when the bytes do not fit it).
  void save(ByteWriter& out) const;
  void load(ByteReader& in);
  // Takes out what `earlier` (this recorder's own state at an earlier step, from save() and
  // load()) had summed: the window then starts where that state ended (recorder_window.cpp).
  void drop_before(const SpectrumAnalyzer& earlier);

 private:
  // The row of a key, found in the map once and then through row_of_ (map nodes stay put).
  Row& row(const Key& key);
  static void add_to(Row& row, int energy_class, double energy_J);

  EnergyClasses classes_;
  std::vector<Species> species_;
  std::map<Key, Row> bins_;
  std::size_t size_slots_ = 1;  // the most size classes of a species, + 1 for "all"
  std::vector<Row*> row_of_;    // (measure, kind, species + 1, size class + 1) -> row
  EnergyClasses legacy_classes_;
  std::map<int, std::uint64_t> legacy_counts_;  // counted as they come: a run's events are many
  std::array<std::uint64_t, kContactKindCount> events_{};
};

const char* measure_name(SpectrumMeasure m);

}  // namespace stirdem
