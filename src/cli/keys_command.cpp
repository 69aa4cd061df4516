// SPDX-License-Identifier: MIT
#include <fmt/format.h>

#include "cli/commands.hpp"
#include "stirdem/case/case_schema.hpp"

namespace stirdem::cli {

void add_keys_command(CLI::App& app, int& exit_status) {
  auto* cmd = app.add_subcommand(
      "keys", "every key a case file may hold: default, type, range, unit and what it does");
  auto kind = std::make_shared<std::string>("mill");
  cmd->add_option("kind", *kind, "mill or scene (default: mill)")
      ->check(CLI::IsMember({"mill", "scene"}));
  cmd->callback([kind, &exit_status] {
    const CaseKind k = *kind == "mill" ? CaseKind::mill : CaseKind::scene;
    fmt::print("# The keys of a {} case (stirdem keys {}); defaults as written.\n", *kind, *kind);
    for (const TableSpec& t : case_schema(k)) fmt::print("\n{}", table_reference(t));
    exit_status = 0;
  });
}

}  // namespace stirdem::cli
