// SPDX-License-Identifier: MIT
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace stirdem {

struct FigureSeries {
  std::string label;
  std::vector<double> x;
  std::vector<double> y;
  std::string style = "line";  // line, points, line_points
};

struct FigurePanel {
  std::string x_label;
  std::string y_label;
  bool log_x = false;
  std::vector<FigureSeries> series;
};

struct Figure {
  std::string title;
  std::vector<FigurePanel> panels;
};

// Writes stem.json (the figure's data) and draws stem.png and stem.svg with matplotlib, through
// python/stirdem_figures.py run by Debian's python3 (STIRDEM_PYTHON and STIRDEM_FIGURES_SCRIPT
// override the interpreter and the script). Throws when they cannot be drawn.
void draw_figure(const Figure& figure, const std::filesystem::path& stem);

}  // namespace stirdem
