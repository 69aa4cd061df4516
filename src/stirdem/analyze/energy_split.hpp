// SPDX-License-Identifier: MIT
#pragma once

// Where the energy went between two ledgers: by contact kind and by surface.

#include <array>
#include <string>
#include <vector>

#include "stirdem/contact/contact_kind.hpp"
#include "stirdem/dynamics/energy_ledger.hpp"
#include "stirdem/scene/scene.hpp"

namespace stirdem {

// The kind of the contacts of a shape: with a shape of a turning group, bead_stirrer.
ContactKind contact_kind_of(const SceneSetup& setup, std::size_t shape);

// The channels of each contact kind between two ledgers (bead-bead from the ledger's own
// sums, the others the sums of their surfaces).
std::array<ChannelEnergies, kContactKindCount> channels_by_kind(const EnergyLedger& from,
                                                                const EnergyLedger& to,
                                                                const SceneSetup& setup);

// One surface (shape) between two ledgers: the work it did on the particles and the channels
// of its contacts.
struct SurfaceFlow {
  std::string name;
  std::string group;  // empty: static
  ContactKind kind = ContactKind::bead_wall;
  double work_J = 0.0;
  ChannelEnergies channel_J;
};
std::vector<SurfaceFlow> surface_flows(const EnergyLedger& from, const EnergyLedger& to,
                                       const SceneSetup& setup);

}  // namespace stirdem
