// SPDX-License-Identifier: MIT
// Every example's case is read as its kind of case (its geometry built, its charge drawn):
// an example that a change of the options broke fails here, not in a user's hands.

#include <gtest/gtest.h>

#include <filesystem>

#include "stirdem/case/mill_case.hpp"
#include "stirdem/case/scene_case.hpp"
#include "stirdem/core/text_file.hpp"

namespace stirdem {
namespace {

namespace fs = std::filesystem;

TEST(ExampleCases, EveryExampleIsRead) {
  int read = 0;
  for (const fs::directory_entry& e :
       fs::directory_iterator(fs::path(STIRDEM_SOURCE_DIR) / "examples")) {
    const fs::path path = e.path() / "case.toml";
    if (!fs::exists(path)) continue;
    const std::string text = read_file_text(path.string(), "case file");
    if (is_mill_case(text, path.string())) {
      const MillCase c = read_mill_case(path.string());
      EXPECT_GT(c.particle_count(), 0u) << path;
      EXPECT_GT(c.mill.free_volume_m3(), 0.0) << path;
    } else {
      EXPECT_NO_THROW(read_scene_case(path.string())) << path;
    }
    ++read;
  }
  EXPECT_GE(read, 12);
}

}  // namespace
}  // namespace stirdem
