// SPDX-License-Identifier: MIT
// A horizontal mill is the vertical mill turned: the same charge and stirrer, with gravity
// turned with them, follow the same paths, turned, and the stirrer does the same work. What a
// horizontal chamber adds (the turn of every wall, pin, disc mesh and of the stirrer's axis) is
// then checked against the vertical mill's physics, which the other tests verify.

#include <gtest/gtest.h>

#include <cstdio>
#include <vector>

#include "stirdem/app/mill_job.hpp"
#include "stirdem/case/mill_case.hpp"
#include "support/cli.hpp"

namespace stirdem {
namespace {

void expect_turned_alike(const std::string& text, const char* name) {
  // Gravity along -z of the world is along +x of the horizontal mill's own frame.
  const MillCase v =
      parse_mill_case(test::with(text, "[run]", "[run]\ngravity_m_s2 = [9.81, 0, 0]"), "v.toml");
  const MillCase h =
      parse_mill_case(test::with(text, "[mill]", "[mill]\naxis = \"horizontal\""), "h.toml");
  ASSERT_EQ(v.settings.time_step_s, h.settings.time_step_s);
  Simulation sv(v.setup, v.settings);
  Simulation sh(h.setup, h.settings);
  fill_mill(sv, v);
  const ParticleStore& pv = sv.particles();
  // (Stores are kept in their own spatial orders: particles are matched by id.)
  auto by_id = [](const ParticleStore& p) {
    std::vector<std::size_t> at(p.size());
    for (std::size_t i = 0; i < p.size(); ++i) at[p.id[i]] = i;
    return at;
  };
  for (std::size_t i : by_id(pv))
    sh.add_particle({h.mill.to_world(pv.position_m[i]), {}, {}, pv.radius_m[i], pv.material[i]});
  sv.initialize();
  sh.initialize();
  // 1500 steps (12 ms): the charge falls toward the wall in some hundred contacts, the stirrer
  // turning through 0.4 rad. (The two differ in the order of the sums, by 1e-19 m at first;
  // the contacts double that every 100 steps or so, as in any granular flow: 1e-13 m here,
  // 1e-6 m by 4000 steps. A part turned wrongly differs by its size at once.)
  for (int k = 0; k < 1500; ++k) {
    sv.step();
    sh.step();
  }
  const ParticleStore& ph = sh.particles();
  const std::vector<std::size_t> iv = by_id(pv), ih = by_id(ph);
  double worst_m = 0.0, worst_w = 0.0;
  for (std::size_t id = 0; id < pv.size(); ++id) {
    const std::size_t a = iv[id], b = ih[id];
    worst_m = std::max(worst_m, norm(h.mill.to_world(pv.position_m[a]) - ph.position_m[b]));
    worst_w = std::max(worst_w, norm(h.mill.to_world(pv.angular_velocity_rad_s[a]) -
                                     ph.angular_velocity_rad_s[b]));
  }
  const double work_v = sv.ledger().work_in_J(), work_h = sh.ledger().work_in_J();
  EXPECT_LT(worst_m, 1e-11) << name;
  EXPECT_LT(worst_w, 1e-5) << name;  // (of spins up to about 100 rad/s)
  EXPECT_GT(work_v, 0.0) << name;
  EXPECT_NEAR(work_h / work_v, 1.0, 1e-9) << name;
  EXPECT_GT(sv.ledger().dissipated_J(), 0.0) << name;
  std::printf(
      "[measured] %s, vertical vs horizontal after 1500 steps: positions within %.2g m, "
      "spins within %.2g rad/s, stirrer work %.6g vs %.6g J\n",
      name, worst_m, worst_w, work_v, work_h);
}

TEST(HorizontalMill, IsTheVerticalMillTurned) {
  const std::string small = test::read_text(test::example("08_small_pin_mill"));
  expect_turned_alike(small, "pins");
  expect_turned_alike(test::small_disc_mill(), "slotted discs");
}

}  // namespace
}  // namespace stirdem
