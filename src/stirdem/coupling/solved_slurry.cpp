// SPDX-License-Identifier: MIT
#include "stirdem/coupling/solved_slurry.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "stirdem/fluid/drag_exchange.hpp"
#include "stirdem/fluid/solid_cover.hpp"

namespace stirdem {

namespace {

// The samples and the report as numbers, for a checkpoint.
void put_samples(ByteWriter& out, const std::vector<FlowSample>& s) {
  out.put(static_cast<std::uint64_t>(s.size()));
  for (const FlowSample& x : s) {
    out.put(x.velocity_m_s);
    out.put(x.angular_velocity_rad_s);
    out.put(x.push_N_m3);
    out.put(x.voidage);
    out.put(x.wet);
  }
}
void get_samples(ByteReader& in, std::vector<FlowSample>& s) {
  s.resize(in.length(11 * sizeof(double)));
  for (FlowSample& x : s) {
    in.get(x.velocity_m_s);
    in.get(x.angular_velocity_rad_s);
    in.get(x.push_N_m3);
    in.get(x.voidage);
    in.get(x.wet);
  }
}
template <class Io, class Report>
void report_fields(Io&& io, Report& r) {
  io(r.shaft_work_J);
  io(r.cover_work_J);
  io(r.viscous_J);
  io(r.cover_dissipation_J);
  io(r.given_to_beads_J);
  io(r.kinetic_J);
  io(r.shaft_torque_N_m);
  io(r.cover_torque_N_m);
  io(r.substeps);
  io(r.couplings);
}

// A bead's summed cylindrical impulse (cylindrical_impulse) as the Cartesian one at where it is
// now, so that spread at its theta the fluid gets its radial impulse and its angular impulse
// about the axis (at the radius BeadField takes it at, clamped into the annulus).
Vec3 cartesian_impulse(const AnnulusGrid& g, const Vec3& x, const Vec3& cylindrical) {
  const double r = std::hypot(x.x, x.y);
  if (!(r > 0.0)) return {0.0, 0.0, cylindrical.z};
  const double at = std::clamp(r, g.r_inner_m(), g.r_outer_m());
  const Vec3 e_r{x.x / r, x.y / r, 0.0}, e_t{-x.y / r, x.x / r, 0.0};
  return e_r * cylindrical.x + e_t * (cylindrical.y / at) + Vec3{0.0, 0.0, cylindrical.z};
}

AnnulusGrid grid_of(const SolvedFlow& f) {
  return AnnulusGrid(
      {f.r_inner_m, f.r_outer_m, f.fill_height_m, f.cells_r, f.cells_theta, f.cells_z});
}

// The beads' drag relaxes the fluid at the rate K = sum beta / (rho_f eps V); at the densest
// packing (the least voidage BeadField reports) and Stokes drag at Di Felice's voidage function
// (eps^-chi, chi <= 3.7 at low Re), an upper bound: K <= (1 - eps) / V_b 3 pi mu d eps^(1 - 3.7)
// / (rho_f eps), with V_b the bead's volume: 18 mu (1 - eps) eps^-3.7 / (rho_f d^2).
double drag_rate_bound_1_s(const SlurrySettings& s, double min_radius_m) {
  const double eps = BeadField::kLeastVoidage;
  const double d = 2.0 * min_radius_m;
  return 18.0 * s.viscosity_Pa_s * (1.0 - eps) * std::pow(eps, -3.7) / (s.density_kg_m3 * d * d);
}

}  // namespace

SolvedSlurry::SolvedSlurry(const SlurrySettings& settings, const Vec3& gravity_m_s2,
                           std::span<const PlacedShape> shapes, int threads, double time_step_s)
    : settings_(settings),
      gravity_m_s2_(gravity_m_s2),
      beads_(settings, gravity_m_s2, shapes, threads),
      time_step_s_(time_step_s) {
  const SolvedFlow& f = settings_.solved;
  const AnnulusGrid grid = grid_of(f);
  flow_ = std::make_unique<AnnulusFlow>(
      grid, AnnulusFlowSpec{settings_.density_kg_m3, settings_.viscosity_Pa_s, EndWall::no_slip,
                            EndWall::free_slip, f.shaft_from_z_m - f.bottom_z_m});
  field_ = std::make_unique<BeadField>(grid, f.kernel_width_m);
  implicit_drag_N_s_.assign(static_cast<std::size_t>(grid.face_count()), 0.0);
  // The stirrer's parts that the grid does not already hold as its inner wall (the coaxial
  // shaft): those that sweep as they turn.
  std::vector<PlacedShape> parts;
  for (const PlacedShape& s : shapes)
    if (s.moves() && s.sweep_radius_m() > 0.0) parts.push_back(s);
  if (!parts.empty()) {
    const double bottom = f.bottom_z_m;
    cover_ =
        std::make_unique<TurningCover>(grid, [parts = std::move(parts), bottom](const Vec3& x) {
          const Vec3 world{x.x, x.y, x.z + bottom};
          double d = std::numeric_limits<double>::infinity();
          for (const PlacedShape& p : parts) d = std::min(d, p.query(world).distance_m);
          return d;
        });
  }
}

SolvedSlurry::SolvedSlurry(SolvedSlurry&&) noexcept = default;
SolvedSlurry& SolvedSlurry::operator=(SolvedSlurry&&) noexcept = default;
SolvedSlurry::~SolvedSlurry() = default;

int SolvedSlurry::default_coupling_steps(const SlurrySettings& s, double time_step_s,
                                         double min_radius_m, double tip_speed_m_s) {
  double interval = 0.5 / drag_rate_bound_1_s(s, min_radius_m);
  if (tip_speed_m_s > 0.0)
    interval = std::min(interval, 0.25 * s.solved.kernel_width_m / tip_speed_m_s);
  return std::max(1, static_cast<int>(interval / time_step_s));
}

std::optional<CouplingProblem> SolvedSlurry::check(const SlurrySettings& s, double time_step_s,
                                                   double min_radius_m, double tip_speed_m_s) {
  const SolvedFlow& f = s.solved;
  const AnnulusGrid grid = grid_of(f);
  if (f.kernel_width_m < 0.5 * std::min(grid.dr_m(), grid.dz_m())) {
    return CouplingProblem{
        "kernel_width_m",
        fmt::format("the kernel's half-width {} m is under half a cell ({:.3g} m): each bead's "
                    "volume would jump from cell to cell; widen it or refine the grid",
                    f.kernel_width_m, 0.5 * std::min(grid.dr_m(), grid.dz_m()))};
  }
  const double interval = f.coupling_steps * time_step_s;
  const double drag = drag_rate_bound_1_s(s, min_radius_m) * interval;
  if (drag > 2.0) {
    return CouplingProblem{
        "coupling_steps",
        fmt::format(
            "a fluid step of {} DEM steps ({:.3g} s) is beyond the drag's relaxation "
            "(the beads' drag would relax the fluid by {:.3g} times in it, at most 2: the beads' "
            "samples of the fluid would lag it): "
            "at most {} steps",
            f.coupling_steps, interval, drag,
            static_cast<long long>(2.0 * f.coupling_steps / drag))};
  }
  // Within one interval the stirrer's tip crosses at most the kernel's half-width.
  if (tip_speed_m_s * interval > f.kernel_width_m) {
    return CouplingProblem{
        "coupling_steps",
        fmt::format("in a fluid step of {} DEM steps ({:.3g} s) the stirrer's tip moves {:.3g} "
                    "m, beyond the kernel's half-width {} m: the beads' samples of the fluid "
                    "would be stale; at most {} steps",
                    f.coupling_steps, interval, tip_speed_m_s * interval, f.kernel_width_m,
                    static_cast<long long>(f.kernel_width_m / (tip_speed_m_s * time_step_s)))};
  }
  return std::nullopt;
}

void SolvedSlurry::wire() {
  beads_.use_field(samples_[next_].data(), samples_[closing_old_ ? 1 - next_ : next_].data(),
                   exchange_N_s_.data());
}

void SolvedSlurry::begin_pass(const PassStart& start) {
  const std::size_t n = start.particles.size();
  for (std::vector<FlowSample>& s : samples_) s.resize(std::max(s.size(), n));
  exchange_N_s_.resize(std::max(exchange_N_s_.size(), n));
  stirrer_speed_rad_s_ =
      start.groups[static_cast<std::size_t>(settings_.flow.group)].angular_speed_rad_s;
  closing_old_ = false;
  if (!coupled_ || start.pass - last_coupling_pass_ >= due_passes_) {
    couple(start);
    last_coupling_pass_ = start.pass;
  }
  wire();
  beads_.begin_pass(start);
}

// One coupling: the beads' volume and impulses onto the grid, the fluid stepped over the next
// interval, its fields sampled at the beads.
void SolvedSlurry::couple(const PassStart& start) {
  const ParticleStore& p = start.particles;
  const AnnulusGrid& g = flow_->grid();
  const double bottom = settings_.solved.bottom_z_m;
  // The beads in the slurry, in the grid's frame (and those that left it since the last
  // coupling with the drag they took in it).
  wet_.clear();
  std::vector<Vec3> x, v, left_x, left_impulse;
  std::vector<double> r, left_r;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3 at{p.position_m[i].x, p.position_m[i].y, p.position_m[i].z - bottom};
    if (!(at.z < g.height_m())) {
      if (i < exchange_N_s_.size() && !(exchange_N_s_[i] == Vec3{})) {
        left_x.push_back(at);
        left_r.push_back(p.radius_m[i]);
        left_impulse.push_back(exchange_N_s_[i]);
      }
      continue;
    }
    wet_.push_back(static_cast<std::uint32_t>(i));
    x.push_back(at);
    v.push_back(p.velocity_m_s[i]);
    r.push_back(p.radius_m[i]);
  }
  field_->build(x, r, v);

