// SPDX-License-Identifier: MIT
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "stirdem/contact/contact_model.hpp"
#include "stirdem/contact/contact_state.hpp"
#include "stirdem/dynamics/energy_ledger.hpp"
#include "stirdem/geometry/shape.hpp"
#include "stirdem/neighbor/cell_grid.hpp"
#include "stirdem/particles/material.hpp"
#include "stirdem/particles/particle_store.hpp"
#include "stirdem/scene/scene.hpp"

namespace stirdem {

// The load on a shape group at the current step: the torque about its axis that drives it
// against the particles (N m), and the power it puts in (W).
struct GroupLoad {
  double torque_N_m = 0.0;
  double power_W = 0.0;
};

// Wall-clock seconds spent per phase of the step.
struct PhaseTimes {
  double neighbor_s = 0.0;
  double pair_contacts_s = 0.0;
  double wall_contacts_s = 0.0;
  double integration_s = 0.0;
  double total() const { return neighbor_s + pair_contacts_s + wall_contacts_s + integration_s; }
  PhaseTimes& operator+=(const PhaseTimes& o) {
    neighbor_s += o.neighbor_s;
    pair_contacts_s += o.pair_contacts_s;
    wall_contacts_s += o.wall_contacts_s;
    integration_s += o.integration_s;
    return *this;
  }
  // The time spent between two readings of phase_times().
  friend PhaseTimes operator-(const PhaseTimes& later, const PhaseTimes& earlier) {
    return {later.neighbor_s - earlier.neighbor_s, later.pair_contacts_s - earlier.pair_contacts_s,
            later.wall_contacts_s - earlier.wall_contacts_s,
            later.integration_s - earlier.integration_s};
  }
};

// The particle system and its contacts, advanced one velocity-Verlet step at a time.
// One step: half kick + drift -> neighbour rebuild if needed -> contact forces (with the energy
// ledger and contact events) -> half kick. Analyzers read the state and `step_events()` after
// each step; they never change it. The half kick and drift of the next step are done in the
// same pass as the closing half kick, into arrays of their own, so that between steps the
// particles show the full step while the particle arrays are streamed once per step.
class Simulation {
 public:
  Simulation(SceneSetup setup, SimulationSettings settings);

  std::uint32_t add_particle(const ParticleInit& init);
  // Computes the first forces; called once after the particles are in (step() does it too).
  void initialize();
  void step();

  // Ends every contact that is still open, handing it out as an event (at the end of a run).
  void close_open_contacts();

  const ParticleStore& particles() const { return particles_; }
  const SceneSetup& setup() const { return setup_; }
  const SimulationSettings& settings() const { return settings_; }
  double time_s() const { return time_s_; }
  std::uint64_t step_count() const { return step_count_; }
  const EnergyLedger& ledger() const { return ledger_; }
  std::span<const GroupLoad> group_loads() const { return group_loads_; }
  // Force that each shape exerts on the particles at the current step (N).
  std::span<const Vec3> shape_forces() const { return shape_force_N_; }
  std::span<const ContactEvent> step_events() const { return step_events_; }
  const PhaseTimes& phase_times() const { return phase_times_; }
  std::uint64_t neighbor_builds() const { return neighbor_builds_; }
  std::size_t active_contacts() const;
  // Entries of the pair list and of the particle-shape candidate list.
  std::pair<std::size_t, std::size_t> list_entries() const {
    return {pair_partner_.size(), wall_shape_.size()};
  }
  // Stable ids of the touching particle pairs (owner id < partner id), for tests.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> touching_pairs() const;
  // (stable id, shape index) of the particles touching a shape, found through the candidate
  // lists, for tests.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> touching_shapes() const;
  // The deepest overlap of any touching pair or particle-shape contact, as a fraction of the
  // smaller radius (for the check that a case does not start with particles inside each other
  // or inside a wall).
  struct Overlap {
    double fraction = 0.0;
    std::uint32_t particle_id = 0;
    bool with_shape = false;
    std::uint32_t partner = 0;  // particle id or shape index
  };
  Overlap deepest_overlap() const;
  // Changes the angular speed of a group from now on (spin-up, stops).
  void set_group_speed(int group, double angular_speed_rad_s);
  // Sets the clock and the angle each group has turned through, for a run that continues from
  // a saved state (before the first step).
  void resume_at(double time_s, std::span<const double> group_angles_rad);
  const std::vector<double>& group_angles_rad() const { return group_angle_rad_; }
  // Bytes held by the particles, the neighbour lists, the contact states and the chunk
  // buffers (capacities, not sizes).
  std::size_t memory_bytes() const;

