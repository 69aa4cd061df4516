// SPDX-License-Identifier: MIT
// One libFuzzer target: the bytes go to the entry named by STIRDEM_FUZZ_ENTRY
// (tests/support/fuzz_entries.hpp). fuzz/CMakeLists.txt builds one target per entry.

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "support/fuzz_entries.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  stirdem::fuzz::STIRDEM_FUZZ_ENTRY(std::string_view(reinterpret_cast<const char*>(data), size));
  return 0;
}
