// SPDX-License-Identifier: MIT
#include "stirdem/coupling/assumed_slurry.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace stirdem {

namespace {

// The kick (as kick_particles, dynamics/velocity_verlet.cpp) with the slurry's body forces: the
// drag in each bead's forces is computed again from its drag coefficient, position and velocity
// before the kick (as it was set), for the energies of the two half kicks it acts over. The sums
// are scalars and the settings locals, so that nothing lives in memory across the loop's stores;
// and the flow's kind and the renewal of the drag coefficients are template arguments, so that the
// usual loop calls nothing out of line (a call makes the compiler keep the vectors it is given in
// memory).
struct WetKick {
  double* drag_coefficient;
  PairPoint* film_point;        // (null: no films)
  Vec3* film_angular_velocity;  // (null: no tangential films)
  const SlurryBody* closing;    // the body that set the forces being closed
  const SlurryBody* next;       // ... and the one for the next step's
  Vec3* exchange;               // (a solved flow) each bead's drag impulse, summed
};
struct WetSums {
  KickSums kick;
  FluidSums closed;  // of this step's closing half kick
  FluidSums opened;  // of the next step's opening one
};
template <FluidFlow::Kind K, bool Refresh>
[[gnu::optimize("no-tree-slp-vectorize")]] WetSums wet_kick(std::size_t lo, std::size_t hi,
                                                            double dt, bool drift_next,
                                                            double half_skin2, KickArrays a,
                                                            const WetKick& slurry) {
  Vec3* __restrict velocity = a.velocity;
  Vec3* __restrict angular_velocity = a.angular_velocity;
  const Vec3* __restrict position = a.position;
  const Vec3* __restrict force = a.force;
  const Vec3* __restrict torque = a.torque;
  const double* __restrict mass = a.mass;
  const double* __restrict inertia = a.inertia;
  const double* __restrict inv_mass = a.inv_mass;
  const double* __restrict inv_inertia = a.inv_inertia;
  const double* __restrict radius = a.radius;
  double* __restrict drag_coefficient = slurry.drag_coefficient;
  const Vec3* __restrict position_at_build = a.position_at_build;
  Vec3* __restrict next_position = a.next_position;
  Vec3* __restrict next_velocity = a.next_velocity;
  Vec3* __restrict next_angular_velocity = a.next_angular_velocity;
  Vec3* __restrict last_force = a.last_force;
  Vec3* __restrict last_torque = a.last_torque;
  PairPoint* __restrict film_point = slurry.film_point;
  Vec3* __restrict film_angular_velocity = slurry.film_angular_velocity;
  Vec3* __restrict exchange = slurry.exchange;
  const SlurrySettings settings = *slurry.closing->settings;
  SlurryBody closing = *slurry.closing, next = *slurry.next;
  closing.settings = &settings;
  next.settings = &settings;
  const double half_dt = 0.5 * dt;
  double translational = 0.0, rotational = 0.0, gravitational = 0.0;
  double drag = 0.0, rotational_drag = 0.0, work = 0.0;
  double drag_next = 0.0, rotational_drag_next = 0.0, work_next = 0.0;
  bool far = false;
  for (std::size_t i = lo; i < hi; ++i) {
    const Vec3 v0 = velocity[i], w0 = angular_velocity[i];
    const Vec3 v = v0 + force[i] * (half_dt * inv_mass[i]);
    const Vec3 w = w0 + torque[i] * (half_dt * inv_inertia[i]);
    const double volume = SlurryBody::volume_m3(radius[i]);
    const SlurryBody::FlowAt here = closing.flow_at<K>(i, position[i], volume);
    const Vec3 f_drag = closing.drag_N(drag_coefficient[i], here, v0);
    const Vec3 t_drag = closing.drag_torque_N_m(radius[i], here, w0);
    const FluidSums closed = closing.half_kick(here, f_drag, t_drag, v0, v, w0, w, half_dt);
    drag += closed.drag_J;
    rotational_drag += closed.rotational_drag_J;
    work += closed.fluid_work_J;
    gravitational += closing.potential_J(mass[i], volume, position[i]);
    velocity[i] = v;
    angular_velocity[i] = w;
    // (The drag set with the forces acts over this half kick and, drifting on, the next one.)
    if constexpr (K == FluidFlow::Kind::solved)
      exchange[i] += cylindrical_impulse(position[i], f_drag, drift_next ? dt : half_dt);
    translational += 0.5 * mass[i] * norm2(v);
    rotational += 0.5 * inertia[i] * norm2(w);
    if (drift_next) {
      const Drifted d =
          kick_and_drift(position[i], v, w, force[i], torque[i], inv_mass[i], inv_inertia[i], dt);
      const Vec3 x1 = d.position_m, v1 = d.velocity_m_s, w1 = d.angular_velocity_rad_s;
      next_velocity[i] = v1;
      next_angular_velocity[i] = w1;
      next_position[i] = x1;
      far = far || norm2(x1 - position_at_build[i]) > half_skin2;
      // As film_points makes them from the particles once the next step has begun; member by
      // member (an aggregate made on the stack and copied in 16-byte words stalls on the 8-byte
      // stores that made it).
      if (film_point != nullptr) {
        PairPoint& fp = film_point[i];
        fp.position_m = x1;
        fp.radius_m = radius[i];
        fp.velocity_m_s = v1 + force[i] * (half_dt * inv_mass[i]);
      }
      if (film_angular_velocity != nullptr)
        film_angular_velocity[i] = w1 + torque[i] * (half_dt * inv_inertia[i]);
      const FluidSums opened = closing.half_kick(here, f_drag, t_drag, v, v1, w, w1, half_dt);
      drag_next += opened.drag_J;
      rotational_drag_next += opened.rotational_drag_J;
      work_next += opened.fluid_work_J;
      const SlurryBody::FlowAt there = next.flow_at<K>(i, x1, volume);
      if constexpr (Refresh)
        drag_coefficient[i] = next.renewed_drag_coefficient(i, radius[i], there, x1, v1);
      Vec3 f1, t1;
      next.set_forces(mass[i], radius[i], volume, there, v1, w1, drag_coefficient[i], f1, t1);
      last_force[i] = f1;
      last_torque[i] = t1;
    }
  }
  return {{translational, rotational, gravitational, far},
          {drag, rotational_drag, work},
          {drag_next, rotational_drag_next, work_next}};
}

}  // namespace

