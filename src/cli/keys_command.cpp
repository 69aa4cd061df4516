// SPDX-License-Identifier: MIT
#include <fmt/format.h>

#include "cli/commands.hpp"
#include "stirdem/case/case_schema.hpp"

namespace stirdem::cli {

void add_keys_command(CLI::App& app, int& exit_status) {
  auto* cmd = app.add_subcommand(
      "keys", "every key a case file may hold: default, type, range, unit and what it does");
  auto kind = std::make_shared<std::string>("mill");
  auto table = std::make_shared<std::string>();
  auto markdown = std::make_shared<bool>(false);
  cmd->add_option("kind", *kind, "mill or scene (default: mill)")
      ->check(CLI::IsMember({"mill", "scene"}));
  cmd->add_option("table", *table, "only this table (e.g. slurry, run, contact.pair)");
  cmd->add_flag("--markdown", *markdown,
                "the reference of both kinds of case as Markdown (docs/case-reference.md)");
  cmd->callback([kind, table, markdown, &exit_status] {
    if (*markdown) {
      fmt::print(
          "# Case keys\n\nEvery key of a mill case and of a scene case: its default, type and "
          "range, unit and what it does. Generated from the option table that reads the cases "
          "(`stirdem keys --markdown > docs/case-reference.md`); a test fails when this file is "
          "out of date. `stirdem keys [mill|scene] [TABLE]` prints the same as TOML.\n");
      for (const auto& [k, title] :
           {std::pair{CaseKind::mill, "Mill cases"}, std::pair{CaseKind::scene, "Scene cases"}}) {
        fmt::print("\n## {}\n", title);
        for (const TableSpec& t : case_schema(k)) fmt::print("\n{}", table_markdown(t));
      }
      exit_status = 0;
      return;
    }
    const CaseKind k = *kind == "mill" ? CaseKind::mill : CaseKind::scene;
    bool found = table->empty();
    if (table->empty())
      fmt::print("# The keys of a {} case (stirdem keys {}); defaults as written.\n", *kind, *kind);
    for (const TableSpec& t : case_schema(k))
      if (table->empty() || t.name == *table) {
        fmt::print("\n{}", table_reference(t));
        found = true;
      }
    if (!found) {
      std::string names;
      for (const TableSpec& t : case_schema(k)) names += (names.empty() ? "" : ", ") + t.name;
      fmt::print(stderr, "stirdem: keys: a {} case has no table [{}] (it has {})\n", *kind, *table,
                 names);
      exit_status = 2;
      return;
    }
    exit_status = 0;
  });
}

}  // namespace stirdem::cli
