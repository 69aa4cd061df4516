// SPDX-License-Identifier: MIT
#include "stirdem/engine/simulation.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "stirdem/contact/contact_kernel.hpp"
#include "stirdem/contact/contact_law_registry.hpp"
#include "stirdem/dynamics/velocity_verlet.hpp"

namespace stirdem {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

NormalLaw common_law(const ContactTable& table) {
  const int n = table.material_count();
  const NormalLaw law = n > 0 ? table.get(0, 0).law : NormalLaw::linear;
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b)
      if (table.get(a, b).law != law)
        throw std::invalid_argument("all contacts of a run must use the same normal law");
  return law;
}

// Zero sums of each kind, keeping the vectors' storage.
void clear_sums(EnergyLedger& l, std::size_t groups, std::size_t shapes) {
  l.stored = {};
  l.channel_J = {};
  l.bead_bead_channel_J = {};
  l.group_work_J.assign(groups, 0.0);
  l.surface_work_J.assign(shapes, 0.0);
  l.surface_channel_J.assign(shapes, ChannelEnergies{});
}

template <class T>
std::size_t bytes_of(const std::vector<T>& v) {
  return v.capacity() * sizeof(T);
}

}  // namespace

namespace {

// The one gather loop, with the pairs near enough for a coupling's pair terms (WithNear: the
// particles from its pair points) or without them.
template <bool WithNear>
std::size_t gather_pairs(std::size_t lo, std::size_t hi, const std::uint32_t* __restrict offset,
                         const std::uint32_t* __restrict partner,
                         const std::uint32_t* __restrict slot, const Vec3* __restrict position,
                         const double* __restrict radius, const PairPoint* __restrict points,
                         double reach_m, std::pair<std::uint32_t, std::uint32_t>* __restrict out,
                         std::pair<std::uint32_t, std::uint32_t>* __restrict near,
                         std::size_t& near_count) {
  const auto centre = [&](std::size_t k) -> const Vec3& {
    if constexpr (WithNear)
      return points[k].position_m;
    else
      return position[k];
  };
  const auto radius_of = [&](std::size_t k) {
    if constexpr (WithNear)
      return points[k].radius_m;
    else
      return radius[k];
  };
  std::size_t count = 0, apart = 0;
  for (std::size_t i = lo; i < hi; ++i) {
    const double xi = centre(i).x, yi = centre(i).y, zi = centre(i).z;
    const double ri = radius_of(i);
    const std::uint32_t end = offset[i + 1];
    for (std::uint32_t e = offset[i]; e < end; ++e) {
      const std::uint32_t j = partner[e];
      const Vec3& xj = centre(j);
      const double dx = xi - xj.x, dy = yi - xj.y, dz = zi - xj.z;
      const double touch = ri + radius_of(j);
      const double dist2 = dx * dx + dy * dy + dz * dz;
      out[count] = {static_cast<std::uint32_t>(i), e};
      count += (slot[e] != UINT32_MAX) | (dist2 < touch * touch);
      if constexpr (WithNear) {
        const double reach = touch + reach_m;
        near[apart] = {static_cast<std::uint32_t>(i), j};
        apart += (dist2 < reach * reach) & (dist2 > touch * touch);
      }
    }
  }
  near_count = apart;
  return count;
}

}  // namespace

std::size_t gather_touching(std::size_t lo, std::size_t hi, const std::uint32_t* __restrict offset,
                            const std::uint32_t* __restrict partner,
                            const std::uint32_t* __restrict slot, const Vec3* __restrict position,
                            const double* __restrict radius,
                            std::pair<std::uint32_t, std::uint32_t>* __restrict out) {
  std::size_t none = 0;
  return gather_pairs<false>(lo, hi, offset, partner, slot, position, radius, nullptr, 0.0, out,
                             nullptr, none);
}

std::size_t gather_touching_and_near(std::size_t lo, std::size_t hi,
                                     const std::uint32_t* __restrict offset,
                                     const std::uint32_t* __restrict partner,
                                     const std::uint32_t* __restrict slot,
                                     const PairPoint* __restrict points, double reach_m,
                                     std::pair<std::uint32_t, std::uint32_t>* __restrict out,
                                     std::pair<std::uint32_t, std::uint32_t>* __restrict near,
                                     std::size_t& near_count) {
  return gather_pairs<true>(lo, hi, offset, partner, slot, nullptr, nullptr, points, reach_m, out,
                            near, near_count);
}

void ChunkResults::clear(std::size_t groups, std::size_t shapes) {
  clear_sums(step, groups, shapes);
  loads.assign(groups, GroupLoad{});
  shape_force_N.assign(shapes, Vec3{});
  events.clear();
  increments.clear();
  for (std::vector<Spill>& to_chunk : spills) to_chunk.clear();
}

