// SPDX-License-Identifier: MIT
#include "stirdem/dynamics/time_step.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "stirdem/core/constants.hpp"

namespace stirdem {

double rayleigh_time_step_s(const Material& m, double radius_m) {
  return pi * radius_m * std::sqrt(m.density_kg_m3 / m.shear_modulus_Pa()) /
         (0.1631 * m.poisson_ratio + 0.8766);
}

namespace {

// docs/performance.md, "The step chosen by accuracy": the demo mill (examples/05, linear,
// e = 0.2) continued from one developed flow over 20 s windows at each step, against 40 steps
// per contact (`validation/step_accuracy.py`). Its dashpots' limit is 7 ln(1/e) steps.
struct MeasuredStep {
  double steps;
  double power_pct, power_error_pct;
  double normal_share, normal_share_error;
};
constexpr MeasuredStep measured_steps[] = {{14, -0.8, 1.6, 0.0005, 0.0013},
                                           {15, -1.9, 1.6, 0.0009, 0.0013},
                                           {16, 0.7, 1.6, -0.0009, 0.0013},
                                           {20, -0.6, 1.5, -0.0021, 0.0013},
                                           {30, 1.7, 1.6, -0.0029, 0.0014}};
constexpr double measured_reference_steps = 40.0;
constexpr double measured_restitution = 0.2;

double sphere_mass_kg(const Material& m, double radius_m) {
  return m.density_kg_m3 * 4.0 / 3.0 * pi * radius_m * radius_m * radius_m;
}
}  // namespace

TimeStepLimit time_step_limit(const std::vector<Material>& materials, const ContactTable& table,
                              const std::vector<MaterialSizes>& particle_sizes,
                              const std::vector<int>& wall_materials, double max_impact_speed_m_s,
                              std::optional<double> steps_per_contact) {
  TimeStepLimit limit;
  limit.shortest_contact_s = std::numeric_limits<double>::infinity();
  double rayleigh = std::numeric_limits<double>::infinity();
  double stable_s = std::numeric_limits<double>::infinity();

  auto consider = [&](int a, int b, double m_eff, double r_eff, const std::string& name) {
    const ContactModel& model = table.get(a, b);
    const double t_c =
        model.law == NormalLaw::linear
            ? linear_contact_duration_s(model.normal_stiffness_N_m, m_eff, model.restitution)
            : hertz_contact_duration_s(model.youngs_star_Pa, r_eff, m_eff, max_impact_speed_m_s);
    if (t_c < limit.shortest_contact_s) {
      limit.shortest_contact_s = t_c;
      limit.limiting_pair = name;
    }
    const DashpotStability d = dashpot_stability(model, m_eff, r_eff, t_c, max_impact_speed_m_s);
    if (d.steps() > 0.0 && t_c / d.steps() < stable_s) {
      stable_s = t_c / d.steps();
      limit.stability_dashpot =
          name + (d.tangential_steps > d.normal_steps ? " tangential" : " normal");
    }
  };

  const int n = static_cast<int>(materials.size());
  for (int a = 0; a < n; ++a) {
    const MaterialSizes& sa = particle_sizes[static_cast<std::size_t>(a)];
    if (sa.count == 0) continue;
    const Material& ma = materials[static_cast<std::size_t>(a)];
    // The smallest particles give the shortest contacts (t_c grows with m* and R*).
    const double mass_a = sphere_mass_kg(ma, sa.min_radius_m);
    if (table.get(a, a).law == NormalLaw::hertz)
      rayleigh = std::min(rayleigh, rayleigh_time_step_s(ma, sa.min_radius_m));
    for (int b = a; b < n; ++b) {
      const MaterialSizes& sb = particle_sizes[static_cast<std::size_t>(b)];
      if (sb.count == 0 || (a == b && sa.count < 2)) continue;
      const double mass_b = sphere_mass_kg(materials[static_cast<std::size_t>(b)], sb.min_radius_m);
      consider(a, b, mass_a * mass_b / (mass_a + mass_b),
               sa.min_radius_m * sb.min_radius_m / (sa.min_radius_m + sb.min_radius_m),
               ma.name + "-" + materials[static_cast<std::size_t>(b)].name);
    }
    for (int w : wall_materials)
      consider(a, w, mass_a, sa.min_radius_m,
               ma.name + "-wall " + materials[static_cast<std::size_t>(w)].name);
  }
  if (!std::isfinite(limit.shortest_contact_s)) {
    limit = TimeStepLimit{};
    return limit;
  }
  if (std::isfinite(stable_s)) limit.stable_time_step_s = stable_s;
  limit.max_time_step_s =
      limit.shortest_contact_s /
      std::max(min_steps_per_contact, stability_margin * limit.stable_steps_per_contact());
  limit.recommended_s =
      limit.shortest_contact_s /
      steps_per_contact.value_or(
          std::max(default_steps_per_contact, stability_margin * limit.stable_steps_per_contact()));
  if (std::isfinite(rayleigh)) {
    limit.rayleigh_step_s = rayleigh;
    limit.recommended_s = std::min(limit.recommended_s, rayleigh_fraction * rayleigh);
  }
  return limit;
}

std::string describe_step_accuracy(const TimeStepLimit& limit, double steps_per_contact) {
  const double stable = limit.stable_steps_per_contact();
  const double measured_limit = 7.0 * std::log(1.0 / measured_restitution);
  // Compared by the margin over the dashpots' limit where there is one, else by the steps.
  const double scale = stable > 0.0 ? measured_limit / stable : 1.0;
  std::string out = stable > 0.0
                        ? fmt::format(
                              "dashpots: stable above {:.4g} steps per contact ({}); this step is "
                              "{:.3g} x that\n",
                              stable, limit.stability_dashpot, steps_per_contact / stable)
                        : "dashpots: none limits the step\n";
  const double at = steps_per_contact * scale;  // the demo's steps at this margin
  if (at >= measured_reference_steps)
    return out + fmt::format(
                     "step bias: at or beyond the {:g} steps of docs/performance.md's "
                     "reference\n",
                     measured_reference_steps);
  const MeasuredStep* row = nullptr;
  for (const MeasuredStep& m : measured_steps)
    if (m.steps <= at * (1.0 + 1e-9)) row = &m;
  if (row == nullptr)
    return out + fmt::format(
                     "step bias: below every step measured stable ({:g} steps at e = "
                     "{:g}); expect a bias\n",
                     measured_steps[0].steps, measured_restitution);
  return out + fmt::format(
                   "step bias, measured in the demo mill at {:g} steps per contact (e = {:g}, "
                   "{:.3g} x its dashpots' limit; docs/performance.md): power {:+.1f} +- {:.1f} "
                   "%, normal share {:+.4f} +- {:.4f} of {:g} steps'\n",
                   row->steps, measured_restitution, row->steps / measured_limit, row->power_pct,
                   row->power_error_pct, row->normal_share, row->normal_share_error,
                   measured_reference_steps);
}

}  // namespace stirdem
