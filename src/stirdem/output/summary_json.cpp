// SPDX-License-Identifier: MIT
#include "stirdem/output/summary_json.hpp"

namespace stirdem {

nlohmann::json phase_share_json(const PhaseTimes& phases) {
  const double total = phases.total();
  auto share = [&](double t) { return total > 0.0 ? t / total : 0.0; };
  return {{"neighbor", share(phases.neighbor_s)},
          {"bead_bead_contacts", share(phases.pair_contacts_s)},
          {"bead_wall_contacts", share(phases.wall_contacts_s)},
          {"integration", share(phases.integration_s)},
          {"coupling", share(phases.coupling_s)}};
}

nlohmann::json losses_json(const ChannelEnergies& values, double per_s) {
  nlohmann::json j = {{"total", values.losses() / per_s}};
  for (const ChannelInfo& c : kChannels)
    if (c.role == ChannelRole::loss) j[std::string(c.name)] = values[c.channel] / per_s;
  return j;
}

nlohmann::json kinds_json(const std::array<ChannelEnergies, kContactKindCount>& by_kind,
                          double per_s) {
  nlohmann::json j = nlohmann::json::object();
  for (const ContactKindInfo& k : kContactKinds)
    j[std::string(k.name)] = losses_json(by_kind[index_of(k.kind)], per_s);
  return j;
}

nlohmann::json surfaces_json(const std::vector<SurfaceFlow>& flows, double per_s,
                             const std::string& unit) {
  nlohmann::json j = nlohmann::json::array();
  for (const SurfaceFlow& f : flows)
    j.push_back({{"name", f.name},
                 {"group", f.group},
                 {"kind", std::string(name_of(f.kind))},
                 {"work_" + unit, f.work_J / per_s},
                 {"dissipation_" + unit, losses_json(f.channel_J, per_s)}});
  return j;
}

}  // namespace stirdem