Simulation::Simulation(SceneSetup setup, SimulationSettings settings)
    : setup_(std::move(setup)), settings_(settings) {
  if (settings_.threads < 1) settings_.threads = 1;
  law_ = common_law(setup_.contacts);
  bool rolling = false;
  for (int a = 0; a < setup_.contacts.material_count(); ++a)
    for (int b = 0; b < setup_.contacts.material_count(); ++b)
      rolling = rolling || setup_.contacts.get(a, b).rolling != RollingModel::none;
  pools_.set_with_rolling(rolling);
  placed_shapes_.reserve(setup_.shapes.size());
  for (const Shape& s : setup_.shapes)
    placed_shapes_.emplace_back(s, s.group >= 0 ? &setup_.groups[s.group] : nullptr);
  group_angle_rad_.assign(setup_.groups.size(), 0.0);
  group_angle_at_build_rad_.assign(setup_.groups.size(), 0.0);
  group_sweep_radius_m_.assign(setup_.groups.size(), 0.0);
  for (std::size_t k = 0; k < placed_shapes_.size(); ++k)
    if (setup_.shapes[k].group >= 0) {
      double& r = group_sweep_radius_m_[static_cast<std::size_t>(setup_.shapes[k].group)];
      r = std::max(r, placed_shapes_[k].sweep_radius_m());
    }
  clear_sums(ledger_, setup_.groups.size(), setup_.shapes.size());
  group_loads_.assign(setup_.groups.size(), {});
  shape_force_N_.assign(setup_.shapes.size(), {});
  moved_far_.assign(static_cast<std::size_t>(settings_.threads), 0);
  thread_kick_s_.assign(static_cast<std::size_t>(settings_.threads), 0.0);
  coupling_ = make_coupling(settings_, placed_shapes_);
}

Vec3 Simulation::body_force_N(std::size_t i) const {
  return with_coupling(coupling_, [&](const auto& c) {
    return c.body_force_N(particles_, i, settings_.time_step_s);
  });
}

double Simulation::list_skin_m() const {
  return settings_.neighbor_skin_m +
         with_coupling(coupling_, [](const auto& c) { return c.reach_m(); });
}

std::uint32_t Simulation::add_particle(const ParticleInit& init) {
  const double density = setup_.materials.at(static_cast<std::size_t>(init.material)).density_kg_m3;
  max_radius_m_ = std::max(max_radius_m_, init.radius_m);
  needs_rebuild_ = true;
  next_ready_ = false;  // the next drift is made afresh, with this particle
  forces_preset_ = false;
  if (initialized_) {
    // Keep the arrays that run parallel to the particles the right length.
    position_at_build_m_.push_back(init.position_m);
  }
  return particles_.add(init, density);
}

void Simulation::set_group_speed(int group, double angular_speed_rad_s) {
  setup_.groups.at(static_cast<std::size_t>(group)).angular_speed_rad_s = angular_speed_rad_s;
}

void Simulation::resume_at(double time_s, std::span<const double> group_angles_rad) {
  if (group_angles_rad.size() != group_angle_rad_.size())
    throw std::invalid_argument("resume_at: one angle per shape group expected");
  time_s_ = time_s;
  group_angle_rad_.assign(group_angles_rad.begin(), group_angles_rad.end());
  for (std::size_t k = 0; k < placed_shapes_.size(); ++k)
    if (setup_.shapes[k].group >= 0)
      placed_shapes_[k].set_angle(
          group_angle_rad_[static_cast<std::size_t>(setup_.shapes[k].group)]);
}

void Simulation::initialize() {
  if (initialized_) return;
  rebuild_neighbors();
  forces_and_kick(0.0, false);
  merge_chunks();
  initialized_ = true;
}

void Simulation::step() {
  initialize();
  const double dt = settings_.time_step_s;
  step_events_.clear();
  step_increments_.clear();
  open_step(dt);  // v(t + dt/2), x(t + dt)
  turn_groups(dt);
  if (needs_rebuild())
    rebuild_neighbors();
  else if (step_count_ % ChunkSchedule::kBalanceSteps == 0)
    schedule_.balance(settings_.threads);
  forces_and_kick(dt, true);  // F(t + dt), v(t + dt), and the next step's v and x
  merge_chunks();
  ++step_count_;
}

void Simulation::open_step(double dt) {
  if (!next_ready_) {
    with_coupling(coupling_, [&](auto& c) { drift_and_kick(c, dt); });
    return;
  }
  // The last pass made this step's half kick and drift; the particles take them over.
  ParticleStore& p = particles_;
  p.position_m.swap(next_position_m_);
  p.velocity_m_s.swap(next_velocity_m_s_);
  p.angular_velocity_rad_s.swap(next_angular_velocity_rad_s_);
  for (char far : moved_far_) needs_rebuild_ = needs_rebuild_ || far;
}

