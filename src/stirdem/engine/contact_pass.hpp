// SPDX-License-Identifier: MIT
#pragma once

// The contacts of one chunk in one pass: its pairs, then its particles' shape contacts. For each
// touching entry: the geometry, the contact law (contact_kernel.hpp), then the force and torques
// into the next force arrays (a spill where the partner is another chunk's particle), the
// step's energy into the chunk's sums (by channel, store, surface and group), and, when the
// contact ends, its event. Templated on the normal law: dispatched once per pass.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "stirdem/contact/contact_kernel.hpp"
#include "stirdem/coupling/coupling.hpp"
#include "stirdem/dynamics/energy_ledger.hpp"
#include "stirdem/engine/chunk_schedule.hpp"
#include "stirdem/engine/contact_pool.hpp"
#include "stirdem/engine/neighbor_lists.hpp"
#include "stirdem/geometry/shape.hpp"
#include "stirdem/particles/particle_store.hpp"
#include "stirdem/scene/scene.hpp"

namespace stirdem {

// What the analyzers that place energy in space (fields, wear maps) get of a contact: where,
// between which bodies, and what it brings since it was last placed: its event's energy by
// channel and its Archard sum, max(F_n, 0) |v_slip| dt (N m; the slip is the tangential
// velocity of the contact points); and, where it began since, its impact, with the impact
// energies of its approach, 1/2 m* v_n^2 and 1/2 m* |v_t|^2 (Xie and Zhao: the shear impact
// energy is the tangential part). A contact is placed every few steps, when it ends, and at the
// end of a window, so that all of its energy is placed, at most a few steps from where it was
// dissipated.
struct ContactIncrement {
  Vec3 point_m;
  std::uint32_t particle_id = 0;
  std::uint32_t partner = 0;  // particle id, or shape index
  ContactKind kind = ContactKind::bead_bead;
  bool impact = false;
  EventEnergies energy_J;
  double archard_N_m = 0.0;
  double impact_normal_J = 0.0;
  double impact_shear_J = 0.0;
};

// An increment with its point and bodies, nothing placed yet.
inline ContactIncrement increment_at(const Vec3& point_m, std::uint32_t particle_id,
                                     std::uint32_t partner,
                                     ContactKind kind = ContactKind::bead_bead) {
  ContactIncrement inc;
  inc.point_m = point_m;
  inc.particle_id = particle_id;
  inc.partner = partner;
  inc.kind = kind;
  return inc;
}

// What of an event is not placed yet (by its totals so far), as an increment at `at`'s point;
// the record is then up to date.
[[gnu::noinline]] inline void place_energy(std::vector<ContactIncrement>& to, ContactIncrement at,
                                           const EventEnergies& event_J, double event_archard_N_m,
                                           PlacementRecord& record) {
  at.energy_J = event_J - record.placed_J;
  at.archard_N_m = event_archard_N_m - record.placed_archard_N_m;
  at.impact = record.impact;
  at.impact_normal_J = record.impact_normal_J;
  at.impact_shear_J = record.impact_shear_J;
  record = PlacementRecord{event_J, event_archard_N_m};
  to.push_back(at);
}

// The impact of a recorded contact on its first step, held until it is placed.
[[gnu::noinline, gnu::cold]] inline void hold_impact(PlacementRecord& r, const ContactGeometry& g,
                                                     double vn, const Vec3& vt) {
  r.impact = true;
  r.impact_normal_J = 0.5 * g.effective_mass_kg * vn * vn;
  r.impact_shear_J = 0.5 * g.effective_mass_kg * norm2(vt);
}

// A recorded contact's step: its Archard sum, its impact on its first step, and, when the step
// places, what it brings (at(): its point and bodies).
template <class At>
[[gnu::always_inline]] inline void record_contact_step(std::vector<ContactIncrement>& to, At&& at,
                                                       const StateRef& ref,
                                                       const ContactGeometry& g,
                                                       const ContactOutcome& out, double dt,
                                                       bool placing) {
  const double vn = dot(g.relative_velocity_m_s, g.normal);
  const Vec3 vt = g.relative_velocity_m_s - g.normal * vn;
  EventTotals& event = ref.state->event;
  event.archard_N_m += std::max(dot(out.force_on_i_N, g.normal), 0.0) * norm(vt) * dt;
  if (out.started) hold_impact(*ref.record, g, vn, vt);
  if (placing) place_energy(to, at(), event.energy_J, event.archard_N_m, *ref.record);
}

struct Spill {
  std::uint32_t particle;
  Vec3 force_N;
  Vec3 torque_N_m;
};

// A facet of a meshed shape near a particle, while its contacts are chosen.
struct MeshHit {
  std::uint32_t entry = 0;  // in the wall list
  ContactMesh::FacetQuery query;
  bool taken = false;
};

// What one chunk's contacts produce in a pass; everything is its own, merged in chunk order.
struct alignas(64) ChunkResults {  // a cache line of its own: chunks run side by side
  // Its forces on other chunks' particles, a list for each chunk it reaches: spills[b -
  // links.first_target] for chunk b. So a kick reads only the spills onto its own particles.
  std::vector<std::vector<Spill>> spills;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> candidates;  // (particle, pair entry)
  // The pairs apart but within the coupling's reach, (i, j), found by the same gather.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> near_pairs;
  std::size_t near_count = 0;
  EnergyLedger step;  // this step's increments and stored energies
  std::vector<GroupLoad> loads;
  std::vector<Vec3> shape_force_N;
  std::vector<ContactEvent> events;
  std::vector<ContactIncrement> increments;  // only when they are recorded
  std::vector<MeshHit> mesh_hits;            // (scratch of mesh_contacts)
  double pair_s = 0.0;                       // time spent on its pairs and shapes this step
  double wall_s = 0.0;
  double cost_s = 0.0;  // all of its work this step, forces and kick (for the balance)

