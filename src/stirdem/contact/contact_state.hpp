// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>

#include "stirdem/core/vec3.hpp"

namespace stirdem {

enum class ContactKind : std::uint8_t { bead_bead, bead_wall, bead_moving_shape };

// What one contact carries from step to step: the tangential spring history, the forces of the
// last step (so that the work of each force over a step is integrated with the trapezoid rule
// along the particles' actual discrete path), and the totals of the contact event so far. The
// rolling resistance's history is a RollingState of its own, kept only in runs that have a
// rolling model (three cache lines a contact instead of four: the pair pass streams them).
struct alignas(64) ContactState {  // whole cache lines (the pair pass prefetches them)
  Vec3 tangential_spring_m;        // Cundall-Strack displacement xi, F_t,el = -k_t xi

  double normal_elastic_N = 0.0;  // along the normal, repulsive > 0
  double normal_damping_N = 0.0;
  Vec3 tangential_elastic_N;
  Vec3 tangential_damping_N;
  double overlap_m = 0.0;

  bool active = false;
  double start_time_s = 0.0;
  double impact_speed_m_s = 0.0;  // normal approach speed at first touch
  double max_overlap_m = 0.0;
  double max_normal_force_N = 0.0;
  double strain_energy_J = 0.0;  // integral of F_n,el d(delta) along the path
  double max_strain_energy_J = 0.0;
  double normal_damping_J = 0.0;
  double tangential_damping_J = 0.0;
  double sliding_J = 0.0;
  double rolling_J = 0.0;
};

struct RollingState {
  Vec3 spring_rad;   // EPSD rolling angle theta, M_r,el = -k_r theta
  Vec3 elastic_N_m;  // EPSD spring moment, or the constant directional torque
  Vec3 damping_N_m;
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
  double normal_damping_J = 0.0;
  double tangential_damping_J = 0.0;
  double sliding_J = 0.0;
  double rolling_J = 0.0;
  bool ended_by_separation = true;  // false: the run ended while the contact lasted

  double tangential_dissipation_J() const { return tangential_damping_J + sliding_J; }
  double total_dissipation_J() const {
    return normal_damping_J + tangential_damping_J + sliding_J + rolling_J;
  }
};

// The event of a contact that is still open at time_s (the run ends, or its pair left the
// neighbour list): its totals so far. Kind, ids, materials and radii are the caller's.
inline void fill_open_event(const ContactState& st, double time_s, ContactEvent& ev) {
  ev.start_time_s = st.start_time_s;
  ev.duration_s = time_s - st.start_time_s;
  ev.impact_speed_m_s = st.impact_speed_m_s;
  ev.max_overlap_m = st.max_overlap_m;
  ev.max_normal_force_N = st.max_normal_force_N;
  ev.max_strain_energy_J = st.max_strain_energy_J;
  ev.normal_damping_J = st.normal_damping_J;
  ev.tangential_damping_J = st.tangential_damping_J;
  ev.sliding_J = st.sliding_J;
  ev.rolling_J = st.rolling_J;
  ev.ended_by_separation = false;
}

}  // namespace stirdem