void Simulation::turn_groups(double dt) {
  time_s_ += dt;
  for (std::size_t g = 0; g < setup_.groups.size(); ++g)
    group_angle_rad_[g] += setup_.groups[g].angular_speed_rad_s * dt;
  for (std::size_t k = 0; k < placed_shapes_.size(); ++k)
    if (setup_.shapes[k].group >= 0)
      placed_shapes_[k].set_angle(
          group_angle_rad_[static_cast<std::size_t>(setup_.shapes[k].group)]);
}

bool Simulation::needs_rebuild() const {
  if (needs_rebuild_) return true;
  // A turning shape's candidates hold while its surface moved less than half the skin.
  for (std::size_t g = 0; g < setup_.groups.size(); ++g)
    if (std::abs(group_angle_rad_[g] - group_angle_at_build_rad_[g]) * group_sweep_radius_m_[g] >
        0.5 * settings_.neighbor_skin_m)
      return true;
  return false;
}

template <class C>
void Simulation::drift_and_kick(C& coupling, double dt) {
  const auto t0 = Clock::now();
  ParticleStore& p = particles_;
  const std::size_t n = p.size();
  const int threads = settings_.threads;
  const double half_skin2 = 0.25 * settings_.neighbor_skin_m * settings_.neighbor_skin_m;
  coupling.begin_opening();
#pragma omp parallel num_threads(threads)
  {
    const auto tid = static_cast<std::size_t>(omp_get_thread_num());
    // (Particles added since the last rebuild are the last thread's; those removed since, the
    // chunks' ranges end past.)
    const std::size_t lo = std::min(schedule_.begin(schedule_.thread_begin(tid)), n);
    const std::size_t hi =
        tid + 1 == moved_far_.size() ? n : std::min(schedule_.begin(schedule_.thread_end(tid)), n);
    bool far = false;
    typename C::OpeningSums opening{};
    for (std::size_t i = lo; i < hi; ++i) {
      const Drifted d = kick_and_drift(p.position_m[i], p.velocity_m_s[i],
                                       p.angular_velocity_rad_s[i], p.force_N[i], p.torque_N_m[i],
                                       p.inv_mass_1_kg[i], p.inv_inertia_1_kg_m2[i], dt);
      coupling.opening(opening, p, i, d, dt);
      p.velocity_m_s[i] = d.velocity_m_s;
      p.angular_velocity_rad_s[i] = d.angular_velocity_rad_s;
      p.position_m[i] = d.position_m;
      far = far || norm2(d.position_m - position_at_build_m_[i]) > half_skin2;
    }
    moved_far_[tid] = far;
    coupling.end_opening(tid, opening);
  }
  for (char far : moved_far_) needs_rebuild_ = needs_rebuild_ || far;
  coupling.finish_opening();
  phase_times_.integration_s += seconds_since(t0);
}

void Simulation::rebuild_neighbors() {
  const auto t0 = Clock::now();
  ParticleStore& p = particles_;
  const std::size_t n = p.size();
  const double skin = list_skin_m();

  // Keep the old lists (indexed by the old order) to carry the contact histories over.
  const std::vector<std::uint32_t> old_id = p.id;
  const NeighborLists old = std::move(lists_);
  std::vector<StatePool> old_pools = std::move(pools_.pools());
  for (StatePool& pool : old_pools) pool.drop_spares();
  // Sort the particles by cell so that neighbours sit close in memory.
  grid_.build(p.position_m, 2.0 * max_radius_m_ + skin);
  std::vector<std::uint32_t> new_index_of_old(n);
  for (std::size_t k = 0; k < n; ++k)
    new_index_of_old[grid_.order()[k]] = static_cast<std::uint32_t>(k);
  p.permute(grid_.order());
  with_coupling(coupling_, [&](auto& c) { c.reorder(grid_.order()); });
  grid_.build(p.position_m, 2.0 * max_radius_m_ + skin);  // identity order now

  std::uint32_t max_id = 0;
  for (std::uint32_t id : old_id) max_id = std::max(max_id, id);
  std::vector<std::uint32_t> old_index_of_id(n > 0 ? max_id + 1 : 0, UINT32_MAX);
  for (std::size_t i = 0; i < old_id.size(); ++i)
    old_index_of_id[old_id[i]] = static_cast<std::uint32_t>(i);

  schedule_.cut(n, 32 - kSlotBits);
  const std::size_t chunk_count = schedule_.count();
  chunks_.resize(chunk_count);
  schedule_.balance(settings_.threads);
  pools_.pools().assign(chunk_count, StatePool{});

  list_neighbors(lists_, p, grid_, placed_shapes_, skin, settings_.threads);
  std::vector<char> carried;
  if (!old.empty())
    carry_slots(lists_, old, p, old_id, old_index_of_id, carried, settings_.threads);
  move_states_into_pools(old_pools);
  // Which chunks reach into which (the kick of a chunk waits for its sources' forces).
  schedule_.link(lists_);
  for (std::size_t c = 0; c < chunk_count; ++c)
    chunks_[c].spills.resize(schedule_.links(c).targets);

  if (!old.empty()) end_lost_contacts(old, carried, old_pools, new_index_of_old);
  old_pools = {};
  // Room for the states that go on, made only now that the old pools are gone (the peak).
  for (StatePool& pool : pools_.pools())
    pool.make_room(pool.states.size() / 4 + 8, pools_.beside());

  position_at_build_m_ = p.position_m;
  group_angle_at_build_rad_ = group_angle_rad_;
  force_next_N_.resize(n);
  torque_next_N_m_.resize(n);
  forces_preset_ = false;  // (set in the old order)
  next_position_m_.resize(n);
  next_velocity_m_s_.resize(n);
  next_angular_velocity_rad_s_.resize(n);
  needs_rebuild_ = false;
  ++neighbor_builds_;
  phase_times_.neighbor_s += seconds_since(t0);
}

