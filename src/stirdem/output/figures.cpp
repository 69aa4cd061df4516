// SPDX-License-Identifier: MIT
#include "stirdem/output/figures.hpp"

#include <fmt/format.h>

#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace stirdem {

namespace {
std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}
}  // namespace

namespace {

void write_spec(const Figure& figure, const std::filesystem::path& spec) {
  using nlohmann::json;
  json panels = json::array();
  for (const FigurePanel& p : figure.panels) {
    json series = json::array();
    for (const FigureSeries& s : p.series)
      series.push_back(
          {{"label", s.label}, {"x", s.x}, {"y", s.y}, {"style", s.style}, {"y_error", s.y_error}});
    json panel{{"x_label", p.x_label}, {"y_label", p.y_label}, {"log_x", p.log_x},
               {"log_y", p.log_y},     {"series", series},     {"categories", p.categories}};
    if (p.map)
      panel["map"] = {{"x_edges", p.map->x_edges},
                      {"y_edges", p.map->y_edges},
                      {"values", p.map->values},
                      {"colour_label", p.map->colour_label},
                      {"equal_aspect", p.map->equal_aspect}};
    panels.push_back(std::move(panel));
  }
  std::ofstream out(spec);
  out << json{{"title", figure.title}, {"panels", panels}}.dump() << "\n";
  if (!out) throw std::runtime_error("cannot write " + spec.string());
}

}  // namespace

void draw_figures(const std::vector<std::pair<Figure, std::filesystem::path>>& figures) {
  if (figures.empty()) return;
  const char* python = std::getenv("STIRDEM_PYTHON");
  const char* script = std::getenv("STIRDEM_FIGURES_SCRIPT");
  std::string command = fmt::format("{} {}", shell_quote(python ? python : "/usr/bin/python3"),
                                    shell_quote(script ? script : STIRDEM_FIGURES_SCRIPT));
  for (const auto& [figure, stem] : figures) {
    const std::filesystem::path spec = stem.string() + ".json";
    write_spec(figure, spec);
    command += " " + shell_quote(spec.string()) + " " + shell_quote(stem.string());
  }
  command += " 2>&1";
  std::string output;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) throw std::runtime_error("cannot run " + command);
  char buffer[512];
  while (fgets(buffer, sizeof buffer, pipe) != nullptr) output += buffer;
  const int status = pclose(pipe);
  if (status != 0) {
    const auto last = output.find_last_not_of('\n');
    const auto line_start = output.rfind('\n', last);
    throw std::runtime_error(fmt::format(
        "cannot draw {}.png (python3 with matplotlib from Debian's python3-matplotlib is needed; "
        "--no-figures skips them): {}",
        figures.front().second.string(),
        output.substr(line_start == std::string::npos ? 0 : line_start + 1, last - line_start)));
  }
}

void draw_figure(const Figure& figure, const std::filesystem::path& stem) {
  draw_figures({{figure, stem}});
}

}  // namespace stirdem