 private:
  // The contact forces at the drifted positions (with the ledger and events), then the second
  // half kick and the kinetic and potential energies, in one parallel pass; with
  // `drift_next`, that pass also makes the next step's half kick and drift (into next_*).
  template <NormalLaw Law>
  void forces_and_kick(double drift_dt, bool drift_next);
  void rebuild_neighbors();
  void balance_threads();
  void drift_and_kick(double dt);

  SceneSetup setup_;
  SimulationSettings settings_;
  ParticleStore particles_;
  std::vector<PlacedShape> placed_shapes_;
  NormalLaw law_ = NormalLaw::linear;
  double max_radius_m_ = 0.0;

  CellGrid grid_;
  // Half pair list: entries [pair_offset_[i], pair_offset_[i+1]) of particle i hold partners j
  // with id[j] > id[i], and the slot of their contact state (kNoContact while apart).
  std::vector<std::uint32_t> pair_offset_;
  std::vector<std::uint32_t> pair_partner_;
  std::vector<std::uint32_t> pair_slot_;
  // Wall candidates: the shapes near each particle, and the slots of their contact states.
  std::vector<std::uint32_t> wall_offset_;
  std::vector<std::uint16_t> wall_shape_;
  std::vector<std::uint32_t> wall_particle_;  // the particle of each entry
  std::vector<std::uint32_t> wall_slot_;

