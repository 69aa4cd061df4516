// SPDX-License-Identifier: MIT
#include "stirdem/analyze/energy_split.hpp"

namespace stirdem {

ContactKind contact_kind_of(const SceneSetup& setup, std::size_t shape) {
  const int g = setup.shapes[shape].group;
  return g >= 0 && setup.groups[static_cast<std::size_t>(g)].is_moving() ? ContactKind::bead_stirrer
                                                                         : ContactKind::bead_wall;
}

std::array<ChannelEnergies, kContactKindCount> channels_by_kind(const EnergyLedger& from,
                                                                const EnergyLedger& to,
                                                                const SceneSetup& setup) {
  std::array<ChannelEnergies, kContactKindCount> by_kind{};
  by_kind[index_of(ContactKind::bead_bead)] = to.bead_bead_channel_J - from.bead_bead_channel_J;
  for (std::size_t s = 0; s < setup.shapes.size() && s < to.surface_channel_J.size(); ++s)
    by_kind[index_of(contact_kind_of(setup, s))] +=
        to.surface_channel_J[s] - from.surface_channel_J[s];
  return by_kind;
}

std::vector<SurfaceFlow> surface_flows(const EnergyLedger& from, const EnergyLedger& to,
                                       const SceneSetup& setup) {
  std::vector<SurfaceFlow> flows;
  for (std::size_t s = 0; s < setup.shapes.size() && s < to.surface_work_J.size(); ++s) {
    const Shape& shape = setup.shapes[s];
    SurfaceFlow f;
    f.name = shape.name;
    if (shape.group >= 0) f.group = setup.groups[static_cast<std::size_t>(shape.group)].name;
    f.kind = contact_kind_of(setup, s);
    f.work_J = to.surface_work_J[s] - from.surface_work_J[s];
    f.channel_J = to.surface_channel_J[s] - from.surface_channel_J[s];
    flows.push_back(std::move(f));
  }
  return flows;
}

}  // namespace stirdem
