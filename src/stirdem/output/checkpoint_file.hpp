// SPDX-License-Identifier: MIT
#pragma once

// The checkpoint file of a run (checkpoint.bin in its run directory): a header, then the
// payload that the job writes (its stage, the simulation, the recorders' sums):
//   "STIRDEM\x1a", format version (u32), stirdem version (u64 length + text),
//   payload length (u64), CRC-32 of the payload (u32, zlib), payload.
// Little-endian, as byte_stream.hpp writes. Written whole or not at all (a temporary file,
// then rename), so a run killed while writing keeps the one before.

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace stirdem {

inline constexpr std::uint32_t kCheckpointFormat =
    3;  // 2: a coupling's state in a section of its own; 3: the solved slurry's channels and store

void write_checkpoint(const std::filesystem::path& path, std::string_view payload);
// The payload; InputError naming the file when it is not a checkpoint, of another format or
// stirdem version, truncated, or its checksum does not match.
std::string read_checkpoint(const std::filesystem::path& path);

}  // namespace stirdem
