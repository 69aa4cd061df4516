// SPDX-License-Identifier: MIT
#include "stirdem/case/option_table.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <toml++/toml.h>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "stirdem/core/notice.hpp"

namespace stirdem {

const OptionSpec* TableSpec::find(const std::string& key) const {
  for (const OptionSpec& o : options)
    if (o.key == key) return &o;
  return nullptr;
}

const OptionSpec* TableSpec::find_renamed(const std::string& old_key) const {
  for (const OptionSpec& o : options)
    if (std::find(o.old_keys.begin(), o.old_keys.end(), old_key) != o.old_keys.end()) return &o;
  return nullptr;
}

std::string renamed_key_notice(const std::string& table, const std::string& old_key,
                               const std::string& key) {
  return fmt::format("`{}.{}` is now `{}.{}`; read as that", table, old_key, table, key);
}

namespace {

SourceLocation location_of(const toml::node& node, const std::string& file) {
  const toml::source_position pos = node.source().begin;
  return {file, static_cast<int>(pos.line), static_cast<int>(pos.column)};
}

std::string range_words(const OptionSpec& o);

std::string type_words(const OptionSpec& o) {
  switch (o.type) {
    case OptionType::real:
      return "a number";
    case OptionType::integer:
      return "an integer";
    case OptionType::boolean:
      return "true or false";
    case OptionType::text:
      return "a string";
    case OptionType::vector3:
      return "an array of 3 numbers";
    case OptionType::text_pair:
      return "an array of 2 strings";
    case OptionType::real_list:
      return fmt::format("an array of numbers{}", range_words(o));
    case OptionType::choice_list:
    case OptionType::choice: {
      std::string s = o.type == OptionType::choice ? "one of" : "an array of strings, each one of";
      for (const std::string& c : o.choices) s += " \"" + c + "\"";
      return s;
    }
  }
  return "a value";
}

std::string range_words(const OptionSpec& o) {
  const bool has_min = o.min > -1e307;
  const bool has_max = o.max < 1e307;
  if (has_min && has_max)
    return fmt::format(" in {}{}, {}]", o.min_exclusive ? "(" : "[", o.min, o.max);
  if (has_min) return fmt::format(" {} {}", o.min_exclusive ? ">" : ">=", o.min);
  if (has_max) return fmt::format(" <= {}", o.max);
  return "";
}

std::optional<double> as_number(const toml::node& n) {
  if (const auto* f = n.as_floating_point()) return f->get();
  if (const auto* i = n.as_integer()) return static_cast<double>(i->get());
  return std::nullopt;
}

std::string describe(const toml::node& n) {
  std::ostringstream out;
  if (n.is_string())
    out << '"' << n.as_string()->get() << '"';
  else if (n.is_table())
    out << "a table";
  else if (n.is_array())
    out << "an array";
  else
    n.visit([&](const auto& value) { out << value; });
  return out.str();
}

OptionValue convert(const toml::node& n, const OptionSpec& o, const std::string& prefix) {
  auto fail = [&]() -> InputError {
    return InputError(fmt::format(
        "{}expected {}{}, got {}", prefix, type_words(o),
        (o.type == OptionType::real || o.type == OptionType::integer) ? range_words(o) : "",
        describe(n)));
  };
  switch (o.type) {
    case OptionType::real: {
      const auto v = as_number(n);
      if (!v || !std::isfinite(*v) || *v < o.min || *v > o.max || (o.min_exclusive && *v <= o.min))
        throw fail();
      return *v;
    }
    case OptionType::integer: {
      const auto* i = n.as_integer();
      if (i == nullptr) throw fail();
      const double v = static_cast<double>(i->get());
      if (v < o.min || v > o.max || (o.min_exclusive && v <= o.min)) throw fail();
      return static_cast<long long>(i->get());
    }
    case OptionType::boolean:
      if (const auto* b = n.as_boolean()) return b->get();
      throw fail();
    case OptionType::text:
      if (const auto* s = n.as_string()) return s->get();
      throw fail();
    case OptionType::choice:
      if (const auto* s = n.as_string())
        if (std::find(o.choices.begin(), o.choices.end(), s->get()) != o.choices.end())
          return s->get();
      throw fail();
    case OptionType::vector3: {
      const auto* a = n.as_array();
      if (a == nullptr || a->size() != 3) throw fail();
      double c[3];
      for (std::size_t k = 0; k < 3; ++k) {
        const auto v = as_number(*a->get(k));
        if (!v || !std::isfinite(*v)) throw fail();
        c[k] = *v;
      }
      return Vec3{c[0], c[1], c[2]};
    }
    case OptionType::text_pair: {
      const auto* a = n.as_array();
      if (a == nullptr || a->size() != 2 || !a->get(0)->is_string() || !a->get(1)->is_string())
        throw fail();
      return std::make_pair(a->get(0)->as_string()->get(), a->get(1)->as_string()->get());
    }
    case OptionType::real_list: {
      const auto* a = n.as_array();
      if (a == nullptr || a->empty()) throw fail();
      std::vector<double> values;
      for (const toml::node& element : *a) {
        const auto v = as_number(element);
        if (!v || !std::isfinite(*v) || *v < o.min || *v > o.max ||
            (o.min_exclusive && *v <= o.min))
          throw InputError(fmt::format("{}expected {}, got {} at position {}", prefix,
                                       type_words(o), describe(element), values.size() + 1));
        values.push_back(*v);
      }
      return values;
    }
    case OptionType::choice_list: {
      const auto* a = n.as_array();
      if (a == nullptr) throw fail();
      std::vector<std::string> values;
      for (const toml::node& element : *a) {
        const auto* s = element.as_string();
        if (s == nullptr ||
            std::find(o.choices.begin(), o.choices.end(), s->get()) == o.choices.end())
          throw InputError(fmt::format("{}expected {}, got {} at position {}", prefix,
                                       type_words(o), describe(element), values.size() + 1));
        if (std::find(values.begin(), values.end(), s->get()) != values.end())
          throw InputError(fmt::format("{}\"{}\" is given twice", prefix, s->get()));
        values.push_back(s->get());
      }
      return values;
    }
  }
  throw fail();
}

}  // namespace

OptionValue convert_option_value(const toml::node& node, const OptionSpec& o,
                                 const std::string& prefix) {
  return convert(node, o, prefix);
}

std::string nearest_key(const std::string& key, const std::vector<std::string>& known) {
  // Levenshtein distance; suggest when at most a third of the letters differ.
  auto distance = [](const std::string& a, const std::string& b) {
    std::vector<std::size_t> row(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
      std::size_t diag = row[0];
      row[0] = i;
      for (std::size_t j = 1; j <= b.size(); ++j) {
        const std::size_t up = row[j];
        row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
        diag = up;
      }
    }
    return row[b.size()];
  };
  std::string best;
  std::size_t best_d = std::max<std::size_t>(2, key.size() / 3) + 1;
  for (const std::string& k : known) {
    const std::size_t d = distance(key, k);
    if (d < best_d) {
      best_d = d;
      best = k;
    }
  }
  return best;
}

void OptionValues::set(const std::string& key, OptionValue v, SourceLocation loc) {
  values_[key] = std::move(v);
  locations_[key] = std::move(loc);
}

const OptionValue& OptionValues::get(const std::string& key) const {
  const auto it = values_.find(key);
  if (it == values_.end()) throw InputError(fmt::format("{}missing required key", where(key)));
  return it->second;
}

double OptionValues::real(const std::string& key) const {
  return std::get<double>(get(key));
}
long long OptionValues::integer(const std::string& key) const {
  return std::get<long long>(get(key));
}
bool OptionValues::boolean(const std::string& key) const {
  return std::get<bool>(get(key));
}
const std::string& OptionValues::text(const std::string& key) const {
  return std::get<std::string>(get(key));
}
Vec3 OptionValues::vector3(const std::string& key) const {
  return std::get<Vec3>(get(key));
}
std::pair<std::string, std::string> OptionValues::text_pair(const std::string& key) const {
  return std::get<std::pair<std::string, std::string>>(get(key));
}
const std::vector<double>& OptionValues::real_list(const std::string& key) const {
  return std::get<std::vector<double>>(get(key));
}
const std::vector<std::string>& OptionValues::choice_list(const std::string& key) const {
  return std::get<std::vector<std::string>>(get(key));
}
std::optional<double> OptionValues::optional_real(const std::string& key) const {
  if (!has(key)) return std::nullopt;
  return real(key);
}

std::string OptionValues::where(const std::string& key) const {
  const auto it = locations_.find(key);
  const SourceLocation& loc = it != locations_.end() ? it->second : table_location_;
  return loc.prefix() + (key.empty() ? path_ : path_ + "." + key) + ": ";
}

OptionValues read_options(const toml::table& table, const TableSpec& spec, const std::string& file,
                          const std::string& path_for_messages) {
  OptionValues values(&spec, location_of(table, file), path_for_messages);
  std::vector<std::string> known;
  for (const OptionSpec& o : spec.options) known.push_back(o.key);
  for (const auto& [key, node] : table) {
    const std::string k(key.str());
    const OptionSpec* o = spec.find(k);
    const SourceLocation loc{file, static_cast<int>(key.source().begin.line),
                             static_cast<int>(key.source().begin.column)};
    const std::string prefix = loc.prefix() + path_for_messages + "." + k + ": ";
    if (o == nullptr && (o = spec.find_renamed(k)) != nullptr) {
      // An old spelling: read as the key's own, unless the table gives that too.
      if (table.contains(o->key))
        throw InputError(
            fmt::format("{}the old spelling of \"{}\", which the table gives too", prefix, o->key));
      notice(loc.prefix() + renamed_key_notice(path_for_messages, k, o->key));
      values.set(o->key, convert(node, *o, prefix), loc);
      continue;
    }
    if (o == nullptr) {
      const std::string near = nearest_key(k, known);
      throw InputError(fmt::format("{}unknown key{}", prefix,
                                   near.empty() ? "" : " (did you mean \"" + near + "\"?)"));
    }
    values.set(k, convert(node, *o, prefix), loc);
  }
  for (const OptionSpec& o : spec.options) {
    if (values.has(o.key)) continue;
    if (o.default_value) {
      values.set(o.key, *o.default_value, location_of(table, file));
    } else if (!o.optional) {
      throw InputError(fmt::format("{}{}: missing required key \"{}\" ({}{})",
                                   location_of(table, file).prefix(), path_for_messages, o.key,
                                   type_words(o), o.unit.empty() ? "" : ", in " + o.unit));
    }
  }
  return values;
}

std::string table_reference(const TableSpec& table) {
  std::string text = fmt::format("{}{}{}  # {}\n", table.is_array ? "[[" : "[", table.name,
                                 table.is_array ? "]]" : "]", table.help);
  for (const OptionSpec& o : table.options) {
    const std::string value = o.default_value ? format_option_value(*o.default_value)
                              : o.optional    ? "(optional)"
                                              : "(required)";
    std::string what = type_words(o);
    if (o.type == OptionType::real || o.type == OptionType::integer) what += range_words(o);
    if (!o.unit.empty()) what += ", " + o.unit;
    text += fmt::format("{} = {}  # {}: {}\n", o.key, value, what, o.help);
  }
  return text;
}

std::string table_markdown(const TableSpec& table) {
  auto cell = [](std::string text) {
    for (std::size_t at = text.find('|'); at != std::string::npos; at = text.find('|', at + 2))
      text.replace(at, 1, "\\|");
    return text;
  };
  std::string text = fmt::format(
      "### `{}{}{}`\n\n{}\n\n| key | default | type | unit | what |\n"
      "|---|---|---|---|---|\n",
      table.is_array ? "[[" : "[", table.name, table.is_array ? "]]" : "]", cell(table.help));
  for (const OptionSpec& o : table.options) {
    const std::string value = o.default_value ? "`" + format_option_value(*o.default_value) + "`"
                              : o.optional    ? "(optional)"
                                              : "(required)";
    std::string what = type_words(o);
    if (o.type == OptionType::real || o.type == OptionType::integer) what += range_words(o);
    text += fmt::format("| `{}` | {} | {} | {} | {} |\n", o.key, cell(value), cell(what), o.unit,
                        cell(o.help));
  }
  return text;
}

std::string format_option_value(const OptionValue& v) {
  struct Visitor {
    std::string operator()(double d) const { return fmt::format("{}", d); }
    std::string operator()(long long i) const { return fmt::format("{}", i); }
    std::string operator()(bool b) const { return b ? "true" : "false"; }
    std::string operator()(const std::string& s) const {
      std::ostringstream out;
      out << toml::value<std::string>(s);
      return out.str();
    }
    std::string operator()(const Vec3& x) const {
      return fmt::format("[{}, {}, {}]", x.x, x.y, x.z);
    }
    std::string operator()(const std::vector<double>& list) const {
      return fmt::format("[{}]", fmt::join(list, ", "));
    }
    std::string operator()(const std::vector<std::string>& list) const {
      std::string text;
      for (const std::string& s : list) text += (text.empty() ? "" : ", ") + (*this)(s);
      return "[" + text + "]";
    }
    std::string operator()(const std::pair<std::string, std::string>& p) const {
      return fmt::format("[{}, {}]", (*this)(p.first), (*this)(p.second));
    }
  };
  return std::visit(Visitor{}, v);
}

}  // namespace stirdem
