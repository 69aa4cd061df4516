// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>

#include "stirdem/contact/contact_kind.hpp"
#include "stirdem/contact/energy_channels.hpp"
#include "stirdem/core/vec3.hpp"

namespace stirdem {

// What a contact needs to go on from one step to the next: the tangential spring history and
// the forces of the last step (so that the work of each force over a step is integrated with
// the trapezoid rule along the particles' actual discrete path). A checkpoint writes it.
struct ContactHistory {
  Vec3 tangential_spring_m;       // Cundall-Strack displacement xi, F_t,el = -k_t xi
  double normal_elastic_N = 0.0;  // along the normal, repulsive > 0
  double normal_damping_N = 0.0;
  Vec3 tangential_elastic_N;
  Vec3 tangential_damping_N;
  double overlap_m = 0.0;
  bool active = false;

  // f(field) for every field of `h` (const or not), in a fixed order: the one list that the
  // serialisation (contact/state_io.hpp) walks.
  template <class Self, class F>
  static void fields(Self& h, F&& f) {
    f(h.tangential_spring_m), f(h.normal_elastic_N), f(h.normal_damping_N);
    f(h.tangential_elastic_N), f(h.tangential_damping_N), f(h.overlap_m), f(h.active);
  }
};

// The totals of the contact event so far (first touch to now), handed out when it ends.
struct EventTotals {
  double start_time_s = 0.0;
  double impact_speed_m_s = 0.0;  // normal approach speed at first touch
  double max_overlap_m = 0.0;
  double max_normal_force_N = 0.0;
  double strain_energy_J = 0.0;  // integral of F_n,el d(delta) along the path
  double max_strain_energy_J = 0.0;
  EventEnergies energy_J;  // the losses of the event, by channel
  // Archard's load times sliding distance, the sum of max(F_n, 0) |v_t| dt (N m), summed only
  // while the run records its contacts' increments (contact_pass.hpp).
  double archard_N_m = 0.0;

  template <class Self, class F>
  static void fields(Self& t, F&& f) {
    f(t.start_time_s), f(t.impact_speed_m_s), f(t.max_overlap_m), f(t.max_normal_force_N);
    f(t.strain_energy_J), f(t.max_strain_energy_J);
    for (auto& e : t.energy_J.J) f(e);
    f(t.archard_N_m);
  }
};

// One contact's state. The rolling resistance's history is a RollingState of its own, kept only
// in runs that have a rolling model (three cache lines a contact instead of four: the pair pass
// streams them).
struct alignas(64) ContactState {  // whole cache lines (the pair pass prefetches them)
  ContactHistory history;
  EventTotals event;

  template <class Self, class F>
  static void fields(Self& st, F&& f) {
    ContactHistory::fields(st.history, f);
    EventTotals::fields(st.event, f);
  }
};
static_assert(sizeof(ContactState) == 192, "three cache lines a contact");

struct RollingState {
  Vec3 spring_rad;   // EPSD rolling angle theta, M_r,el = -k_r theta
  Vec3 elastic_N_m;  // EPSD spring moment, or the constant directional torque
  Vec3 damping_N_m;

  template <class Self, class F>
  static void fields(Self& r, F&& f) {
    f(r.spring_rad), f(r.elastic_N_m), f(r.damping_N_m);
  }
};

// One finished contact, from first touch to separation, as handed to the analyzers.
struct ContactEvent {
  ContactKind kind = ContactKind::bead_bead;
  std::uint32_t particle_id = 0;
  std::uint32_t partner = 0;  // particle id, or shape index for wall contacts
  std::int32_t material_i = 0;
  std::int32_t material_j = 0;
  double radius_i_m = 0.0;
  double radius_j_m = 0.0;  // 0 for walls
  double start_time_s = 0.0;
  double duration_s = 0.0;
  double impact_speed_m_s = 0.0;
  double rebound_speed_m_s = 0.0;  // normal separation speed
  double max_overlap_m = 0.0;
  double max_normal_force_N = 0.0;
  double max_strain_energy_J = 0.0;
  EventEnergies energy_J;
  double archard_N_m = 0.0;         // (where recorded: EventTotals)
  bool ended_by_separation = true;  // false: the run ended while the contact lasted

  double normal_dissipation_J() const { return energy_J.sum(LossMode::normal); }
  double tangential_dissipation_J() const { return energy_J.sum(LossMode::shear); }
  double total_dissipation_J() const { return energy_J.losses(); }
};

// The event of a contact that is still open at time_s (the run ends, or its pair left the
// neighbour list): its totals so far. Kind, ids, materials and radii are the caller's.
inline void fill_open_event(const ContactState& st, double time_s, ContactEvent& ev) {
  const EventTotals& t = st.event;
  ev.start_time_s = t.start_time_s;
  ev.duration_s = time_s - t.start_time_s;
  ev.impact_speed_m_s = t.impact_speed_m_s;
  ev.max_overlap_m = t.max_overlap_m;
  ev.max_normal_force_N = t.max_normal_force_N;
  ev.max_strain_energy_J = t.max_strain_energy_J;
  ev.energy_J = t.energy_J;
  ev.archard_N_m = t.archard_N_m;
  ev.ended_by_separation = false;
}

}  // namespace stirdem
