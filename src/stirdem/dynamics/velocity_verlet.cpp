// SPDX-License-Identifier: MIT
#include "stirdem/dynamics/velocity_verlet.hpp"

namespace stirdem {

namespace {

KickSums dry_kick(std::size_t lo, std::size_t hi, double dt, bool drift_next,
                  const BodyForces& body, double half_skin2, KickArrays a) {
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
  const BodyForces forces = body;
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
    gravitational += forces.gravity.potential_J(mass[i], position[i]);
    if (drift_next) {
      const Drifted d =
          kick_and_drift(position[i], v, w, force[i], torque[i], inv_mass[i], inv_inertia[i], dt);
      next_velocity[i] = d.velocity_m_s;
      next_angular_velocity[i] = d.angular_velocity_rad_s;
      next_position[i] = d.position_m;
      far = far || norm2(d.position_m - position_at_build[i]) > half_skin2;
      forces.set(mass[i], last_force[i], last_torque[i]);
    }
  }
  return {translational, rotational, gravitational, far, {}, {}};
}

// As dry_kick, with the slurry's body forces: the drag in each bead's forces is computed again
// from its drag coefficient, position and velocity before the kick (as it was set), for the
// energies of the two half kicks it acts over. The sums are scalars and the settings locals, so
// that nothing lives in memory across the loop's stores; and the flow's kind and the renewal of
// the drag coefficients are template arguments, so that the usual loop calls nothing out of
// line (a call makes the compiler keep the vectors it is given in memory).
template <FluidFlow::Kind K, bool Refresh>
[[gnu::optimize("no-tree-slp-vectorize")]] KickSums wet_kick(std::size_t lo, std::size_t hi,
                                                             double dt, bool drift_next,
                                                             double half_skin2, KickArrays a,
                                                             const SlurryKick& slurry) {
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
  double* __restrict drag_coefficient = a.drag_coefficient;
  const Vec3* __restrict position_at_build = a.position_at_build;
  Vec3* __restrict next_position = a.next_position;
  Vec3* __restrict next_velocity = a.next_velocity;
  Vec3* __restrict next_angular_velocity = a.next_angular_velocity;
  Vec3* __restrict last_force = a.last_force;
  Vec3* __restrict last_torque = a.last_torque;
  FilmPoint* __restrict film_point = a.film_point;
  Vec3* __restrict film_angular_velocity = a.film_angular_velocity;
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
    const SlurryBody::FlowAt here = closing.flow_at<K>(position[i], volume);
    const Vec3 f_drag = closing.drag_N(drag_coefficient[i], here, v0);
    const Vec3 t_drag = closing.drag_torque_N_m(radius[i], here, w0);
    const FluidSums closed = closing.half_kick(here, f_drag, t_drag, v0, v, w0, w, half_dt);
    drag += closed.drag_J;
    rotational_drag += closed.rotational_drag_J;
    work += closed.fluid_work_J;
    gravitational += closing.potential_J(mass[i], volume, position[i]);
    velocity[i] = v;
    angular_velocity[i] = w;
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
        FilmPoint& fp = film_point[i];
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
      const SlurryBody::FlowAt there = next.flow_at<K>(x1, volume);
      if constexpr (Refresh)
        drag_coefficient[i] = next.renewed_drag_coefficient(radius[i], there, x1, v1);
      Vec3 f1, t1;
      next.set_forces(mass[i], radius[i], volume, there, v1, w1, drag_coefficient[i], f1, t1);
      last_force[i] = f1;
      last_torque[i] = t1;
    }
  }
  return {translational,
          rotational,
          gravitational,
          far,
          {drag, rotational_drag, work},
          {drag_next, rotational_drag_next, work_next}};
}

}  // namespace

KickSums kick_particles(std::size_t lo, std::size_t hi, double dt, bool drift_next,
                        const BodyForces& body, double half_skin2, KickArrays a,
                        const SlurryKick* slurry) {
  if (slurry != nullptr) {
    const auto run = [&]<FluidFlow::Kind K>() {
      return slurry->next->refresh
                 ? wet_kick<K, true>(lo, hi, dt, drift_next, half_skin2, a, *slurry)
                 : wet_kick<K, false>(lo, hi, dt, drift_next, half_skin2, a, *slurry);
    };
    switch (slurry->next->settings->flow.kind) {
      case FluidFlow::Kind::rest:
        return run.template operator()<FluidFlow::Kind::rest>();
      case FluidFlow::Kind::solid_body:
        return run.template operator()<FluidFlow::Kind::solid_body>();
      case FluidFlow::Kind::table:
        break;
    }
    return run.template operator()<FluidFlow::Kind::table>();
  }
  return dry_kick(lo, hi, dt, drift_next, body, half_skin2, a);
}

}  // namespace stirdem
