// SPDX-License-Identifier: MIT
#include "stirdem/contact/contact_law_registry.hpp"

#include <array>
#include <stdexcept>

namespace stirdem {

namespace {

constexpr std::array kRegistry{
    LawEntry{LawSlot::normal, "law", "linear", static_cast<int>(NormalLaw::linear),
             "linear spring-dashpot (Cundall & Strack 1979)"},
    LawEntry{LawSlot::normal, "law", "hertz_mindlin", static_cast<int>(NormalLaw::hertz),
             "Hertz normal spring (Johnson 1985) with Mindlin's no-slip tangential stiffness"},
    LawEntry{LawSlot::damping, "tangential_damping", "from_stiffness",
             static_cast<int>(TangentialDamping::from_stiffness),
             "gamma_t = (the normal damping factor) sqrt(m* k_t) (EDEM, LIGGGHTS hertz)"},
    LawEntry{LawSlot::damping, "tangential_damping", "equal_normal",
             static_cast<int>(TangentialDamping::equal_normal),
             "gamma_t = gamma_n (LIGGGHTS hooke)"},
    LawEntry{LawSlot::damping, "tangential_damping", "ratio",
             static_cast<int>(TangentialDamping::ratio),
             "gamma_t = tangential_damping_ratio gamma_n (LAMMPS)"},
    LawEntry{LawSlot::rolling, "rolling", "none", static_cast<int>(RollingModel::none),
             "no rolling resistance"},
    LawEntry{LawSlot::rolling, "rolling", "constant_torque",
             static_cast<int>(RollingModel::constant_torque),
             "constant directional torque (Ai et al. 2011 model A, EDEM's default)"},
    LawEntry{LawSlot::rolling, "rolling", "epsd", static_cast<int>(RollingModel::epsd),
             "elastic-plastic spring-dashpot (Ai et al. 2011 model C, LIGGGHTS epsd)"},
    LawEntry{LawSlot::convention, "convention", "stirdem",
             static_cast<int>(ContactConvention::stirdem),
             "the Coulomb limit on the whole tangential force, the scheme's restitution corrected"},
    LawEntry{LawSlot::convention, "convention", "liggghts",
             static_cast<int>(ContactConvention::liggghts),
             "LIGGGHTS 3.8's: the limit on the spring only, the dashpot added while sticking"},
};

}  // namespace

std::span<const LawEntry> contact_law_registry() {
  return kRegistry;
}

std::vector<std::string> law_keywords(std::string_view option) {
  std::vector<std::string> keywords;
  for (const LawEntry& e : kRegistry)
    if (e.option == option) keywords.emplace_back(e.keyword);
  return keywords;
}

const LawEntry& law_entry(std::string_view option, std::string_view keyword) {
  for (const LawEntry& e : kRegistry)
    if (e.option == option && e.keyword == keyword) return e;
  throw std::invalid_argument("no contact law keyword \"" + std::string(keyword) + "\" for " +
                              std::string(option));
}

std::string_view law_keyword(LawSlot slot, int value) {
  for (const LawEntry& e : kRegistry)
    if (e.slot == slot && e.value == value) return e.keyword;
  return "?";
}

}  // namespace stirdem
