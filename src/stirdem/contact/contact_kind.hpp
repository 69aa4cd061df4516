// SPDX-License-Identifier: MIT
#pragma once

// The kinds of contact, declared once with the one name every file and printout uses.

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace stirdem {

enum class ContactKind : std::uint8_t { bead_bead, bead_wall, bead_stirrer };

struct ContactKindInfo {
  ContactKind kind;
  std::string_view name;
  std::string_view description;
};

inline constexpr std::array kContactKinds{
    ContactKindInfo{ContactKind::bead_bead, "bead_bead", "two particles"},
    ContactKindInfo{ContactKind::bead_wall, "bead_wall", "a particle and a static shape"},
    ContactKindInfo{ContactKind::bead_stirrer, "bead_stirrer",
                    "a particle and a moving shape (a stirrer, a paddle, any turning group)"},
};
inline constexpr std::size_t kContactKindCount = kContactKinds.size();

constexpr std::size_t index_of(ContactKind k) {
  return static_cast<std::size_t>(k);
}
constexpr std::string_view name_of(ContactKind k) {
  return kContactKinds[index_of(k)].name;
}

}  // namespace stirdem