// The open contacts' states, from the old pools into the pools of their new chunks (each
// chunk's in the order of its particles' entries); the slots point to them.
void Simulation::move_states_into_pools(const std::vector<StatePool>& old_pools) {
  const Beside beside = pools_.beside();
  const std::size_t chunk_count = schedule_.count();
#pragma omp parallel for num_threads(settings_.threads) schedule(dynamic, 1)
  for (std::size_t c = 0; c < chunk_count; ++c) {
    StatePool& pool = pools_[c];
    const auto chunk = static_cast<std::uint32_t>(c);
    const std::size_t first = schedule_.begin(c);
    const std::size_t last = schedule_.end(c);
    auto carry = [&](std::uint32_t old_slot) {
      return pool.add(chunk, old_pools[chunk_of_slot(old_slot)], index_of_slot(old_slot), beside);
    };
    const auto open = [](std::uint32_t s) { return s != kNoContact; };
    const auto count = static_cast<std::size_t>(
        std::count_if(lists_.pair_slot.begin() + lists_.pair_offset[first],
                      lists_.pair_slot.begin() + lists_.pair_offset[last], open) +
        std::count_if(lists_.wall_slot.begin() + lists_.wall_offset[first],
                      lists_.wall_slot.begin() + lists_.wall_offset[last], open));
    pool.make_room(count, beside);
    for (std::size_t i = first; i < last; ++i) {
      for (std::uint32_t e = lists_.pair_offset[i]; e < lists_.pair_offset[i + 1]; ++e)
        if (lists_.pair_slot[e] != kNoContact) lists_.pair_slot[e] = carry(lists_.pair_slot[e]);
      for (std::uint32_t e = lists_.wall_offset[i]; e < lists_.wall_offset[i + 1]; ++e)
        if (lists_.wall_slot[e] != kNoContact) lists_.wall_slot[e] = carry(lists_.wall_slot[e]);
    }
  }
}

// An open contact whose pair fell out of the list (a particle jumped more than the skin in one
// step) ends at the rebuild, as an event.
void Simulation::end_lost_contacts(const NeighborLists& old, const std::vector<char>& carried,
                                   const std::vector<StatePool>& old_pools,
                                   const std::vector<std::uint32_t>& new_index_of_old) {
  for (std::size_t oi = 0; oi + 1 < old.pair_offset.size(); ++oi) {
    for (std::uint32_t oe = old.pair_offset[oi]; oe < old.pair_offset[oi + 1]; ++oe) {
      const std::uint32_t slot = old.pair_slot[oe];
      if (slot == kNoContact || carried[oe]) continue;
      const std::uint32_t i = new_index_of_old[oi], j = new_index_of_old[old.pair_partner[oe]];
      const StatePool& pool = old_pools[chunk_of_slot(slot)];
      const ContactState& st = pool.states[index_of_slot(slot)];
      step_events_.push_back(open_pair_event(st, i, j));
      if (pools_.beside().records) {
        PlacementRecord record = pool.records[index_of_slot(slot)];
        place_energy(step_increments_, pair_point(i, j), st.event.energy_J, st.event.archard_N_m,
                     record);
      }
    }
  }
}

ContactEvent Simulation::open_pair_event(const ContactState& st, std::size_t i,
                                         std::size_t j) const {
  ContactEvent ev;
  fill_open_event(st, time_s_, ev);
  name_bead_pair(ev, particles_, i, j);
  return ev;
}

