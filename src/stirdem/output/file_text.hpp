// SPDX-License-Identifier: MIT
#pragma once

// Two small things every writer of text files needs: a file written whole (a temporary name,
// then renamed, so that a reader never sees half of it) and text made safe for XML and HTML.

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>

namespace stirdem {

// `bytes` into `path`, whole: written (and flushed) under a temporary name beside it,
// `.<name>.partial-<pid>` (hidden, this process's own), then renamed over it. A failed write
// removes the temporary and throws Error ("cannot write <path>"; an InputError where the user
// named the file); a failed rename throws std::filesystem::filesystem_error, naming both.
template <class Error = std::runtime_error>
void write_whole_file(const std::filesystem::path& path, std::string_view bytes) {
  const std::filesystem::path partial =
      path.parent_path() /
      ("." + path.filename().string() + ".partial-" + std::to_string(::getpid()));
  std::ofstream out(partial, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (!out) {
    std::error_code ignored;
    std::filesystem::remove(partial, ignored);
    throw Error("cannot write " + path.string());
  }
  std::filesystem::rename(partial, path);
}

// & < > " as entities.
inline std::string xml_escaped(std::string_view text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

}  // namespace stirdem
