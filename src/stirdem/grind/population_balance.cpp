// SPDX-License-Identifier: MIT
#include "stirdem/grind/population_balance.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <stdexcept>
#include <unsupported/Eigen/MatrixFunctions>

namespace stirdem {

SizeClasses::SizeClasses(std::vector<double> apertures_m) : apertures_m_(std::move(apertures_m)) {
  if (apertures_m_.size() < 2)
    throw std::invalid_argument("SizeClasses: at least two apertures (a class and the pan)");
  for (std::size_t k = 0; k < apertures_m_.size(); ++k)
    if (!(apertures_m_[k] > 0.0) || (k > 0 && !(apertures_m_[k] < apertures_m_[k - 1])))
      throw std::invalid_argument("SizeClasses: apertures > 0, coarsest first, each finer");
}

double BreakageFunction::cumulative(double x_over_y) const {
  if (!(x_over_y > 0.0)) return 0.0;
  if (x_over_y >= 1.0) return 1.0;
  return phi * std::pow(x_over_y, gamma) + (1.0 - phi) * std::pow(x_over_y, beta);
}

std::vector<std::vector<double>> breakage_matrix(const SizeClasses& classes,
                                                 const BreakageFunction& b) {
  const int n = classes.count();
  std::vector<std::vector<double>> m(n, std::vector<double>(n, 0.0));
  for (int j = 0; j + 1 < n; ++j) {
    const double y = classes.upper_m(j);
    // Into class i > j: finer than its upper edge, not finer than the next's (the pan: all
    // finer than its upper edge); over the sum, what leaves class j.
    const double leaves = b.cumulative(classes.upper_m(j + 1) / y);
    for (int i = j + 1; i < n; ++i) {
      const double finer_than_next = i + 1 < n ? b.cumulative(classes.upper_m(i + 1) / y) : 0.0;
      m[i][j] = (b.cumulative(classes.upper_m(i) / y) - finer_than_next) / leaves;
    }
  }
  return m;
}

double FractureEnergy::median_J_kg(double size_m) const {
  return e_inf_J_kg * (1.0 + std::pow(d0_m / size_m, phi));
}

double FractureEnergy::breakage_probability(double e_J_kg, double size_m) const {
  if (!(e_J_kg > 0.0)) return 0.0;
  // Phi(z) = erfc(-z / sqrt 2) / 2.
  return 0.5 * std::erfc(-std::log(e_J_kg / median_J_kg(size_m)) / (sigma * std::sqrt(2.0)));
}

BatchGrinding::BatchGrinding(std::vector<std::vector<double>> breakage, std::vector<double> mass)
    : breakage_(std::move(breakage)), mass_(std::move(mass)) {
  const std::size_t n = mass_.size();
  if (breakage_.size() != n)
    throw std::invalid_argument("BatchGrinding: a breakage matrix of the classes' size");
  for (std::size_t j = 0; j + 1 < n; ++j) {
    double column = 0.0;
    for (std::size_t i = j + 1; i < n; ++i) {
      if (breakage_[i].size() != n || breakage_[i][j] < 0.0)
        throw std::invalid_argument("BatchGrinding: b_ij >= 0, n x n");
      column += breakage_[i][j];
    }
    if (std::abs(column - 1.0) > 1e-12)
      throw std::invalid_argument("BatchGrinding: each class's fragments sum to one");
  }
}

double BatchGrinding::total_mass() const {
  double sum = 0.0;
  for (double m : mass_) sum += m;
  return sum;
}

void BatchGrinding::advance(const std::vector<double>& rate_1_s, double h_s) {
  const int n = count();
  if (static_cast<int>(rate_1_s.size()) != n || !(h_s >= 0.0))
    throw std::invalid_argument("BatchGrinding::advance: a rate per class, h >= 0");
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
  for (int j = 0; j + 1 < n; ++j) {
    const double s = rate_1_s[static_cast<std::size_t>(j)];
    if (!(s >= 0.0)) throw std::invalid_argument("BatchGrinding::advance: rates >= 0");
    a(j, j) = -s;
    for (int i = j + 1; i < n; ++i) a(i, j) = breakage_[i][j] * s;
  }
  const Eigen::MatrixXd step = (a * h_s).exp();
  Eigen::VectorXd m(n);
  for (int i = 0; i < n; ++i) m[i] = mass_[static_cast<std::size_t>(i)];
  const Eigen::VectorXd next = step * m;
  for (int i = 0; i < n; ++i) mass_[static_cast<std::size_t>(i)] = next[i];
}

}  // namespace stirdem
