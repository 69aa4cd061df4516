// SPDX-License-Identifier: MIT
#pragma once

// The slurry of an assumed flow (docs/theory/slurry.md), as a coupling: a fluid of given
// density and viscosity between the beads, its velocity assumed (at rest, turning as a solid
// body, or a table), one-way coupled. Its forces are the closures of dynamics/slurry.hpp and
// dynamics/slurry_body.hpp: on each bead the weight less buoyancy, drag, the turning flow's
// pressure and rotational drag (set with the body forces, their energy split over the two half
// kicks they act for); between surfaces apart by less than the films' reach the squeeze (and
// shear) films. Its state: each bead's drag coefficient, the voidage it is taken at, the film
// points the kick makes for the next pass, and the energies of an opening half kick that belong
// to the next step.

#include <array>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "stirdem/coupling/coupling.hpp"
#include "stirdem/dynamics/slurry.hpp"
#include "stirdem/dynamics/slurry_body.hpp"

namespace stirdem {

class AssumedSlurry {
 public:
  static constexpr std::string_view kName = "assumed_slurry";
  static constexpr std::array<Channel, 4> kChannels{Channel::drag, Channel::rotational_drag,
                                                    Channel::fluid_work, Channel::lubrication};

  // `shapes`: the run's shapes, placed (the static ones bound the fluid's domain for the
  // voidage); `threads`: the threads of the opening half kick.
  AssumedSlurry(const SlurrySettings& settings, const Vec3& gravity_m_s2,
                std::span<const PlacedShape> shapes, int threads);

  // Its settings against the run's time step: a film at the roughness gap too stiff for it (the
  // explicit step of the lightest bead in it would diverge). `min_density_radius`: the least
  // density x radius of the beads (kg/m2).
  static std::optional<CouplingProblem> check(const SlurrySettings& s, double time_step_s,
                                              double min_density_radius);

  double reach_m() const { return films() ? settings_.lubrication.outer_gap_m : 0.0; }
  void begin_pass(const PassStart& start);
  bool points_due() const { return points_due_; }
  void make_points(const ParticleStore& p, std::size_t lo, std::size_t hi, double dt);
  void set_body_forces(const ParticleStore& p, std::size_t lo, std::size_t hi, Vec3* force,
                       Vec3* torque);
  const PairPoint* pair_points() const { return films() ? points_.data() : nullptr; }
  double pair_reach_m() const { return reach_m(); }
  // The squeeze films of a chunk's pairs apart by less than their reach (gathered with the
  // contacts), in a loop of their own (the contact loop stays as dry); `spill(j, f, t)` takes
  // the force and torque on a partner of another chunk.
  template <class Spill>
  void pair_terms(std::span<const std::pair<std::uint32_t, std::uint32_t>> pairs, std::size_t lo,
                  std::size_t hi, double dt, ChunkTerms& terms, Spill&& spill) const {
    if (settings_.lubrication.tangential)
      pair_films<true>(pairs, lo, hi, dt, terms, spill);
    else
      pair_films<false>(pairs, lo, hi, dt, terms, spill);
  }
  // The film between particle i and shape s (of group `group`, index `group_index`; at the
  // surface point of `q`) while they are apart: its force on both, what it dissipates, and the
  // work of a moving surface through it.
  void wall_term(const ParticleStore& p, std::size_t i, std::uint16_t s, const SurfaceQuery& q,
                 const ShapeGroup* group, int group_index, double dt, ChunkTerms& terms) const {
    const Vec3 point = p.position_m[i] - q.normal * q.distance_m;
    const Vec3 wall_velocity =
        group != nullptr && group->is_moving() ? group->surface_velocity_m_s(point) : Vec3{};
    Vec3 v = p.velocity_m_s[i] + p.force_N[i] * (0.5 * dt * p.inv_mass_1_kg[i]) - wall_velocity;
    if (settings_.lubrication.tangential) {
      const Vec3 wi =
          p.angular_velocity_rad_s[i] + p.torque_N_m[i] * (0.5 * dt * p.inv_inertia_1_kg_m2[i]);
      v -= cross(wi * p.radius_m[i], q.normal);
    }
    const FilmOutcome film = film_force(settings_.lubrication, p.radius_m[i],
                                        q.distance_m - p.radius_m[i], q.normal, v, dt);
    terms.force[i] += film.force_on_i_N;
    if (settings_.lubrication.tangential)
      terms.torque[i] += cross(q.normal * -p.radius_m[i], film.force_on_i_N);
    terms.sums.channel_J[Channel::lubrication] += film.dissipated_J;
    terms.sums.surface_channel_J[s][Channel::lubrication] += film.dissipated_J;
    terms.shape_force_N[s] += film.force_on_i_N;
    if (group != nullptr) {
      const double work_J = dot(film.force_on_i_N, wall_velocity) * dt;
      const auto gi = static_cast<std::size_t>(group_index);
      terms.loads[gi].torque_N_m +=
          dot(group->axis, cross(point - group->axis_point_m, film.force_on_i_N));
      terms.sums.group_work_J[gi] += work_J;
      terms.sums.surface_work_J[s] += work_J;
    }
  }
  KickSums kick(std::size_t chunk, std::size_t lo, std::size_t hi, double dt, bool drift_next,
                double half_skin2, const KickArrays& a, EnergyLedger& sums);
  void end_pass(bool drift_next);
  void merge(EnergyLedger& ledger);

