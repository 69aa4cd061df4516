// SPDX-License-Identifier: MIT
#pragma once

// The batch grinding population balance of the ore's size classes (Austin, Klimpel and Luckie,
// Process Engineering of Size Reduction: Ball Milling, 1984, ch. 3): the mass in class i
// (coarsest first, the last the pan below the finest sieve) changes as
//   dm_i/dt = -S_i m_i + sum_{j<i} b_ij S_j m_j,
// S_j the specific rate at which class j breaks (1/s), b_ij the mass fraction of j's fragments
// that land in class i (each column summing to one over i > j: what stays in its own class is
// counted as not broken). Linear with S constant over a step, so a step is exactly
// m(t + h) = exp(A h) m(t) with A = (B - I) diag(S): a lower-triangular matrix whose columns sum
// to zero, so the mass is kept to round-off; the exponential by Eigen's Pade approximant with
// scaling and squaring (unsupported/MatrixFunctions, Higham 2005), which also holds where two
// rates are equal and Reid's closed form (1965) divides by their difference.
//
// The rates come from the mill (a later step: the stress events of a run's spectra); here the
// balance itself, its breakage function and its classes.

#include <vector>

namespace stirdem {

// Size classes from sieve apertures (m), coarsest first: class i holds what passes aperture i
// and stays on aperture i + 1; the last class, the pan, what passes the finest.
class SizeClasses {
 public:
  explicit SizeClasses(std::vector<double> apertures_m);
  int count() const { return static_cast<int>(apertures_m_.size()); }
  // The upper edge of class i (its sieve's aperture); the pan's lower edge is 0.
  double upper_m(int i) const { return apertures_m_[static_cast<std::size_t>(i)]; }
  const std::vector<double>& apertures_m() const { return apertures_m_; }

 private:
  std::vector<double> apertures_m_;
};

// Austin's normalised cumulative breakage function: of a particle of size y broken, the mass
// fraction finer than x is B(x, y) = phi (x/y)^gamma + (1 - phi) (x/y)^beta (Austin and Luckie
// 1972).
struct BreakageFunction {
  double phi = 0.5;
  double gamma = 1.0;
  double beta = 4.0;
  double cumulative(double x_over_y) const;
};

// The lower-triangular matrix b (b[i][j], i > j) of a breakage function on the classes: a class's
// fragments by the class they fall in, its upper edge the parent's size, normalised over the
// finer classes.
std::vector<std::vector<double>> breakage_matrix(const SizeClasses& classes,
                                                 const BreakageFunction& b);

// The fracture energies of particles of one size: log-normal about the median E50(d) =
// E_inf (1 + (d0 / d)^phi) (Tavares and King 1998, Int. J. Miner. Process. 54, 1; the size
// dependence of Tavares 2007, Handbook of Powder Technology 12, ch. 1), of spread sigma (of
// ln E), specific energies (J/kg). The fraction of the size's particles that one stress event
// of specific energy e breaks, P(e) = Phi(ln(e / E50) / sigma) (Phi the standard normal's
// distribution).
struct FractureEnergy {
  double e_inf_J_kg = 0.0;
  double d0_m = 0.0;
  double phi = 1.0;
  double sigma = 0.8;
  double median_J_kg(double size_m) const;
  double breakage_probability(double specific_energy_J_kg, double size_m) const;
};

// A batch grinding: the mass per class (kg, or any unit kept), advanced over steps of constant
// rates.
class BatchGrinding {
 public:
  BatchGrinding(std::vector<std::vector<double>> breakage, std::vector<double> mass);
  int count() const { return static_cast<int>(mass_.size()); }
  const std::vector<double>& mass() const { return mass_; }
  double total_mass() const;
  // m <- exp(A h) m with the rates S (1/s, the pan's ignored: it does not break).
  void advance(const std::vector<double>& rate_1_s, double h_s);

 private:
  std::vector<std::vector<double>> breakage_;
  std::vector<double> mass_;
};

}  // namespace stirdem
