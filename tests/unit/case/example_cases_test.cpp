// SPDX-License-Identifier: MIT
// Every example's case is read as its kind of case (its geometry built, its charge drawn):
// an example that a change of the options broke fails here, not in a user's hands.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "stirdem/case/mill_case.hpp"
#include "stirdem/case/overrides.hpp"
#include "stirdem/case/scene_case.hpp"
#include "stirdem/core/error.hpp"
#include "stirdem/core/notice.hpp"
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

// The notices given while it lives.
struct NoticesCaught {
  NoticesCaught() = default;
  NoticesCaught(const NoticesCaught&) = delete;
  NoticesCaught& operator=(const NoticesCaught&) = delete;
  ~NoticesCaught() { set_notice_sink(before); }
  std::vector<std::string> lines;
  NoticeSink before = set_notice_sink([this](const std::string& l) { lines.push_back(l); });
};

// A key's old spelling is read as its new one, with a notice of where: example 12 with its
// counter-pins' depth under the old name is example 12.
TEST(ExampleCases, AKeysOldSpellingIsReadAsTheNewWithANotice) {
  const fs::path path =
      fs::path(STIRDEM_SOURCE_DIR) / "examples" / "12_lab_mill_counter_pins" / "case.toml";
  const std::string text = read_file_text(path.string(), "case file");
  const std::string key = "first_counter_pin_from_top_m = ";
  const std::size_t at = text.find("\n" + key) + 1;
  ASSERT_NE(at, 0u);
  const auto line =
      1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n');
  std::string old_text = text;
  old_text.replace(at, key.size(), "counter_pin_first_from_top_m = ");

  NoticesCaught notices;
  const MillCase now = parse_mill_case(text, "case.toml");
  EXPECT_TRUE(notices.lines.empty());
  const MillCase old = parse_mill_case(old_text, "case.toml");
  EXPECT_EQ(notices.lines, std::vector<std::string>{fmt::format(
                               "case.toml:{}:1: `mill.counter_pin_first_from_top_m` is now "
                               "`mill.first_counter_pin_from_top_m`; read as that",
                               line)});
  EXPECT_EQ(old.mill.counter_pin_first_from_top_m, 0.0955);
  EXPECT_EQ(resolved_case_toml(old), resolved_case_toml(now));

  // Both spellings: refused. An override under either replaces the file's.
  std::string both = old_text;
  both.insert(at, key + "0.09\n");
  EXPECT_THROW(parse_mill_case(both, "case.toml"), InputError);
  notices.lines.clear();
  const OverriddenCase set_new =
      apply_overrides(old_text, "case.toml", {"mill.first_counter_pin_from_top_m=0.09"});
  EXPECT_EQ(parse_mill_case(set_new.text, set_new.source).mill.counter_pin_first_from_top_m, 0.09);
  EXPECT_TRUE(notices.lines.empty());
  const OverriddenCase set_old =
      apply_overrides(text, "case.toml", {"mill.counter_pin_first_from_top_m=0.09"});
  EXPECT_EQ(parse_mill_case(set_old.text, set_old.source).mill.counter_pin_first_from_top_m, 0.09);
  EXPECT_EQ(notices.lines,
            std::vector<std::string>{
                "--set mill.counter_pin_first_from_top_m=0.09: `mill.counter_pin_first_from_top_m` "
                "is now `mill.first_counter_pin_from_top_m`; read as that"});
}

}  // namespace
}  // namespace stirdem
