// SPDX-License-Identifier: MIT
#pragma once

// Parts of summary.json that scene and mill runs share.

#include <array>
#include <nlohmann/json.hpp>
#include <string>

#include "stirdem/analyze/energy_split.hpp"
#include "stirdem/engine/simulation.hpp"

namespace stirdem {

// The share of the step's time by phase.
nlohmann::json phase_share_json(const PhaseTimes& phases);
// {"<channel>": value / per_s, ...} for the loss channels, with their "total".
nlohmann::json losses_json(const ChannelEnergies& values, double per_s);
// {"<kind>": value, ...}, one value per contact kind.
template <class T>
nlohmann::json by_kind_json(const std::array<T, kContactKindCount>& values) {
  nlohmann::json j = nlohmann::json::object();
  for (const ContactKindInfo& k : kContactKinds) j[std::string(k.name)] = values[index_of(k.kind)];
  return j;
}
// {"<kind>": losses_json, ...}.
nlohmann::json kinds_json(const std::array<ChannelEnergies, kContactKindCount>& by_kind,
                          double per_s);
// [{"name", "group", "kind", "work_<unit>", "dissipation_<unit>": losses_json}, ...], one per
// surface, the energies divided by `per_s` (a window's length, for rates; 1 for J).
nlohmann::json surfaces_json(const std::vector<SurfaceFlow>& flows, double per_s,
                             const std::string& unit);

}  // namespace stirdem
