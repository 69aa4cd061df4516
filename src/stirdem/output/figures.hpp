// SPDX-License-Identifier: MIT
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace stirdem {

struct FigureSeries {
  std::string label;
  std::vector<double> x;
  std::vector<double> y;
  std::string style = "line";        // line, points, line_points, bars (over the categories)
  std::vector<double> y_error = {};  // error bars (+-), one a point, or none
};

// A map: values on a grid of cells, x_edges.size() - 1 by y_edges.size() - 1, x fastest.
struct FigureMap {
  std::vector<double> x_edges;
  std::vector<double> y_edges;
  std::vector<double> values;
  std::string colour_label;
  bool equal_aspect = false;  // lengths on both axes
};

struct FigurePanel {
  std::string x_label;
  std::string y_label;
  bool log_x = false;
  std::vector<FigureSeries> series;
  std::optional<FigureMap> map = std::nullopt;  // drawn under the series
  bool log_y = false;
  // Named places on the x axis, for bars: a bar series' y[k] stands over categories[k], the
  // series side by side (its x is not read).
  std::vector<std::string> categories = {};
};

struct Figure {
  std::string title;
  std::vector<FigurePanel> panels;
};

// Writes stem.json (the figure's data) and draws stem.png and stem.svg with matplotlib, through
// python/stirdem_figures.py run by Debian's python3 (STIRDEM_PYTHON and STIRDEM_FIGURES_SCRIPT
// override the interpreter and the script). Throws when they cannot be drawn.
void draw_figure(const Figure& figure, const std::filesystem::path& stem);
// Several figures, each at its stem, with one run of Python.
void draw_figures(const std::vector<std::pair<Figure, std::filesystem::path>>& figures);

}  // namespace stirdem
