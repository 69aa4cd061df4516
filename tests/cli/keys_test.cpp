// SPDX-License-Identifier: MIT
// `stirdem keys`: the case reference comes from the option table itself, and
// docs/case-reference.md is what it prints now.

#include <gtest/gtest.h>

#include <filesystem>

#include "support/cli.hpp"

namespace stirdem {
namespace {

TEST(Keys, TheCaseReferenceIsUpToDate) {
  const test::CommandResult r = test::run_stirdem("keys --markdown");
  ASSERT_EQ(r.exit_status, 0);
  const std::string file =
      test::read_text(std::filesystem::path(STIRDEM_SOURCE_DIR) / "docs" / "case-reference.md");
  EXPECT_TRUE(r.output == file)
      << "docs/case-reference.md is out of date: ./build/release/src/stirdem keys --markdown > "
         "docs/case-reference.md";
  // Every table of both kinds, the slurry's included.
  for (const char* table :
       {"### `[mill]`", "### `[[species]]`", "### `[slurry]`", "### `[[particle]]`"})
    EXPECT_NE(r.output.find(table), std::string::npos) << table;
}

TEST(Keys, OneTableOrAClearRefusal) {
  const test::CommandResult one = test::run_stirdem("keys mill slurry");
  EXPECT_EQ(one.exit_status, 0);
  EXPECT_EQ(one.output.rfind("\n[slurry]  # ", 0), 0u) << one.output;
  EXPECT_NE(one.output.find("film_gap_m = (optional)"), std::string::npos);
  const test::CommandResult none = test::run_stirdem("keys scene slury");
  EXPECT_EQ(none.exit_status, 2);
  EXPECT_NE(none.output.find("a scene case has no table [slury] (it has run, output,"),
            std::string::npos)
      << none.output;
}

}  // namespace
}  // namespace stirdem
