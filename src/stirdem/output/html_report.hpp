// SPDX-License-Identifier: MIT
#pragma once

// One self-contained HTML page: text, tables and figures (each SVG embedded in the page as a
// data URI, so that the page needs no other file, no network and no script to be read).

#include <filesystem>
#include <string>
#include <vector>

namespace stirdem {

struct ReportTable {
  std::string caption;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
};

struct ReportImage {
  std::filesystem::path svg;  // embedded
  std::string caption;
};

struct ReportSection {
  std::string id;  // the anchor of the contents' link
  std::string title;
  std::vector<std::string> paragraphs;
  std::vector<ReportTable> tables;
  std::vector<ReportImage> images;
  std::string preformatted;  // a table as text (a command's printout), or empty
};

struct ReportPage {
  std::string title;
  std::string subtitle;
  std::vector<ReportSection> sections;
};

// Written whole (a temporary name, then renamed); throws when an image cannot be read.
void write_html_report(const std::filesystem::path& path, const ReportPage& page);

// RFC 4648 base64.
std::string base64(const std::string& bytes);

}  // namespace stirdem
