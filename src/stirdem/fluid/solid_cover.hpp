// SPDX-License-Identifier: MIT
#pragma once

// How much of each velocity face's control volume a solid body (a stirrer's disc or pin, a
// shaft's collar) covers, and the body's velocity there: the input of AnnulusFlow's volume
// penalisation (Brinkman), k = covered_fraction / tau driving the face's component towards
// the body's (Angot, Bruneau & Fabrie 1999, Numer. Math. 81, 497-520).
//
// The sampling: each face's staggered control volume (from one cell's centre to the next, cut
// at the walls) is split into 2^L x 2^L x 2^L sub-boxes in (r, theta, z), L =
// refinement_levels (default 4: 16 x 16 x 16), each counted with its volume
// (r dr dtheta dz). Adaptively, as an octree: a box (the whole control volume first) whose
// centre is farther from the surface than the box's reach plus w/2 is wholly out or in with
// one query, else it is split in eight; so only the sub-boxes near the surface are sampled
// and the result is that of sampling all of them. A sample counts not as in or out but
// through a smoothed step of its signed distance d,
//   H(d) = clamp(1/2 - d / w, 0, 1), w = the finest sub-box's largest edge,
// so the covered fraction moves smoothly with a moving body (the samples' ramps along an
// axis add up to a linear function of the surface's position) and a body thinner than a
// cell is still seen: any body that holds a ball of radius (sqrt(3) - 1)/2 w ~ 0.37 w
// reaches some sample with d < w/2. The error: for a flat surface none but that of the
// sub-boxes' aspect; a curved one gains (w^2 / 24) times its integrated curvature
// (kappa_1 + kappa_2) dA (the step is odd about d = 0, the level sets' area grows linearly),
// for a cylinder of radius rho w^2 / (12 rho^2) of its volume: 1-2% for a pin of a third of a
// cell at the default levels (1% in cubic cells, more where the arc is the longest edge).
//
// The signed distance must not overstate the distance to the surface (|grad d| <= 1, as an
// exact distance does).

#include <functional>
#include <vector>

#include "stirdem/core/vec3.hpp"
#include "stirdem/fluid/annulus_flow.hpp"
#include "stirdem/fluid/annulus_grid.hpp"

namespace stirdem {

// Sub-boxes per direction 2^L: 16, so a pin of a third of a cell is some 5 sub-boxes across.
inline constexpr int kCoverRefinementLevels = 4;

// The penalisation's relaxation time in fluid steps: tau = kPenalisationSteps dt. With the
// implicit update u = (u* + dt k u_s) / (1 + dt k) a fully covered face closes half its slip
// per stage; a smaller tau pins it harder but makes the projection push the flow round the
// body within one step.
inline constexpr double kPenalisationSteps = 1.0;

// Per face (flat numbering): the covered fraction of its control volume in [0, 1], and the
// body's velocity component (along the face's direction) at the face's centre where covered,
// else 0.
struct FaceCover {
  std::vector<double> covered_fraction;
  std::vector<double> body_velocity_m_s;
};

using SignedDistance = std::function<double(const Vec3& x_m)>;  // negative inside the solid
using BodyVelocity = std::function<Vec3(const Vec3& x_m)>;      // e.g. omega x r

FaceCover cover_faces(const AnnulusGrid& grid, const SignedDistance& signed_distance_m,
                      const BodyVelocity& velocity_m_s,
                      int refinement_levels = kCoverRefinementLevels);

// The face's control volume in cylindrical coordinates (cut at the walls).
struct FaceBox {
  double r_lo_m = 0.0, r_hi_m = 0.0;
  double theta_lo_rad = 0.0, theta_hi_rad = 0.0;
  double z_lo_m = 0.0, z_hi_m = 0.0;
};
FaceBox face_box(const AnnulusGrid& grid, int face);

// The unit vector of a face's component at its centre (Cartesian).
Vec3 face_direction(const AnnulusGrid& grid, int face);

// tau = kPenalisationSteps times the fluid's step.
inline double penalisation_time_s(double fluid_step_s) {
  return kPenalisationSteps * fluid_step_s;
}

// Sets the flow's penalisation from a cover: k = covered_fraction / tau, target the body's
// velocity component (overwriting what was there).
void set_penalisation(const FaceCover& cover, double tau_s, AnnulusFlow& flow);

}  // namespace stirdem
