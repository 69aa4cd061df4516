// SPDX-License-Identifier: MIT
#include "stirdem/engine/simulation.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "stirdem/contact/contact_kernel.hpp"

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

// Inside a spin-wait: tells the core it is one.
inline void spin_pause() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}

// Who an event between particles i and j is about: kind, ids, materials and radii.
void name_bead_pair(ContactEvent& ev, const ParticleStore& p, std::size_t i, std::size_t j) {
  ev.kind = ContactKind::bead_bead;
  ev.particle_id = p.id[i];
  ev.partner = p.id[j];
  ev.material_i = p.material[i];
  ev.material_j = p.material[j];
  ev.radius_i_m = p.radius_m[i];
  ev.radius_j_m = p.radius_m[j];
}

// The pair pass's first loop: the entries of particles [lo, hi) that touch or have a contact
// open, as (particle, entry), in a loop without branches (most entries are apart). Returns
// their count. (Restrict pointers: nothing is reloaded for fear of the stores.)
std::size_t gather_touching(std::size_t lo, std::size_t hi, const std::uint32_t* __restrict offset,
                            const std::uint32_t* __restrict partner,
                            const std::uint32_t* __restrict slot, const Vec3* __restrict position,
                            const double* __restrict radius,
                            std::pair<std::uint32_t, std::uint32_t>* __restrict out) {
  std::size_t count = 0;
  for (std::size_t i = lo; i < hi; ++i) {
    const double xi = position[i].x, yi = position[i].y, zi = position[i].z;
    const double ri = radius[i];
    const std::uint32_t end = offset[i + 1];
    for (std::uint32_t e = offset[i]; e < end; ++e) {
      const std::uint32_t j = partner[e];
      const double dx = xi - position[j].x, dy = yi - position[j].y, dz = zi - position[j].z;
      const double reach = ri + radius[j];
      out[count] = {static_cast<std::uint32_t>(i), e};
      count += (slot[e] != UINT32_MAX) | (dx * dx + dy * dy + dz * dz < reach * reach);
    }
  }
  return count;
}

// The half kick and drift that open a step, for one particle. Both the plain pass
// (drift_and_kick) and the one fused into the last step's kick use it, so that they agree bit
// for bit.
struct Drifted {
  Vec3 velocity_m_s, angular_velocity_rad_s, position_m;
};
inline Drifted kick_and_drift(const Vec3& x, const Vec3& v, const Vec3& w, const Vec3& force,
                              const Vec3& torque, double inv_mass, double inv_inertia, double dt) {
  Drifted d;
  d.velocity_m_s = v + force * (0.5 * dt * inv_mass);
  d.angular_velocity_rad_s = w + torque * (0.5 * dt * inv_inertia);
  d.position_m = x + d.velocity_m_s * dt;
  return d;
}

// The fused pass over particles [lo, hi) once their forces are final: the closing half kick
// with the new forces and the energies; then the next step's half kick and drift (kick_and_drift,
// as drift_and_kick does it) into the next_* arrays, the displacement test, and the body forces
// set into the arrays of the last forces (read no more: the contacts that read them are done).
// (Restrict pointers: nothing is reloaded for fear of the stores.)
struct KickArrays {
  Vec3* __restrict velocity;
  Vec3* __restrict angular_velocity;
  const Vec3* __restrict position;
  const Vec3* __restrict force;
  const Vec3* __restrict torque;
  const double* __restrict mass;
  const double* __restrict inertia;
  const double* __restrict inv_mass;
  const double* __restrict inv_inertia;
  const Vec3* __restrict position_at_build;
  Vec3* __restrict next_position;
  Vec3* __restrict next_velocity;
  Vec3* __restrict next_angular_velocity;
  Vec3* __restrict last_force;
  Vec3* __restrict last_torque;
};
struct KickSums {
  double translational_J = 0.0, rotational_J = 0.0, gravitational_J = 0.0;
  bool moved_far = false;
};
[[gnu::noinline]]  // (a call of its own, as measured)
KickSums
kick_particles(std::size_t lo, std::size_t hi, double dt, bool drift_next, const Vec3& gravity_m_s2,
               double half_skin2, KickArrays a) {
  Vec3* __restrict velocity = a.velocity;
  Vec3* __restrict angular_velocity = a.angular_velocity;
  const Vec3* __restrict position = a.position;
  const Vec3* __restrict force = a.force;
  const Vec3* __restrict torque = a.torque;
  const double* __restrict mass = a.mass;
  const double* __restrict inertia = a.inertia;
  const double* __restrict inv_mass = a.inv_mass;
  const double* __restrict inv_inertia = a.inv_inertia;
  const Vec3* __restrict position_at_build = a.position_at_build;
  Vec3* __restrict next_position = a.next_position;
  Vec3* __restrict next_velocity = a.next_velocity;
  Vec3* __restrict next_angular_velocity = a.next_angular_velocity;
  Vec3* __restrict last_force = a.last_force;
  Vec3* __restrict last_torque = a.last_torque;
  const Vec3 gravity = gravity_m_s2;
  const double half_dt = 0.5 * dt;
  double translational = 0.0, rotational = 0.0, gravitational = 0.0;
  bool far = false;
  for (std::size_t i = lo; i < hi; ++i) {
    const Vec3 v = velocity[i] + force[i] * (half_dt * inv_mass[i]);
    const Vec3 w = angular_velocity[i] + torque[i] * (half_dt * inv_inertia[i]);
    velocity[i] = v;
    angular_velocity[i] = w;
    translational += 0.5 * mass[i] * norm2(v);
    rotational += 0.5 * inertia[i] * norm2(w);
    gravitational -= mass[i] * dot(gravity, position[i]);
    if (drift_next) {
      const Drifted d =
          kick_and_drift(position[i], v, w, force[i], torque[i], inv_mass[i], inv_inertia[i], dt);
      next_velocity[i] = d.velocity_m_s;
      next_angular_velocity[i] = d.angular_velocity_rad_s;
      next_position[i] = d.position_m;
      far = far || norm2(d.position_m - position_at_build[i]) > half_skin2;
      last_force[i] = gravity * mass[i];
      last_torque[i] = Vec3{};
    }
  }
  return {translational, rotational, gravitational, far};
}

