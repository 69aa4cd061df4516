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

struct alignas(64) StatePool {  // a cache line of its own
  std::vector<ContactState> states;
  std::vector<ContactState> next;
  // The rolling histories, beside the states (index for index), in runs with rolling.
  std::vector<RollingState> rolling;
  std::vector<RollingState> rolling_next;

  // Appends the state at `index` of another pool (carried over at a rebuild); returns its slot.
  std::uint32_t add(std::uint32_t chunk, const StatePool& from, std::uint32_t index,
                    bool with_rolling) {
    states.push_back(from.states[index]);
    if (with_rolling) rolling.push_back(from.rolling[index]);
    return (chunk << kSlotBits) | static_cast<std::uint32_t>(states.size() - 1);
  }
  // Room for `extra` more states than the pool holds, in both buffers.
  void make_room(std::size_t extra, bool with_rolling) {
    states.reserve(states.size() + extra);
    next.reserve(states.size() + extra);
    if (!with_rolling) return;
    rolling.reserve(states.size() + extra);
    rolling_next.reserve(states.size() + extra);
  }
  // The state of a contact that goes on this step (a fresh one where `slot` is kNoContact):
  // where it is, or, in a compacting step, moved to the end of `next`; `slot` becomes its
  // place. Returns its state and rolling history (null without rolling).
  std::pair<ContactState*, RollingState*> keep(std::uint32_t chunk, std::uint32_t& slot,
                                               bool with_rolling, bool compacting) {
    const std::uint32_t index = index_of_slot(slot);
    std::vector<ContactState>& to = compacting ? next : states;
    std::vector<RollingState>& rolling_to = compacting ? rolling_next : rolling;
    if (slot == kNoContact) {
      to.emplace_back();
      if (with_rolling) rolling_to.emplace_back();
    } else if (compacting) {
      next.push_back(states[index]);
      if (with_rolling) rolling_next.push_back(rolling[index]);
    } else {
      return {&states[index], with_rolling ? &rolling[index] : nullptr};
    }
    slot = (chunk << kSlotBits) | static_cast<std::uint32_t>(to.size() - 1);
    return {&to.back(), with_rolling ? &rolling_to.back() : nullptr};
  }
  // After the chunk's contacts in a compacting step: the kept states are the pool.
  void turn_over() {
    states.swap(next);
    next.clear();
    rolling.swap(rolling_next);
    rolling_next.clear();
  }
};

// All chunks' pools, addressed by slot.
class ContactPools {
 public:
  std::vector<StatePool>& pools() { return pools_; }
  StatePool& operator[](std::size_t chunk) { return pools_[chunk]; }
  ContactState& state(std::uint32_t slot) {
    return pools_[chunk_of_slot(slot)].states[index_of_slot(slot)];
  }
  const ContactState& state(std::uint32_t slot) const {
    return pools_[chunk_of_slot(slot)].states[index_of_slot(slot)];
  }
  // The rolling history of a contact, or null in a run without rolling.
  RollingState* rolling(std::uint32_t slot) {
    return with_rolling_ ? &pools_[chunk_of_slot(slot)].rolling[index_of_slot(slot)] : nullptr;
  }
  bool with_rolling() const { return with_rolling_; }
  void set_with_rolling(bool r) { with_rolling_ = r; }
  std::size_t memory_bytes() const {
    std::size_t b = 0;
    for (const StatePool& p : pools_)
      b += (p.states.capacity() + p.next.capacity()) * sizeof(ContactState) +
           (p.rolling.capacity() + p.rolling_next.capacity()) * sizeof(RollingState);
    return b;
  }

 private:
  std::vector<StatePool> pools_;
  bool with_rolling_ = false;
};

}  // namespace stirdem
