// SPDX-License-Identifier: MIT
#pragma once

// The slurry's forces on each bead apart from the films between surfaces: buoyancy (in the
// potential energy: the bead's weight less the fluid's), drag against the assumed flow, the
// pressure gradient that turns a rotating flow, and rotational drag. And the energy they move
// in a half kick, split exactly: a force F held while the velocity goes from v_a to v_b does
// the work F . (v_a + v_b)/2 h; of the drag's F_d . v, F_d . u is the flow's work on the bead
// and F_d . (u - v) what the drag dissipates.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <unordered_map>
#include <vector>

#include "stirdem/core/vec3.hpp"
#include "stirdem/dynamics/slurry.hpp"

namespace stirdem {

// The fluid's share of the volume around each point: the beads' volumes (each wholly in the
// cell of its centre) over the volume of the cell inside the fluid's domain, on a lattice of
// cubic cells; at least 1 - 0.74 (the densest packing), so that a cell cut by a wall or holding
// one bead of another cell's share cannot make the drag blow up.
class VoidageGrid {
 public:
  static constexpr double kLeast = 0.26;
  // `inside(x)`: whether the point is in the fluid's domain (out of every static wall); each
  // cell's fluid volume is sampled at 4^3 points, once.
  VoidageGrid(double cell_m, std::function<bool(const Vec3&)> inside);
  void build(std::span<const Vec3> position_m, std::span<const double> radius_m);
  double voidage_at(const Vec3& x) const;

 private:
  long long key(long long ix, long long iy, long long iz) const;
  double fluid_fraction(long long ix, long long iy, long long iz);

  double cell_m_ = 0.0;
  std::function<bool(const Vec3&)> inside_;
  long long lo_[3]{}, dims_[3]{};
  std::vector<double> voidage_;  // by cell of the box around the beads
  std::unordered_map<long long, double> fluid_fraction_;
};

// The slurry's sums of a half kick (or of many), in J.
struct FluidSums {
  double drag_J = 0.0;
  double rotational_drag_J = 0.0;
  double fluid_work_J = 0.0;
  FluidSums& operator+=(const FluidSums& o) {
    drag_J += o.drag_J;
    rotational_drag_J += o.rotational_drag_J;
    fluid_work_J += o.fluid_work_J;
    return *this;
  }
};

// A solved flow where a bead is, renewed at each coupling: the fluid's velocity and rotation (its
// angular velocity about the axis there), the push per unit volume of the pressure's gradient
// (-grad p, the hydrostatic part aside; a bead above the slurry's level: +rho_f g, its buoyancy
// taken back), the voidage its drag is taken at, and whether it is in the slurry (1, else 0).
struct FlowSample {
  Vec3 velocity_m_s;
  Vec3 angular_velocity_rad_s;
  Vec3 push_N_m3;
  double voidage = 1.0;
  double wet = 0.0;
};

// A force held for h at x, as the impulse a solved flow's exchange sums: along e_r at x, about
// the axis (the z axis: r x F . e_z) and along z, so that the torque and the radial push the
// fluid gets back are the bead's whatever it turned since (coupling/solved_slurry.hpp).
inline Vec3 cylindrical_impulse(const Vec3& x, const Vec3& f, double h) {
  const double r = std::sqrt(x.x * x.x + x.y * x.y);
  const double radial = r > 0.0 ? (x.x * f.x + x.y * f.y) / r : 0.0;
  return {radial * h, (x.x * f.y - x.y * f.x) * h, f.z * h};
}

// The forces of one pass: the settings, the flow's angular speed and the voidage.
struct SlurryBody {
  const SlurrySettings* settings = nullptr;
  Vec3 gravity_m_s2;
  double flow_speed_rad_s = 0.0;  // the flow's group's angular speed times its fraction
  const VoidageGrid* voidage = nullptr;
  const FlowSample* field = nullptr;  // by bead (a solved flow)
  bool refresh = false;               // new drag coefficients at this pass's forces

  static double volume_m3(double radius_m) {
    return 4.0 / 3.0 * pi * radius_m * radius_m * radius_m;
  }

