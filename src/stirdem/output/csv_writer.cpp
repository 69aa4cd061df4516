// SPDX-License-Identifier: MIT
#include "stirdem/output/csv_writer.hpp"

#include <stdexcept>

namespace stirdem {

CsvWriter::CsvWriter(const std::filesystem::path& path, const std::vector<std::string>& header)
    : out_(path, std::ios::binary), path_(path) {
  if (!out_) throw std::runtime_error("cannot write " + path.string());
  for (const std::string& h : header) add(h);
  end_row();
}

void CsvWriter::end_row() {
  row_ += '\n';
  out_ << row_;
  row_.clear();
  row_started_ = false;
  if (!out_) throw std::runtime_error("cannot write " + path_.string());
}

}  // namespace stirdem
