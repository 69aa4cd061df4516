// SPDX-License-Identifier: MIT
// Every input the fuzz targets ever failed on (tests/data/fuzz/<target>/, kept by
// scripts/fuzz.sh) and every seed, replayed through the same entries: each gives a result or
// the contract's InputError, nothing else.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

#include "support/fuzz_entries.hpp"

namespace stirdem {
namespace {

namespace fs = std::filesystem;

std::string bytes_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Replays the kept inputs of `entry`, and the files of `seed_dir` whose names match.
std::size_t replay(const std::string& entry, const std::function<void(std::string_view)>& f,
                   const fs::path& seed_dir, const std::string& extension) {
  std::size_t n = 0;
  const fs::path kept = fs::path(STIRDEM_SOURCE_DIR) / "tests/data/fuzz" / entry;
  if (fs::exists(kept))
    for (const auto& e : fs::directory_iterator(kept)) {
      SCOPED_TRACE(e.path().string());
      EXPECT_NO_THROW(f(bytes_of(e.path())));
      ++n;
    }
  for (const auto& e : fs::recursive_directory_iterator(seed_dir))
    if (e.path().extension() == extension) {
      SCOPED_TRACE(e.path().string());
      EXPECT_NO_THROW(f(bytes_of(e.path())));
      ++n;
    }
  return n;
}

const fs::path examples = fs::path(STIRDEM_SOURCE_DIR) / "examples";

TEST(FuzzRegressions, CaseFiles) {
  EXPECT_GT(replay("case_file", fuzz::case_file, examples, ".toml"), 5u);
}
TEST(FuzzRegressions, LegacyInputs) {
  EXPECT_GT(replay("legacy_input", fuzz::legacy_input, examples, ".dat"), 0u);
}
TEST(FuzzRegressions, LabTables) {
  const fs::path lab = examples / "09_lab_data";
  EXPECT_GT(replay("mill_log", fuzz::mill_log, lab, ".tsv"), 0u);
  EXPECT_GT(replay("sieve_table", fuzz::sieve_table, lab, ".tsv"), 0u);
  EXPECT_GT(replay("wear_table", fuzz::wear_table, lab, ".tsv"), 0u);
}

}  // namespace
}  // namespace stirdem
