// SPDX-License-Identifier: MIT
#pragma once

#include <string>
#include <string_view>

namespace stirdem {

// The seed's mill-program input (a "variable script": one value per line, `value ; comment`,
// where a line may hold further `;`-separated alternatives after the value) as a stirdem mill
// case in TOML. Every line must be there and parse; an error names the line and the field.
std::string convert_legacy_input(std::string_view text, const std::string& source);

}  // namespace stirdem
