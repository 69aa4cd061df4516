// SPDX-License-Identifier: MIT
#include "stirdem/core/error.hpp"

#include <fmt/format.h>

namespace stirdem {

std::string SourceLocation::prefix() const {
  if (line > 0 && column > 0) return fmt::format("{}:{}:{}: ", file, line, column);
  if (line > 0) return fmt::format("{}:{}: ", file, line);
  if (!file.empty()) return file + ": ";
  return {};
}

}  // namespace stirdem