  // 1. The drag (fluid/drag_exchange.hpp): implicit at the beads' drag coefficients, and
  // explicit what the beads took since the last coupling less what the implicit drag of the
  // last step gave the fluid, so that over the run the fluid gets exactly the reaction of the
  // beads' drag impulses (the last step's implicit part ahead).
  const double elapsed = since_coupling_s_;
  const std::size_t faces = static_cast<std::size_t>(g.face_count());
  std::vector<double> correction_N_s(faces, 0.0), beta(wet_.size());
  if (coupled_) {
    std::vector<Vec3> impulse(wet_.size());
    for (std::size_t k = 0; k < wet_.size(); ++k)
      impulse[k] = cartesian_impulse(g, x[k], exchange_N_s_[wet_[k]]);
    field_->add_reaction_forces_N(impulse, correction_N_s);
    if (!left_x.empty()) {
      BeadField left(g, settings_.solved.kernel_width_m);
      left.build(left_x, left_r, std::vector<Vec3>(left_x.size()));
      for (std::size_t k = 0; k < left_x.size(); ++k)
        left_impulse[k] = cartesian_impulse(g, left_x[k], left_impulse[k]);
      left.add_reaction_forces_N(left_impulse, correction_N_s);
    }
  }
  const std::vector<double>& coefficients = beads_.drag_coefficients();
  for (std::size_t k = 0; k < wet_.size(); ++k)
    beta[k] = wet_[k] < coefficients.size() ? coefficients[wet_[k]] : 0.0;
  // (A bead above the level took no drag: its impulse is zero.)
  std::fill(exchange_N_s_.begin(), exchange_N_s_.end(), Vec3{});
  for (std::size_t f = 0; f < faces; ++f) correction_N_s[f] -= implicit_drag_N_s_[f];

