// SPDX-License-Identifier: MIT
#include <fmt/format.h>

#include "cli/commands.hpp"
#include "stirdem/case/case_reader.hpp"
#include "stirdem/case/legacy_input.hpp"
#include "stirdem/case/mill_case.hpp"

namespace stirdem::cli {

void add_convert_command(CLI::App& app, int& exit_status) {
  auto* cmd =
      app.add_subcommand("convert", "convert a legacy mill-program input to a TOML case (stdout)");
  auto path = std::make_shared<std::string>();
  cmd->add_option("legacy_input", *path, "the mill program's variable script (.dat)")->required();
  cmd->callback([path, &exit_status] {
    const std::string toml = convert_legacy_input(read_file_text(*path, "legacy input"), *path);
    parse_mill_case(toml, *path + " (converted)");  // what it writes must be a valid case
    fmt::print("{}", toml);
    exit_status = 0;
  });
}

}  // namespace stirdem::cli
