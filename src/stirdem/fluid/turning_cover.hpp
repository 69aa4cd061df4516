// SPDX-License-Identifier: MIT
#pragma once

// The cover of a body that turns about the chamber's axis (a stirrer's pins and discs), sampled
// once and turned with it: the grid is uniform and periodic in theta, so the cover of the body
// turned by a whole number k of cells is the cover at angle 0 moved k cells along theta (each
// face's sub-boxes are those of the face k cells back, turned); between two whole turns each
// fraction is blended linearly, as the smoothed step makes a surface's crossing of a cell move
// it. Sampling costs many fluid steps, a turn a pass over the faces (docs/performance.md).
//
// The body's velocity at a face is that of its turning, omega x r: omega r along theta, nothing
// along r or z.

#include "stirdem/fluid/solid_cover.hpp"

namespace stirdem {

class TurningCover {
 public:
  // The body as it stands at angle 0 (its signed distance, negative inside).
  TurningCover(const AnnulusGrid& grid, const SignedDistance& at_zero_m,
               int refinement_levels = kCoverRefinementLevels);

  // The cover of the body turned by `angle_rad` about +z, turning at `omega_rad_s`.
  FaceCover at(double angle_rad, double omega_rad_s) const;
  const FaceCover& at_zero() const { return zero_; }

 private:
  AnnulusGrid grid_;
  FaceCover zero_;
};

}  // namespace stirdem
