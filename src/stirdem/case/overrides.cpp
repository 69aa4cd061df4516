// SPDX-License-Identifier: MIT
#include "stirdem/case/overrides.hpp"

#include <fmt/format.h>

#include <cctype>
#include <cmath>
#include <sstream>

#include "stirdem/case/case_reader.hpp"
#include "stirdem/core/notice.hpp"

namespace stirdem {

namespace {

std::vector<std::string> split(const std::string& s, char by) {
  std::vector<std::string> parts;
  std::string::size_type from = 0;
  for (std::string::size_type at; (at = s.find(by, from)) != std::string::npos; from = at + 1)
    parts.push_back(s.substr(from, at - from));
  parts.push_back(s.substr(from));
  return parts;
}

bool is_index(const std::string& s) {
  if (s.empty() || s.size() > 6) return false;
  for (char ch : s)
    if (!std::isdigit(static_cast<unsigned char>(ch))) return false;
  return true;
}

// The value as TOML; what does not read as a TOML value is a string (a bare word).
toml::table value_table(const std::string& value) {
  try {
    toml::table t = toml::parse("v = " + value);
    if (t.size() == 1) return t;
  } catch (const toml::parse_error&) {
  }
  toml::table t;
  t.insert("v", value);
  return t;
}

// Where one override goes: the table it names (made if absent) and its option.
struct Target {
  toml::table* table = nullptr;
  const OptionSpec* option = nullptr;
  std::string path;  // as in messages: species[1]
};

Target find_target(toml::table& root, CaseKind kind, const std::string& key,
                   const std::string& prefix) {
  std::vector<std::string> parts = split(key, '.');
  for (const std::string& p : parts)
    if (p.empty()) throw InputError(prefix + "expected table.key=value, a dotted option name");
  if (parts.size() < 2)
    throw InputError(prefix +
                     "expected table.key=value (an option of a table, e.g. "
                     "contact.sliding_friction=0.3)");
  const std::string option = parts.back();
  parts.pop_back();
  std::optional<std::size_t> index;
  if (is_index(parts.back())) {
    index = static_cast<std::size_t>(std::stoul(parts.back()));
    parts.pop_back();
  }
  std::string name;
  for (const std::string& p : parts) name += (name.empty() ? "" : ".") + p;
  std::vector<std::string> known;
  const TableSpec* spec = nullptr;
  for (const TableSpec& t : case_schema(kind)) {
    known.push_back(t.name);
    if (t.name == name) spec = &t;
  }
  if (spec == nullptr) {
    const std::string near = nearest_key(name, known);
    throw InputError(fmt::format("{}unknown table \"{}\"{}", prefix, name,
                                 near.empty() ? "" : " (did you mean \"" + near + "\"?)"));
  }
  Target target;
  target.option = spec->find(option);
  if (target.option == nullptr && (target.option = spec->find_renamed(option)) != nullptr)
    notice(prefix + renamed_key_notice(name, option, target.option->key));
  if (target.option == nullptr) {
    std::vector<std::string> keys;
    for (const OptionSpec& o : spec->options) keys.push_back(o.key);
    const std::string near = nearest_key(option, keys);
    throw InputError(fmt::format("{}unknown key \"{}\" of [{}]{}", prefix, option, name,
                                 near.empty() ? "" : " (did you mean \"" + near + "\"?)"));
  }
  // Walk to the table, making the tables on the way (an override may give a table the file
  // leaves out).
  toml::table* at = &root;
  for (std::size_t k = 0; k < parts.size(); ++k) {
    const bool last = k + 1 == parts.size();
    toml::node* child = at->get(parts[k]);
    if (last && spec->is_array) {
      toml::array* list = child != nullptr ? child->as_array() : nullptr;
      const std::size_t count = list != nullptr ? list->size() : 0;
      if (!index && count != 1)
        throw InputError(
            fmt::format("{}the case has {} [[{}]] tables: name one, {}.K.{} with K "
                        "from 0",
                        prefix, count, name, name, option));
      const std::size_t i = index.value_or(0);
      if (i >= count)
        throw InputError(
            fmt::format("{}the case has {} [[{}]] tables (from 0): no {}", prefix, count, name, i));
      target.table = (*list)[i].as_table();
      target.path = fmt::format("{}[{}]", name, i);
      if (target.table == nullptr) throw InputError(prefix + name + " is not an array of tables");
      return target;
    }
    if (last && index)
      throw InputError(fmt::format("{}[{}] is a single table: {}.{}", prefix, name, name, option));
    if (child == nullptr) child = at->insert(parts[k], toml::table{}).first->second.as_table();
    at = child->as_table();
    if (at == nullptr) throw InputError(fmt::format("{}{} is not a table", prefix, parts[k]));
  }
  target.path = name;
  target.table = at;
  return target;
}

// TOML text of a value: numbers in the shortest form that reads back to the same double (a float
// keeps a point or an exponent, so it stays a float).
std::string value_text(const toml::node& n) {
  if (const auto* s = n.as_string()) {
    std::string out = "\"";
    for (const char ch : s->get()) {
      if (ch == '"' || ch == '\\')
        out += std::string("\\") + ch;
      else if (static_cast<unsigned char>(ch) < 0x20)
        out += fmt::format("\\u{:04x}", static_cast<int>(static_cast<unsigned char>(ch)));
      else
        out += ch;
    }
    return out + "\"";
  }
  if (const auto* d = n.as_floating_point()) {
    const double v = d->get();
    if (std::isnan(v)) return "nan";
    if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    std::string t = fmt::format("{}", v);
    if (t.find_first_of(".eE") == std::string::npos) t += ".0";
    return t;
  }
  if (const auto* i = n.as_integer()) return fmt::format("{}", i->get());
  if (const auto* b = n.as_boolean()) return b->get() ? "true" : "false";
  if (const auto* a = n.as_array()) {
    std::string out = "[";
    for (std::size_t k = 0; k < a->size(); ++k) out += (k ? ", " : "") + value_text((*a)[k]);
    return out + "]";
  }
  if (const auto* t = n.as_table()) {
    std::string out = "{";
    bool first = true;
    for (const auto& [key, v] : *t) {
      out += (first ? "" : ", ") + std::string(key.str()) + " = " + value_text(v);
      first = false;
    }
    return out + "}";
  }
  std::ostringstream other;  // dates and times, as toml++ writes them
  n.visit([&](const auto& v) { other << toml::toml_formatter(v); });
  return other.str();
}

bool is_array_of_tables(const toml::node& n) {
  const auto* a = n.as_array();
  return a != nullptr && !a->empty() && a->is_array_of_tables();
}

// A table as TOML: its values, then its tables ([path]) and arrays of tables ([[path]]).
void table_text(const toml::table& t, const std::string& path, std::string& out) {
  for (const auto& [key, v] : t)
    if (!v.is_table() && !is_array_of_tables(v))
      out += std::string(key.str()) + " = " + value_text(v) + "\n";
  for (const auto& [key, v] : t) {
    const std::string name =
        path.empty() ? std::string(key.str()) : path + "." + std::string(key.str());
    if (const auto* sub = v.as_table()) {
      out += "\n[" + name + "]\n";
      table_text(*sub, name, out);
    } else if (is_array_of_tables(v)) {
      for (const auto& element : *v.as_array()) {
        out += "\n[[" + name + "]]\n";
        table_text(*element.as_table(), name, out);
      }
    }
  }
}

}  // namespace

OverriddenCase apply_overrides(std::string_view text, const std::string& source,
                               const std::vector<std::string>& sets) {
  if (sets.empty()) return {std::string(text), source};
  toml::table root = parse_toml(text, source);
  const CaseKind kind =
      root.contains("mill") || root.contains("stirrer") || root.contains("species")
          ? CaseKind::mill
          : CaseKind::scene;
  std::string named = source;
  for (const std::string& set : sets) {
    const std::string prefix = fmt::format("--set {}: ", set);
    const auto eq = set.find('=');
    if (eq == std::string::npos || eq == 0)
      throw InputError(prefix + "expected KEY=VALUE, e.g. contact.sliding_friction=0.3");
    const std::string key = set.substr(0, eq);
    const toml::table value = value_table(set.substr(eq + 1));
    const Target target = find_target(root, kind, key, prefix);
    const toml::node& v = *value.get("v");
    convert_option_value(v, *target.option,
                         fmt::format("--set {}: {}.{}: ", set, target.path, target.option->key));
    // (The value replaces the file's, under its old spelling too.)
    for (const std::string& old : target.option->old_keys) target.table->erase(old);
    target.table->insert_or_assign(target.option->key, v);
    named += " --set " + set;
  }
  std::string out = "# " + named + "\n";
  table_text(root, "", out);
  return {out, named};
}

}  // namespace stirdem
