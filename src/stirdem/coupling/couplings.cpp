// SPDX-License-Identifier: MIT
#include "stirdem/coupling/couplings.hpp"

namespace stirdem {

AnyCoupling make_coupling(const SimulationSettings& settings, std::span<const PlacedShape> shapes) {
  if (settings.slurry.present && settings.slurry.flow.kind == FluidFlow::Kind::solved)
    return AnyCoupling(std::in_place_type<SolvedSlurry>, settings.slurry, settings.gravity_m_s2,
                       shapes, settings.threads, settings.time_step_s);
  if (settings.slurry.present)
    return AnyCoupling(std::in_place_type<AssumedSlurry>, settings.slurry, settings.gravity_m_s2,
                       shapes, settings.threads);
  return AnyCoupling(std::in_place_type<GravityOnly>, settings.gravity_m_s2);
}

}  // namespace stirdem
