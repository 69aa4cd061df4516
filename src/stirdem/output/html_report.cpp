// SPDX-License-Identifier: MIT
#include "stirdem/output/html_report.hpp"

#include <fmt/format.h>

#include <fstream>
#include <sstream>
#include <stdexcept>

#include "stirdem/output/file_text.hpp"

namespace stirdem {

namespace fs = std::filesystem;

std::string base64(const std::string& bytes) {
  static constexpr char kDigits[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::size_t n = std::min<std::size_t>(3, bytes.size() - i);
    std::uint32_t v = 0;
    for (std::size_t k = 0; k < 3; ++k)
      v = (v << 8) | (k < n ? static_cast<unsigned char>(bytes[i + k]) : 0u);
    for (std::size_t k = 0; k < 4; ++k) out += k <= n ? kDigits[(v >> (18 - 6 * k)) & 63u] : '=';
  }
  return out;
}

namespace {

std::string read_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path.string());
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

constexpr const char* kStyle = R"(
body { font-family: sans-serif; max-width: 1100px; margin: 2em auto; padding: 0 1em; color: #222; }
h1 { margin-bottom: 0.2em; } .subtitle { color: #555; margin-top: 0; }
nav a { margin-right: 1em; } section { margin-top: 2.5em; }
table { border-collapse: collapse; margin: 1em 0; font-size: 0.9em; }
caption { text-align: left; font-weight: bold; padding-bottom: 0.3em; }
th, td { border: 1px solid #ccc; padding: 0.25em 0.6em; text-align: right; }
th:first-child, td:first-child { text-align: left; }
figure { margin: 1.5em 0; } figure img { max-width: 100%; height: auto; }
figcaption { color: #444; font-size: 0.9em; } pre { background: #f6f6f6; padding: 0.8em; overflow-x: auto; }
)";

}  // namespace

void write_html_report(const fs::path& path, const ReportPage& page) {
  std::string html = fmt::format(
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>{}</title>\n"
      "<style>{}</style>\n</head>\n<body>\n<h1>{}</h1>\n<p class=\"subtitle\">{}</p>\n<nav>",
      xml_escaped(page.title), kStyle, xml_escaped(page.title), xml_escaped(page.subtitle));
  for (const ReportSection& s : page.sections)
    html += fmt::format("<a href=\"#{}\">{}</a>", s.id, xml_escaped(s.title));
  html += "</nav>\n";
  for (const ReportSection& s : page.sections) {
    html += fmt::format("<section id=\"{}\">\n<h2>{}</h2>\n", s.id, xml_escaped(s.title));
    for (const std::string& p : s.paragraphs) html += "<p>" + xml_escaped(p) + "</p>\n";
    for (const ReportTable& t : s.tables) {
      html += "<table>\n<caption>" + xml_escaped(t.caption) + "</caption>\n<tr>";
      for (const std::string& h : t.header) html += "<th>" + xml_escaped(h) + "</th>";
      html += "</tr>\n";
      for (const auto& row : t.rows) {
        html += "<tr>";
        for (const std::string& cell : row) html += "<td>" + xml_escaped(cell) + "</td>";
        html += "</tr>\n";
      }
      html += "</table>\n";
    }
    if (!s.preformatted.empty()) html += "<pre>" + xml_escaped(s.preformatted) + "</pre>\n";
    for (const ReportImage& image : s.images)
      html += fmt::format(
          "<figure><img alt=\"{0}\" src=\"data:image/svg+xml;base64,{1}\">"
          "<figcaption>{0}</figcaption></figure>\n",
          xml_escaped(image.caption), base64(read_bytes(image.svg)));
    html += "</section>\n";
  }
  html += "</body>\n</html>\n";
  write_whole_file(path, html);
}

}  // namespace stirdem