  const double kinetic_before = flow_->kinetic_energy_J();
  flow_->set_voidage(field_->cell_voidage(), coupled_ ? elapsed : 0.0);

  // 2. The fluid over the next interval (whole DEM steps of the last one), in stable steps.
  const double dt = time_step_s_;
  due_passes_ = std::max<std::uint64_t>(
      1, static_cast<std::uint64_t>(std::llround(settings_.solved.coupling_interval_s / dt)));
  const double interval = static_cast<double>(due_passes_) * dt;
  const double omega = stirrer_speed_rad_s_;
  flow_->set_inner_speed(omega);
  const double stable = flow_->stable_time_step_s();
  const int substeps = std::max(
      1, static_cast<int>(std::min(std::ceil(interval / stable), double{kMostSubsteps} + 1.0)));
  if (substeps > kMostSubsteps) {
    problem_ = describe_fastest(
        "breaks its stability limit: a fluid step of the coupling "
        "interval would need more than " +
        std::to_string(kMostSubsteps) + " stable steps");
    return;
  }
  const double h = interval / substeps;
  set_implicit_drag(*field_, x, v, beta, *flow_);
  set_exchange_source(correction_N_s, interval, *flow_);
  std::fill(implicit_drag_N_s_.begin(), implicit_drag_N_s_.end(), 0.0);
  FluidReport step;
  for (int s = 0; s < substeps; ++s) {
    if (cover_) {
      set_penalisation(cover_->at(angle_rad_ + omega * h * s, omega), penalisation_time_s(h),
                       *flow_);
    }
    const double torque_before = flow_->inner_wall_torque_N_m();
    const double viscous_before = flow_->viscous_dissipation_W();
    flow_->step(h);
    const double torque_after = flow_->inner_wall_torque_N_m();
    step.shaft_torque_N_m = torque_after;
    step.shaft_work_J += 0.5 * (torque_before + torque_after) * omega * h;
    step.viscous_J += 0.5 * (viscous_before + flow_->viscous_dissipation_W()) * h;
    const std::vector<double>& push = flow_->penal_momentum_kg_m_s();
    const std::vector<double>& target = flow_->penal_target_m_s();
    double cover_torque = 0.0;
    double cover_work = 0.0;
    for (int f = 0; f < g.face_count(); ++f) {
      if (push[f] == 0.0) continue;
      cover_work += push[f] * target[f];
      const FaceIndex fi = g.face_index(f);
      if (fi.kind == FaceKind::theta) cover_torque += g.r_centre_m(fi.i) * push[f] / h;
    }
    step.cover_work_J += cover_work;
    step.cover_dissipation_J += cover_work - flow_->penal_kinetic_J();
    step.cover_torque_N_m = cover_torque;
    const std::vector<double>& drag = flow_->drag_momentum_kg_m_s();
    for (std::size_t f = 0; f < faces; ++f) implicit_drag_N_s_[f] += drag[f];
    if (!std::isfinite(flow_->kinetic_energy_J())) break;
  }
  step.kinetic_J = flow_->kinetic_energy_J();
  if (!std::isfinite(step.kinetic_J)) problem_ = describe_fastest("is not finite");
  step.substeps = substeps;
  step.given_to_beads_J = step.shaft_work_J + step.cover_work_J - step.viscous_J -
                          step.cover_dissipation_J - (step.kinetic_J - kinetic_before);

