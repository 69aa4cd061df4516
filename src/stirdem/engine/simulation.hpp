// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <utility>
#include <vector>

#include "stirdem/cells/cell_grid.hpp"
#include "stirdem/contact/contact_state.hpp"
#include "stirdem/coupling/couplings.hpp"
#include "stirdem/dynamics/energy_ledger.hpp"
#include "stirdem/dynamics/velocity_verlet.hpp"
#include "stirdem/engine/chunk_schedule.hpp"
#include "stirdem/engine/contact_pass.hpp"
#include "stirdem/engine/contact_pool.hpp"
#include "stirdem/engine/neighbor_lists.hpp"
#include "stirdem/geometry/shape.hpp"
#include "stirdem/particles/particle_store.hpp"
#include "stirdem/scene/scene.hpp"

namespace stirdem {

// Wall-clock seconds spent per phase of the step.
struct PhaseTimes {
  double neighbor_s = 0.0;
  double pair_contacts_s = 0.0;
  double wall_contacts_s = 0.0;
  double integration_s = 0.0;
  double coupling_s = 0.0;  // the coupling's own work at a pass's start (a solved slurry's fluid)
  double total() const {
    return neighbor_s + pair_contacts_s + wall_contacts_s + integration_s + coupling_s;
  }
  PhaseTimes& operator+=(const PhaseTimes& o) {
    neighbor_s += o.neighbor_s;
    pair_contacts_s += o.pair_contacts_s;
    wall_contacts_s += o.wall_contacts_s;
    integration_s += o.integration_s;
    coupling_s += o.coupling_s;
    return *this;
  }
  // The time spent between two readings of phase_times().
  friend PhaseTimes operator-(const PhaseTimes& later, const PhaseTimes& earlier) {
    return {later.neighbor_s - earlier.neighbor_s, later.pair_contacts_s - earlier.pair_contacts_s,
            later.wall_contacts_s - earlier.wall_contacts_s,
            later.integration_s - earlier.integration_s, later.coupling_s - earlier.coupling_s};
  }
};

// The particle system and its contacts, advanced one velocity-Verlet step at a time (step()
// lists the phases). Analyzers read the state, `step_events()` and `step_increments()` after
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
  // Takes the particle of stable id `id` out of the run (worn to nothing, or gone through an
  // outlet): its open contacts end as events (not ended by separation) with their increments,
  // which replace the last step's as close_open_contacts' do; the lists drop it and are rebuilt
  // at the next step. std::invalid_argument for an id not in the run.
  void remove_particle(std::uint32_t id);