AssumedSlurry::AssumedSlurry(const SlurrySettings& settings, const Vec3& gravity_m_s2,
                             std::span<const PlacedShape> shapes, int threads)
    : settings_(settings), gravity_m_s2_(gravity_m_s2) {
  thread_fluid_.assign(static_cast<std::size_t>(std::max(threads, 1)), FluidSums{});
  if ((settings_.drag == DragLaw::di_felice || settings_.drag == DragLaw::gidaspow) &&
      settings_.flow.kind != FluidFlow::Kind::solved) {
    // The fluid's domain: out of every static shape (the stirrer's volume, which moves, is
    // counted as fluid).
    std::vector<PlacedShape> walls;
    for (const PlacedShape& s : shapes)
      if (!s.moves()) walls.push_back(s);
    voidage_.emplace(settings_.voidage_cell_m, [walls = std::move(walls)](const Vec3& x) {
      for (const PlacedShape& w : walls)
        if (!(w.query(x).distance_m > 0.0)) return false;
      return true;
    });
  }
}

std::optional<CouplingProblem> AssumedSlurry::check(const SlurrySettings& s, double dt,
                                                    double min_density_radius) {
  if (!s.lubricates()) return std::nullopt;
  // c / m = 6 pi mu R^2 / (h rho 4/3 pi R^3) = 4.5 mu / (h rho R).
  constexpr double kMost = 0.5;
  const double number =
      4.5 * s.viscosity_Pa_s * dt / (s.lubrication.inner_gap_m * min_density_radius);
  if (!(number > kMost)) return std::nullopt;
  return CouplingProblem{
      "roughness_m",
      fmt::format("the film at the roughness gap ({} m) is too stiff for the time step {} s (its "
                  "damping x step / mass is {:.3g}, at most {}): raise roughness_m to {:.3g} m or "
                  "shorten the step",
                  s.lubrication.inner_gap_m, dt, number, kMost,
                  s.lubrication.inner_gap_m * number / kMost)};
}

SlurryBody AssumedSlurry::body(double flow_speed_rad_s, bool refresh) {
  SlurryBody b;
  b.settings = &settings_;
  b.gravity_m_s2 = gravity_m_s2_;
  b.flow_speed_rad_s = flow_speed_rad_s;
  b.refresh = refresh;
  b.field = next_field_;
  return b;
}