  // The opening half kick of a step no pass made: its energies under the drag in the forces
  // (set at the flow's speed of then, and, but for beads added since, at the velocity they have
  // now: the first step's forces, or a loaded state's).
  using OpeningSums = FluidSums;
  void begin_opening();
  void opening(OpeningSums& sums, const ParticleStore& p, std::size_t i, const Drifted& d,
               double dt) const;
  void end_opening(std::size_t thread, const OpeningSums& sums) { thread_fluid_[thread] = sums; }
  void finish_opening();

  // Particle i taken out of the store (those after it move down by one).
  void remove(std::size_t i);
  void reorder(std::span<const std::uint32_t> order) {
    reorder_by_particle(drag_coefficient_, order);
    points_preset_ = false;
  }
  // The force that is not the contacts' or films': the slurry's apparent weight, turning push
  // and drag (N), as the present forces hold it. (The drag is at the drag coefficient of now,
  // which the step after a renewal no longer holds.)
  Vec3 body_force_N(const ParticleStore& p, std::size_t i, double dt) const;
  void save(ByteWriter& out) const;
  // A section of another coupling's (a dry state continued wet): the forces are set afresh.
  void load(ByteReader& in, std::size_t particles, bool initialized, bool& forces_preset);
  std::size_t memory_bytes() const;

  // A solved flow's samples by bead (coupling/solved_slurry.hpp): those the next forces are set
  // with, those that set the present ones, and where each bead's drag impulse is summed
  // (cylindrical_impulse: N s, N m s, N s).
  void use_field(const FlowSample* next, const FlowSample* closing, Vec3* exchange_N_s) {
    next_field_ = next;
    closing_field_ = closing;
    exchange_ = exchange_N_s;
  }
  const SlurrySettings& settings() const { return settings_; }
  const std::vector<double>& drag_coefficients() const { return drag_coefficient_; }

 private:
  bool films() const { return settings_.lubricates(); }
  SlurryBody body(double flow_speed_rad_s, bool refresh);
  template <bool Tangential, class Spill>
  void pair_films(std::span<const std::pair<std::uint32_t, std::uint32_t>> pairs, std::size_t lo,
                  std::size_t hi, double dt, ChunkTerms& terms, Spill& spill) const;

  SlurrySettings settings_;
  Vec3 gravity_m_s2_;

