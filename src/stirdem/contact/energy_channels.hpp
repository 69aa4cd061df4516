// SPDX-License-Identifier: MIT
#pragma once

// The energy channels, declared once: every way the contact model or the slurry takes
// mechanical energy from the particles (a loss), puts it in without a force doing work for it
// (model work), or the assumed flow of a slurry does work on them (work in). The
// kernel's increments, the ledger, the event totals, the chunk merge, the power sampler and
// every file and printout iterate this list. Energies are in J, their rates in W.
//
// Adding a channel: its value in `Channel` and its row in `kChannels` (a channel that a contact
// event totals goes before the first that it does not), then the code that produces it.

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

namespace stirdem {

enum class Channel : std::uint8_t {
  normal_damping,
  tangential_damping,
  sliding,
  rolling,
  stiffness_work,
  drag,
  rotational_drag,
  lubrication,
  fluid_work,
  fluid_stirring,
  fluid_viscous,
};

enum class ChannelRole : std::uint8_t { loss, model_work, work_in };
// Which part of the impact/shear split a loss belongs to (the wear models' input); the slurry's
// losses are in none of the contacts' modes.
enum class LossMode : std::uint8_t { normal, shear, rolling, fluid, none };

struct ChannelInfo {
  Channel channel;
  std::string_view name;  // in files: `<name>_J`, `<name>_W`
  ChannelRole role;
  LossMode mode;
  bool per_event;  // totalled per contact event (and so in the contact's state)
  std::string_view description;
};

inline constexpr std::array kChannels{
    ChannelInfo{Channel::normal_damping, "normal_damping", ChannelRole::loss, LossMode::normal,
                true, "normal dashpot"},
    ChannelInfo{Channel::tangential_damping, "tangential_damping", ChannelRole::loss,
                LossMode::shear, true, "tangential dashpot"},
    ChannelInfo{Channel::sliding, "sliding", ChannelRole::loss, LossMode::shear, true,
                "Coulomb slider of the tangential spring"},
    ChannelInfo{Channel::rolling, "rolling", ChannelRole::loss, LossMode::rolling, true,
                "rolling resistance (its dashpot and slider)"},
    ChannelInfo{Channel::stiffness_work, "stiffness_work", ChannelRole::model_work, LossMode::none,
                false,
                "energy put into the springs by a stiffness that varies with overlap (Mindlin "
                "k_t, Hertz EPSD k_r); zero for the linear law"},
    ChannelInfo{Channel::drag, "drag", ChannelRole::loss, LossMode::fluid, false,
                "the slurry's drag on the beads, F_d . (u - v)"},
    ChannelInfo{Channel::rotational_drag, "rotational_drag", ChannelRole::loss, LossMode::fluid,
                false, "the slurry's torque on spinning beads"},
    ChannelInfo{Channel::lubrication, "lubrication", ChannelRole::loss, LossMode::fluid, false,
                "the squeeze films between approaching beads and between beads and surfaces"},
    ChannelInfo{Channel::fluid_work, "fluid_work", ChannelRole::work_in, LossMode::none, false,
                "work of the slurry's assumed flow on the beads (drag at the flow's velocity "
                "and the pressure gradient that turns it); zero in fluid at rest. With the "
                "solved flow: that work less what the fluid's own balance gave (the exchange's "
                "mismatch)"},
    ChannelInfo{Channel::fluid_stirring, "fluid_stirring", ChannelRole::work_in, LossMode::none,
                false,
                "work of the stirrer on the solved fluid: the shaft's viscous torque and the "
                "pins' and discs' push"},
    ChannelInfo{Channel::fluid_viscous, "fluid_viscous", ChannelRole::loss, LossMode::fluid, false,
                "the solved fluid's viscous dissipation, on the grid and in the unresolved "
                "layers at the stirrer's parts"},
};
inline constexpr std::size_t kChannelCount = kChannels.size();

constexpr std::size_t index_of(Channel c) {
  return static_cast<std::size_t>(c);
}
constexpr const ChannelInfo& info(Channel c) {
  return kChannels[index_of(c)];
}

namespace detail {
constexpr bool channels_in_order() {
  for (std::size_t k = 0; k < kChannelCount; ++k)
    if (index_of(kChannels[k].channel) != k) return false;
  return true;
}
constexpr std::size_t count_event_channels() {
  std::size_t n = 0;
  while (n < kChannelCount && kChannels[n].per_event) ++n;
  for (std::size_t k = n; k < kChannelCount; ++k)
    if (kChannels[k].per_event) return kChannelCount + 1;  // not a prefix
  return n;
}
}  // namespace detail
static_assert(detail::channels_in_order(), "kChannels lists the channels in enum order");
inline constexpr std::size_t kEventChannelCount = detail::count_event_channels();
static_assert(kEventChannelCount <= kChannelCount,
              "the channels a contact event totals come first in kChannels");
// Those channels.
inline constexpr std::span<const ChannelInfo, kEventChannelCount> kEventChannels =
    std::span(kChannels).first<kEventChannelCount>();

// One value per channel (the first N channels), indexed by Channel.
template <std::size_t N>
struct ChannelValues {
  std::array<double, N> J{};

  double& operator[](Channel c) { return J[index_of(c)]; }
  double operator[](Channel c) const { return J[index_of(c)]; }
  template <std::size_t M>
  ChannelValues& operator+=(const ChannelValues<M>& o) {
    static_assert(M >= N);
    for (std::size_t k = 0; k < N; ++k) J[k] += o.J[k];
    return *this;
  }
  friend ChannelValues operator-(const ChannelValues& a, const ChannelValues& b) {
    ChannelValues d;
    for (std::size_t k = 0; k < N; ++k) d.J[k] = a.J[k] - b.J[k];
    return d;
  }
  // The sum over the channels of a role (in list order, so that every sum of the same channels
  // rounds the same way).
  template <class Pick>
  double sum_if(Pick&& pick) const {
    double s = 0.0;
    bool first = true;  // (a sum starts at its first term: no 0 + x)
    for (std::size_t k = 0; k < N; ++k)
      if (pick(kChannels[k])) {
        s = first ? J[k] : s + J[k];
        first = false;
      }
    return s;
  }
  double sum(ChannelRole role) const {
    return sum_if([role](const ChannelInfo& c) { return c.role == role; });
  }
  double losses() const { return sum(ChannelRole::loss); }
  double sum(LossMode mode) const {
    return sum_if(
        [mode](const ChannelInfo& c) { return c.role == ChannelRole::loss && c.mode == mode; });
  }
};
using ChannelEnergies = ChannelValues<kChannelCount>;
using EventEnergies = ChannelValues<kEventChannelCount>;

}  // namespace stirdem