  // The states of the open contacts, one pool per chunk (below): between rebuilds only the chunk
  // that owns a particle starts, updates and ends its contacts, so a pool needs no lock. A slot
  // is (chunk << kSlotBits) | index in that chunk's pool. Only touching pairs hold a state, so a
  // list entry costs 8 bytes, not a whole contact history. A contact's state is updated where it
  // is, and one that starts goes at the end of the pool; an ended one leaves a hole. Every
  // kCompactSteps steps a chunk instead moves the states of the contacts that go on into `next`,
  // in the order it visits them, and the two swap: so the pair pass reads them nearly in order
  // (with freed slots reused, a contact that started later sat anywhere in the pool and its
  // first read was a tenth of the step), and only one step in kCompactSteps copies them
  // (in-process A/B against copying every step: 2-3 % less time a step at 8k, 31.5k and 250k).
  static constexpr std::uint32_t kNoContact = UINT32_MAX;
  static constexpr int kSlotBits = 20;
  static constexpr std::uint64_t kCompactSteps = 8;
  static constexpr std::uint32_t chunk_of_slot(std::uint32_t slot) { return slot >> kSlotBits; }
  static constexpr std::uint32_t index_of_slot(std::uint32_t slot) {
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
  template <class Pools>  // std::vector<StatePool>, const or not
  static auto& state_in(Pools& pools, std::uint32_t slot) {
    return pools[chunk_of_slot(slot)].states[index_of_slot(slot)];
  }
  std::vector<StatePool> pools_;
  ContactState& state(std::uint32_t slot) { return state_in(pools_, slot); }
  const ContactState& state(std::uint32_t slot) const { return state_in(pools_, slot); }
  // The rolling history of a contact, or null in a run without rolling.
  RollingState* rolling_state(std::uint32_t slot) {
    return has_rolling_ ? &pools_[chunk_of_slot(slot)].rolling[index_of_slot(slot)] : nullptr;
  }
  bool has_rolling_ = false;  // a contact model of the run has rolling resistance
  std::vector<Vec3> position_at_build_m_;
  // The next step's drift, made by the last pass of this one: positions after the drift and the
  // half-step velocities. Valid while `next_ready_`; step() swaps them in.
  std::vector<Vec3> next_position_m_;
  std::vector<Vec3> next_velocity_m_s_;
  std::vector<Vec3> next_angular_velocity_rad_s_;
  bool next_ready_ = false;
  // force_next_N_ and torque_next_N_m_ already hold the body forces (set by the last pass), until
  // a rebuild re-sorts the particles.
  bool forces_preset_ = false;
  bool initialized_ = false;
  bool needs_rebuild_ = true;

  // The particles are cut into chunks of consecutive indices (in cell order), fixed at each
  // rebuild by the particle count alone. Each thread takes a contiguous range of them (below),
  // but everything a chunk adds up is its own: the forces of its contacts go straight
  // into the next force arrays where the particle is the chunk's, the few on another chunk's
  // particles are spills added afterwards in chunk order, and its ledger sums and events are
  // merged in chunk order. So a run is bitwise the same for any thread count.
  static constexpr std::size_t kChunkParticles = 512;
  std::vector<std::size_t> chunk_begin_;
  std::vector<Vec3> force_next_N_;
  std::vector<Vec3> torque_next_N_m_;
  struct Spill {
    std::uint32_t particle;
    Vec3 force_N;
    Vec3 torque_N_m;
  };
  struct alignas(64) ChunkBuffer {  // a cache line of its own: chunks run side by side
    // Its forces on other chunks' particles (touching pairs across a chunk boundary), a list for
    // each chunk it reaches: spills[b - first_target] for chunk b (set at each rebuild). So a
    // kick reads only the spills onto its own particles, however many chunks reach into it.
    std::vector<std::vector<Spill>> spills;
    std::size_t first_target = 0;
    std::vector<std::pair<std::uint32_t, std::uint32_t>> candidates;  // (particle, pair entry)
    EnergyLedger step;  // this step's increments and stored energies
    std::vector<GroupLoad> loads;
    std::vector<Vec3> shape_force_N;
    std::vector<ContactEvent> events;
    double pair_s = 0.0;  // time spent on its pairs and shapes this step
    double wall_s = 0.0;
    double cost_s = 0.0;  // all of its work this step, forces and kick (for the balance)
    // The chunks whose pairs reach into this one's particles, [first_source, last_source]
    // (itself included; set at each rebuild): they read its particles' velocities and old
    // forces and they spill onto them, so it is kicked only once they are all done.
    std::size_t first_source = 0;
    std::size_t last_source = 0;
  };
  std::vector<ChunkBuffer> chunks_;
  std::size_t chunk_of_particle(std::size_t i) const {  // (chunk_begin_[c] = n c / chunks)
    return ((i + 1) * chunks_.size() - 1) / particles_.size();
  }
  // Per chunk, the pass (forces_and_kick calls so far) whose forces it has finished.
  struct alignas(64) DoneFlag {
    std::atomic<std::uint64_t> pass{0};
  };
  std::unique_ptr<DoneFlag[]> forces_done_;
  std::uint64_t pass_ = 0;
  // Thread t works on the chunks [thread_chunk_begin_[t], thread_chunk_begin_[t+1]) in every
  // pass of a step, so that its particles stay in its cache (on this project's 2-core machine a
  // kick of particles whose forces the other core computed took twice as long, and taking chunks
  // as threads came free made a step 30 % slower). There is no barrier between the force pass
  // and the kick: a thread kicks each of its chunks as soon as the chunks that reach into it have
  // their forces, so only the few chunks at the ends of a range wait for the neighbouring
  // thread. The ranges are balanced every kBalanceSteps steps and at each rebuild by the time
  // each chunk took (forces and kick) since the last balance; since no result depends on which
  // thread computes a chunk, balancing by the clock keeps runs reproducible.
  static constexpr std::uint64_t kBalanceSteps = 32;
  std::vector<std::size_t> thread_chunk_begin_;
  std::vector<double> chunk_cost_s_;
  std::vector<char> moved_far_;  // per thread, from the drift
  std::vector<double> thread_kick_s_;

  double time_s_ = 0.0;
  std::vector<double> group_angle_rad_;
  std::vector<double> group_angle_at_build_rad_;
  std::vector<double> group_sweep_radius_m_;  // the largest sweep radius of a group's shapes
  std::uint64_t step_count_ = 0;
  std::uint64_t neighbor_builds_ = 0;
  EnergyLedger ledger_;
  std::vector<GroupLoad> group_loads_;
  std::vector<Vec3> shape_force_N_;
  std::vector<ContactEvent> step_events_;
  PhaseTimes phase_times_;
};

}  // namespace stirdem