void AssumedSlurry::begin_pass(const PassStart& start) {
  const ParticleStore& p = start.particles;
  const std::size_t n = p.size();
  if (!start.forces_preset) drag_coefficient_.resize(n);
  if (films()) {
    points_.resize(n);
    if (settings_.lubrication.tangential) point_angular_velocity_rad_s_.resize(n);
  }
  const auto every = static_cast<std::uint64_t>(std::max(settings_.drag_refresh_steps, 1));
  // The flow's angular speed: its group's times its fraction.
  const FluidFlow& flow = settings_.flow;
  const double flow_speed =
      flow.kind == FluidFlow::Kind::rest
          ? 0.0
          : flow.speed_fraction *
                start.groups[static_cast<std::size_t>(flow.group)].angular_speed_rad_s;
  next_body_ = body(flow_speed, !start.forces_preset || start.pass % every == 0);
  if (next_body_.refresh && voidage_) {
    voidage_->build(p.position_m, p.radius_m);
    next_body_.voidage = &*voidage_;
  }
  closing_body_ = next_body_;
  if (start.forces_preset) {
    closing_body_.flow_speed_rad_s = forces_flow_speed_rad_s_;
    closing_body_.field = closing_field_;
  }
  points_due_ = films() && !(points_preset_ && start.forces_preset);
  chunk_next_.resize(start.chunks);
}

// The particles as the films read them, for [lo, hi): the velocities the half-step ones with
// the last forces' half kick, as the contacts' geometry predicts them.
void AssumedSlurry::make_points(const ParticleStore& p, std::size_t lo, std::size_t hi, double dt) {
  const double half_dt = 0.5 * dt;
  for (std::size_t i = lo; i < hi; ++i)
    points_[i] = {p.position_m[i], p.radius_m[i],
                  p.velocity_m_s[i] + p.force_N[i] * (half_dt * p.inv_mass_1_kg[i])};
  if (settings_.lubrication.tangential)
    for (std::size_t i = lo; i < hi; ++i)
      point_angular_velocity_rad_s_[i] =
          p.angular_velocity_rad_s[i] + p.torque_N_m[i] * (half_dt * p.inv_inertia_1_kg_m2[i]);
}

void AssumedSlurry::set_body_forces(const ParticleStore& p, std::size_t lo, std::size_t hi,
                                    Vec3* force, Vec3* torque) {
  for (std::size_t i = lo; i < hi; ++i) {
    const double volume = SlurryBody::volume_m3(p.radius_m[i]);
    next_body_.set(i, p.mass_kg[i], p.radius_m[i], volume,
                   next_body_.flow_at(i, p.position_m[i], volume), p.position_m[i],
                   p.velocity_m_s[i], p.angular_velocity_rad_s[i], drag_coefficient_[i], force[i],
                   torque[i]);
  }
}

KickSums AssumedSlurry::kick(std::size_t chunk, std::size_t lo, std::size_t hi, double dt,
                             bool drift_next, double half_skin2, const KickArrays& a,
                             EnergyLedger& sums) {
  const WetKick wet{
      drag_coefficient_.data(),
      points_.empty() ? nullptr : points_.data(),
      point_angular_velocity_rad_s_.empty() ? nullptr : point_angular_velocity_rad_s_.data(),
      &closing_body_,
      &next_body_,
      exchange_};
  const auto run = [&]<FluidFlow::Kind K>() {
    return next_body_.refresh ? wet_kick<K, true>(lo, hi, dt, drift_next, half_skin2, a, wet)
                              : wet_kick<K, false>(lo, hi, dt, drift_next, half_skin2, a, wet);
  };
  WetSums s;
  switch (settings_.flow.kind) {
    case FluidFlow::Kind::rest:
      s = run.template operator()<FluidFlow::Kind::rest>();
      break;
    case FluidFlow::Kind::solid_body:
      s = run.template operator()<FluidFlow::Kind::solid_body>();
      break;
    case FluidFlow::Kind::table:
      s = run.template operator()<FluidFlow::Kind::table>();
      break;
    case FluidFlow::Kind::solved:
      s = run.template operator()<FluidFlow::Kind::solved>();
      break;
  }
  sums.channel_J[Channel::drag] += s.closed.drag_J;
  sums.channel_J[Channel::rotational_drag] += s.closed.rotational_drag_J;
  sums.channel_J[Channel::fluid_work] += s.closed.fluid_work_J;
  chunk_next_[chunk].sums = s.opened;
  return s.kick;
}

void AssumedSlurry::end_pass(bool drift_next) {
  points_preset_ = drift_next && films();
  forces_flow_speed_rad_s_ = next_body_.flow_speed_rad_s;
}

