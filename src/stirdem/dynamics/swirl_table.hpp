// SPDX-License-Identifier: MIT
#pragma once

// The fluid's swirl u_theta(r, z) about the stirrer's axis on a grid of nodes (a CFD result):
// bilinear between the nodes, held at the outermost nodes' values beyond them.

#include <vector>

namespace stirdem {

class SwirlTable {
 public:
  // The nodes' radii and heights along the axis, each strictly increasing (at least two), and
  // u at node (i, j) as u_m_s[i * z_m.size() + j].
  SwirlTable(std::vector<double> r_m, std::vector<double> z_m, std::vector<double> u_m_s);

  struct Sample {
    double u_m_s = 0.0;
    double du_dr_1_s = 0.0;  // the slope in r of the cell the point is in (0 beyond the nodes)
  };
  Sample at(double r_m, double z_m) const;

  const std::vector<double>& r_m() const { return r_m_; }
  const std::vector<double>& z_m() const { return z_m_; }

 private:
  std::vector<double> r_m_, z_m_, u_m_s_;
};

}  // namespace stirdem