  report_.shaft_work_J += step.shaft_work_J;
  report_.cover_work_J += step.cover_work_J;
  report_.viscous_J += step.viscous_J;
  report_.cover_dissipation_J += step.cover_dissipation_J;
  report_.given_to_beads_J += step.given_to_beads_J;
  report_.kinetic_J = step.kinetic_J;
  report_.shaft_torque_N_m = step.shaft_torque_N_m;
  report_.cover_torque_N_m = step.cover_torque_N_m;
  report_.substeps = substeps;
  ++report_.couplings;
  step_ = step;
  step_kinetic_change_J_ = step.kinetic_J - kinetic_before;

  // 3. The samples for the next interval's forces; the present ones stay for the pass that
  // closes them.
  closing_old_ = coupled_;
  next_ = 1 - next_;
  sample_beads(p);
  coupled_ = true;
  since_coupling_s_ = 0.0;
}

// The face of the largest (or a non-finite) velocity, in words.
std::string SolvedSlurry::describe_fastest(const std::string& what) const {
  const AnnulusGrid& g = flow_->grid();
  const std::vector<double>& u = flow_->velocity_m_s();
  int worst = 0;
  for (int f = 0; f < g.face_count(); ++f) {
    if (!std::isfinite(u[f])) {
      worst = f;
      break;
    }
    if (std::abs(u[f]) > std::abs(u[worst])) worst = f;
  }
  const FaceIndex x = g.face_index(worst);
  const CylindricalPoint c = g.face_centre(worst);
  const char* component = x.kind == FaceKind::r       ? "u_r"
                          : x.kind == FaceKind::theta ? "u_theta"
                                                      : "u_z";
  return fmt::format(
      "the solved slurry's velocity {}: {} = {:.4g} m/s at cell (r {}, theta {}, "
      "z {}) of the fluid's grid, r = {:.4g} m, theta = {:.4g} rad, z = {:.4g} m "
      "above the floor",
      what, component, u[worst], x.i, x.j, x.k, c.r_m, c.theta_rad, c.z_m);
}