void add_step_energies(EnergyLedger& sums, const ContactOutcome& out) {
  sums.channel_J += out.energy_J;
  sums[Store::elastic_normal] += out.stored_normal_J;
  sums[Store::elastic_tangential] += out.stored_tangential_J;
  sums[Store::elastic_rolling] += out.stored_rolling_J;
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

}  // namespace

Simulation::Simulation(SceneSetup setup, SimulationSettings settings)
    : setup_(std::move(setup)), settings_(settings) {
  if (settings_.threads < 1) settings_.threads = 1;
  law_ = common_law(setup_.contacts);
  for (int a = 0; a < setup_.contacts.material_count(); ++a)
    for (int b = 0; b < setup_.contacts.material_count(); ++b)
      has_rolling_ = has_rolling_ || setup_.contacts.get(a, b).rolling != RollingModel::none;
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

void Simulation::balance_threads() {
  const std::size_t chunk_count = chunks_.size();
  const auto threads = static_cast<std::size_t>(settings_.threads);
  // Each chunk's cost: its time in the force pass and the kick since the last balance (when the
  // chunks are the same ones; equal costs before the first measure).
  if (chunk_cost_s_.size() != chunk_count) chunk_cost_s_.assign(chunk_count, 0.0);
  double total = 0.0;
  for (double t : chunk_cost_s_) total += t;
  if (total <= 0.0) {
    chunk_cost_s_.assign(chunk_count, 1.0);
    total = static_cast<double>(chunk_count);
  }
  thread_chunk_begin_.assign(threads + 1, chunk_count);
  thread_chunk_begin_[0] = 0;
  double sum = 0.0;
  std::size_t t = 1;
  for (std::size_t c = 0; c < chunk_count && t < threads; ++c) {
    while (t < threads && sum >= total * static_cast<double>(t) / static_cast<double>(threads))
      thread_chunk_begin_[t++] = c;
    sum += chunk_cost_s_[c];
  }
  chunk_cost_s_.assign(chunk_count, 0.0);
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
  if (law_ == NormalLaw::linear)
    forces_and_kick<NormalLaw::linear>(0.0, false);
  else
    forces_and_kick<NormalLaw::hertz>(0.0, false);
  initialized_ = true;
}

void Simulation::step() {
  initialize();
  const double dt = settings_.time_step_s;
  step_events_.clear();
  if (next_ready_) {
    // The last pass made this step's half kick and drift; the particles take them over.
    ParticleStore& p = particles_;
    p.position_m.swap(next_position_m_);
    p.velocity_m_s.swap(next_velocity_m_s_);
    p.angular_velocity_rad_s.swap(next_angular_velocity_rad_s_);
    for (char far : moved_far_) needs_rebuild_ = needs_rebuild_ || far;
  } else {
    drift_and_kick(dt);
  }
  time_s_ += dt;
  for (std::size_t g = 0; g < setup_.groups.size(); ++g)
    group_angle_rad_[g] += setup_.groups[g].angular_speed_rad_s * dt;
  for (std::size_t k = 0; k < placed_shapes_.size(); ++k)
    if (setup_.shapes[k].group >= 0)
      placed_shapes_[k].set_angle(
          group_angle_rad_[static_cast<std::size_t>(setup_.shapes[k].group)]);
  // A turning shape's candidates hold while its surface moved less than half the skin.
  for (std::size_t g = 0; g < setup_.groups.size(); ++g)
    if (std::abs(group_angle_rad_[g] - group_angle_at_build_rad_[g]) * group_sweep_radius_m_[g] >
        0.5 * settings_.neighbor_skin_m)
      needs_rebuild_ = true;
  if (needs_rebuild_)
    rebuild_neighbors();
  else if (step_count_ % kBalanceSteps == 0)
    balance_threads();
  if (law_ == NormalLaw::linear)
    forces_and_kick<NormalLaw::linear>(dt, true);
  else
    forces_and_kick<NormalLaw::hertz>(dt, true);
  ++step_count_;
}

void Simulation::drift_and_kick(double dt) {
  const auto t0 = Clock::now();
  ParticleStore& p = particles_;
  const std::size_t n = p.size();
  const int threads = settings_.threads;
  const double half_skin2 = 0.25 * settings_.neighbor_skin_m * settings_.neighbor_skin_m;
#pragma omp parallel num_threads(threads)
  {
    const auto tid = static_cast<std::size_t>(omp_get_thread_num());
    const std::size_t lo = chunk_begin_[thread_chunk_begin_[tid]];
    // (Particles added since the last rebuild are the last thread's.)
    const std::size_t hi =
        tid + 1 == moved_far_.size() ? n : chunk_begin_[thread_chunk_begin_[tid + 1]];
    bool far = false;
    for (std::size_t i = lo; i < hi; ++i) {
      const Drifted d = kick_and_drift(p.position_m[i], p.velocity_m_s[i],
                                       p.angular_velocity_rad_s[i], p.force_N[i], p.torque_N_m[i],
                                       p.inv_mass_1_kg[i], p.inv_inertia_1_kg_m2[i], dt);
      p.velocity_m_s[i] = d.velocity_m_s;
      p.angular_velocity_rad_s[i] = d.angular_velocity_rad_s;
      p.position_m[i] = d.position_m;
      far = far || norm2(d.position_m - position_at_build_m_[i]) > half_skin2;
    }
    moved_far_[tid] = far;
  }
  for (char far : moved_far_) needs_rebuild_ = needs_rebuild_ || far;
  phase_times_.integration_s += seconds_since(t0);
}

void Simulation::rebuild_neighbors() {
  const auto t0 = Clock::now();
  ParticleStore& p = particles_;
  const std::size_t n = p.size();
  const double skin = settings_.neighbor_skin_m;

  // Keep the old lists (indexed by the old order) to carry the contact histories over.
  const std::vector<std::uint32_t> old_id = p.id;
  const std::vector<std::uint32_t> old_pair_offset = std::move(pair_offset_);
  const std::vector<std::uint32_t> old_pair_partner = std::move(pair_partner_);
  const std::vector<std::uint32_t> old_pair_slot = std::move(pair_slot_);
  const std::vector<std::uint32_t> old_wall_offset = std::move(wall_offset_);
  const std::vector<std::uint16_t> old_wall_shape = std::move(wall_shape_);
  const std::vector<std::uint32_t> old_wall_slot = std::move(wall_slot_);
  std::vector<StatePool> old_pools = std::move(pools_);
  for (StatePool& pool : old_pools) {  // (their spare buffers are empty between steps)
    pool.next = {};
    pool.rolling_next = {};
  }
  // Sort the particles by cell so that neighbours sit close in memory.
  grid_.build(p.position_m, 2.0 * max_radius_m_ + skin);
  std::vector<std::uint32_t> new_index_of_old(n);
  for (std::size_t k = 0; k < n; ++k)
    new_index_of_old[grid_.order()[k]] = static_cast<std::uint32_t>(k);
  p.permute(grid_.order());
  grid_.build(p.position_m, 2.0 * max_radius_m_ + skin);  // identity order now

  std::uint32_t max_id = 0;
  for (std::uint32_t id : old_id) max_id = std::max(max_id, id);
  std::vector<std::uint32_t> old_index_of_id(n > 0 ? max_id + 1 : 0, UINT32_MAX);
  for (std::size_t i = 0; i < old_id.size(); ++i)
    old_index_of_id[old_id[i]] = static_cast<std::uint32_t>(i);
  const bool have_old = !old_pair_offset.empty();

  // The chunks (below: their pools of contact states).
  const std::size_t chunk_size = std::max(kChunkParticles, (n >> (32 - kSlotBits)) + 1);
  const std::size_t chunk_count = std::max<std::size_t>(1, (n + chunk_size - 1) / chunk_size);
  chunk_begin_.resize(chunk_count + 1);
  for (std::size_t c = 0; c <= chunk_count; ++c) chunk_begin_[c] = n * c / chunk_count;
  chunks_.resize(chunk_count);
  balance_threads();
  pools_.assign(chunk_count, StatePool{});

  // The lists, in parallel: each thread lists a contiguous range of particles into buffers of
  // its own, joined in order, so that the lists are entry for entry those of one thread.
  const auto threads = static_cast<std::size_t>(settings_.threads);
  struct ListPart {
    std::vector<std::uint32_t> partner;
    std::vector<std::uint16_t> shape;
    std::vector<std::uint32_t> shape_particle;
  };
  std::vector<ListPart> parts(threads);
  pair_offset_.assign(n + 1, 0);
  wall_offset_.assign(n + 1, 0);
  std::vector<char> carried(old_pair_slot.size(), 0);
#pragma omp parallel num_threads(settings_.threads)
  {
    const auto t = static_cast<std::size_t>(omp_get_thread_num());
    const std::size_t lo = n * t / threads;
    const std::size_t hi = n * (t + 1) / threads;
    ListPart& part = parts[t];
    for (std::size_t i = lo; i < hi; ++i) {
      // Pairs within R_i + R_j + skin, owned by the particle with the smaller id.
      const Vec3 xi = p.position_m[i];
      const double ri = p.radius_m[i];
      const std::uint32_t idi = p.id[i];
      grid_.for_each_neighbor_cell(grid_.coords_of(xi), [&](std::size_t c) {
        for (std::uint32_t j = grid_.start(c); j < grid_.start(c + 1); ++j) {
          if (p.id[j] <= idi) continue;
          const double reach = ri + p.radius_m[j] + skin;
          if (norm2(xi - p.position_m[j]) < reach * reach) part.partner.push_back(j);
        }
      });
      pair_offset_[i + 1] = static_cast<std::uint32_t>(part.partner.size());
      // Shape candidates: shapes within R_i + skin, turning shapes at their angle now.
      for (std::size_t s = 0; s < placed_shapes_.size(); ++s) {
        if (placed_shapes_[s].query(xi).distance_m < ri + skin) {
          part.shape.push_back(static_cast<std::uint16_t>(s));
          part.shape_particle.push_back(static_cast<std::uint32_t>(i));
        }
      }
      wall_offset_[i + 1] = static_cast<std::uint32_t>(part.shape.size());
    }
#pragma omp barrier
#pragma omp single
    {
      std::size_t pairs = 0, walls = 0;
      for (const ListPart& q : parts) {
        pairs += q.partner.size();
        walls += q.shape.size();
      }
      pair_partner_.resize(pairs);
      pair_slot_.assign(pairs, kNoContact);
      wall_shape_.resize(walls);
      wall_particle_.resize(walls);
      wall_slot_.assign(walls, kNoContact);
    }  // (a barrier)
    std::uint32_t pair_base = 0, wall_base = 0;
    for (std::size_t u = 0; u < t; ++u) {
      pair_base += static_cast<std::uint32_t>(parts[u].partner.size());
      wall_base += static_cast<std::uint32_t>(parts[u].shape.size());
    }
    for (std::size_t i = lo; i < hi; ++i) {
      pair_offset_[i + 1] += pair_base;
      wall_offset_[i + 1] += wall_base;
    }
    std::copy(part.partner.begin(), part.partner.end(), pair_partner_.begin() + pair_base);
    std::copy(part.shape.begin(), part.shape.end(), wall_shape_.begin() + wall_base);
    std::copy(part.shape_particle.begin(), part.shape_particle.end(),
              wall_particle_.begin() + wall_base);
#pragma omp barrier

    // Carry the histories over: same owner id, same partner id (or shape).
    for (std::size_t i = lo; have_old && i < hi; ++i) {
      const std::uint32_t oi = old_index_of_id[p.id[i]];
      if (oi == UINT32_MAX) continue;
      for (std::uint32_t e = pair_offset_[i]; e < pair_offset_[i + 1]; ++e) {
        const std::uint32_t partner_id = p.id[pair_partner_[e]];
        for (std::uint32_t oe = old_pair_offset[oi]; oe < old_pair_offset[oi + 1]; ++oe) {
          if (old_id[old_pair_partner[oe]] == partner_id) {
            pair_slot_[e] = old_pair_slot[oe];  // moved into the new pools below
            carried[oe] = 1;
            break;
          }
        }
      }
      if (old_wall_offset.empty()) continue;
      for (std::uint32_t e = wall_offset_[i]; e < wall_offset_[i + 1]; ++e)
        for (std::uint32_t oe = old_wall_offset[oi]; oe < old_wall_offset[oi + 1]; ++oe)
          if (old_wall_shape[oe] == wall_shape_[e]) {
            wall_slot_[e] = old_wall_slot[oe];
            break;
          }
    }
#pragma omp barrier
    // The open contacts move into the pools of their chunks.
    auto carry = [&](StatePool& pool, std::uint32_t chunk, std::uint32_t old_slot) {
      return pool.add(chunk, old_pools[chunk_of_slot(old_slot)], index_of_slot(old_slot),
                      has_rolling_);
    };
#pragma omp for schedule(dynamic, 1)
    for (std::size_t c = 0; c < chunk_count; ++c) {
      StatePool& pool = pools_[c];
      const auto chunk = static_cast<std::uint32_t>(c);
      const std::size_t first = chunk_begin_[c];
      const std::size_t last = chunk_begin_[c + 1];
      const auto open = [](std::uint32_t s) { return s != kNoContact; };
      const auto count =
          static_cast<std::size_t>(std::count_if(pair_slot_.begin() + pair_offset_[first],
                                                 pair_slot_.begin() + pair_offset_[last], open) +
                                   std::count_if(wall_slot_.begin() + wall_offset_[first],
                                                 wall_slot_.begin() + wall_offset_[last], open));
      pool.states.reserve(count);
      if (has_rolling_) pool.rolling.reserve(count);
      for (std::size_t i = first; i < last; ++i) {
        for (std::uint32_t e = pair_offset_[i]; e < pair_offset_[i + 1]; ++e)
          if (pair_slot_[e] != kNoContact) pair_slot_[e] = carry(pool, chunk, pair_slot_[e]);
        for (std::uint32_t e = wall_offset_[i]; e < wall_offset_[i + 1]; ++e)
          if (wall_slot_[e] != kNoContact) wall_slot_[e] = carry(pool, chunk, wall_slot_[e]);
      }
    }
  }
  // Which chunks reach into which (the kick of a chunk waits for its sources' forces).
  forces_done_ = std::make_unique<DoneFlag[]>(chunk_count);
  for (std::size_t c = 0; c < chunk_count; ++c)
    chunks_[c].first_source = chunks_[c].last_source = c;
  for (std::size_t a = 0; a < chunk_count; ++a) {
    std::size_t first_target = a, last_target = a;
    for (std::uint32_t e = pair_offset_[chunk_begin_[a]]; e < pair_offset_[chunk_begin_[a + 1]];
         ++e) {
      const std::size_t b = chunk_of_particle(pair_partner_[e]);
      chunks_[b].first_source = std::min(chunks_[b].first_source, a);
      chunks_[b].last_source = std::max(chunks_[b].last_source, a);
      first_target = std::min(first_target, b);
      last_target = std::max(last_target, b);
    }
    chunks_[a].first_target = first_target;
    chunks_[a].spills.resize(last_target - first_target + 1);
  }

  // An open contact whose pair fell out of the list (a particle jumped more than the skin in
  // one step) ends here.
  for (std::size_t oi = 0; have_old && oi + 1 < old_pair_offset.size(); ++oi) {
    for (std::uint32_t oe = old_pair_offset[oi]; oe < old_pair_offset[oi + 1]; ++oe) {
      if (old_pair_slot[oe] == kNoContact || carried[oe]) continue;
      ContactEvent ev;
      fill_open_event(state_in(old_pools, old_pair_slot[oe]), time_s_, ev);
      name_bead_pair(ev, p, new_index_of_old[oi], new_index_of_old[old_pair_partner[oe]]);
      step_events_.push_back(ev);
    }
  }

  old_pools = {};
  // Room for the states that go on, made only now that the old pools are gone (the peak).
  for (StatePool& pool : pools_) pool.make_room(pool.states.size() / 4 + 8, has_rolling_);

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

template <NormalLaw Law>
void Simulation::forces_and_kick(double dt, bool drift_next) {
  ParticleStore& p = particles_;
  const int threads = settings_.threads;
  const std::size_t group_count = setup_.groups.size();
  const ContactTable& table = setup_.contacts;
  const double t = time_s_;
  const double half_dt = 0.5 * dt;  // p.force_N still holds the previous step's forces here
  const std::uint64_t pass = ++pass_;
  const Vec3 gravity = settings_.gravity_m_s2;
  const std::size_t chunk_count = chunks_.size();
  const bool compacting = pass % kCompactSteps == 0;
  Vec3* force = force_next_N_.data();
  Vec3* torque = torque_next_N_m_.data();

#pragma omp parallel num_threads(threads)
  {
    const auto tid = static_cast<std::size_t>(omp_get_thread_num());
    for (std::size_t c = thread_chunk_begin_[tid]; c < thread_chunk_begin_[tid + 1]; ++c) {
      ChunkBuffer& buf = chunks_[c];
      StatePool& pool = pools_[c];
      const auto chunk = static_cast<std::uint32_t>(c);
      const auto t_chunk = Clock::now();
      clear_sums(buf.step, group_count, placed_shapes_.size());
      buf.loads.assign(group_count, GroupLoad{});
      buf.shape_force_N.assign(placed_shapes_.size(), Vec3{});
      buf.events.clear();
      for (std::vector<Spill>& to_chunk : buf.spills) to_chunk.clear();
      const std::size_t lo = chunk_begin_[c];
      const std::size_t hi = chunk_begin_[c + 1];
      const auto t_pairs = Clock::now();
      if (!forces_preset_)
        for (std::size_t i = lo; i < hi; ++i) {
          force[i] = gravity * p.mass_kg[i];
          torque[i] = Vec3{};
        }

      // First the entries that touch or have a contact open, in a tight loop without branches
      // (most entries are apart); then their contacts.
      buf.candidates.resize(pair_offset_[hi] - pair_offset_[lo]);
      const std::size_t candidates =
          gather_touching(lo, hi, pair_offset_.data(), pair_partner_.data(), pair_slot_.data(),
                          p.position_m.data(), p.radius_m.data(), buf.candidates.data());
      const Vec3* position = p.position_m.data();
      const double* radius = p.radius_m.data();
      // The open contacts' states are where this loop waits on memory (nearly in order, but 192
      // bytes each): each is asked for a few candidates ahead.
      constexpr std::size_t kAhead = 6;
      auto prefetch_state = [&](std::size_t k) {
        const std::uint32_t ahead_slot = pair_slot_[buf.candidates[k].second];
        if (ahead_slot == kNoContact) return;
        const char* line = reinterpret_cast<const char*>(&state(ahead_slot));
        for (std::size_t b = 0; b < sizeof(ContactState); b += 64) __builtin_prefetch(line + b, 1);
      };
      for (std::size_t k = 0; k < std::min(kAhead, candidates); ++k) prefetch_state(k);
      for (std::size_t k = 0; k < candidates; ++k) {
        if (k + kAhead < candidates) prefetch_state(k + kAhead);
        const auto [i32, e] = buf.candidates[k];
        const std::size_t i = i32;
        const Vec3 xi = position[i];
        const double ri = radius[i];
        {
          const std::uint32_t j = pair_partner_[e];
          std::uint32_t& slot = pair_slot_[e];
          const Vec3 r = xi - p.position_m[j];
          const double dist2 = norm2(r);
          const double contact_dist = ri + p.radius_m[j];

          const double dist = std::sqrt(dist2);
          ContactGeometry g;
          g.normal = r / dist;
          g.overlap_m = contact_dist - dist;
          if (slot == kNoContact && g.overlap_m <= 0.0) continue;
          g.lever_i_m = ri - 0.5 * g.overlap_m;
          g.lever_j_m = p.radius_m[j] - 0.5 * g.overlap_m;
          const ContactModel& model = table.get(p.material[i], p.material[j]);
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
          g.relative_velocity_m_s = p.velocity_m_s[i] - p.velocity_m_s[j] -
                                    cross(p.angular_velocity_rad_s[i] * g.lever_i_m +
                                              p.angular_velocity_rad_s[j] * g.lever_j_m,
                                          g.normal);
          g.relative_angular_velocity_rad_s =
              p.angular_velocity_rad_s[i] - p.angular_velocity_rad_s[j];
          {
            const Vec3 wi = p.angular_velocity_rad_s[i] +
                            p.torque_N_m[i] * (half_dt * p.inv_inertia_1_kg_m2[i]);
            const Vec3 wj = p.angular_velocity_rad_s[j] +
                            p.torque_N_m[j] * (half_dt * p.inv_inertia_1_kg_m2[j]);
            g.predicted_relative_velocity_m_s =
                p.velocity_m_s[i] + p.force_N[i] * (half_dt * p.inv_mass_1_kg[i]) -
                p.velocity_m_s[j] - p.force_N[j] * (half_dt * p.inv_mass_1_kg[j]) -
                cross(wi * g.lever_i_m + wj * g.lever_j_m, g.normal);
            g.predicted_relative_angular_velocity_rad_s = wi - wj;
          }

          ContactOutcome out;
          if (g.overlap_m > 0.0) {
            const auto [st, rolling] = pool.keep(chunk, slot, has_rolling_, compacting);
            out = evaluate_contact<Law>(model, g, *st, dt, t, rolling);
          } else {
            ContactEvent ev;
            out = finish_contact<Law>(model, g, state(slot), dt, t, ev, rolling_state(slot));
            name_bead_pair(ev, p, i, j);
            buf.events.push_back(ev);
            slot = kNoContact;
          }
          add_step_energies(buf.step, out);
          const Vec3 tangential_torque = cross(g.normal, out.tangential_force_N);
          force[i] += out.force_on_i_N;
          torque[i] += out.rolling_torque_on_i_N_m - tangential_torque * g.lever_i_m;
          const Vec3 torque_j = out.rolling_torque_on_i_N_m + tangential_torque * g.lever_j_m;
          if (j >= lo && j < hi) {
            force[j] -= out.force_on_i_N;
            torque[j] -= torque_j;
          } else {
            buf.spills[chunk_of_particle(j) - buf.first_target].push_back(
                {j, -out.force_on_i_N, -torque_j});
          }
        }
      }
      buf.step.bead_bead_channel_J = buf.step.channel_J;  // (only pairs so far)
      const auto t_walls = Clock::now();
      buf.pair_s = std::chrono::duration<double>(t_walls - t_pairs).count();

      {  // (the entries of the chunk's particles, which are few: no loop over every particle)
        for (std::uint32_t e = wall_offset_[lo]; e < wall_offset_[hi]; ++e) {
          const std::size_t i = wall_particle_[e];
          const Vec3 xi = p.position_m[i];
          const double ri = p.radius_m[i];
          const std::uint16_t s = wall_shape_[e];
          std::uint32_t& slot = wall_slot_[e];
          if (slot == kNoContact && placed_shapes_[s].is_beyond(xi, ri)) continue;
          const SurfaceQuery q = placed_shapes_[s].query(xi);
          if (slot == kNoContact && q.distance_m >= ri) continue;

          const Shape& shape = setup_.shapes[s];
          const ShapeGroup* group = placed_shapes_[s].group();
          ContactGeometry g;
          g.normal = q.normal;
          g.overlap_m = ri - q.distance_m;
          g.lever_i_m = ri - 0.5 * g.overlap_m;
          g.effective_radius_m = ri;
          g.effective_mass_kg = p.mass_kg[i];
          g.rolling_inertia_kg_m2 = p.inertia_kg_m2[i] + p.mass_kg[i] * g.lever_i_m * g.lever_i_m;
          const Vec3 contact_point = xi - g.normal * g.lever_i_m;
          g.relative_velocity_m_s =
              p.velocity_m_s[i] - cross(p.angular_velocity_rad_s[i] * g.lever_i_m, g.normal);
          g.relative_angular_velocity_rad_s = p.angular_velocity_rad_s[i];
          {
            const Vec3 wi = p.angular_velocity_rad_s[i] +
                            p.torque_N_m[i] * (half_dt * p.inv_inertia_1_kg_m2[i]);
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
          const ContactModel& model = table.get(p.material[i], shape.material);

          ContactOutcome out;
          if (g.overlap_m > 0.0) {
            const auto [st, rolling] = pool.keep(chunk, slot, has_rolling_, compacting);
            out = evaluate_contact<Law>(model, g, *st, dt, t, rolling);
          } else {
            ContactEvent ev;
            out = finish_contact<Law>(model, g, state(slot), dt, t, ev, rolling_state(slot));
            ev.kind = g.partner_moves ? ContactKind::bead_stirrer : ContactKind::bead_wall;
            ev.particle_id = p.id[i];
            ev.partner = s;
            ev.material_i = p.material[i];
            ev.material_j = shape.material;
            ev.radius_i_m = ri;
            buf.events.push_back(ev);
            slot = kNoContact;
          }
          add_step_energies(buf.step, out);
          buf.step.surface_channel_J[s] += out.energy_J;
          buf.step.surface_work_J[s] += out.work_by_partner_J;
          const Vec3 torque_i =
              out.rolling_torque_on_i_N_m - cross(g.normal, out.tangential_force_N) * g.lever_i_m;
          force[i] += out.force_on_i_N;
          torque[i] += torque_i;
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
      }
      if (compacting) pool.turn_over();
      const auto t_end = Clock::now();
      buf.wall_s = std::chrono::duration<double>(t_end - t_walls).count();
      buf.cost_s = std::chrono::duration<double>(t_end - t_chunk).count();
      forces_done_[c].pass.store(pass, std::memory_order_release);
    }

    // The kick of each chunk, once the chunks that reach into it are done: first the spills onto
    // its particles (only touching pairs across a chunk boundary), in the order of their chunks;
    // then kick_particles. The chunks that wait on the thread below (its last chunks, done last)
    // go last.
    const auto kick_t0 = Clock::now();
    const double half_skin2 = 0.25 * settings_.neighbor_skin_m * settings_.neighbor_skin_m;
    bool far = false;
    const std::size_t own_begin = thread_chunk_begin_[tid];
    const std::size_t own_end = thread_chunk_begin_[tid + 1];
    auto kick_chunk = [&](std::size_t c) {
      ChunkBuffer& buf = chunks_[c];
      for (std::size_t a = buf.first_source; a <= buf.last_source; ++a)
        while (forces_done_[a].pass.load(std::memory_order_acquire) != pass) spin_pause();
      const auto t0 = Clock::now();
      const std::size_t lo = chunk_begin_[c];
      const std::size_t hi = chunk_begin_[c + 1];
      for (std::size_t a = buf.first_source; a <= buf.last_source; ++a) {
        const ChunkBuffer& source = chunks_[a];
        if (c < source.first_target || c - source.first_target >= source.spills.size()) continue;
        for (const Spill& sp : source.spills[c - source.first_target]) {
          force[sp.particle] += sp.force_N;
          torque[sp.particle] += sp.torque_N_m;
        }
      }
      const KickSums sums = kick_particles(
          lo, hi, dt, drift_next, gravity, half_skin2,
          {p.velocity_m_s.data(), p.angular_velocity_rad_s.data(), p.position_m.data(), force,
           torque, p.mass_kg.data(), p.inertia_kg_m2.data(), p.inv_mass_1_kg.data(),
           p.inv_inertia_1_kg_m2.data(), position_at_build_m_.data(), next_position_m_.data(),
           next_velocity_m_s_.data(), next_angular_velocity_rad_s_.data(), p.force_N.data(),
           p.torque_N_m.data()});
      far = far || sums.moved_far;
      buf.step[Store::kinetic_translational] = sums.translational_J;
      buf.step[Store::kinetic_rotational] = sums.rotational_J;
      buf.step[Store::gravitational] = sums.gravitational_J;
      buf.cost_s += seconds_since(t0);
    };
    for (std::size_t c = own_begin; c < own_end; ++c)
      if (chunks_[c].first_source >= own_begin) kick_chunk(c);
    for (std::size_t c = own_begin; c < own_end; ++c)
      if (chunks_[c].first_source < own_begin) kick_chunk(c);
    moved_far_[tid] = far;
    thread_kick_s_[tid] = seconds_since(kick_t0);
  }
  p.force_N.swap(force_next_N_);
  p.torque_N_m.swap(torque_next_N_m_);
  next_ready_ = drift_next;
  forces_preset_ = drift_next;
  // Chunk times are thread times: divided by the threads, they are shares of the wall clock.
  double pair_s = 0.0, wall_s = 0.0;
  for (std::size_t c = 0; c < chunk_count; ++c) {
    pair_s += chunks_[c].pair_s;
    wall_s += chunks_[c].wall_s;
    chunk_cost_s_[c] += chunks_[c].cost_s;
  }
  phase_times_.pair_contacts_s += pair_s / threads;
  phase_times_.wall_contacts_s += wall_s / threads;
  for (double k : thread_kick_s_) phase_times_.integration_s += k / threads;

  ledger_.stored = {};
  for (GroupLoad& l : group_loads_) l = GroupLoad{};
  std::fill(shape_force_N_.begin(), shape_force_N_.end(), Vec3{});
  for (const ChunkBuffer& b : chunks_) {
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
  }
  for (std::size_t g = 0; g < group_count; ++g)
    group_loads_[g].power_W = group_loads_[g].torque_N_m * setup_.groups[g].angular_speed_rad_s;
}

void Simulation::close_open_contacts() {
  const ParticleStore& p = particles_;
  auto emit = [&](const ContactState& st, ContactEvent ev) {
    fill_open_event(st, time_s_, ev);
    step_events_.push_back(ev);
  };
  step_events_.clear();
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (std::uint32_t e = pair_offset_[i]; e < pair_offset_[i + 1]; ++e) {
      if (pair_slot_[e] == kNoContact) continue;
      ContactEvent ev;
      name_bead_pair(ev, p, i, pair_partner_[e]);
      emit(state(pair_slot_[e]), ev);
    }
    for (std::uint32_t e = wall_offset_[i]; e < wall_offset_[i + 1]; ++e) {
      if (wall_slot_[e] == kNoContact) continue;
      const Shape& shape = setup_.shapes[wall_shape_[e]];
      ContactEvent ev;
      ev.kind = placed_shapes_[wall_shape_[e]].moves() ? ContactKind::bead_stirrer
                                                       : ContactKind::bead_wall;
      ev.particle_id = p.id[i];
      ev.partner = wall_shape_[e];
      ev.material_i = p.material[i];
      ev.material_j = shape.material;
      ev.radius_i_m = p.radius_m[i];
      emit(state(wall_slot_[e]), ev);
    }
  }
}

namespace {
template <class T>
std::size_t bytes_of(const std::vector<T>& v) {
  return v.capacity() * sizeof(T);
}
}  // namespace

std::size_t Simulation::memory_bytes() const {
  const ParticleStore& p = particles_;
  std::size_t b = bytes_of(p.position_m) + bytes_of(p.velocity_m_s) +
                  bytes_of(p.angular_velocity_rad_s) + bytes_of(p.force_N) +
                  bytes_of(p.torque_N_m) + bytes_of(p.radius_m) + bytes_of(p.mass_kg) +
                  bytes_of(p.inv_mass_1_kg) + bytes_of(p.inertia_kg_m2) +
                  bytes_of(p.inv_inertia_1_kg_m2) + bytes_of(p.material) + bytes_of(p.id);
  b += grid_.memory_bytes();
  b += bytes_of(pair_offset_) + bytes_of(pair_partner_) + bytes_of(pair_slot_);
  b += bytes_of(wall_offset_) + bytes_of(wall_shape_) + bytes_of(wall_slot_) +
       bytes_of(wall_particle_);
  for (const StatePool& pool : pools_)
    b += bytes_of(pool.states) + bytes_of(pool.next) + bytes_of(pool.rolling) +
         bytes_of(pool.rolling_next);
  b += bytes_of(position_at_build_m_);
  b += bytes_of(force_next_N_) + bytes_of(torque_next_N_m_);
  b += bytes_of(next_position_m_) + bytes_of(next_velocity_m_s_) +
       bytes_of(next_angular_velocity_rad_s_);
  for (const ChunkBuffer& c : chunks_) {
    b += bytes_of(c.spills) + bytes_of(c.events) + bytes_of(c.candidates);
    for (const auto& to_chunk : c.spills) b += bytes_of(to_chunk);
  }
  return b;
}

std::size_t Simulation::active_contacts() const {
  const auto open = [](std::uint32_t slot) { return slot != kNoContact; };
  return static_cast<std::size_t>(std::count_if(pair_slot_.begin(), pair_slot_.end(), open) +
                                  std::count_if(wall_slot_.begin(), wall_slot_.end(), open));
}

std::vector<std::pair<std::uint32_t, std::uint32_t>> Simulation::touching_pairs() const {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  const ParticleStore& p = particles_;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::uint32_t e = pair_offset_[i]; e < pair_offset_[i + 1]; ++e) {
      const std::uint32_t j = pair_partner_[e];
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
    for (std::uint32_t e = wall_offset_[i]; e < wall_offset_[i + 1]; ++e)
      if (placed_shapes_[wall_shape_[e]].query(p.position_m[i]).distance_m < p.radius_m[i])
        touching.emplace_back(p.id[i], wall_shape_[e]);
  std::sort(touching.begin(), touching.end());
  return touching;
}

Simulation::Overlap Simulation::deepest_overlap() const {
  Overlap worst;
  const ParticleStore& p = particles_;
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (std::uint32_t e = pair_offset_[i]; e < pair_offset_[i + 1]; ++e) {
      const std::uint32_t j = pair_partner_[e];
      const double overlap =
          p.radius_m[i] + p.radius_m[j] - norm(p.position_m[i] - p.position_m[j]);
      const double fraction = overlap / std::min(p.radius_m[i], p.radius_m[j]);
      if (fraction > worst.fraction) worst = {fraction, p.id[i], false, p.id[j]};
    }
    for (std::uint32_t e = wall_offset_[i]; e < wall_offset_[i + 1]; ++e) {
      const double overlap =
          p.radius_m[i] - placed_shapes_[wall_shape_[e]].query(p.position_m[i]).distance_m;
      const double fraction = overlap / p.radius_m[i];
      if (fraction > worst.fraction) worst = {fraction, p.id[i], true, wall_shape_[e]};
    }
  }
  return worst;
}

}  // namespace stirdem