ContactEvent Simulation::open_wall_event(const ContactState& st, std::size_t i,
                                         std::uint32_t e) const {
  const std::uint16_t s = lists_.wall_shape[e];
  ContactEvent ev;
  fill_open_event(st, time_s_, ev);
  name_bead_shape(ev, particles_, i, s,
                  placed_shapes_[s].moves() ? ContactKind::bead_stirrer : ContactKind::bead_wall,
                  setup_.shapes[s].material);
  return ev;
}

void Simulation::forces_and_kick(double dt, bool drift_next) {
  with_coupling(coupling_, [&](auto& coupling) {
    with_normal_law(law_,
                    [&](auto law) { fused_pass<decltype(law)::value>(coupling, dt, drift_next); });
  });
}

template <NormalLaw Law, class C>
void Simulation::fused_pass(C& coupling, double dt, bool drift_next) {
  const int threads = settings_.threads;
  const std::uint64_t pass = ++pass_;
  const auto coupling_start = Clock::now();
  coupling.begin_pass({.particles = particles_,
                       .groups = setup_.groups,
                       .pass = pass,
                       .chunks = schedule_.count(),
                       .forces_preset = forces_preset_});
  phase_times_.coupling_s += seconds_since(coupling_start);
  const ContactPassInputs in{
      .particles = particles_,
      .lists = lists_,
      .pools = pools_,
      .schedule = schedule_,
      .shapes = placed_shapes_,
      .setup = setup_,
      .force = force_next_N_.data(),
      .torque = torque_next_N_m_.data(),
      .dt = dt,
      .time_s = time_s_,
      .compacting = pass % kCompactSteps == 0,
      .recording = pools_.beside().records,
      .placing = pools_.beside().records && (step_count_ + 1) % placement_steps_ == 0,
  };
  const bool points_due = coupling.points_due();
#pragma omp parallel num_threads(threads)
  {
    const auto tid = static_cast<std::size_t>(omp_get_thread_num());
    const std::size_t own_begin = schedule_.thread_begin(tid);
    const std::size_t own_end = schedule_.thread_end(tid);
    if (points_due) {
      coupling.make_points(particles_, schedule_.begin(own_begin), schedule_.begin(own_end), dt);
#pragma omp barrier
    }
    // The forces of each chunk: its pairs, then its particles' shape contacts.
    for (std::size_t c = own_begin; c < own_end; ++c) {
      ChunkResults& buf = chunks_[c];
      const auto t_chunk = Clock::now();
      buf.clear(setup_.groups.size(), placed_shapes_.size());
      const auto t_pairs = Clock::now();
      if (!forces_preset_)
        coupling.set_body_forces(particles_, schedule_.begin(c), schedule_.end(c), in.force,
                                 in.torque);
      pair_contacts<Law>(in, coupling, c, buf);
      buf.step.bead_bead_channel_J = buf.step.channel_J;  // (only pairs so far)
      const auto t_walls = Clock::now();
      buf.pair_s = std::chrono::duration<double>(t_walls - t_pairs).count();
      wall_contacts<Law>(in, coupling, c, buf);
      if (in.compacting) pools_[c].turn_over();
      const auto t_end = Clock::now();
      buf.wall_s = std::chrono::duration<double>(t_end - t_walls).count();
      buf.cost_s = std::chrono::duration<double>(t_end - t_chunk).count();
      schedule_.mark_done(c, pass);
    }
    // The kick of each chunk, once the chunks that reach into it are done. The chunks that wait
    // on the thread below (its last chunks, done last) go last.
    const auto kick_t0 = Clock::now();
    bool far = false;
    for (std::size_t c = own_begin; c < own_end; ++c)
      if (schedule_.links(c).first_source >= own_begin)
        kick_chunk(coupling, c, pass, dt, drift_next, far);
    for (std::size_t c = own_begin; c < own_end; ++c)
      if (schedule_.links(c).first_source < own_begin)
        kick_chunk(coupling, c, pass, dt, drift_next, far);
    moved_far_[tid] = far;
    thread_kick_s_[tid] = seconds_since(kick_t0);
  }
  particles_.force_N.swap(force_next_N_);
  particles_.torque_N_m.swap(torque_next_N_m_);
  next_ready_ = drift_next;
  forces_preset_ = drift_next;
  coupling.end_pass(drift_next);
  // Chunk times are thread times: divided by the threads, they are shares of the wall clock.
  double pair_s = 0.0, wall_s = 0.0;
  for (std::size_t c = 0; c < chunks_.size(); ++c) {
    pair_s += chunks_[c].pair_s;
    wall_s += chunks_[c].wall_s;
    schedule_.add_cost(c, chunks_[c].cost_s);
  }
  phase_times_.pair_contacts_s += pair_s / threads;
  phase_times_.wall_contacts_s += wall_s / threads;
  for (double k : thread_kick_s_) phase_times_.integration_s += k / threads;
}

