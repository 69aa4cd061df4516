// SPDX-License-Identifier: MIT
#pragma once

#include <numbers>

namespace stirdem {

inline constexpr double pi = std::numbers::pi;
inline constexpr double standard_gravity_m_s2 = 9.80665;

inline constexpr double rpm_to_rad_s(double rpm) {
  return rpm * 2.0 * pi / 60.0;
}

}  // namespace stirdem
