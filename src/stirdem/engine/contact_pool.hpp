// SPDX-License-Identifier: MIT
#pragma once

// The states of the open contacts, one pool per chunk: between rebuilds only the chunk that owns
// a particle starts, updates and ends its contacts, so a pool needs no lock. A slot is
// (chunk << kSlotBits) | index in that chunk's pool. Only touching pairs hold a state, so a list
// entry costs 8 bytes (partner and slot), not a whole contact history. A contact's state is
// updated where it is, and one that starts goes at the end of the pool; an ended one leaves a
// hole. Every kCompactSteps steps a chunk instead moves the states of the contacts that go on
// into `next`, in the order it visits them, and the two swap: so the pair pass reads them nearly
// in order, and only one step in kCompactSteps copies them (docs/performance.md).

#include <cstdint>
#include <utility>
#include <vector>

#include "stirdem/contact/contact_state.hpp"

namespace stirdem {

inline constexpr std::uint32_t kNoContact = UINT32_MAX;
inline constexpr int kSlotBits = 20;
inline constexpr std::uint64_t kCompactSteps = 8;
constexpr std::uint32_t chunk_of_slot(std::uint32_t slot) {
  return slot >> kSlotBits;
}
constexpr std::uint32_t index_of_slot(std::uint32_t slot) {
  return slot & ((1u << kSlotBits) - 1);
}

// What a contact keeps beside its state in a run that places its energy in space (fields, wear
// maps): how much of its event's energy and Archard sum is placed already, and its impact
// until it is placed (with the contact's next placement). Written only when the contact
// begins, is placed or ends.
struct alignas(64) PlacementRecord {
  EventEnergies placed_J;
  double placed_archard_N_m = 0.0;
  double impact_normal_J = 0.0;
  double impact_shear_J = 0.0;
  bool impact = false;  // not placed yet
};

// Which histories a run keeps beside the states (index for index).
struct Beside {
  bool rolling = false;  // a rolling model
  bool records = false;  // contact energies placed
};

// A contact's state and what is kept beside it (null where the run keeps none).
struct StateRef {
  ContactState* state = nullptr;
  RollingState* rolling = nullptr;
  PlacementRecord* record = nullptr;
};

struct alignas(64) StatePool {  // a cache line of its own
  std::vector<ContactState> states;
  std::vector<ContactState> next;
  std::vector<RollingState> rolling, rolling_next;
  std::vector<PlacementRecord> records, records_next;

  // Appends the state at `index` of another pool (carried over at a rebuild); returns its slot.
  std::uint32_t add(std::uint32_t chunk, const StatePool& from, std::uint32_t index, Beside b) {
    states.push_back(from.states[index]);
    if (b.rolling) rolling.push_back(from.rolling[index]);
    if (b.records) records.push_back(from.records[index]);
    return (chunk << kSlotBits) | static_cast<std::uint32_t>(states.size() - 1);
  }
  // Room for `extra` more states than the pool holds, in both buffers.
  void make_room(std::size_t extra, Beside b) {
    const std::size_t n = states.size() + extra;
    states.reserve(n);
    next.reserve(n);
    if (b.rolling) {
      rolling.reserve(n);
      rolling_next.reserve(n);
    }
    if (b.records) {
      records.reserve(n);
      records_next.reserve(n);
    }
  }
  // The state of a contact that goes on this step (a fresh one where `slot` is kNoContact):
  // where it is, or, in a compacting step, moved to the end of `next`; `slot` becomes its
  // place.
  [[gnu::always_inline]] StateRef keep(std::uint32_t chunk, std::uint32_t& slot, Beside b,
                                       bool compacting) {
    const std::uint32_t index = index_of_slot(slot);
    if (slot != kNoContact && !compacting)
      return {&states[index], b.rolling ? &rolling[index] : nullptr,
              b.records ? &records[index] : nullptr};
    std::vector<ContactState>& to = compacting ? next : states;
    std::vector<RollingState>& rolling_to = compacting ? rolling_next : rolling;
    std::vector<PlacementRecord>& records_to = compacting ? records_next : records;
    if (slot == kNoContact) {
      to.emplace_back();
      if (b.rolling) rolling_to.emplace_back();
      if (b.records) records_to.emplace_back();
    } else {
      next.push_back(states[index]);
      if (b.rolling) rolling_next.push_back(rolling[index]);
      if (b.records) records_next.push_back(records[index]);
    }
    const auto at = to.size() - 1;
    slot = (chunk << kSlotBits) | static_cast<std::uint32_t>(at);
    return {&to.back(), b.rolling ? &rolling_to[at] : nullptr,
            b.records ? &records_to[at] : nullptr};
  }
  // After the chunk's contacts in a compacting step: the kept states are the pool.
  void turn_over() {
    states.swap(next);
    next.clear();
    rolling.swap(rolling_next);
    rolling_next.clear();
    records.swap(records_next);
    records_next.clear();
  }
  // The spare buffers, which are empty between steps, given back.
  void drop_spares() {
    next = {};
    rolling_next = {};
    records_next = {};
  }
};

// All chunks' pools, addressed by slot.
class ContactPools {
 public:
  std::vector<StatePool>& pools() { return pools_; }
  StatePool& operator[](std::size_t chunk) { return pools_[chunk]; }
  const StatePool& operator[](std::size_t chunk) const { return pools_[chunk]; }
  std::size_t size() const { return pools_.size(); }
  ContactState& state(std::uint32_t slot) {
    return pools_[chunk_of_slot(slot)].states[index_of_slot(slot)];
  }
  const ContactState& state(std::uint32_t slot) const {
    return pools_[chunk_of_slot(slot)].states[index_of_slot(slot)];
  }
  // The rolling history of a contact, or null in a run without rolling.
  RollingState* rolling(std::uint32_t slot) {
    return beside_.rolling ? &pools_[chunk_of_slot(slot)].rolling[index_of_slot(slot)] : nullptr;
  }
  PlacementRecord& record(std::uint32_t slot) {
    return pools_[chunk_of_slot(slot)].records[index_of_slot(slot)];
  }
  Beside beside() const { return beside_; }
  bool with_rolling() const { return beside_.rolling; }
  void set_with_rolling(bool r) { beside_.rolling = r; }
  // Placement records from now on (or none): each open contact's event counts as placed.
  void keep_records(bool on) {
    beside_.records = on;
    for (StatePool& p : pools_) {
      p.records.clear();
      if (!on) continue;
      p.records.resize(p.states.size());
      for (std::size_t k = 0; k < p.states.size(); ++k) {
        p.records[k].placed_J = p.states[k].event.energy_J;
        p.records[k].placed_archard_N_m = p.states[k].event.archard_N_m;
      }
    }
  }
  std::size_t memory_bytes() const {
    std::size_t b = 0;
    for (const StatePool& p : pools_)
      b += (p.states.capacity() + p.next.capacity()) * sizeof(ContactState) +
           (p.rolling.capacity() + p.rolling_next.capacity()) * sizeof(RollingState) +
           (p.records.capacity() + p.records_next.capacity()) * sizeof(PlacementRecord);
    return b;
  }

 private:
  std::vector<StatePool> pools_;
  Beside beside_;
};

}  // namespace stirdem