// First the spills onto the chunk's particles (only touching pairs across a chunk boundary), in
// the order of their chunks; then the closing half kick (and the next step's opening one).
template <class C>
void Simulation::kick_chunk(C& coupling, std::size_t c, std::uint64_t pass, double dt,
                            bool drift_next, bool& moved_far) {
  schedule_.wait_for_sources(c, pass);
  const auto t0 = Clock::now();
  ParticleStore& p = particles_;
  ChunkResults& buf = chunks_[c];
  Vec3* force = force_next_N_.data();
  Vec3* torque = torque_next_N_m_.data();
  const ChunkSchedule::Links& links = schedule_.links(c);
  for (std::size_t a = links.first_source; a <= links.last_source; ++a) {
    const std::size_t first_target = schedule_.links(a).first_target;
    const ChunkResults& source = chunks_[a];
    if (c < first_target || c - first_target >= source.spills.size()) continue;
    for (const Spill& sp : source.spills[c - first_target]) {
      force[sp.particle] += sp.force_N;
      torque[sp.particle] += sp.torque_N_m;
    }
  }
  const double half_skin2 = 0.25 * settings_.neighbor_skin_m * settings_.neighbor_skin_m;
  const KickSums sums =
      coupling.kick(c, schedule_.begin(c), schedule_.end(c), dt, drift_next, half_skin2,
                    {
                        .velocity = p.velocity_m_s.data(),
                        .angular_velocity = p.angular_velocity_rad_s.data(),
                        .position = p.position_m.data(),
                        .force = force,
                        .torque = torque,
                        .mass = p.mass_kg.data(),
                        .inertia = p.inertia_kg_m2.data(),
                        .inv_mass = p.inv_mass_1_kg.data(),
                        .inv_inertia = p.inv_inertia_1_kg_m2.data(),
                        .position_at_build = position_at_build_m_.data(),
                        .next_position = next_position_m_.data(),
                        .next_velocity = next_velocity_m_s_.data(),
                        .next_angular_velocity = next_angular_velocity_rad_s_.data(),
                        .last_force = p.force_N.data(),
                        .last_torque = p.torque_N_m.data(),
                        .radius = p.radius_m.data(),
                    },
                    buf.step);
  moved_far = moved_far || sums.moved_far;
  buf.step[Store::kinetic_translational] = sums.translational_J;
  buf.step[Store::kinetic_rotational] = sums.rotational_J;
  buf.step[Store::gravitational] = sums.gravitational_J;
  buf.cost_s += seconds_since(t0);
}

void Simulation::merge_chunks() {
  const std::size_t group_count = setup_.groups.size();
  ledger_.stored = {};
  for (GroupLoad& l : group_loads_) l = GroupLoad{};
  std::fill(shape_force_N_.begin(), shape_force_N_.end(), Vec3{});
  // (The coupling's energies made in the last pass that belong to this step.)
  with_coupling(coupling_, [&](auto& c) { c.merge(ledger_); });
  for (const ChunkResults& b : chunks_) {
    const EnergyLedger& s = b.step;
    ledger_.channel_J += s.channel_J;
    ledger_.bead_bead_channel_J += s.bead_bead_channel_J;
    for (std::size_t k = 0; k < kStoreCount; ++k) ledger_.stored[k] += s.stored[k];
    for (std::size_t k = 0; k < s.surface_work_J.size(); ++k) {
      ledger_.surface_work_J[k] += s.surface_work_J[k];
      ledger_.surface_channel_J[k] += s.surface_channel_J[k];
    }
    for (std::size_t g = 0; g < group_count; ++g) {
      ledger_.group_work_J[g] += s.group_work_J[g];
      group_loads_[g].torque_N_m += b.loads[g].torque_N_m;
    }
    for (std::size_t k = 0; k < shape_force_N_.size(); ++k) shape_force_N_[k] += b.shape_force_N[k];
    step_events_.insert(step_events_.end(), b.events.begin(), b.events.end());
    step_increments_.insert(step_increments_.end(), b.increments.begin(), b.increments.end());
  }
  for (std::size_t g = 0; g < group_count; ++g)
    group_loads_[g].power_W = group_loads_[g].torque_N_m * setup_.groups[g].angular_speed_rad_s;
}

void Simulation::record_contact_increments(bool on, std::uint64_t placement_steps) {
  if (placement_steps < 1) throw std::invalid_argument("contacts are placed every 1 or more steps");
  placement_steps_ = placement_steps;
  if (on != pools_.beside().records) pools_.keep_records(on);
}

