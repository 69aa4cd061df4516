// SPDX-License-Identifier: MIT
#pragma once

// The one place where the case file's contact keywords meet the kernel's slots (as LAMMPS's
// gran_sub_mod_register.cpp). Each row names a keyword, the option it is a value of, the slot
// it fills and the slot's value; the case schema takes its choices from here and the case
// reader maps keywords through it. Adding a law: its row here, its slot function in
// contact_kernel.hpp, and (for a normal law) its branch in `with_normal_law`.

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "stirdem/contact/contact_model.hpp"

namespace stirdem {

// The kernel's slots, in the order it composes them.
enum class LawSlot { normal, damping, friction_limit, tangential, rolling, convention };

struct LawEntry {
  LawSlot slot;
  std::string_view option;   // the [contact] key whose value the keyword is
  std::string_view keyword;  // the value in the case file
  int value;                 // the slot's enum value (NormalLaw, TangentialDamping, RollingModel,
                             // ContactConvention)
  std::string_view description;
};

std::span<const LawEntry> contact_law_registry();

// The keywords of an option, in registry order (the schema's choices).
std::vector<std::string> law_keywords(std::string_view option);
// The entry of an option's keyword (the schema has checked that it is one).
const LawEntry& law_entry(std::string_view option, std::string_view keyword);
// The keyword of a slot's value, for messages and the resolved case.
std::string_view law_keyword(LawSlot slot, int value);

// Calls f(std::integral_constant<NormalLaw, law>{}) with the law as a compile-time value: the
// kernel is instantiated per normal law and dispatched once per pass, never per contact.
template <class F>
decltype(auto) with_normal_law(NormalLaw law, F&& f) {
  switch (law) {
    case NormalLaw::hertz:
      return f(std::integral_constant<NormalLaw, NormalLaw::hertz>{});
    case NormalLaw::linear:
      break;
  }
  return f(std::integral_constant<NormalLaw, NormalLaw::linear>{});
}

}  // namespace stirdem
