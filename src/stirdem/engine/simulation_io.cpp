// SPDX-License-Identifier: MIT
// A simulation's state as bytes, for checkpoints: everything that a step reads from the steps
// before it, so that a loaded simulation steps on bit for bit as the saved one would have.
#include <algorithm>

#include "stirdem/contact/state_io.hpp"
#include "stirdem/engine/simulation.hpp"

namespace stirdem {

namespace {

void put_record(ByteWriter& out, const PlacementRecord& r) {
  out.put(r.placed_J.J);
  out.put(r.placed_archard_N_m);
  out.put(r.impact_normal_J);
  out.put(r.impact_shear_J);
  out.put(r.impact);
}
void get_record(ByteReader& in, PlacementRecord& r) {
  in.get(r.placed_J.J);
  in.get(r.placed_archard_N_m);
  in.get(r.impact_normal_J);
  in.get(r.impact_shear_J);
  in.get(r.impact);
}

}  // namespace

void Simulation::save(ByteWriter& out) const {
  particles_.save(out);
  for (const ShapeGroup& g : setup_.groups) out.put(g.angular_speed_rad_s);
  out.put(time_s_);
  out.put(step_count_);
  out.put(neighbor_builds_);
  out.put(pass_);
  out.put(max_radius_m_);
  out.put(placement_steps_);
  out.put_vector(group_angle_rad_);
  out.put_vector(group_angle_at_build_rad_);
  out.put(initialized_);
  out.put(needs_rebuild_);
  out.put(next_ready_);
  out.put(forces_preset_);
  out.put(std::any_of(moved_far_.begin(), moved_far_.end(), [](char f) { return f != 0; }));
  for (const auto* v : {&position_at_build_m_, &next_position_m_, &next_velocity_m_s_,
                        &next_angular_velocity_rad_s_, &force_next_N_, &torque_next_N_m_})
    out.put_vector(*v);
  out.put_vector(lists_.pair_offset);
  out.put_vector(lists_.pair_partner);
  out.put_vector(lists_.pair_slot);
  out.put_vector(lists_.wall_offset);
  out.put_vector(lists_.wall_shape);
  out.put_vector(lists_.wall_facet);
  out.put_vector(lists_.wall_particle);
  out.put_vector(lists_.wall_slot);
  const Beside beside = pools_.beside();
  out.put(beside.records);
  out.put(static_cast<std::uint64_t>(pools_.size()));
  for (std::size_t c = 0; c < pools_.size(); ++c) {
    const StatePool& pool = pools_[c];
    out.put(static_cast<std::uint64_t>(pool.states.size()));
    for (std::size_t k = 0; k < pool.states.size(); ++k) {
      append_state(out.bytes(), pool.states[k], beside.rolling ? &pool.rolling[k] : nullptr);
      if (beside.records) put_record(out, pool.records[k]);
    }
  }
  out.put_vector(drag_coefficient_);
  out.put(forces_flow_speed_rad_s_);
  out.put(fluid_pending_.drag_J);
  out.put(fluid_pending_.rotational_drag_J);
  out.put(fluid_pending_.fluid_work_J);
  save_ledger(out, ledger_);
  for (const GroupLoad& g : group_loads_) out.put(g.torque_N_m), out.put(g.power_W);
  out.put_vector(shape_force_N_);
}

void Simulation::load(ByteReader& in) {
  if (particles_.size() != 0) throw std::logic_error("Simulation::load: particles already in");
  particles_.load(in);
  const std::size_t n = particles_.size();
  for (ShapeGroup& g : setup_.groups) in.get(g.angular_speed_rad_s);
  in.get(time_s_);
  in.get(step_count_);
  in.get(neighbor_builds_);
  in.get(pass_);
  in.get(max_radius_m_);
  in.get(placement_steps_);
  in.get_vector(group_angle_rad_);
  in.get_vector(group_angle_at_build_rad_);
  if (group_angle_rad_.size() != setup_.groups.size() ||
      group_angle_at_build_rad_.size() != setup_.groups.size())
    in.fail("another number of shape groups");
  in.get(initialized_);
  in.get(needs_rebuild_);
  in.get(next_ready_);
  in.get(forces_preset_);
  films_preset_ = false;
  moved_far_.assign(static_cast<std::size_t>(settings_.threads), 0);
  moved_far_[0] = in.get<bool>() ? 1 : 0;
  for (auto* v : {&position_at_build_m_, &next_position_m_, &next_velocity_m_s_,
                  &next_angular_velocity_rad_s_, &force_next_N_, &torque_next_N_m_}) {
    in.get_vector(*v);
    if (initialized_ && v->size() != n) in.fail("arrays of another length than the particles");
  }
  in.get_vector(lists_.pair_offset);
  in.get_vector(lists_.pair_partner);
  in.get_vector(lists_.pair_slot);
  in.get_vector(lists_.wall_offset);
  in.get_vector(lists_.wall_shape);
  in.get_vector(lists_.wall_facet);
  in.get_vector(lists_.wall_particle);
  in.get_vector(lists_.wall_slot);
  const bool lists_ok =
      !initialized_ || (lists_.pair_offset.size() == n + 1 && lists_.wall_offset.size() == n + 1 &&
                        lists_.pair_offset.back() == lists_.pair_partner.size() &&
                        lists_.pair_slot.size() == lists_.pair_partner.size() &&
                        lists_.wall_offset.back() == lists_.wall_shape.size() &&
                        lists_.wall_particle.size() == lists_.wall_shape.size() &&
                        lists_.wall_facet.size() == lists_.wall_shape.size() &&
                        lists_.wall_slot.size() == lists_.wall_shape.size() &&
                        std::all_of(lists_.pair_partner.begin(), lists_.pair_partner.end(),
                                    [n](std::uint32_t j) { return j < n; }) &&
                        std::all_of(lists_.wall_particle.begin(), lists_.wall_particle.end(),
                                    [n](std::uint32_t i) { return i < n; }) &&
                        std::all_of(lists_.wall_shape.begin(), lists_.wall_shape.end(),
                                    [&](std::uint16_t s) { return s < placed_shapes_.size(); }));
  bool facets_ok = true;
  for (std::size_t e = 0; lists_ok && e < lists_.wall_facet.size(); ++e) {
    const ContactMesh* mesh = placed_shapes_[lists_.wall_shape[e]].mesh();
    facets_ok = facets_ok && lists_.wall_facet[e] < (mesh != nullptr ? mesh->facets() : 1);
  }
  if (!lists_ok || !facets_ok) in.fail("neighbour lists that do not fit the particles");
  Beside beside = pools_.beside();
  in.get(beside.records);
  pools_.keep_records(beside.records);
  // The chunks as the last rebuild cut them (by the particle count alone).
  if (initialized_) {
    schedule_.cut(n, 32 - kSlotBits);
    chunks_.resize(schedule_.count());
    schedule_.balance(settings_.threads);
  }
  const std::uint64_t pool_count = in.get<std::uint64_t>();
  if (pool_count != (initialized_ ? schedule_.count() : 0)) in.fail("another number of chunks");
  pools_.pools().assign(pool_count, StatePool{});
  const std::size_t state_size = state_bytes(beside.rolling);
  for (StatePool& pool : pools_.pools()) {
    pool.states.resize(in.length(state_size));
    if (beside.rolling) pool.rolling.resize(pool.states.size());
    if (beside.records) pool.records.resize(pool.states.size());
    for (std::size_t k = 0; k < pool.states.size(); ++k) {
      try {
        read_state(in.all(), in.offset(), pool.states[k],
                   beside.rolling ? &pool.rolling[k] : nullptr);
      } catch (const std::runtime_error&) {
        in.fail("the bytes end in a contact state");
      }
      if (beside.records) get_record(in, pool.records[k]);
    }
    pool.make_room(pool.states.size() / 4 + 8, beside);
  }
  for (const auto* slots : {&lists_.pair_slot, &lists_.wall_slot})
    for (std::uint32_t slot : *slots)
      if (slot != kNoContact && (chunk_of_slot(slot) >= pool_count ||
                                 index_of_slot(slot) >= pools_[chunk_of_slot(slot)].states.size()))
        in.fail("a contact slot past its pool");
  in.get_vector(drag_coefficient_);
  if (settings_.slurry.present && initialized_ && !drag_coefficient_.empty() &&
      drag_coefficient_.size() != n)
    in.fail("slurry arrays of another length than the particles");
  // A dry state taken into a slurry: its next forces are set afresh, with the slurry's.
  if (settings_.slurry.present && drag_coefficient_.empty()) forces_preset_ = false;
  in.get(forces_flow_speed_rad_s_);
  in.get(fluid_pending_.drag_J);
  in.get(fluid_pending_.rotational_drag_J);
  in.get(fluid_pending_.fluid_work_J);
  load_ledger(in, ledger_);
  for (GroupLoad& g : group_loads_) in.get(g.torque_N_m), in.get(g.power_W);
  in.get_vector(shape_force_N_);
  if (shape_force_N_.size() != setup_.shapes.size()) in.fail("another number of shapes");
  if (initialized_) {
    schedule_.link(lists_);
    for (std::size_t c = 0; c < chunks_.size(); ++c)
      chunks_[c].spills.resize(schedule_.links(c).targets);
  }
  for (std::size_t k = 0; k < placed_shapes_.size(); ++k)
    if (setup_.shapes[k].group >= 0)
      placed_shapes_[k].set_angle(
          group_angle_rad_[static_cast<std::size_t>(setup_.shapes[k].group)]);
}

}  // namespace stirdem