  // Empties the results for a new pass, keeping their storage.
  void clear(std::size_t groups, std::size_t shapes);
};

// What every chunk's contact pass reads and writes.
struct ContactPassInputs {
  const ParticleStore& particles;  // positions after the drift, velocities, last forces
  NeighborLists& lists;            // (their slots change as contacts start and end)
  ContactPools& pools;
  const ChunkSchedule& schedule;
  std::span<const PlacedShape> shapes;
  const SceneSetup& setup;
  Vec3* force;  // the forces being made, by particle
  Vec3* torque;
  double dt = 0.0;
  double time_s = 0.0;
  bool compacting = false;
  bool recording = false;  // the contacts' increments (ContactIncrement)
  bool placing = false;    // this step places every open contact's energy
};

// Who an event between particles i and j is about: kind, ids, materials and radii.
inline void name_bead_pair(ContactEvent& ev, const ParticleStore& p, std::size_t i, std::size_t j) {
  ev.kind = ContactKind::bead_bead;
  ev.particle_id = p.id[i];
  ev.partner = p.id[j];
  ev.material_i = p.material[i];
  ev.material_j = p.material[j];
  ev.radius_i_m = p.radius_m[i];
  ev.radius_j_m = p.radius_m[j];
}

// Who an event between particle i and shape s is about.
inline void name_bead_shape(ContactEvent& ev, const ParticleStore& p, std::size_t i,
                            std::uint16_t s, ContactKind kind, int shape_material) {
  ev.kind = kind;
  ev.particle_id = p.id[i];
  ev.partner = s;
  ev.material_i = p.material[i];
  ev.material_j = shape_material;
  ev.radius_i_m = p.radius_m[i];
}

inline void add_step_energies(EnergyLedger& sums, const ContactOutcome& out) {
  sums.channel_J += out.energy_J;
  sums[Store::elastic_normal] += out.stored_normal_J;
  sums[Store::elastic_tangential] += out.stored_tangential_J;
  sums[Store::elastic_rolling] += out.stored_rolling_J;
}

// The pair pass's first loop: the entries of particles [lo, hi) that touch or have a contact
// open, as (particle, entry), in a loop without branches (most entries are apart). Returns
// their count. (Restrict pointers: nothing is reloaded for fear of the stores.)
std::size_t gather_touching(std::size_t lo, std::size_t hi, const std::uint32_t* __restrict offset,
                            const std::uint32_t* __restrict partner,
                            const std::uint32_t* __restrict slot, const Vec3* __restrict position,
                            const double* __restrict radius,
                            std::pair<std::uint32_t, std::uint32_t>* __restrict out);
// The same, and in one pass the pairs apart by less than `reach_m`, (i, j), into `near` (their
// count into `near_count`): a coupling with pair terms reads the pair list once, and the
// particles from its pair points.
std::size_t gather_touching_and_near(std::size_t lo, std::size_t hi,
                                     const std::uint32_t* __restrict offset,
                                     const std::uint32_t* __restrict partner,
                                     const std::uint32_t* __restrict slot,
                                     const PairPoint* __restrict points, double reach_m,
                                     std::pair<std::uint32_t, std::uint32_t>* __restrict out,
                                     std::pair<std::uint32_t, std::uint32_t>* __restrict near,
                                     std::size_t& near_count);

// The rest of a touching pair's geometry, once its normal and overlap are known: the levers, the
// effective radius, mass and rolling inertia, and the relative velocities (at the drift and
// predicted at the force's time: `half_dt` with the last forces).
template <NormalLaw Law>
[[gnu::always_inline]] inline void pair_geometry(const ParticleStore& p, std::size_t i,
                                                 std::size_t j, const ContactModel& model,
                                                 double half_dt, ContactGeometry& g) {
  const double ri = p.radius_m[i];
  const double contact_dist = ri + p.radius_m[j];
  g.lever_i_m = ri - 0.5 * g.overlap_m;
  g.lever_j_m = p.radius_m[j] - 0.5 * g.overlap_m;
  // (Divisions only where the model uses them: the linear law without rolling needs no
  // effective radius, and only EPSD rolling an inertia.)
  if (Law == NormalLaw::hertz || model.rolling != RollingModel::none)
    g.effective_radius_m = ri * p.radius_m[j] / contact_dist;
  g.effective_mass_kg = p.mass_kg[i] * p.mass_kg[j] / (p.mass_kg[i] + p.mass_kg[j]);
  if (model.rolling == RollingModel::epsd) {
    const double inertia_i = p.inertia_kg_m2[i] + p.mass_kg[i] * g.lever_i_m * g.lever_i_m;
    const double inertia_j = p.inertia_kg_m2[j] + p.mass_kg[j] * g.lever_j_m * g.lever_j_m;
    g.rolling_inertia_kg_m2 = inertia_i * inertia_j / (inertia_i + inertia_j);
  }
  g.relative_velocity_m_s =
      p.velocity_m_s[i] - p.velocity_m_s[j] -
      cross(p.angular_velocity_rad_s[i] * g.lever_i_m + p.angular_velocity_rad_s[j] * g.lever_j_m,
            g.normal);
  g.relative_angular_velocity_rad_s = p.angular_velocity_rad_s[i] - p.angular_velocity_rad_s[j];
  {
    const Vec3 wi =
        p.angular_velocity_rad_s[i] + p.torque_N_m[i] * (half_dt * p.inv_inertia_1_kg_m2[i]);
    const Vec3 wj =
        p.angular_velocity_rad_s[j] + p.torque_N_m[j] * (half_dt * p.inv_inertia_1_kg_m2[j]);
    g.predicted_relative_velocity_m_s =
        p.velocity_m_s[i] + p.force_N[i] * (half_dt * p.inv_mass_1_kg[i]) - p.velocity_m_s[j] -
        p.force_N[j] * (half_dt * p.inv_mass_1_kg[j]) -
        cross(wi * g.lever_i_m + wj * g.lever_j_m, g.normal);
    g.predicted_relative_angular_velocity_rad_s = wi - wj;
  }
}

// The law for one touching entry: a contact that goes on (or starts) is evaluated in its state;
// one whose overlap has ended is finished, its event named by `on_end` and kept in `buf`, and
// its slot freed. When recording, the contact's increments (at(): its point and bodies) go to
// `buf` too.
template <NormalLaw Law, class At, class OnEnd>
[[gnu::always_inline]] inline ContactOutcome step_contact(
    const ContactPassInputs& in, StatePool& pool, std::uint32_t chunk, std::uint32_t& slot,
    const ContactModel& model, const ContactGeometry& g, ChunkResults& buf, At&& at,
    OnEnd&& on_end) {
  if (g.overlap_m > 0.0) {
    const StateRef ref = pool.keep(chunk, slot, in.pools.beside(), in.compacting);
    const ContactOutcome out =
        evaluate_contact<Law>(model, g, *ref.state, in.dt, in.time_s, ref.rolling);
    if (in.recording) record_contact_step(buf.increments, at, ref, g, out, in.dt, in.placing);
    return out;
  }
  ContactEvent ev;
  const ContactOutcome out = finish_contact<Law>(model, g, in.pools.state(slot), in.dt, in.time_s,
                                                 ev, in.pools.rolling(slot));
  on_end(ev);
  buf.events.push_back(ev);
  if (in.recording)
    place_energy(buf.increments, at(), ev.energy_J, ev.archard_N_m, in.pools.record(slot));
  slot = kNoContact;
  return out;
}

// The chunk's pairs: their contacts, then the coupling's pair terms of those apart within its
// reach (gathered with them).
template <NormalLaw Law, class C>
void pair_contacts(const ContactPassInputs& in, const C& coupling, std::size_t c,
                   ChunkResults& buf) {
  const ParticleStore& p = in.particles;
  NeighborLists& lists = in.lists;
  StatePool& pool = in.pools[c];
  const ContactTable& table = in.setup.contacts;
  const auto chunk = static_cast<std::uint32_t>(c);
  const std::size_t lo = in.schedule.begin(c);
  const std::size_t hi = in.schedule.end(c);
  const std::size_t first_target = in.schedule.links(c).first_target;
  const double half_dt = 0.5 * in.dt;  // p.force_N still holds the previous step's forces here
  Vec3* force = in.force;
  Vec3* torque = in.torque;

  // First the entries that touch or have a contact open, in a tight loop without branches
  // (most entries are apart); then their contacts.
  const std::size_t entries = lists.pair_offset[hi] - lists.pair_offset[lo];
  buf.candidates.resize(entries);
  std::size_t candidates = 0;
  const PairPoint* points = coupling.pair_points();
  if (points == nullptr) {
    candidates = gather_touching(lo, hi, lists.pair_offset.data(), lists.pair_partner.data(),
                                 lists.pair_slot.data(), p.position_m.data(), p.radius_m.data(),
                                 buf.candidates.data());
  } else {
    buf.near_pairs.resize(entries);
    candidates = gather_touching_and_near(
        lo, hi, lists.pair_offset.data(), lists.pair_partner.data(), lists.pair_slot.data(), points,
        coupling.pair_reach_m(), buf.candidates.data(), buf.near_pairs.data(), buf.near_count);
  }
  const Vec3* position = p.position_m.data();
  const double* radius = p.radius_m.data();
  // The open contacts' states are where this loop waits on memory (nearly in order, but 192
  // bytes each): each is asked for a few candidates ahead.
  constexpr std::size_t kAhead = 6;
  auto prefetch_state = [&](std::size_t k) {
    const std::uint32_t ahead_slot = lists.pair_slot[buf.candidates[k].second];
    if (ahead_slot == kNoContact) return;
    const char* line = reinterpret_cast<const char*>(&in.pools.state(ahead_slot));
    for (std::size_t b = 0; b < sizeof(ContactState); b += 64) __builtin_prefetch(line + b, 1);
  };
  for (std::size_t k = 0; k < std::min(kAhead, candidates); ++k) prefetch_state(k);
  for (std::size_t k = 0; k < candidates; ++k) {
    if (k + kAhead < candidates) prefetch_state(k + kAhead);
    const auto [i32, e] = buf.candidates[k];
    const std::size_t i = i32;
    const Vec3 xi = position[i];
    const double ri = radius[i];
    const std::uint32_t j = lists.pair_partner[e];
    std::uint32_t& slot = lists.pair_slot[e];
    const Vec3 r = xi - p.position_m[j];
    const double dist2 = norm2(r);
    const double contact_dist = ri + p.radius_m[j];

    const double dist = std::sqrt(dist2);
    ContactGeometry g;
    g.normal = r / dist;
    g.overlap_m = contact_dist - dist;
    if (slot == kNoContact && !(g.overlap_m > 0.0)) continue;  // (a NaN distance too)
    const ContactModel& model = table.get(p.material[i], p.material[j]);
    pair_geometry<Law>(p, i, j, model, half_dt, g);

    const auto at = [&] { return increment_at(xi - g.normal * g.lever_i_m, p.id[i], p.id[j]); };
    const ContactOutcome out =
        step_contact<Law>(in, pool, chunk, slot, model, g, buf, at,
                          [&](ContactEvent& ev) { name_bead_pair(ev, p, i, j); });
    add_step_energies(buf.step, out);
    const Vec3 tangential_torque = cross(g.normal, out.tangential_force_N);
    force[i] += out.force_on_i_N;
    torque[i] += out.rolling_torque_on_i_N_m - tangential_torque * g.lever_i_m;
    const Vec3 torque_j = out.rolling_torque_on_i_N_m + tangential_torque * g.lever_j_m;
    if (j >= lo && j < hi) {
      force[j] -= out.force_on_i_N;
      torque[j] -= torque_j;
    } else {
      buf.spills[in.schedule.chunk_of_particle(j) - first_target].push_back(
          {j, -out.force_on_i_N, -torque_j});
    }
  }
  if (points == nullptr) return;
  ChunkTerms terms{force, torque, buf.step, buf.shape_force_N.data(), buf.loads.data()};
  coupling.pair_terms(
      std::span(buf.near_pairs.data(), buf.near_count), lo, hi, in.dt, terms,
      [&](std::uint32_t j, const Vec3& f, const Vec3& t) {
        buf.spills[in.schedule.chunk_of_particle(j) - first_target].push_back({j, f, t});
      });
}

// A particle's geometry against a shape at the surface point `q`: the lever, its mass and
// rolling inertia, the relative velocities (the shape's surface velocity taken off where its
// group turns). Returns the contact point.
[[gnu::always_inline]] inline Vec3 wall_geometry(const ParticleStore& p, std::size_t i,
                                                 const SurfaceQuery& q, const ShapeGroup* group,
                                                 double half_dt, ContactGeometry& g) {
  g.normal = q.normal;
  g.overlap_m = p.radius_m[i] - q.distance_m;
  g.lever_i_m = p.radius_m[i] - 0.5 * g.overlap_m;
  g.effective_radius_m = p.radius_m[i];
  g.effective_mass_kg = p.mass_kg[i];
  g.rolling_inertia_kg_m2 = p.inertia_kg_m2[i] + p.mass_kg[i] * g.lever_i_m * g.lever_i_m;
  const Vec3 contact_point = p.position_m[i] - g.normal * g.lever_i_m;
  g.relative_velocity_m_s =
      p.velocity_m_s[i] - cross(p.angular_velocity_rad_s[i] * g.lever_i_m, g.normal);
  g.relative_angular_velocity_rad_s = p.angular_velocity_rad_s[i];
  {
    const Vec3 wi =
        p.angular_velocity_rad_s[i] + p.torque_N_m[i] * (half_dt * p.inv_inertia_1_kg_m2[i]);
    g.predicted_relative_velocity_m_s = p.velocity_m_s[i] +
                                        p.force_N[i] * (half_dt * p.inv_mass_1_kg[i]) -
                                        cross(wi * g.lever_i_m, g.normal);
    g.predicted_relative_angular_velocity_rad_s = wi;
  }
  if (group != nullptr && group->is_moving()) {
    g.partner_moves = true;
    g.partner_velocity_m_s = group->surface_velocity_m_s(contact_point);
    g.partner_angular_velocity_rad_s = group->angular_velocity_rad_s();
    g.relative_velocity_m_s -= g.partner_velocity_m_s;
    g.relative_angular_velocity_rad_s -= g.partner_angular_velocity_rad_s;
    g.predicted_relative_velocity_m_s -= g.partner_velocity_m_s;
    g.predicted_relative_angular_velocity_rad_s -= g.partner_angular_velocity_rad_s;
  }
  return contact_point;
}

// A particle's contact with shape s at the surface point of `q` (world frame) through its slot:
// geometry, law, and the force, torques, energies and the group's load.
template <NormalLaw Law>
[[gnu::always_inline]] inline void wall_contact(const ContactPassInputs& in, StatePool& pool,
                                                std::uint32_t chunk, ChunkResults& buf,
                                                std::size_t i, std::uint16_t s,
                                                const SurfaceQuery& q, std::uint32_t& slot) {
  const ParticleStore& p = in.particles;
  const Shape& shape = in.setup.shapes[s];
  const ShapeGroup* group = in.shapes[s].group();
  ContactGeometry g;
  const Vec3 contact_point = wall_geometry(p, i, q, group, 0.5 * in.dt, g);
  const ContactModel& model = in.setup.contacts.get(p.material[i], shape.material);
  const ContactKind kind = g.partner_moves ? ContactKind::bead_stirrer : ContactKind::bead_wall;

  const auto at = [&] { return increment_at(contact_point, p.id[i], s, kind); };
  const ContactOutcome out = step_contact<Law>(
      in, pool, chunk, slot, model, g, buf, at,
      [&](ContactEvent& ev) { name_bead_shape(ev, p, i, s, kind, shape.material); });
  add_step_energies(buf.step, out);
  buf.step.surface_channel_J[s] += out.energy_J;
  buf.step.surface_work_J[s] += out.work_by_partner_J;
  const Vec3 torque_i =
      out.rolling_torque_on_i_N_m - cross(g.normal, out.tangential_force_N) * g.lever_i_m;
  in.force[i] += out.force_on_i_N;
  in.torque[i] += torque_i;
  buf.shape_force_N[s] += out.force_on_i_N;
  if (group != nullptr) {
    // The torque about the axis that drives the group against this contact.
    const std::size_t gi = static_cast<std::size_t>(shape.group);
    const double axis_torque =
        dot(group->axis, cross(contact_point - group->axis_point_m, out.force_on_i_N) +
                             out.rolling_torque_on_i_N_m);
    buf.loads[gi].torque_N_m += axis_torque;
    buf.step.group_work_J[gi] += out.work_by_partner_J;
  }
}

// A particle's entries [e0, e1) with one meshed shape. One contact per convex region of the
// mesh: the facets in reach are taken nearest first, and one whose nearest point lies on an
// edge or a vertex of a nearer facet in reach (the same contact seen across the edge), or at
// the point of a contact taken, is left out. A contact that moves to a facet sharing a vertex
// (rolling across an edge) takes its state, and so its tangential history, along; one left
// out otherwise ends.
template <NormalLaw Law, class C>
void mesh_contacts(const ContactPassInputs& in, const C& coupling, StatePool& pool,
                   std::uint32_t chunk, ChunkResults& buf, std::uint32_t e0, std::uint32_t e1) {
  NeighborLists& lists = in.lists;
  const std::size_t i = lists.wall_particle[e0];
  const std::uint16_t s = lists.wall_shape[e0];
  const PlacedShape& placed = in.shapes[s];
  const ContactMesh& mesh = *placed.mesh();
  const double ri = in.particles.radius_m[i];
  const double coupling_m = coupling.reach_m();
  const double reach = ri + coupling_m;
  const Vec3 body_x = placed.to_body(in.particles.position_m[i]);
  std::vector<MeshHit>& hits = buf.mesh_hits;
  hits.clear();
  for (std::uint32_t e = e0; e < e1; ++e) {
    const ContactMesh::FacetQuery q = mesh.query_facet(body_x, lists.wall_facet[e]);
    if (q.distance_m < reach || lists.wall_slot[e] != kNoContact) hits.push_back({e, q, false});
  }
  if (hits.empty()) return;
  std::stable_sort(hits.begin(), hits.end(), [](const MeshHit& a, const MeshHit& b) {
    return a.query.distance_m < b.query.distance_m;
  });
  const double same_point2 = 1e-18 * ri * ri;
  for (std::size_t k = 0; k < hits.size(); ++k) {
    MeshHit& h = hits[k];
    if (!(h.query.distance_m < reach)) break;  // (the rest are open contacts now out of reach)
    const std::uint32_t f = lists.wall_facet[h.entry];
    h.taken = true;
    for (std::size_t m = 0; m < k && h.taken; ++m)
      h.taken = !mesh.feature_on(f, h.query.feature, lists.wall_facet[hits[m].entry]) &&
                !(hits[m].taken && norm2(hits[m].query.point_m - h.query.point_m) < same_point2);
  }
  for (MeshHit& from : hits) {
    std::uint32_t& slot = lists.wall_slot[from.entry];
    if (from.taken || slot == kNoContact) continue;
    for (MeshHit& to : hits)
      if (to.taken && to.query.distance_m < ri && lists.wall_slot[to.entry] == kNoContact &&
          mesh.share_vertex(lists.wall_facet[from.entry], lists.wall_facet[to.entry])) {
        std::swap(lists.wall_slot[to.entry], slot);
        break;
      }
  }
  for (const MeshHit& h : hits) {
    std::uint32_t& slot = lists.wall_slot[h.entry];
    SurfaceQuery q{h.query.distance_m, placed.to_world(h.query.normal)};
    if (!h.taken) {
      if (slot == kNoContact) continue;
      q.distance_m = std::max(q.distance_m, ri);  // left out: the contact ends
    } else if (coupling_m > 0.0 && !(q.distance_m < ri) && q.distance_m < reach) {
      ChunkTerms terms{in.force, in.torque, buf.step, buf.shape_force_N.data(), buf.loads.data()};
      coupling.wall_term(in.particles, i, s, q, placed.group(), in.setup.shapes[s].group, in.dt,
                         terms);
    }
    if (slot == kNoContact && !(q.distance_m < ri)) continue;
    wall_contact<Law>(in, pool, chunk, buf, i, s, q, slot);
  }
}

// The chunk's particles' shape contacts, and the coupling's wall terms of those apart within its
// reach.
template <NormalLaw Law, class C>
void wall_contacts(const ContactPassInputs& in, const C& coupling, std::size_t c,
                   ChunkResults& buf) {
  const ParticleStore& p = in.particles;
  NeighborLists& lists = in.lists;
  StatePool& pool = in.pools[c];
  const auto chunk = static_cast<std::uint32_t>(c);
  const std::size_t lo = in.schedule.begin(c);
  const std::size_t hi = in.schedule.end(c);
  const double coupling_m = coupling.reach_m();
  ChunkTerms terms{in.force, in.torque, buf.step, buf.shape_force_N.data(), buf.loads.data()};
  // (The entries of the chunk's particles, which are few: no loop over every particle.)
  const std::uint32_t end = lists.wall_offset[hi];
  for (std::uint32_t e = lists.wall_offset[lo]; e < end; ++e) {
    const std::size_t i = lists.wall_particle[e];
    const std::uint16_t s = lists.wall_shape[e];
    if (in.shapes[s].mesh() != nullptr) {
      std::uint32_t run_end = e + 1;
      while (run_end < end && lists.wall_shape[run_end] == s && lists.wall_particle[run_end] == i)
        ++run_end;
      mesh_contacts<Law>(in, coupling, pool, chunk, buf, e, run_end);
      e = run_end - 1;
      continue;
    }
    const Vec3 xi = p.position_m[i];
    const double ri = p.radius_m[i];
    std::uint32_t& slot = lists.wall_slot[e];
    if (slot == kNoContact && in.shapes[s].is_beyond(xi, ri + coupling_m)) continue;
    const SurfaceQuery q = in.shapes[s].query(xi);
    if (coupling_m > 0.0 && !(q.distance_m < ri) && q.distance_m < ri + coupling_m)
      coupling.wall_term(p, i, s, q, in.shapes[s].group(), in.setup.shapes[s].group, in.dt, terms);
    if (slot == kNoContact && !(q.distance_m < ri)) continue;
    wall_contact<Law>(in, pool, chunk, buf, i, s, q, slot);
  }
}

}  // namespace stirdem
