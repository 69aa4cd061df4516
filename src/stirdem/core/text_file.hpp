// SPDX-License-Identifier: MIT
#pragma once

#include <string>

namespace stirdem {

// The whole text of a file; InputError "<path>: cannot open the <what>" when it cannot be read.
std::string read_file_text(const std::string& path, const std::string& what);

}  // namespace stirdem
