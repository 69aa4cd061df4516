// SPDX-License-Identifier: MIT
#include "stirdem/lab/table.hpp"

#include <csv.h>
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>

#include "stirdem/core/error.hpp"
#include "stirdem/core/text_file.hpp"

namespace stirdem::lab {

namespace {

struct Collector {
  std::vector<std::vector<std::string>> rows;
  std::vector<int> lines;
  std::vector<std::string> current;
  int line = 1;
};

extern "C" void on_field(void* data, std::size_t len, void* user) {
  auto* c = static_cast<Collector*>(user);
  c->current.emplace_back(static_cast<const char*>(data), len);
}

extern "C" void on_row(int, void* user) {
  auto* c = static_cast<Collector*>(user);
  const bool empty = std::all_of(c->current.begin(), c->current.end(), [](const std::string& s) {
    return s.find_first_not_of(" \t\r") == std::string::npos;
  });
  if (!empty) {
    c->rows.push_back(std::move(c->current));
    c->lines.push_back(c->line);
  }
  c->current.clear();
  ++c->line;
}

// Only the blank counts as padding; a tab may be the separator.
extern "C" int is_blank(unsigned char c) {
  return c == ' ' ? 1 : 0;
}

char detect_separator(std::string_view text) {
  const std::string_view first = text.substr(0, text.find('\n'));
  for (char c : {'\t', ';', ','})
    if (first.find(c) != std::string_view::npos) return c;
  return '\t';
}

// Well-formed UTF-8 (no overlong forms, surrogates or code points past U+10FFFF).
bool is_utf8(std::string_view text) {
  auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
  for (std::size_t k = 0; k < text.size();) {
    const unsigned char c = byte(k);
    std::size_t n = 0;
    unsigned char lo = 0x80, hi = 0xBF;  // the second byte's range
    if (c < 0x80)
      n = 1;
    else if (c >= 0xC2 && c <= 0xDF)
      n = 2;
    else if (c >= 0xE0 && c <= 0xEF)
      n = 3, lo = c == 0xE0 ? 0xA0 : 0x80, hi = c == 0xED ? 0x9F : 0xBF;
    else if (c >= 0xF0 && c <= 0xF4)
      n = 4, lo = c == 0xF0 ? 0x90 : 0x80, hi = c == 0xF4 ? 0x8F : 0xBF;
    if (n == 0 || k + n > text.size()) return false;
    if (n > 1 && (byte(k + 1) < lo || byte(k + 1) > hi)) return false;
    for (std::size_t m = 2; m < n; ++m)
      if ((byte(k + m) >> 6) != 0x2) return false;
    k += n;
  }
  return true;
}

// Windows-1252, which Excel writes on Windows, decoded to UTF-8 (its five unassigned bytes as
// U+FFFD): 0x80-0x9F by the code page's table, 0xA0-0xFF as Latin-1.
std::string from_windows_1252(std::string_view text) {
  static constexpr char16_t high[32] = {
      0x20AC, 0xFFFD, 0x201A, 0x0192, 0x201E, 0x2026, 0x2020, 0x2021, 0x02C6, 0x2030, 0x0160,
      0x2039, 0x0152, 0xFFFD, 0x017D, 0xFFFD, 0xFFFD, 0x2018, 0x2019, 0x201C, 0x201D, 0x2022,
      0x2013, 0x2014, 0x02DC, 0x2122, 0x0161, 0x203A, 0x0153, 0xFFFD, 0x017E, 0x0178};
  std::string out;
  out.reserve(text.size() + text.size() / 8);
  for (char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    const char32_t u = c < 0x80 ? c : c < 0xA0 ? high[c - 0x80] : c;
    if (u < 0x80) {
      out += static_cast<char>(u);
    } else if (u < 0x800) {
      out += static_cast<char>(0xC0 | (u >> 6));
      out += static_cast<char>(0x80 | (u & 0x3F));
    } else {
      out += static_cast<char>(0xE0 | (u >> 12));
      out += static_cast<char>(0x80 | ((u >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (u & 0x3F));
    }
  }
  return out;
}

}  // namespace

Table parse_table(std::string_view text, const std::string& file) {
  Table t;
  t.file = file;
  // Skip a UTF-8 byte-order mark; a table that is not UTF-8 is read as Windows-1252.
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
  std::string decoded;
  if (!is_utf8(text)) {
    decoded = from_windows_1252(text);
    text = decoded;
  }
  t.separator = detect_separator(text);
  csv_parser parser;
  if (csv_init(&parser, CSV_APPEND_NULL) != 0)
    throw std::runtime_error("libcsv: cannot initialise");
  csv_set_delim(&parser, static_cast<unsigned char>(t.separator));
  csv_set_space_func(&parser, is_blank);
  Collector c;
  const std::size_t parsed = csv_parse(&parser, text.data(), text.size(), on_field, on_row, &c);
  if (parsed != text.size() || csv_fini(&parser, on_field, on_row, &c) != 0) {
    const std::string error = csv_strerror(csv_error(&parser));
    csv_free(&parser);
    throw InputError(fmt::format("{}:{}: cannot read the table: {}", file, c.line, error));
  }
  csv_free(&parser);
  t.rows = std::move(c.rows);
  t.lines = std::move(c.lines);
  if (t.rows.empty()) throw InputError(file + ": the table is empty");
  return t;
}

Table read_table(const std::string& path) {
  return parse_table(read_file_text(path, "table"), path);
}

std::size_t Table::find_header_row(bool (*is_header_cell)(const std::string&),
                                   int min_cells) const {
  for (std::size_t r = 0; r < rows.size(); ++r) {
    int n = 0;
    for (const std::string& cell : rows[r]) n += is_header_cell(cell) ? 1 : 0;
    if (n >= min_cells) return r;
  }
  return rows.size();
}

std::optional<double> parse_decimal(std::string_view text) {
  while (!text.empty() && (text.front() == ' ' || text.front() == '\t')) text.remove_prefix(1);
  while (!text.empty() && (text.back() == ' ' || text.back() == '\t' || text.back() == '\r'))
    text.remove_suffix(1);
  if (text.empty()) return std::nullopt;
  std::string s(text);
  const auto commas = std::count(s.begin(), s.end(), ',');
  const auto points = std::count(s.begin(), s.end(), '.');
  if (commas + points > 1) return std::nullopt;
  std::replace(s.begin(), s.end(), ',', '.');
  if (s.front() == '+') s.erase(s.begin());
  double v = 0.0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (r.ec != std::errc() || r.ptr != s.data() + s.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::vector<double> parse_decimal_list(const std::string& text, const std::string& option) {
  std::vector<double> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t end = std::min(text.find(',', start), text.size());
    const std::string item = text.substr(start, end - start);
    const auto v = parse_decimal(item);
    if (!v)
      throw InputError(
          fmt::format("{}: expected numbers separated by commas, got \"{}\"", option, shown(item)));
    out.push_back(*v);
    start = end + 1;
  }
  return out;
}

std::string cell_where(const Table& t, std::size_t row, const std::string& column) {
  return fmt::format("{}:{}: column \"{}\": ", t.file, t.lines[row], shown(column));
}

std::string shown(std::string_view cell) {
  constexpr std::size_t kLongest = 40;
  // (A table's text is UTF-8: its characters are shown, control bytes escaped, and a long cell
  // is cut between characters.)
  std::string out;
  std::size_t k = 0;
  for (; k < cell.size(); ++k) {
    const auto c = static_cast<unsigned char>(cell[k]);
    if (k >= kLongest && (c & 0xC0) != 0x80) break;
    if (c < 0x20 || c == 0x7f)
      out += fmt::format("\\x{:02x}", c);
    else
      out += static_cast<char>(c);
  }
  if (k < cell.size()) out += "...";
  return out;
}

double number_at(const Table& t, std::size_t row, std::size_t col, const std::string& column_name) {
  const auto& cells = t.rows[row];
  if (col >= cells.size())
    throw InputError(cell_where(t, row, column_name) + "expected a number, the row ends before it");
  const auto v = parse_decimal(cells[col]);
  if (!v)
    throw InputError(fmt::format("{}expected a number, got \"{}\"", cell_where(t, row, column_name),
                                 shown(cells[col])));
  return *v;
}

std::string normalized_name(std::string_view s) {
  std::string out;
  bool space = false;
  for (char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if (std::isspace(c) || c == '_') {
      space = !out.empty();
      continue;
    }
    if (space) out += ' ';
    space = false;
    out += static_cast<char>(std::tolower(c));
  }
  return out;
}

int find_column(const std::vector<std::string>& header, std::initializer_list<const char*> names) {
  for (const char* name : names) {
    const std::string wanted = normalized_name(name);
    for (std::size_t k = 0; k < header.size(); ++k)
      if (normalized_name(header[k]) == wanted) return static_cast<int>(k);
  }
  return -1;
}

}  // namespace stirdem::lab
