// SPDX-License-Identifier: MIT
#include "stirdem/output/checkpoint_file.hpp"

#include <fmt/format.h>
#include <zlib.h>

#include <fstream>
#include <sstream>

#include "stirdem/core/byte_stream.hpp"
#include "stirdem/core/error.hpp"

namespace stirdem {

namespace {

constexpr std::string_view kMagic{"STIRDEM\x1a", 8};

std::uint32_t crc32_of(std::string_view bytes) {
  uLong crc = crc32(0L, Z_NULL, 0);
  // (zlib takes a uInt length: feed it in pieces of at most 1 GiB.)
  for (std::size_t at = 0; at < bytes.size(); at += std::size_t{1} << 30) {
    const std::size_t n = std::min(bytes.size() - at, std::size_t{1} << 30);
    crc = crc32(crc, reinterpret_cast<const Bytef*>(bytes.data() + at), static_cast<uInt>(n));
  }
  return static_cast<std::uint32_t>(crc);
}

}  // namespace

void write_checkpoint(const std::filesystem::path& path, std::string_view payload) {
  ByteWriter header;
  header.bytes().append(kMagic);
  header.put(kCheckpointFormat);
  header.put_string(STIRDEM_VERSION);
  header.put(static_cast<std::uint64_t>(payload.size()));
  header.put(crc32_of(payload));
  const std::filesystem::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    out.write(header.bytes().data(), static_cast<std::streamsize>(header.bytes().size()));
    out.write(payload.data(), static_cast<std::streamsize>(payload.size()));
    out.flush();
    if (!out) throw std::runtime_error("cannot write " + tmp.string());
  }
  std::filesystem::rename(tmp, path);
}

std::string read_checkpoint(const std::filesystem::path& path) {
  const std::string where = path.string();
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(where + ": cannot open the checkpoint");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  const std::string bytes = std::move(buffer).str();
  if (bytes.size() < kMagic.size() || std::string_view(bytes).substr(0, kMagic.size()) != kMagic)
    throw InputError(where + ": not a stirdem checkpoint");
  try {
    ByteReader r(std::string_view(bytes).substr(kMagic.size()), where);
    const auto format = r.get<std::uint32_t>();
    if (format != kCheckpointFormat)
      throw InputError(fmt::format("{}: a checkpoint of format {}; this stirdem reads format {}",
                                   where, format, kCheckpointFormat));
    const std::string version = r.get_string();
    if (version != STIRDEM_VERSION)
      throw InputError(fmt::format("{}: a checkpoint of stirdem {}; this is stirdem {}", where,
                                   version, STIRDEM_VERSION));
    const auto length = r.get<std::uint64_t>();
    const auto crc = r.get<std::uint32_t>();
    const std::string_view rest = r.all().substr(r.offset());
    if (rest.size() != length)
      throw InputError(
          fmt::format("{}: truncated or padded: {} bytes of payload, the header says {}", where,
                      rest.size(), length));
    if (crc32_of(rest) != crc)
      throw InputError(where + ": corrupt: its checksum does not match its bytes");
    return std::string(rest);
  } catch (const std::runtime_error& e) {
    if (dynamic_cast<const InputError*>(&e)) throw;
    throw InputError(where + ": truncated: the header ends early");
  }
}

}  // namespace stirdem
