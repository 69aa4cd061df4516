// SPDX-License-Identifier: MIT
#pragma once

#include <vector>

namespace stirdem {

// Where the energy is, at one step (stored parts) and since the start (work and losses), in J.
// Filled by the force kernel and the integrator; the balance
//   work_in + model_work = change of stored + dissipated
// holds to the integration error, and that error is what `balance_residual_J` reports.
struct EnergyLedger {
  double kinetic_translational_J = 0.0;
  double kinetic_rotational_J = 0.0;
  double gravitational_J = 0.0;  // -sum m g . x
  double normal_elastic_J = 0.0;
  double tangential_elastic_J = 0.0;
  double rolling_elastic_J = 0.0;

  double normal_damping_J = 0.0;
  double tangential_damping_J = 0.0;
  double sliding_J = 0.0;
  double rolling_J = 0.0;
  // Energy that a stiffness varying with overlap (Mindlin k_t, Hertz EPSD k_r) puts into the
  // springs without a force doing work for it; zero for the linear law.
  double stiffness_work_J = 0.0;
  std::vector<double> group_work_J;  // work done on the particles by each shape group

  double kinetic_J() const { return kinetic_translational_J + kinetic_rotational_J; }
  double elastic_J() const { return normal_elastic_J + tangential_elastic_J + rolling_elastic_J; }
  double stored_J() const { return kinetic_J() + gravitational_J + elastic_J(); }
  double dissipated_J() const {
    return normal_damping_J + tangential_damping_J + sliding_J + rolling_J;
  }
  double work_in_J() const {
    double w = 0.0;
    for (double g : group_work_J) w += g;
    return w;
  }
};

// (work in + model work) - (change of stored + dissipated) between two ledgers, in J.
inline double balance_residual_J(const EnergyLedger& from, const EnergyLedger& to) {
  const double in =
      (to.work_in_J() - from.work_in_J()) + (to.stiffness_work_J - from.stiffness_work_J);
  const double out = (to.stored_J() - from.stored_J()) + (to.dissipated_J() - from.dissipated_J());
  return in - out;
}

}  // namespace stirdem
