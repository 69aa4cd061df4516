// SPDX-License-Identifier: MIT
#include "stirdem/core/text_file.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "stirdem/core/error.hpp"

namespace stirdem {

std::string read_file_text(const std::string& path, const std::string& what) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError(path + ": a directory, expected the " + what + " (a file)");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open the " + what);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace stirdem
