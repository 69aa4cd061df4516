// SPDX-License-Identifier: MIT
// A checkpoint of another format (one written before the couplings' sections, say) is refused
// in one line that names the file and both formats.

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "stirdem/core/error.hpp"
#include "stirdem/output/checkpoint_file.hpp"

namespace stirdem {
namespace {

namespace fs = std::filesystem;

TEST(CheckpointFile, OneOfTheFormatBeforeIsRefusedNamingBoth) {
  const fs::path path = fs::temp_directory_path() / "stirdem-checkpoint-format.bin";
  write_checkpoint(path, "the state");
  EXPECT_EQ(read_checkpoint(path), "the state");
  std::string bytes;
  {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    bytes = s.str();
  }
  const std::uint32_t before = kCheckpointFormat - 1;
  std::memcpy(bytes.data() + 8, &before, sizeof before);  // (after the 8 bytes of the magic)
  std::ofstream(path, std::ios::binary) << bytes;
  try {
    read_checkpoint(path);
    FAIL() << "read";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what, path.string() + ": a checkpoint of format " + std::to_string(before) +
                        "; this stirdem reads format " + std::to_string(kCheckpointFormat));
  }
  fs::remove(path);
}

}  // namespace
}  // namespace stirdem
