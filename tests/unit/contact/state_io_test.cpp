// SPDX-License-Identifier: MIT
// A contact's state written to bytes and read back carries on exactly as the original: the same
// forces and energies, bit for bit, step after step (what a checkpoint needs).

#include <gtest/gtest.h>

#include <cstring>

#include "stirdem/contact/contact_kernel.hpp"
#include "stirdem/contact/state_io.hpp"

namespace stirdem {
namespace {

Material steel() {
  Material m;
  m.name = "steel";
  m.density_kg_m3 = 7800;
  m.youngs_modulus_Pa = 2e11;
  m.poisson_ratio = 0.3;
  return m;
}

// An oblique, spinning Hertz contact with EPSD rolling, at step k of a made-up approach.
ContactGeometry geometry(int k) {
  ContactGeometry g;
  g.normal = normalized(Vec3{0.1, 0.0, 1.0});
  g.overlap_m = 1e-6 * (1.0 + 0.3 * k - 0.01 * k * k);
  g.lever_i_m = g.lever_j_m = 0.002;
  g.effective_radius_m = 0.001;
  g.effective_mass_kg = 1e-4;
  g.rolling_inertia_kg_m2 = 1e-10;
  g.relative_velocity_m_s = g.predicted_relative_velocity_m_s = {0.3, 0.1 * k, -0.2};
  g.relative_angular_velocity_rad_s = g.predicted_relative_angular_velocity_rad_s = {5, -3, 1};
  return g;
}

bool same(const ContactOutcome& a, const ContactOutcome& b) {
  return std::memcmp(&a.force_on_i_N, &b.force_on_i_N, sizeof(Vec3)) == 0 &&
         std::memcmp(&a.rolling_torque_on_i_N_m, &b.rolling_torque_on_i_N_m, sizeof(Vec3)) == 0 &&
         a.energy_J.J == b.energy_J.J;
}

TEST(StateIo, ARestoredContactCarriesOnBitForBit) {
  ContactSpec spec;
  spec.law = NormalLaw::hertz;
  spec.restitution = 0.4;
  spec.sliding_friction = 0.3;
  spec.rolling = RollingModel::epsd;
  spec.rolling_friction = 0.1;
  const ContactModel m = resolve_contact(spec, steel(), steel());
  const double dt = 1e-7;
  ContactState st;
  RollingState rolling;
  for (int k = 0; k < 10; ++k)
    evaluate_contact<NormalLaw::hertz>(m, geometry(k), st, dt, k * dt, &rolling);
  std::string bytes;
  append_state(bytes, st, &rolling);
  EXPECT_EQ(bytes.size(), state_bytes(true));
  ContactState restored;
  RollingState restored_rolling;
  std::size_t at = 0;
  read_state(bytes, at, restored, &restored_rolling);
  EXPECT_EQ(at, bytes.size());
  EXPECT_TRUE(restored.history.active);
  EXPECT_GT(restored.event.max_strain_energy_J, 0.0);
  for (int k = 10; k < 20; ++k) {
    const ContactOutcome a =
        evaluate_contact<NormalLaw::hertz>(m, geometry(k), st, dt, k * dt, &rolling);
    const ContactOutcome b =
        evaluate_contact<NormalLaw::hertz>(m, geometry(k), restored, dt, k * dt, &restored_rolling);
    EXPECT_TRUE(same(a, b)) << "step " << k;
  }
  EXPECT_EQ(st.event.energy_J.J, restored.event.energy_J.J);
}

TEST(StateIo, TooFewBytesAreRefused) {
  std::string bytes;
  append_state(bytes, ContactState{}, nullptr);
  EXPECT_EQ(bytes.size(), state_bytes(false));
  bytes.pop_back();
  ContactState st;
  std::size_t at = 0;
  EXPECT_THROW(read_state(bytes, at, st, nullptr), std::runtime_error);
}

}  // namespace
}  // namespace stirdem