  // Each bead's drag coefficient; the voidage it is taken at (Di Felice).
  std::optional<VoidageGrid> voidage_;
  std::vector<double> drag_coefficient_;
  // With films: each particle as the films' pairs read it (its velocity predicted at the
  // force's time), made by the last pass's kick while `points_preset_` (as the engine's
  // preset forces; not kept in a checkpoint), else at the pass's start.
  std::vector<PairPoint> points_;
  std::vector<Vec3> point_angular_velocity_rad_s_;  // (tangential films)
  bool points_preset_ = false;
  bool points_due_ = false;
  // This pass's bodies: `next` sets its new forces (afresh, after a rebuild, or the next
  // step's), `closing` is the one that set the forces this pass closes.
  SlurryBody next_body_, closing_body_;
  double forces_flow_speed_rad_s_ = 0.0;  // the flow's speed that set the present forces
  // The energies of an opening half kick made by the last pass (or a step's own), which belong
  // to this step; by chunk, those of this pass's; by thread, those of an opening.
  struct alignas(64) ChunkNext {
    FluidSums sums;
  };
  FluidSums pending_;
  std::vector<ChunkNext> chunk_next_;
  std::vector<FluidSums> thread_fluid_;
  SlurryBody opening_body_;
  const FlowSample* next_field_ = nullptr;
  const FlowSample* closing_field_ = nullptr;
  Vec3* exchange_ = nullptr;  // (written by the const opening: each bead by one thread)
};

template <bool Tangential, class Spill>
void AssumedSlurry::pair_films(std::span<const std::pair<std::uint32_t, std::uint32_t>> pairs,
                               std::size_t lo, std::size_t hi, double dt, ChunkTerms& terms,
                               Spill& spill) const {
  const Lubrication films = settings_.lubrication;
  const PairPoint* __restrict point = points_.data();
  const Vec3* __restrict angular_velocity = point_angular_velocity_rad_s_.data();
  Vec3* __restrict force = terms.force;
  Vec3* __restrict torque = terms.torque;
  const std::pair<std::uint32_t, std::uint32_t>* __restrict out = pairs.data();
  const std::size_t count = pairs.size();
  double dissipated_J = 0.0;
  for (std::size_t k = 0; k < count; ++k) {
    const auto [i, j] = out[k];
    const PairPoint& a = point[i];
    const PairPoint& b = point[j];
    const Vec3 r = a.position_m - b.position_m;
    const double dist = std::sqrt(norm2(r));
    Vec3 f, tj;
    if constexpr (Tangential) {
      // (The surfaces at the gap: i's at -R_i n from its centre, j's at +R_j n.)
      const Vec3 n = r * (1.0 / dist);
      const Vec3 v = a.velocity_m_s - b.velocity_m_s -
                     cross(angular_velocity[i] * a.radius_m + angular_velocity[j] * b.radius_m, n);
      const double touch = a.radius_m + b.radius_m;
      const FilmOutcome film =
          film_force(films, a.radius_m * b.radius_m / touch, dist - touch, n, v, dt);
      dissipated_J += film.dissipated_J;
      f = film.force_on_i_N;
      // (The shear force's torques, at the gap; the squeeze force, along n, has none.)
      torque[i] += cross(n * -a.radius_m, f);
      tj = cross(n * -b.radius_m, f);
    } else {
      const Vec3 v = a.velocity_m_s - b.velocity_m_s;
      const double vr = dot(v, r);
      const double s = films.pair_factor_N_s_m3(a.radius_m, b.radius_m, dist);
      f = r * (-s * vr);
      dissipated_J += s * vr * vr * dt;  // c v_n^2 dt
    }
    force[i] += f;
    if (j >= lo && j < hi) {
      force[j] -= f;
      if constexpr (Tangential) torque[j] += tj;
    } else {
      spill(j, -f, tj);
    }
  }
  terms.sums.channel_J[Channel::lubrication] += dissipated_J;
}

}  // namespace stirdem