ContactIncrement Simulation::pair_point(std::size_t i, std::size_t j) const {
  const ParticleStore& p = particles_;
  const Vec3 r = p.position_m[i] - p.position_m[j];
  const double dist = norm(r);
  const double overlap = p.radius_m[i] + p.radius_m[j] - dist;
  return increment_at(p.position_m[i] - r * ((p.radius_m[i] - 0.5 * overlap) / dist), p.id[i],
                      p.id[j]);
}

SurfaceQuery Simulation::wall_query(std::size_t i, std::uint32_t e) const {
  return placed_shapes_[lists_.wall_shape[e]].query_facet(particles_.position_m[i],
                                                          lists_.wall_facet[e]);
}

ContactIncrement Simulation::wall_point(std::size_t i, std::uint32_t e) const {
  const ParticleStore& p = particles_;
  const std::uint16_t s = lists_.wall_shape[e];
  const SurfaceQuery q = wall_query(i, e);
  const double lever = p.radius_m[i] - 0.5 * (p.radius_m[i] - q.distance_m);
  return increment_at(
      p.position_m[i] - q.normal * lever, p.id[i], s,
      placed_shapes_[s].moves() ? ContactKind::bead_stirrer : ContactKind::bead_wall);
}

template <class Pair, class Wall>
void Simulation::for_each_open_contact(Pair&& pair, Wall&& wall) const {
  for (std::size_t i = 0; i < particles_.size(); ++i) {
    for (std::uint32_t e = lists_.pair_offset[i]; e < lists_.pair_offset[i + 1]; ++e)
      if (lists_.pair_slot[e] != kNoContact) pair(lists_.pair_slot[e], i, lists_.pair_partner[e]);
    for (std::uint32_t e = lists_.wall_offset[i]; e < lists_.wall_offset[i + 1]; ++e)
      if (lists_.wall_slot[e] != kNoContact) wall(lists_.wall_slot[e], i, e);
  }
}

void Simulation::place_open_contacts() {
  step_increments_.clear();
  if (!pools_.beside().records) return;
  auto place = [&](std::uint32_t slot, const ContactIncrement& at) {
    const EventTotals& event = pools_.state(slot).event;
    place_energy(step_increments_, at, event.energy_J, event.archard_N_m, pools_.record(slot));
  };
  for_each_open_contact(
      [&](std::uint32_t slot, std::size_t i, std::size_t j) { place(slot, pair_point(i, j)); },
      [&](std::uint32_t slot, std::size_t i, std::uint32_t e) { place(slot, wall_point(i, e)); });
}

void Simulation::close_open_contacts() {
  place_open_contacts();
  step_events_.clear();
  for_each_open_contact(
      [&](std::uint32_t slot, std::size_t i, std::size_t j) {
        step_events_.push_back(open_pair_event(pools_.state(slot), i, j));
      },
      [&](std::uint32_t slot, std::size_t i, std::uint32_t e) {
        step_events_.push_back(open_wall_event(pools_.state(slot), i, e));
      });
}

void Simulation::remove_particle(std::uint32_t id) {
  const auto found = std::find(particles_.id.begin(), particles_.id.end(), id);
  if (found == particles_.id.end())
    throw std::invalid_argument("remove_particle: no particle of id " + std::to_string(id));
  const auto i = static_cast<std::size_t>(found - particles_.id.begin());
  step_events_.clear();
  step_increments_.clear();
  if (!lists_.empty()) {
    const bool records = pools_.beside().records;
    const auto end_pair = [&](std::uint32_t& slot, std::size_t a, std::size_t b) {
      if (slot == kNoContact) return;
      const ContactState& st = pools_.state(slot);
      if (records)
        place_energy(step_increments_, pair_point(a, b), st.event.energy_J, st.event.archard_N_m,
                     pools_.record(slot));
      step_events_.push_back(open_pair_event(st, a, b));
      slot = kNoContact;
    };
    for (std::size_t k = 0; k < particles_.size(); ++k)
      for (std::uint32_t e = lists_.pair_offset[k]; e < lists_.pair_offset[k + 1]; ++e)
        if (k == i || lists_.pair_partner[e] == i)
          end_pair(lists_.pair_slot[e], k, lists_.pair_partner[e]);
    for (std::uint32_t e = lists_.wall_offset[i]; e < lists_.wall_offset[i + 1]; ++e) {
      std::uint32_t& slot = lists_.wall_slot[e];
      if (slot == kNoContact) continue;
      const ContactState& st = pools_.state(slot);
      if (records)
        place_energy(step_increments_, wall_point(i, e), st.event.energy_J, st.event.archard_N_m,
                     pools_.record(slot));
      step_events_.push_back(open_wall_event(st, i, e));
      slot = kNoContact;
    }
    drop_particle(lists_, i);
  }
  particles_.remove(i);
  if (i < position_at_build_m_.size())
    position_at_build_m_.erase(position_at_build_m_.begin() + static_cast<std::ptrdiff_t>(i));
  with_coupling(coupling_, [&](auto& c) { c.remove(i); });
  needs_rebuild_ = true;
  next_ready_ = false;  // the next drift is made afresh, without it
  forces_preset_ = false;
}

