// SPDX-License-Identifier: MIT
// The legacy mill-program input: converted to the same resolved case as the equivalent TOML
// file, and every broken line named.

#include <gtest/gtest.h>

#include "stirdem/case/legacy_input.hpp"
#include "stirdem/case/mill_case.hpp"
#include "stirdem/core/error.hpp"
#include "support/cli.hpp"

namespace stirdem {
namespace {

const std::string seed_file =
    std::string(STIRDEM_SOURCE_DIR) + "/examples/07_legacy_input/StirrExp1.dat";

// The resolved case without its first lines (which name the source file).
std::string body(const MillCase& c) {
  const std::string text = resolved_case_toml(c);
  return text.substr(text.find("\n[mill]"));
}

TEST(LegacyInput, ConvertsToTheSameCaseAsTheEquivalentToml) {
  const MillCase converted = parse_mill_case(
      convert_legacy_input(test::read_text(seed_file), "StirrExp1.dat"), "converted");
  const std::string toml_path =
      std::string(STIRDEM_SOURCE_DIR) + "/examples/07_legacy_input/StirrExp1.toml";
  const MillCase written = read_mill_case(toml_path);
  EXPECT_EQ(body(converted), body(written));
  // What the seed file says, as the case has it.
  EXPECT_DOUBLE_EQ(converted.mill.chamber_diameter_m, 0.180);
  EXPECT_EQ(converted.mill.pin_count, 4);
  EXPECT_DOUBLE_EQ(converted.mill.speed_rpm, 404);
  EXPECT_EQ(converted.mode, "demo");
  EXPECT_DOUBLE_EQ(converted.class_width_J, 0.05);
  ASSERT_EQ(converted.species.size(), 2u);
  EXPECT_DOUBLE_EQ(converted.species[0].sizes.min_diameter_m, 0.004);
  EXPECT_DOUBLE_EQ(converted.species[0].sizes.max_diameter_m, 0.006);
  EXPECT_DOUBLE_EQ(converted.species[1].density_kg_m3, 2670);
}

std::string message_for(const std::string& text) {
  try {
    convert_legacy_input(text, "bad.dat");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(LegacyInput, EveryBadLineIsNamed) {
  std::string text = test::read_text(seed_file);
  std::string bad = text;
  bad.replace(bad.find("4 ;Number of Pins"), 1, "4.5");
  EXPECT_EQ(message_for(bad),
            "bad.dat:7: expected the number of pins (a whole number), got \"4.5\"");
  bad = text;
  bad.replace(bad.find("404;"), 3, "fast");
  EXPECT_EQ(message_for(bad),
            "bad.dat:11: expected the rotation speed (rpm) (a number), got \"fast\"");
  bad = text.substr(0, text.find("0 ; Type 0"));
  EXPECT_EQ(message_for(bad),
            "bad.dat:27: the file ends here; expected line 28 with the type (0 demo, 1 actual)");
  bad = text;
  bad.replace(bad.find("0 ; Type 0"), 1, "2");
  EXPECT_EQ(message_for(bad), "bad.dat:28: expected the type (0 demo, 1 actual), got 2");
}

}  // namespace
}  // namespace stirdem