  // The weight less the buoyancy, (m - rho_f V) g, and its potential energy.
  Vec3 apparent_weight_N(double mass_kg, double volume_m3) const {
    return gravity_m_s2 * (mass_kg - settings->density_kg_m3 * volume_m3);
  }
  double potential_J(double mass_kg, double volume_m3, const Vec3& x) const {
    return -((mass_kg - settings->density_kg_m3 * volume_m3) * dot(gravity_m_s2, x));
  }
  // The flow where a bead of volume V is: its velocity, its rotation (half its vorticity, what
  // rotational drag acts against), and -V grad p less the hydrostatic part (that is in the
  // apparent weight): the centripetal push -rho_f V u_theta^2 / r that a swirling fluid exerts
  // on what it holds (-rho_f V Omega^2 r turning as a solid body).
  struct FlowAt {
    Vec3 velocity_m_s;
    Vec3 angular_velocity_rad_s;
    Vec3 turning_N;
  };
  FlowAt flow_at(std::size_t i, const Vec3& x, double volume_m3) const {
    switch (settings->flow.kind) {
      case FluidFlow::Kind::rest:
        return flow_at<FluidFlow::Kind::rest>(i, x, volume_m3);
      case FluidFlow::Kind::solid_body:
        return flow_at<FluidFlow::Kind::solid_body>(i, x, volume_m3);
      case FluidFlow::Kind::table:
        return flow_at<FluidFlow::Kind::table>(i, x, volume_m3);
      case FluidFlow::Kind::solved:
        break;
    }
    return flow_at<FluidFlow::Kind::solved>(i, x, volume_m3);
  }
  // The same for a flow known to be of kind K (the kick's loops: only a table's calls out), at
  // bead i (a solved flow's samples are by bead).
  template <FluidFlow::Kind K>
  FlowAt flow_at(std::size_t i, const Vec3& x, double volume_m3) const {
    const FluidFlow& flow = settings->flow;
    if constexpr (K == FluidFlow::Kind::rest) {
      return {};
    } else if constexpr (K == FluidFlow::Kind::solved) {
      const FlowSample& s = field[i];
      return {s.velocity_m_s, s.angular_velocity_rad_s, s.push_N_m3 * volume_m3};
    } else {
      const Vec3 d = x - flow.axis_point_m;
      const Vec3 radial = d - flow.axis * dot(d, flow.axis);
      const double rho_v = settings->density_kg_m3 * volume_m3;
      if constexpr (K == FluidFlow::Kind::solid_body)
        return {cross(flow.axis * flow_speed_rad_s, radial), flow.axis * flow_speed_rad_s,
                radial * (-rho_v * flow_speed_rad_s * flow_speed_rad_s)};
      else
        return swirl_at(d, radial, rho_v);
    }
  }
  // A table's swirl at d from the axis point, `radial` from the axis (out of line: the solid
  // body's flow above stays small enough to inline in the kick).
  FlowAt swirl_at(const Vec3& d, const Vec3& radial, double rho_v) const;

  // The drag force and torque on a bead of drag coefficient beta at (v, w), the flow `at`.
  Vec3 drag_N(double drag_coefficient, const FlowAt& at, const Vec3& v) const {
    return (at.velocity_m_s - v) * drag_coefficient;
  }
  Vec3 drag_torque_N_m(double radius_m, const FlowAt& at, const Vec3& w) const {
    if (!settings->rotational_drag) return {};
    return (at.angular_velocity_rad_s - w) *
           rotational_drag_coefficient_N_m_s(settings->viscosity_Pa_s, radius_m);
  }

  // A bead's body force and torque at (x, v, w), the flow there `at`, its drag coefficient
  // renewed first when `refresh`. (The kick that closes these forces computes the drag again
  // from the same numbers, for its energy: nothing more is stored per bead.)
  void set(std::size_t i, double mass_kg, double radius_m, double volume_m3, const FlowAt& at,
           const Vec3& x, const Vec3& v, const Vec3& w, double& drag_coefficient, Vec3& force_N,
           Vec3& torque_N_m) const {
    if (refresh) drag_coefficient = renewed_drag_coefficient(i, radius_m, at, x, v);
    set_forces(mass_kg, radius_m, volume_m3, at, v, w, drag_coefficient, force_N, torque_N_m);
  }
  // The drag coefficient of bead i at (x, v) (out of line: it calls out); none above a solved
  // flow's level.
  double renewed_drag_coefficient(std::size_t i, double radius_m, const FlowAt& at, const Vec3& x,
                                  const Vec3& v) const;
  // The forces under the drag coefficient as it is.
  void set_forces(double mass_kg, double radius_m, double volume_m3, const FlowAt& at,
                  const Vec3& v, const Vec3& w, double drag_coefficient, Vec3& force_N,
                  Vec3& torque_N_m) const {
    force_N =
        apparent_weight_N(mass_kg, volume_m3) + at.turning_N + drag_N(drag_coefficient, at, v);
    torque_N_m = drag_torque_N_m(radius_m, at, w);
  }

  // The energy of a half kick of length h from (v_a, w_a) to (v_b, w_b), under the drag force
  // and torque set where the flow is `at` (at this body's flow speed).
  FluidSums half_kick(const FlowAt& at, const Vec3& drag_N, const Vec3& drag_torque_N_m,
                      const Vec3& v_a, const Vec3& v_b, const Vec3& w_a, const Vec3& w_b,
                      double h) const {
    const Vec3 v_mean = (v_a + v_b) * 0.5;
    FluidSums s;
    s.drag_J = dot(drag_N, at.velocity_m_s - v_mean) * h;
    s.fluid_work_J = (dot(drag_N, at.velocity_m_s) + dot(at.turning_N, v_mean)) * h;
    if (settings->rotational_drag) {
      const Vec3& omega_f = at.angular_velocity_rad_s;
      s.rotational_drag_J = dot(drag_torque_N_m, omega_f - (w_a + w_b) * 0.5) * h;
      s.fluid_work_J += dot(drag_torque_N_m, omega_f) * h;
    }
    return s;
  }
};

}  // namespace stirdem
