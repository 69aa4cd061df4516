// SPDX-License-Identifier: MIT
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

#include "stirdem/core/byte_stream.hpp"

#include "stirdem/contact/energy_channels.hpp"

namespace stirdem {

// Where the particles' energy is stored at one step, declared once (the ledger, energy.csv and
// the summaries iterate it).
enum class Store : std::uint8_t {
  kinetic_translational,
  kinetic_rotational,
  gravitational,  // -sum (m - rho_f V) g . x (with the slurry's buoyancy)
  elastic_normal,
  elastic_tangential,
  elastic_rolling,
  fluid_kinetic,  // the solved slurry's
};
enum class StoreKind : std::uint8_t { kinetic, potential, elastic, fluid };
struct StoreInfo {
  Store store;
  std::string_view name;  // in files: `<name>_J`
  StoreKind kind;
};
inline constexpr std::array kStores{
    StoreInfo{Store::kinetic_translational, "kinetic_translational", StoreKind::kinetic},
    StoreInfo{Store::kinetic_rotational, "kinetic_rotational", StoreKind::kinetic},
    StoreInfo{Store::gravitational, "gravitational", StoreKind::potential},
    StoreInfo{Store::elastic_normal, "elastic_normal", StoreKind::elastic},
    StoreInfo{Store::elastic_tangential, "elastic_tangential", StoreKind::elastic},
    StoreInfo{Store::elastic_rolling, "elastic_rolling", StoreKind::elastic},
    StoreInfo{Store::fluid_kinetic, "fluid_kinetic", StoreKind::fluid},
};
inline constexpr std::size_t kStoreCount = kStores.size();
constexpr std::size_t index_of(Store s) {
  return static_cast<std::size_t>(s);
}

// Where the energy is, at one step (stored) and since the start (the channels, the work of the
// shape groups), in J, with the same flows split by surface (each shape) and for the
// bead-bead contacts. Filled by the engine; the balance
//   work in + model work = change of stored + losses
// holds to the integration error, and that error is what `balance_residual_J` reports.
struct EnergyLedger {
  std::array<double, kStoreCount> stored{};
  ChannelEnergies channel_J;
  std::vector<double> group_work_J;                // work done on the particles by each shape group
  std::vector<double> surface_work_J;              // ... by each shape
  std::vector<ChannelEnergies> surface_channel_J;  // the channels of each shape's contacts
  ChannelEnergies bead_bead_channel_J;             // the channels of the bead-bead contacts

  double& operator[](Store s) { return stored[index_of(s)]; }
  double operator[](Store s) const { return stored[index_of(s)]; }
  double stored_of(StoreKind kind) const {
    double sum = 0.0;
    bool first = true;
    for (std::size_t k = 0; k < kStoreCount; ++k)
      if (kStores[k].kind == kind) {
        sum = first ? stored[k] : sum + stored[k];
        first = false;
      }
    return sum;
  }
  double kinetic_J() const { return stored_of(StoreKind::kinetic); }
  double potential_J() const { return stored_of(StoreKind::potential); }
  double elastic_J() const { return stored_of(StoreKind::elastic); }
  double fluid_J() const { return stored_of(StoreKind::fluid); }  // (a solved slurry's)
  double stored_J() const { return kinetic_J() + potential_J() + elastic_J() + fluid_J(); }
  double dissipated_J() const { return channel_J.losses(); }
  double model_work_J() const { return channel_J.sum(ChannelRole::model_work); }
  double fluid_work_J() const { return channel_J.sum(ChannelRole::work_in); }
  // The shape groups' work and the slurry flow's (channels of role work_in).
  double work_in_J() const {
    double w = 0.0;
    for (double g : group_work_J) w += g;
    return w + channel_J.sum(ChannelRole::work_in);
  }
};

// The terms of the balance between two ledgers, in J: work in + model work = change of stored +
// losses + residual.
struct BalanceTerms {
  double work_in_J = 0.0;
  double model_work_J = 0.0;
  double kinetic_change_J = 0.0;
  double potential_change_J = 0.0;
  double elastic_change_J = 0.0;
  double stored_change_J = 0.0;
  double dissipated_J = 0.0;
  double residual_J = 0.0;
};
inline BalanceTerms balance_terms(const EnergyLedger& from, const EnergyLedger& to) {
  BalanceTerms b;
  b.work_in_J = to.work_in_J() - from.work_in_J();
  b.model_work_J = to.model_work_J() - from.model_work_J();
  b.kinetic_change_J = to.kinetic_J() - from.kinetic_J();
  b.potential_change_J = to.potential_J() - from.potential_J();
  b.elastic_change_J = to.elastic_J() - from.elastic_J();
  b.stored_change_J = to.stored_J() - from.stored_J();
  b.dissipated_J = to.dissipated_J() - from.dissipated_J();
  b.residual_J = (b.work_in_J + b.model_work_J) - (b.stored_change_J + b.dissipated_J);
  return b;
}
inline double balance_residual_J(const EnergyLedger& from, const EnergyLedger& to) {
  return balance_terms(from, to).residual_J;
}

// A ledger as bytes (checkpoints).
inline void put_channels(ByteWriter& out, const std::vector<ChannelEnergies>& v) {
  out.put(static_cast<std::uint64_t>(v.size()));
  for (const ChannelEnergies& c : v) out.put(c.J);
}
inline void get_channels(ByteReader& in, std::vector<ChannelEnergies>& v) {
  v.resize(in.length(sizeof(ChannelEnergies)));
  for (ChannelEnergies& c : v) in.get(c.J);
}

inline void save_ledger(ByteWriter& out, const EnergyLedger& l) {
  out.put(l.stored);
  out.put(l.channel_J.J);
  out.put_vector(l.group_work_J);
  out.put_vector(l.surface_work_J);
  put_channels(out, l.surface_channel_J);
  out.put(l.bead_bead_channel_J.J);
}

inline void load_ledger(ByteReader& in, EnergyLedger& l) {
  in.get(l.stored);
  in.get(l.channel_J.J);
  in.get_vector(l.group_work_J);
  in.get_vector(l.surface_work_J);
  get_channels(in, l.surface_channel_J);
  in.get(l.bead_bead_channel_J.J);
}

}  // namespace stirdem
