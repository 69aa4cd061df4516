// SPDX-License-Identifier: MIT
#include "stirdem/dynamics/slurry.hpp"

#include <algorithm>

namespace stirdem {

SlurryProperties mix_slurry(const SlurryRecipe& r) {
  SlurryProperties s;
  const double solids_m3 = r.solids_mass_kg / r.solids_density_kg_m3;
  const double liquid_m3 = r.liquid_mass_kg / r.liquid_density_kg_m3;
  s.volume_m3 = solids_m3 + liquid_m3;
  s.density_kg_m3 = (r.solids_mass_kg + r.liquid_mass_kg) / s.volume_m3;
  s.solids_volume_fraction = solids_m3 / s.volume_m3;
  s.viscosity_Pa_s =
      r.liquid_viscosity_Pa_s * krieger_dougherty_relative_viscosity(
                                    s.solids_volume_fraction, r.max_packing, r.intrinsic_viscosity);
  return s;
}

double drag_coefficient_N_s_m(DragLaw law, double density_kg_m3, double viscosity_Pa_s,
                              double radius_m, double relative_speed_m_s, double voidage) {
  // Stokes' 3 pi mu d, the limit of every law as Re -> 0 (and its value at rest).
  const double stokes = 6.0 * pi * viscosity_Pa_s * radius_m;
  const double d = 2.0 * radius_m;
  switch (law) {
    case DragLaw::none:
      return 0.0;
    case DragLaw::stokes:
      return stokes;
    case DragLaw::schiller_naumann: {
      const double re = particle_reynolds(density_kg_m3, viscosity_Pa_s, d, relative_speed_m_s);
      // C_d Re / 24 times Stokes: the same force without dividing by Re (finite at rest).
      if (re < 1000.0) return stokes * (1.0 + 0.15 * std::pow(re, 0.687));
      return 0.5 * density_kg_m3 * 0.44 * pi * radius_m * radius_m * relative_speed_m_s;
    }
    case DragLaw::di_felice: {
      const double eps = std::clamp(voidage, 0.05, 1.0);
      const double re = std::max(
          particle_reynolds(density_kg_m3, viscosity_Pa_s, d, eps * relative_speed_m_s), 1e-12);
      // 1/2 rho C_d pi R^2 |u - v| = (0.63 sqrt(Re) + 4.8)^2 / 24 * 3 pi mu d / eps (C_d Re
      // written out, so that the coefficient stays finite as Re -> 0).
      const double a = 0.63 * std::sqrt(re) + 4.8;
      const double cd_re_over_24 = a * a / 24.0;
      return stokes * cd_re_over_24 / eps * std::pow(eps, 2.0 - di_felice_exponent(re));
    }
    case DragLaw::gidaspow: {
      // The volume coefficient beta_V (F per unit volume = beta_V (u - v), u - v interstitial)
      // of Gidaspow (1994, Multiphase Flow and Fluidization, eq. 5.43-5.44): Ergun's below a
      // voidage of 0.8, Wen & Yu's above; a bead's share is beta_V V_b / (1 - eps).
      const double eps = std::clamp(voidage, 0.05, 1.0);
      const double solids = std::max(1.0 - eps, 1e-12);
      const double volume = 4.0 / 3.0 * pi * radius_m * radius_m * radius_m;
      double beta_v = 0.0;
      if (eps < 0.8) {
        beta_v = 150.0 * solids * solids * viscosity_Pa_s / (eps * d * d) +
                 1.75 * solids * density_kg_m3 * relative_speed_m_s / d;
      } else {
        const double re =
            particle_reynolds(density_kg_m3, viscosity_Pa_s, d, eps * relative_speed_m_s);
        // C_d Re_eps / 24 (finite as Re -> 0), C_d of Schiller & Naumann at eps Re.
        const double cd_re_over_24 =
            re < 1000.0 ? 1.0 + 0.15 * std::pow(re, 0.687) : 0.44 * re / 24.0;
        // 3/4 C_d rho eps (1 - eps) |u - v| eps^-2.65 / d, with C_d |u - v| = 24 mu/(rho d eps) x
        // (C_d Re/24).
        beta_v = 18.0 * viscosity_Pa_s * solids * cd_re_over_24 * std::pow(eps, -2.65) / (d * d);
      }
      return beta_v * volume / solids;
    }
  }
  return 0.0;
}

}  // namespace stirdem
