// SPDX-License-Identifier: MIT
// The step a mill case gets: run.steps_per_contact, its default and least, the dashpots'
// stability limit, and the scheme's restitution correction made at the case's own step.

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "stirdem/case/mill_case.hpp"
#include "stirdem/core/error.hpp"
#include "stirdem/core/text_file.hpp"

namespace stirdem {
namespace {

std::string demo_case(const std::string& run_keys, double restitution = 0.2) {
  std::string text = read_file_text(
      std::string(STIRDEM_SOURCE_DIR) + "/examples/05_lab_mill_demo/case.toml", "case file");
  text.replace(text.find("restitution = 0.2"), 17, "restitution = " + std::to_string(restitution));
  text.replace(text.find("[run]"), 5, "[run]\n" + run_keys);
  return text;
}

std::string refusal(const std::string& run_keys) {
  try {
    parse_mill_case(demo_case(run_keys), "case.toml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(TimeStepRule, TheStepIsTheShortestContactOverTheStepsAsked) {
  const MillCase c = parse_mill_case(demo_case("steps_per_contact = 25"), "case.toml");
  EXPECT_NEAR(c.steps_per_contact, 25.0, 1e-9);
  EXPECT_NEAR(c.settings.time_step_s * 25.0 / c.time_step_limit.shortest_contact_s, 1.0, 1e-12);
}

TEST(TimeStepRule, TheDefaultIsTheLeastOrTheMarginOverTheDashpotsLimit) {
  // Linear law: the tangential dashpot's limit is 7 ln(1/e) steps per contact
  // (docs/theory/contact-laws.md), whatever the masses.
  for (double e : {0.2, 0.1}) {
    const MillCase c = parse_mill_case(demo_case("", e), "case.toml");
    const double limit = 7.0 * std::log(1.0 / e);
    EXPECT_NEAR(c.time_step_limit.stable_steps_per_contact(), limit, 1e-9 * limit) << e;
    EXPECT_NE(c.time_step_limit.stability_dashpot.find("tangential"), std::string::npos);
    EXPECT_NEAR(c.steps_per_contact, std::max(default_steps_per_contact, stability_margin * limit),
                1e-9)
        << e;
  }
}

TEST(TimeStepRule, FewerStepsThanTheLeastOrTheStableAreRefused) {
  const std::string least = refusal("steps_per_contact = 14");
  EXPECT_NE(least.find("run.steps_per_contact: 14 steps per contact"), std::string::npos) << least;
  EXPECT_NE(least.find("fewer than the least, 16"), std::string::npos) << least;
  const std::string unstable = refusal("steps_per_contact = 10");
  EXPECT_NE(unstable.find("beads-beads tangential dashpot is unstable below 11.27"),
            std::string::npos)
      << unstable;
  const std::string seconds = refusal("time_step_s = 6e-6");
  EXPECT_NE(seconds.find("run.time_step_s: 6e-06 s gives"), std::string::npos) << seconds;
  EXPECT_NE(refusal("steps_per_contact = 20\ntime_step_s = 1e-6").find("not both"),
            std::string::npos);
  // For measuring a step's bias (validation/step_accuracy.py).
  EXPECT_EQ(refusal("steps_per_contact = 10\nallow_any_step = true"), "");
}

TEST(TimeStepRule, TheRestitutionCorrectionIsMadeAtTheCasesStep) {
  // The one-dimensional impact of the engine's scheme rebounds as at 1000 steps per contact
  // (e to 1e-5), averaged over where in a step it begins, at the case's 18 steps per contact.
  const MillCase c = parse_mill_case(demo_case("steps_per_contact = 18"), "case.toml");
  const int beads = c.species.front().material;
  const ContactModel& m = c.setup.contacts.get(beads, beads);
  EXPECT_NEAR(scheme_restitution(m, 18.0) / m.restitution, 1.0, 2e-5);
  EXPECT_NE(m.damping_step_correction, damping_step_correction(m, 20.0));
}

}  // namespace
}  // namespace stirdem
