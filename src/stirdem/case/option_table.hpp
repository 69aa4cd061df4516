// SPDX-License-Identifier: MIT
#pragma once

// The option table: every key a case file may hold, with its type, default, unit, allowed
// range and help. It drives the TOML reader (types, ranges, unknown keys with the nearest
// known key suggested), the resolved case that every run writes, and the user docs.

#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "stirdem/core/error.hpp"
#include "stirdem/core/vec3.hpp"

namespace toml {
inline namespace v3 {
class node;
class table;
}  // namespace v3
}  // namespace toml

namespace stirdem {

enum class OptionType {
  real,
  integer,
  boolean,
  text,
  vector3,
  choice,
  text_pair,
  real_list,
  choice_list
};

using OptionValue =
    std::variant<double, long long, bool, std::string, Vec3, std::pair<std::string, std::string>,
                 std::vector<double>, std::vector<std::string>>;

struct OptionSpec {
  std::string key;
  OptionType type = OptionType::real;
  std::optional<OptionValue> default_value;  // none: required unless `optional`
  bool optional = false;                     // may be absent (no default)
  std::string unit;
  double min = -1e308;
  double max = 1e308;
  bool min_exclusive = false;
  std::vector<std::string> choices;
  std::string help;
  // Its earlier spellings: read as this key, with a notice on stderr ("file:line:col:
  // `table.old` is now `table.key`; read as that"). The reference lists only the key.
  std::vector<std::string> old_keys;
};

// The options of one TOML table (or of each element of an array of tables).
struct TableSpec {
  std::string name;  // dotted path, e.g. "contact" or "shape"
  bool is_array = false;
  std::vector<OptionSpec> options;
  std::string help;

  const OptionSpec* find(const std::string& key) const;
  // The option that `old_key` is an earlier spelling of (OptionSpec::old_keys), or null.
  const OptionSpec* find_renamed(const std::string& old_key) const;
};

// The notice for a key read under its old spelling: "`table.old` is now `table.key`; read as
// that" (after the place, "file:line:col: " or "--set ...: ").
std::string renamed_key_notice(const std::string& table, const std::string& old_key,
                               const std::string& key);

// The values read for one table, defaults filled in, with where each came from.
class OptionValues {
 public:
  OptionValues() = default;
  OptionValues(const TableSpec* spec, SourceLocation table_location, std::string path = {})
      : spec_(spec),
        table_location_(std::move(table_location)),
        path_(path.empty() && spec != nullptr ? spec->name : std::move(path)) {}

  bool has(const std::string& key) const { return values_.count(key) != 0; }
  double real(const std::string& key) const;
  long long integer(const std::string& key) const;
  bool boolean(const std::string& key) const;
  const std::string& text(const std::string& key) const;
  Vec3 vector3(const std::string& key) const;
  std::pair<std::string, std::string> text_pair(const std::string& key) const;
  const std::vector<double>& real_list(const std::string& key) const;
  const std::vector<std::string>& choice_list(const std::string& key) const;
  std::optional<double> optional_real(const std::string& key) const;

  // "file:line:col: table.key: " for messages about this value (or the table).
  std::string where(const std::string& key) const;
  const TableSpec& spec() const { return *spec_; }
  const std::map<std::string, OptionValue>& values() const { return values_; }

  void set(const std::string& key, OptionValue v, SourceLocation loc);

 private:
  const OptionValue& get(const std::string& key) const;
  const TableSpec* spec_ = nullptr;
  SourceLocation table_location_;
  std::string path_;  // e.g. "particle[3]"
  std::map<std::string, OptionValue> values_;
  std::map<std::string, SourceLocation> locations_;
};

// Reads one table against its spec: every key known and of the right type and range, every
// required key present, defaults filled. Throws InputError naming file, line and key.
OptionValues read_options(const toml::table& table, const TableSpec& spec, const std::string& file,
                          const std::string& path_for_messages);

// One value against its option: its type and range, as read_options checks it (an error starts
// with `prefix`).
OptionValue convert_option_value(const toml::node& node, const OptionSpec& o,
                                 const std::string& prefix);

// The known key nearest to `key` (for "did you mean ...?"), or empty when none is close.
std::string nearest_key(const std::string& key, const std::vector<std::string>& known);

// The reference of a table's keys, as TOML comments and defaults: the table's help, then for
// each key its default (or "required"/"optional"), type, range, unit and help.
std::string table_reference(const TableSpec& table);
// The same as a Markdown section: the table's name and help, then a row per key (default,
// type and range, unit, help), for docs/case-reference.md.
std::string table_markdown(const TableSpec& table);

// TOML text of one value, as the resolved case writes it.
std::string format_option_value(const OptionValue& v);

}  // namespace stirdem