void SolvedSlurry::sample_beads(const ParticleStore& p) {
  const AnnulusGrid& g = flow_->grid();
  std::vector<FlowSample>& out = samples_[next_];
  out.assign(std::max(out.size(), p.size()), FlowSample{});
  // Above the level: no fluid, and the buoyancy that the apparent weight took off given back.
  const FlowSample dry{{}, {}, gravity_m_s2_ * settings_.density_kg_m3, 1.0, 0.0};
  std::fill(out.begin(), out.end(), dry);
  const std::size_t n = wet_.size();
  std::vector<Vec3> velocity(n), gradient(n);
  std::vector<double> voidage(n);
  field_->fluid_velocity_at_beads(flow_->velocity_m_s(), velocity);
  field_->fluid_velocity_at_beads(flow_->pressure_gradient_Pa_m(), gradient);
  field_->voidage_at_beads(voidage);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = wet_[k];
    const Vec3& x = p.position_m[i];
    const double r = std::hypot(x.x, x.y);
    // The fluid's rotation about the axis there, u_theta / r (a solid body's locally), at the
    // grid's radius for a bead nearer the axis than the shaft's surface (below the shaft's
    // end), where the grid's flow is sampled too.
    const double spin =
        r > 0.0 ? (x.x * velocity[k].y - x.y * velocity[k].x) / r / std::max(r, g.r_inner_m())
                : 0.0;
    out[i] = {velocity[k], {0.0, 0.0, spin}, gradient[k] * -1.0, voidage[k], 1.0};
  }
}

KickSums SolvedSlurry::kick(std::size_t chunk, std::size_t lo, std::size_t hi, double dt,
                            bool drift_next, double half_skin2, const KickArrays& a,
                            EnergyLedger& sums) {
  if (chunk == 0) {
    since_coupling_s_ += dt;
    angle_rad_ += stirrer_speed_rad_s_ * dt;
    time_step_s_ = dt;
  }
  return beads_.kick(chunk, lo, hi, dt, drift_next, half_skin2, a, sums);
}

// The fluid's energies of the last coupling's step spread over the DEM steps it spans (its
// kinetic energy along with them): the ledger holds the steps before it and the part of it
// the beads have reached.
void SolvedSlurry::merge(EnergyLedger& ledger) {
  beads_.merge(ledger);
  const double interval = static_cast<double>(due_passes_) * time_step_s_;
  const double ahead = 1.0 - std::min(1.0, since_coupling_s_ / interval);
  const double stirring = report_.shaft_work_J + report_.cover_work_J -
                          ahead * (step_.shaft_work_J + step_.cover_work_J);
  const double viscous = report_.viscous_J + report_.cover_dissipation_J -
                         ahead * (step_.viscous_J + step_.cover_dissipation_J);
  const double given = report_.given_to_beads_J - ahead * step_.given_to_beads_J;
  ledger.channel_J[Channel::fluid_stirring] += stirring - merged_stirring_J_;
  ledger.channel_J[Channel::fluid_viscous] += viscous - merged_viscous_J_;
  ledger.channel_J[Channel::fluid_work] -= given - merged_given_J_;
  ledger[Store::fluid_kinetic] = report_.kinetic_J - ahead * step_kinetic_change_J_;
  merged_stirring_J_ = stirring;
  merged_viscous_J_ = viscous;
  merged_given_J_ = given;
}

