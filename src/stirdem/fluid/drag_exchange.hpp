// SPDX-License-Identifier: MIT
#pragma once

// The beads' drag on the fluid for one coupling interval, as the solved slurry hands it over
// (coupling/solved_slurry.hpp): implicit, each face relaxing at K = sum beta / (rho eps V)
// towards the beads' beta-weighted velocity (the sums spread with BeadField's weights, a bead's
// beta along each of e_r, e_theta and e_z); and explicit, a source that gives each face the
// momentum `correction_N_s` over the interval (the beads' impulses less what the last
// interval's implicit drag gave). Shared by the coupling and the verification that holds it to
// Di Felice, Richardson and Zaki and Ergun.

#include <span>

#include "stirdem/core/vec3.hpp"
#include "stirdem/fluid/annulus_flow.hpp"
#include "stirdem/fluid/bead_field.hpp"

namespace stirdem {

// The implicit part: the beads as `field` was built with them (positions in the grid's frame,
// their velocities) and their drag coefficients beta (N s/m); the flow's voidage set first (the
// faces' masses).
void set_implicit_drag(const BeadField& field, std::span<const Vec3> position_m,
                       std::span<const Vec3> velocity_m_s, std::span<const double> beta_N_s_m,
                       AnnulusFlow& flow);
// The explicit part: the source that gives each face its `correction_N_s` over `interval_s`.
void set_exchange_source(std::span<const double> correction_N_s, double interval_s,
                         AnnulusFlow& flow);

}  // namespace stirdem