std::size_t Simulation::memory_bytes() const {
  const ParticleStore& p = particles_;
  std::size_t b = bytes_of(p.position_m) + bytes_of(p.velocity_m_s) +
                  bytes_of(p.angular_velocity_rad_s) + bytes_of(p.force_N) +
                  bytes_of(p.torque_N_m) + bytes_of(p.radius_m) + bytes_of(p.mass_kg) +
                  bytes_of(p.inv_mass_1_kg) + bytes_of(p.inertia_kg_m2) +
                  bytes_of(p.inv_inertia_1_kg_m2) + bytes_of(p.material) + bytes_of(p.id);
  b += grid_.memory_bytes() + lists_.memory_bytes() + pools_.memory_bytes();
  b += bytes_of(position_at_build_m_);
  b += bytes_of(force_next_N_) + bytes_of(torque_next_N_m_);
  b += bytes_of(next_position_m_) + bytes_of(next_velocity_m_s_) +
       bytes_of(next_angular_velocity_rad_s_);
  b += with_coupling(coupling_, [](const auto& c) { return c.memory_bytes(); });
  for (const ChunkResults& c : chunks_) {
    b += bytes_of(c.spills) + bytes_of(c.events) + bytes_of(c.candidates) + bytes_of(c.near_pairs) +
         bytes_of(c.increments);
    for (const auto& to_chunk : c.spills) b += bytes_of(to_chunk);
  }
  return b;
}

std::vector<std::pair<std::uint32_t, std::uint32_t>> Simulation::touching_pairs() const {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  const ParticleStore& p = particles_;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::uint32_t e = lists_.pair_offset[i]; e < lists_.pair_offset[i + 1]; ++e) {
      const std::uint32_t j = lists_.pair_partner[e];
      const double reach = p.radius_m[i] + p.radius_m[j];
      if (norm2(p.position_m[i] - p.position_m[j]) < reach * reach)
        pairs.emplace_back(p.id[i], p.id[j]);
    }
  std::sort(pairs.begin(), pairs.end());
  return pairs;
}

std::vector<std::pair<std::uint32_t, std::uint32_t>> Simulation::touching_shapes() const {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> touching;
  const ParticleStore& p = particles_;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::uint32_t e = lists_.wall_offset[i]; e < lists_.wall_offset[i + 1]; ++e)
      if (wall_query(i, e).distance_m < p.radius_m[i])
        touching.emplace_back(p.id[i], lists_.wall_shape[e]);
  std::sort(touching.begin(), touching.end());
  return touching;
}

std::optional<Simulation::BlowUp> Simulation::find_non_finite() const {
  const ParticleStore& p = particles_;
  const auto finite = [](const Vec3& v) {  // (its square too: the energies take it)
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z) &&
           std::isfinite(norm2(v));
  };
  std::optional<BlowUp> first;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const char* what = !finite(p.position_m[i])               ? "position"
                       : !finite(p.velocity_m_s[i])           ? "velocity"
                       : !finite(p.angular_velocity_rad_s[i]) ? "angular velocity"
                       : !finite(p.force_N[i])                ? "force"
                                                              : nullptr;
    if (what != nullptr && (!first || p.id[i] < first->particle_id))
      first = BlowUp{p.id[i], p.material[i], what};
  }
  return first;
}

Simulation::Overlap Simulation::deepest_overlap() const {
  Overlap worst;
  const ParticleStore& p = particles_;
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (std::uint32_t e = lists_.pair_offset[i]; e < lists_.pair_offset[i + 1]; ++e) {
      const std::uint32_t j = lists_.pair_partner[e];
      const double overlap =
          p.radius_m[i] + p.radius_m[j] - norm(p.position_m[i] - p.position_m[j]);
      const double fraction = overlap / std::min(p.radius_m[i], p.radius_m[j]);
      if (fraction > worst.fraction) worst = {fraction, p.id[i], false, p.id[j]};
    }
    for (std::uint32_t e = lists_.wall_offset[i]; e < lists_.wall_offset[i + 1]; ++e) {
      const double overlap = p.radius_m[i] - wall_query(i, e).distance_m;
      const double fraction = overlap / p.radius_m[i];
      if (fraction > worst.fraction) worst = {fraction, p.id[i], true, lists_.wall_shape[e]};
    }
  }
  return worst;
}

}  // namespace stirdem
