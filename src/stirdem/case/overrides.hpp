// SPDX-License-Identifier: MIT
#pragma once

// `--set KEY=VALUE` on a case file: the option names dotted (`contact.sliding_friction`; an
// element of an array of tables as `species.1.mass_kg`, or `species.mass_kg` where the array has
// one), each value read as TOML (a bare word as a string: `run.mode=actual`) and checked as the
// file's own value would be: unknown tables and keys with the nearest known name, type, range.

#include <string>
#include <string_view>
#include <vector>

namespace stirdem {

struct OverriddenCase {
  std::string text;    // the case as TOML, the overrides in
  std::string source;  // the file's name and the overrides, for messages and the resolved case
};

// No overrides: the text and source unchanged.
OverriddenCase apply_overrides(std::string_view text, const std::string& source,
                               const std::vector<std::string>& sets);

}  // namespace stirdem
