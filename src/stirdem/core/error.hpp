// SPDX-License-Identifier: MIT
#pragma once

#include <stdexcept>
#include <string>

namespace stirdem {

// An error in what the user gave us (a case file, a data file, an option).
// The message is one line that names the file, line or field and what was expected;
// the program prints it as it is and exits with status 2.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

// Where in a file a value came from, for messages like "case.toml:12:5: ...".
struct SourceLocation {
  std::string file;
  int line = 0;
  int column = 0;

  std::string prefix() const;
};

}  // namespace stirdem
