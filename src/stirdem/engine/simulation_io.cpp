// SPDX-License-Identifier: MIT
// A simulation's state as bytes, for checkpoints: everything that a step reads from the steps
// before it, so that a loaded simulation steps on bit for bit as the saved one would have. One
// list of fields (`Simulation::fields`) that saving and loading both walk.
#include <algorithm>

#include "stirdem/contact/state_io.hpp"
#include "stirdem/engine/simulation.hpp"

namespace stirdem {

namespace {

template <class Self, class F>
void record_fields(Self& r, F&& f) {
  f(r.placed_J.J);
  f(r.placed_archard_N_m);
  f(r.impact_normal_J);
  f(r.impact_shear_J);
  f(r.impact);
}

}  // namespace

template <class Self, class F>
void Simulation::fields(Self& s, F&& f) {
  f(s.particles_);
  for (auto& g : s.setup_.groups) f(g.angular_speed_rad_s);
  f(s.time_s_);
  f(s.step_count_);
  f(s.neighbor_builds_);
  f(s.pass_);
  f(s.max_radius_m_);
  f(s.placement_steps_);
  f(s.group_angle_rad_);
  f(s.group_angle_at_build_rad_);
  f.check(s.group_angle_rad_.size() == s.setup_.groups.size() &&
              s.group_angle_at_build_rad_.size() == s.setup_.groups.size(),
          "another number of shape groups");
  f(s.initialized_);
  f(s.needs_rebuild_);
  f(s.next_ready_);
  f(s.forces_preset_);
  // (Whether any thread's particle moved far: the next step rebuilds.)
  f.either(
      s,
      [](ByteWriter& out, const auto& st) {
        out.put(std::any_of(st.moved_far_.begin(), st.moved_far_.end(),
                            [](char far) { return far != 0; }));
      },
      [](ByteReader& in, auto& st) {
        st.moved_far_.assign(static_cast<std::size_t>(st.settings_.threads), 0);
        st.moved_far_[0] = in.template get<bool>() ? 1 : 0;
      });
  for (auto* v : {&s.position_at_build_m_, &s.next_position_m_, &s.next_velocity_m_s_,
                  &s.next_angular_velocity_rad_s_, &s.force_next_N_, &s.torque_next_N_m_}) {
    f(*v);
    f.check(!s.initialized_ || v->size() == s.particles_.size(),
            "arrays of another length than the particles");
  }
  NeighborLists::fields(s.lists_, f);
  f.check(s.lists_fit(), "neighbour lists that do not fit the particles");
  f.either(
      s, [](ByteWriter& out, const auto& st) { st.save_pools(out); },
      [](ByteReader& in, auto& st) { st.load_pools(in); });
  with_coupling(s.coupling_, [&](auto& c) {
    f.either(
        c, [](ByteWriter& out, const auto& own) { own.save(out); },
        [&](ByteReader& in, auto& own) {
          own.load(in, s.particles_.size(), s.initialized_, s.forces_preset_);
        });
  });
  f.either(
      s.ledger_, [](ByteWriter& out, const auto& l) { save_ledger(out, l); },
      [](ByteReader& in, auto& l) { load_ledger(in, l); });
  for (auto& g : s.group_loads_) {
    f(g.torque_N_m);
    f(g.power_W);
  }
  f(s.shape_force_N_);
  f.check(s.shape_force_N_.size() == s.setup_.shapes.size(), "another number of shapes");
}

bool Simulation::lists_fit() const {
  const std::size_t n = particles_.size();
  if (!initialized_) return true;
  const bool lists_ok = lists_.pair_offset.size() == n + 1 && lists_.wall_offset.size() == n + 1 &&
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
                                    [&](std::uint16_t s) { return s < placed_shapes_.size(); });
  if (!lists_ok) return false;
  for (std::size_t e = 0; e < lists_.wall_facet.size(); ++e) {
    const ContactMesh* mesh = placed_shapes_[lists_.wall_shape[e]].mesh();
    if (lists_.wall_facet[e] >= (mesh != nullptr ? mesh->facets() : 1)) return false;
  }
  return true;
}

// The contact pools with their holes, each state and (when recorded) its placement record.
void Simulation::save_pools(ByteWriter& out) const {
  const Beside beside = pools_.beside();
  FieldPut put(out);
  out.put(beside.records);
  out.put(static_cast<std::uint64_t>(pools_.size()));
  for (std::size_t c = 0; c < pools_.size(); ++c) {
    const StatePool& pool = pools_[c];
    out.put(static_cast<std::uint64_t>(pool.states.size()));
    for (std::size_t k = 0; k < pool.states.size(); ++k) {
      append_state(out.bytes(), pool.states[k], beside.rolling ? &pool.rolling[k] : nullptr);
      if (beside.records) record_fields(pool.records[k], put);
    }
  }
}

void Simulation::load_pools(ByteReader& in) {
  const std::size_t n = particles_.size();
  Beside beside = pools_.beside();
  FieldGet get(in);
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
      if (beside.records) record_fields(pool.records[k], get);
    }
    pool.make_room(pool.states.size() / 4 + 8, beside);
  }
  for (const auto* slots : {&lists_.pair_slot, &lists_.wall_slot})
    for (std::uint32_t slot : *slots)
      if (slot != kNoContact && (chunk_of_slot(slot) >= pool_count ||
                                 index_of_slot(slot) >= pools_[chunk_of_slot(slot)].states.size()))
        in.fail("a contact slot past its pool");
}

void Simulation::save(ByteWriter& out) const {
  fields(*this, FieldPut{out});
}

void Simulation::load(ByteReader& in) {
  if (particles_.size() != 0) throw std::logic_error("Simulation::load: particles already in");
  FieldGet get(in);
  fields(*this, get);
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