void AssumedSlurry::merge(EnergyLedger& ledger) {
  // The opening half kick that the last pass (or this step's drift) made belongs here.
  ledger.channel_J[Channel::drag] += pending_.drag_J;
  ledger.channel_J[Channel::rotational_drag] += pending_.rotational_drag_J;
  ledger.channel_J[Channel::fluid_work] += pending_.fluid_work_J;
  pending_ = {};
  for (const ChunkNext& c : chunk_next_) pending_ += c.sums;
}

void AssumedSlurry::begin_opening() {
  opening_body_ = body(forces_flow_speed_rad_s_, false);
  opening_body_.field = closing_field_;
}

void AssumedSlurry::opening(OpeningSums& sums, const ParticleStore& p, std::size_t i,
                            const Drifted& d, double dt) const {
  if (i >= drag_coefficient_.size()) return;
  const SlurryBody& closing = opening_body_;
  const SlurryBody::FlowAt at =
      closing.flow_at(i, p.position_m[i], SlurryBody::volume_m3(p.radius_m[i]));
  const Vec3 drag = closing.drag_N(drag_coefficient_[i], at, p.velocity_m_s[i]);
  if (exchange_ != nullptr) exchange_[i] += cylindrical_impulse(p.position_m[i], drag, 0.5 * dt);
  sums += closing.half_kick(at, drag,
                            closing.drag_torque_N_m(p.radius_m[i], at, p.angular_velocity_rad_s[i]),
                            p.velocity_m_s[i], d.velocity_m_s, p.angular_velocity_rad_s[i],
                            d.angular_velocity_rad_s, 0.5 * dt);
}

void AssumedSlurry::finish_opening() {
  for (const FluidSums& f : thread_fluid_) pending_ += f;
}

void AssumedSlurry::remove(std::size_t i) {
  if (i < drag_coefficient_.size())
    drag_coefficient_.erase(drag_coefficient_.begin() + static_cast<std::ptrdiff_t>(i));
  points_preset_ = false;
}

Vec3 AssumedSlurry::body_force_N(const ParticleStore& p, std::size_t i, double dt) const {
  if (i >= drag_coefficient_.size()) return Gravity{gravity_m_s2_}.force_N(p.mass_kg[i]);
  SlurryBody b;
  b.settings = &settings_;
  b.gravity_m_s2 = gravity_m_s2_;
  b.flow_speed_rad_s = forces_flow_speed_rad_s_;
  b.field = closing_field_;
  const double volume = SlurryBody::volume_m3(p.radius_m[i]);
  const SlurryBody::FlowAt at = b.flow_at(i, p.position_m[i], volume);
  // The drag was set at the half step's velocity, before the closing half kick.
  const Vec3 v_half = p.velocity_m_s[i] - p.force_N[i] * (0.5 * dt * p.inv_mass_1_kg[i]);
  return b.apparent_weight_N(p.mass_kg[i], volume) + at.turning_N +
         b.drag_N(drag_coefficient_[i], at, v_half);
}

void AssumedSlurry::save(ByteWriter& out) const {
  save_section(out, kName, [&](ByteWriter& o) {
    o.put_vector(drag_coefficient_);
    o.put(forces_flow_speed_rad_s_);
    o.put(pending_.drag_J);
    o.put(pending_.rotational_drag_J);
    o.put(pending_.fluid_work_J);
  });
}

void AssumedSlurry::load(ByteReader& in, std::size_t particles, bool initialized,
                         bool& forces_preset) {
  points_preset_ = false;
  const bool ours = load_section(in, kName, [&](ByteReader& r) {
    r.get_vector(drag_coefficient_);
    if (initialized && !drag_coefficient_.empty() && drag_coefficient_.size() != particles)
      r.fail("slurry arrays of another length than the particles");
    r.get(forces_flow_speed_rad_s_);
    r.get(pending_.drag_J);
    r.get(pending_.rotational_drag_J);
    r.get(pending_.fluid_work_J);
  });
  // A dry state taken into a slurry: its next forces are set afresh, with the slurry's.
  if (!ours || drag_coefficient_.empty()) forces_preset = false;
}

std::size_t AssumedSlurry::memory_bytes() const {
  return drag_coefficient_.capacity() * sizeof(double) + points_.capacity() * sizeof(PairPoint) +
         point_angular_velocity_rad_s_.capacity() * sizeof(Vec3);
}

}  // namespace stirdem
