// SPDX-License-Identifier: MIT
#pragma once

// The couplings a run can have, one of them chosen by its settings: the list the engine's pass
// is instantiated for (`with_coupling`, as `with_normal_law` for the laws). A new coupling is a
// class with the hooks of coupling.hpp, its alternative here and its case in make_coupling.

#include <span>
#include <variant>

#include "stirdem/coupling/assumed_slurry.hpp"
#include "stirdem/coupling/gravity_only.hpp"
#include "stirdem/coupling/solved_slurry.hpp"
#include "stirdem/scene/scene.hpp"

namespace stirdem {

using AnyCoupling = std::variant<GravityOnly, AssumedSlurry, SolvedSlurry>;
static_assert(Coupling<GravityOnly> && Coupling<AssumedSlurry> && Coupling<SolvedSlurry>);

// The coupling of a run of these settings (`shapes`: its shapes, placed).
AnyCoupling make_coupling(const SimulationSettings& settings, std::span<const PlacedShape> shapes);

// f(coupling) for the coupling that `c` holds, as its own type.
template <class F>
decltype(auto) with_coupling(AnyCoupling& c, F&& f) {
  return std::visit(std::forward<F>(f), c);
}
template <class F>
decltype(auto) with_coupling(const AnyCoupling& c, F&& f) {
  return std::visit(std::forward<F>(f), c);
}

}  // namespace stirdem