  const ParticleStore& particles() const { return particles_; }
  const SceneSetup& setup() const { return setup_; }
  const SimulationSettings& settings() const { return settings_; }
  double time_s() const { return time_s_; }
  std::uint64_t step_count() const { return step_count_; }
  const EnergyLedger& ledger() const { return ledger_; }
  // What acts on the particles besides their contacts (a solved slurry's fluid, for its fields).
  const AnyCoupling& coupling() const { return coupling_; }
  std::span<const GroupLoad> group_loads() const { return group_loads_; }
  // Force that each shape exerts on the particles at the current step (N).
  std::span<const Vec3> shape_forces() const { return shape_force_N_; }
  std::span<const ContactEvent> step_events() const { return step_events_; }
  // The contacts' increments (contact_pass.hpp) of the last step, in a fixed order: the
  // impacts of the contacts that began, the energy of those that ended, and, every
  // `placement_steps` steps, the energy of every open contact since it was last placed. Turned
  // on, the energy of the open contacts so far counts as placed. Empty unless recorded.
  void record_contact_increments(bool on, std::uint64_t placement_steps = 1);
  bool records_contact_increments() const { return pools_.beside().records; }
  std::span<const ContactIncrement> step_increments() const { return step_increments_; }
  // The energy not yet placed of every open contact, now, as the increments (which replace
  // the last step's); close_open_contacts() does it too.
  void place_open_contacts();
  const PhaseTimes& phase_times() const { return phase_times_; }
  std::uint64_t neighbor_builds() const { return neighbor_builds_; }
  std::size_t active_contacts() const { return lists_.open_contacts(); }
  // Entries of the pair list and of the particle-shape candidate list.
  std::pair<std::size_t, std::size_t> list_entries() const {
    return {lists_.pair_partner.size(), lists_.wall_shape.size()};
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
  // The first particle (in stable-id order) whose position, velocity, angular velocity or force
  // (or its square) is not finite: what blew up, for the watchdog; empty while all are finite.
  struct BlowUp {
    std::uint32_t particle_id = 0;
    int material = 0;
    const char* what = "";
  };
  std::optional<BlowUp> find_non_finite() const;
  // The force on particle i (by index) that is not its contacts' or its coupling's pair terms':
  // gravity, or a fluid's apparent weight, push and drag (N), as the present forces hold it.
  Vec3 body_force_N(std::size_t i) const;
  // Changes the angular speed of a group from now on (spin-up, stops).
  void set_group_speed(int group, double angular_speed_rad_s);
  // Sets the clock and the angle each group has turned through, for a run that continues from
  // a saved state (before the first step).
  void resume_at(double time_s, std::span<const double> group_angles_rad);
  const std::vector<double>& group_angles_rad() const { return group_angle_rad_; }
  // Everything the next steps read, as bytes (a checkpoint), and back: load into a simulation
  // made from the same setup and settings, without particles (std::runtime_error when the
  // bytes do not fit it).
  void save(ByteWriter& out) const;
  void load(ByteReader& in);
  // (The state's fields, in one list that save and load both walk: simulation_io.cpp.)
  template <class Self, class F>
  static void fields(Self& s, F&& f);
  // Bytes held by the particles, the neighbour lists, the contact states and the chunk
  // buffers (capacities, not sizes).
  std::size_t memory_bytes() const;

 private:
  bool lists_fit() const;  // (a loaded state's lists against its particles and shapes)
  void save_pools(ByteWriter& out) const;
  void load_pools(ByteReader& in);
  // The phases of a step.
  void open_step(double dt);    // the half kick and drift (made by the last pass, or now)
  void turn_groups(double dt);  // the clock, the groups' angles, the shapes at them
  bool needs_rebuild() const;
  void rebuild_neighbors();
  void move_states_into_pools(const std::vector<StatePool>& old_pools);
  void end_lost_contacts(const NeighborLists& old, const std::vector<char>& carried,
                         const std::vector<StatePool>& old_pools,
                         const std::vector<std::uint32_t>& new_index_of_old);
  // The contact forces at the drifted positions, then the second half kick and the energies,
  // in one parallel pass; with `drift_next`, the next step's half kick and drift too. Made for
  // each normal law and each coupling (coupling/coupling.hpp: the hooks it calls).
  void forces_and_kick(double dt, bool drift_next);
  template <NormalLaw Law, class C>
  void fused_pass(C& coupling, double dt, bool drift_next);
  template <class C>
  void kick_chunk(C& coupling, std::size_t c, std::uint64_t pass, double dt, bool drift_next,
                  bool& moved_far);
  template <class C>
  void drift_and_kick(C& coupling, double dt);
  void merge_chunks();  // the chunks' results, in chunk order: ledger, loads, events
  // The list's reach beyond contact: the skin, and the coupling's reach.
  double list_skin_m() const;
  // Event of a pair contact that is still open (its pair left the list, or the run ends).
  ContactEvent open_pair_event(const ContactState& st, std::size_t i, std::size_t j) const;
  // ... and of particle i's contact through wall entry e.
  ContactEvent open_wall_event(const ContactState& st, std::size_t i, std::uint32_t e) const;
  // An increment's point and bodies for the contact of particles i and j, or of i and shape s,
  // at the current positions.
  ContactIncrement pair_point(std::size_t i, std::size_t j) const;
  // Particle i against the shape (and facet) of wall entry e.
  SurfaceQuery wall_query(std::size_t i, std::uint32_t e) const;
  ContactIncrement wall_point(std::size_t i, std::uint32_t e) const;
  // pair(slot, i, j) for each open pair contact, wall(slot, i, shape) for each shape contact.
  template <class Pair, class Wall>
  void for_each_open_contact(Pair&& pair, Wall&& wall) const;

  SceneSetup setup_;
  SimulationSettings settings_;
  ParticleStore particles_;
  std::vector<PlacedShape> placed_shapes_;
  NormalLaw law_ = NormalLaw::linear;
  double max_radius_m_ = 0.0;

  CellGrid grid_;
  NeighborLists lists_;
  ContactPools pools_;
  ChunkSchedule schedule_;
  std::vector<ChunkResults> chunks_;
  std::uint64_t pass_ = 0;  // forces_and_kick calls so far

  std::vector<Vec3> position_at_build_m_;
  // The next step's drift, made by the last pass of this one: positions after the drift and the
  // half-step velocities. Valid while `next_ready_`; step() swaps them in.
  std::vector<Vec3> next_position_m_;
  std::vector<Vec3> next_velocity_m_s_;
  std::vector<Vec3> next_angular_velocity_rad_s_;
  bool next_ready_ = false;
  // The forces being made (swapped in at the end of a pass). They already hold the body forces
  // (set by the last pass) while `forces_preset_`, until a rebuild re-sorts the particles.
  std::vector<Vec3> force_next_N_;
  std::vector<Vec3> torque_next_N_m_;
  bool forces_preset_ = false;
  bool initialized_ = false;
  bool needs_rebuild_ = true;
  std::vector<char> moved_far_;  // per thread, from the drift
  std::vector<double> thread_kick_s_;
  // What acts on the particles besides their contacts: gravity, or a fluid (its state with it).
  AnyCoupling coupling_;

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
  std::uint64_t placement_steps_ = 1;
  std::vector<ContactIncrement> step_increments_;
  PhaseTimes phase_times_;
};

}  // namespace stirdem
