// SPDX-License-Identifier: MIT
#pragma once

// Lab tables as the instruments and spreadsheets export them: a header row, then rows;
// separated by tabs, semicolons or commas (found from the header); numbers with a decimal
// point or a decimal comma, even mixed in one column. Tokenising is libcsv's; every number is
// parsed strictly here, without the process locale.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace stirdem::lab {

struct Table {
  std::string file;
  char separator = '\t';
  std::vector<std::vector<std::string>> rows;  // every non-empty row, header rows included
  std::vector<int> lines;                      // 1-based line of each row in the file

  // The first row with a cell for which `is_header_cell` holds at least `min_cells` times.
  std::size_t find_header_row(bool (*is_header_cell)(const std::string&), int min_cells) const;
};

// (A table that is not UTF-8 is read as Windows-1252, which Excel writes on Windows.)
Table read_table(const std::string& path);
Table parse_table(std::string_view text, const std::string& file);

// A number as lab exports write it: sign, digits, one decimal point or decimal comma,
// exponent. Anything else (thousands separators, units, "1.234,5") is not a number.
std::optional<double> parse_decimal(std::string_view text);

// Numbers separated by commas on the command line ("4,5,6"), each parsed as parse_decimal
// does; InputError naming the option otherwise.
std::vector<double> parse_decimal_list(const std::string& text, const std::string& option);

// Where a cell is, for messages: "file:line: column "name": ".
std::string cell_where(const Table& t, std::size_t row, const std::string& column);
// A cell's text as a message quotes it: control bytes as \xNN, cut after 40 bytes (between
// characters), so that the message stays one readable line.
std::string shown(std::string_view cell);

// The number in a cell, or InputError naming file, line and column and what was expected.
double number_at(const Table& t, std::size_t row, std::size_t col, const std::string& column_name);

// The index of the header cell that matches one of the names (case and spacing ignored), or
// -1.
int find_column(const std::vector<std::string>& header, std::initializer_list<const char*> names);

std::string normalized_name(std::string_view s);

}  // namespace stirdem::lab