void SolvedSlurry::remove(std::size_t i) {
  beads_.remove(i);
  const auto at = static_cast<std::ptrdiff_t>(i);
  for (std::vector<FlowSample>& s : samples_)
    if (i < s.size()) s.erase(s.begin() + at);
  if (i < exchange_N_s_.size()) exchange_N_s_.erase(exchange_N_s_.begin() + at);
  wire();
}

void SolvedSlurry::reorder(std::span<const std::uint32_t> order) {
  beads_.reorder(order);
  for (std::vector<FlowSample>& s : samples_) reorder_by_particle(s, order);
  reorder_by_particle(exchange_N_s_, order);
  wire();
}

void SolvedSlurry::save(ByteWriter& out) const {
  save_section(out, kName, [&](ByteWriter& o) {
    beads_.save(o);
    o.put_vector(flow_->velocity_m_s());
    o.put_vector(flow_->cell_voidage());
    put_samples(o, samples_[0]);
    put_samples(o, samples_[1]);
    o.put(static_cast<std::int32_t>(next_));
    o.put(static_cast<std::uint8_t>(closing_old_));
    o.put_vector(exchange_N_s_);
    o.put_vector(implicit_drag_N_s_);
    o.put(due_passes_);
    o.put(last_coupling_pass_);
    o.put(static_cast<std::uint8_t>(coupled_));
    o.put(since_coupling_s_);
    o.put(angle_rad_);
    report_fields([&](const auto& v) { o.put(v); }, report_);
    o.put(merged_stirring_J_);
    o.put(merged_viscous_J_);
    o.put(merged_given_J_);
    report_fields([&](const auto& v) { o.put(v); }, step_);
    o.put(step_kinetic_change_J_);
  });
}

void SolvedSlurry::load(ByteReader& in, std::size_t particles, bool initialized,
                        bool& forces_preset) {
  const bool ours = load_section(in, kName, [&](ByteReader& r) {
    beads_.load(r, particles, initialized, forces_preset);
    std::vector<double> velocity, voidage;
    r.get_vector(velocity);
    r.get_vector(voidage);
    if (velocity.size() != flow_->velocity_m_s().size() ||
        voidage.size() != flow_->cell_voidage().size())
      r.fail("a solved slurry of another grid");
    flow_->set_voidage(voidage, 0.0);
    flow_->velocity_m_s() = velocity;
    get_samples(r, samples_[0]);
    get_samples(r, samples_[1]);
    std::int32_t next = 0;
    std::uint8_t closing_old = 0, coupled = 0;
    r.get(next);
    r.get(closing_old);
    next_ = next != 0 ? 1 : 0;
    closing_old_ = closing_old != 0;
    r.get_vector(exchange_N_s_);
    r.get_vector(implicit_drag_N_s_);
    r.get(due_passes_);
    r.get(last_coupling_pass_);
    r.get(coupled);
    coupled_ = coupled != 0;
    r.get(since_coupling_s_);
    r.get(angle_rad_);
    report_fields([&](auto& v) { r.get(v); }, report_);
    r.get(merged_stirring_J_);
    r.get(merged_viscous_J_);
    r.get(merged_given_J_);
    report_fields([&](auto& v) { r.get(v); }, step_);
    r.get(step_kinetic_change_J_);
  });
  // A state of another coupling (dry, or an assumed flow) taken on with a fluid at rest.
  if (!ours) forces_preset = false;
  wire();
}

double SolvedSlurry::mean_swirl_m_s(double r_m) const {
  const AnnulusGrid& g = flow_->grid();
  double sum = 0.0;
  for (int k = 0; k < g.nz(); ++k) sum += flow_->u_theta_at(r_m, g.z_centre_m(k));
  return sum / g.nz();
}

std::size_t SolvedSlurry::memory_bytes() const {
  return beads_.memory_bytes() +
         (samples_[0].capacity() + samples_[1].capacity()) * sizeof(FlowSample) +
         exchange_N_s_.capacity() * sizeof(Vec3) +
         flow_->velocity_m_s().size() * sizeof(double) * 8;
}

}  // namespace stirdem
