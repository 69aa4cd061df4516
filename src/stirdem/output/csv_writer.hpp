// SPDX-License-Identifier: MIT
#pragma once

#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <string>
#include <vector>

namespace stirdem {

// Comma-separated values for spreadsheets: a header row, then rows of numbers written with the
// shortest text that reads back to the same double.
class CsvWriter {
 public:
  CsvWriter(const std::filesystem::path& path, const std::vector<std::string>& header);

  CsvWriter& add(double v) {
    separate();
    fmt::format_to(std::back_inserter(row_), "{}", v);
    return *this;
  }
  CsvWriter& add(long long v) {
    separate();
    fmt::format_to(std::back_inserter(row_), "{}", v);
    return *this;
  }
  CsvWriter& add(const std::string& text) {
    separate();
    row_ += text;
    return *this;
  }
  void end_row();

 private:
  void separate() {
    if (row_started_) row_ += ',';
    row_started_ = true;
  }
  std::ofstream out_;
  std::string row_;
  bool row_started_ = false;
  std::filesystem::path path_;
};

}  // namespace stirdem
