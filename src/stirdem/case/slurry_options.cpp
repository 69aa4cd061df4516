// SPDX-License-Identifier: MIT
#include "stirdem/case/slurry_options.hpp"

#include <fmt/format.h>

#include "stirdem/core/error.hpp"

namespace stirdem {

CaseSlurry read_slurry(const OptionValues& t, const std::vector<ShapeGroup>& groups, int flow_group,
                       double r_min_m, double r_max_m) {
  CaseSlurry c;
  SlurrySettings& s = c.settings;
  s.present = true;
  const bool recipe =
      t.has("solids_mass_kg") || t.has("solids_density_kg_m3") || t.has("water_mass_kg");
  if (recipe) {
    for (const char* key : {"solids_mass_kg", "solids_density_kg_m3", "water_mass_kg"})
      if (!t.has(key))
        throw InputError(t.where(key) +
                         "a recipe needs solids_mass_kg, solids_density_kg_m3 and water_mass_kg");
    if (t.has("density_kg_m3"))
      throw InputError(t.where("density_kg_m3") +
                       "give the density or the recipe (solids and water masses), not both");
    SlurryRecipe r;
    r.solids_mass_kg = t.real("solids_mass_kg");
    r.solids_density_kg_m3 = t.real("solids_density_kg_m3");
    r.liquid_mass_kg = t.real("water_mass_kg");
    r.liquid_density_kg_m3 = t.real("water_density_kg_m3");
    r.liquid_viscosity_Pa_s = t.real("water_viscosity_Pa_s");
    r.max_packing = t.real("max_packing");
    r.intrinsic_viscosity = t.real("intrinsic_viscosity");
    const SlurryProperties p = mix_slurry(r);
    if (!(p.solids_volume_fraction < r.max_packing))
      throw InputError(fmt::format(
          "{}the solids take {:.3f} of the slurry's volume, at or above max_packing ({}): no "
          "Krieger-Dougherty viscosity",
          t.where("solids_mass_kg"), p.solids_volume_fraction, r.max_packing));
    c.mixed = p;
    s.density_kg_m3 = p.density_kg_m3;
    s.viscosity_Pa_s = t.optional_real("viscosity_Pa_s").value_or(p.viscosity_Pa_s);
  } else {
    for (const char* key : {"density_kg_m3", "viscosity_Pa_s"})
      if (!t.has(key))
        throw InputError(t.where(key) +
                         "expected the slurry's density_kg_m3 and viscosity_Pa_s, or its "
                         "recipe (solids_mass_kg, solids_density_kg_m3, water_mass_kg)");
    s.density_kg_m3 = t.real("density_kg_m3");
    s.viscosity_Pa_s = t.real("viscosity_Pa_s");
  }

  const std::string& flow = t.text("flow");
  if (flow == "solid_body") {
    int g = flow_group;
    if (t.has("flow_group")) {
      const std::string& name = t.text("flow_group");
      g = -1;
      for (std::size_t k = 0; k < groups.size(); ++k)
        if (groups[k].name == name) g = static_cast<int>(k);
      if (g < 0) throw InputError(t.where("flow_group") + "no [[group]] named \"" + name + "\"");
    }
    if (g < 0 || g >= static_cast<int>(groups.size()))
      throw InputError(t.where("flow") +
                       "a solid_body flow needs flow_group, the [[group]] "
                       "whose axis and speed it follows");
    s.flow.kind = FluidFlow::Kind::solid_body;
    s.flow.group = g;
    s.flow.speed_fraction = t.real("flow_speed_fraction");
    s.flow.axis_point_m = groups[static_cast<std::size_t>(g)].axis_point_m;
    s.flow.axis = groups[static_cast<std::size_t>(g)].axis;
  }

  const std::string& drag = t.text("drag");
  s.drag = drag == "di_felice"          ? DragLaw::di_felice
           : drag == "schiller_naumann" ? DragLaw::schiller_naumann
           : drag == "stokes"           ? DragLaw::stokes
                                        : DragLaw::none;
  s.voidage_cell_m = t.optional_real("voidage_cell_m").value_or(8.0 * r_max_m);
  s.drag_refresh_steps = static_cast<int>(t.integer("drag_refresh_steps"));
  s.rotational_drag = t.boolean("rotational_drag");
  if (t.text("closure") == "restitution") s.wet_critical_stokes = t.real("critical_stokes");
  if (t.text("closure") == "lubrication") {
    s.lubrication.viscosity_Pa_s = s.viscosity_Pa_s;
    s.lubrication.outer_gap_m = t.optional_real("film_gap_m").value_or(0.1 * r_min_m);
    s.lubrication.inner_gap_m = t.optional_real("roughness_m").value_or(1e-3 * r_min_m);
    if (!(s.lubrication.inner_gap_m < s.lubrication.outer_gap_m))
      throw InputError(fmt::format("{}the roughness ({} m) must be below film_gap_m ({} m)",
                                   t.where("roughness_m"), s.lubrication.inner_gap_m,
                                   s.lubrication.outer_gap_m));
  }
  return c;
}

void check_film_step(const OptionValues& t, const SlurrySettings& s, double dt,
                     double min_density_radius) {
  if (!s.lubricates()) return;
  // c / m = 6 pi mu R^2 / (h rho 4/3 pi R^3) = 4.5 mu / (h rho R).
  constexpr double kMost = 0.5;
  const double number =
      4.5 * s.viscosity_Pa_s * dt / (s.lubrication.inner_gap_m * min_density_radius);
  if (number > kMost)
    throw InputError(fmt::format(
        "{}the film at the roughness gap ({} m) is too stiff for the time step {} s (its "
        "damping x step / mass is {:.3g}, at most {}): raise roughness_m to {:.3g} m or shorten "
        "the step",
        t.where("roughness_m"), s.lubrication.inner_gap_m, dt, number, kMost,
        s.lubrication.inner_gap_m * number / kMost));
}

std::string describe_slurry(const CaseSlurry& c) {
  const SlurrySettings& s = c.settings;
  std::string out =
      fmt::format("slurry: {:.0f} kg/m3, {:.3g} mPa s", s.density_kg_m3, 1e3 * s.viscosity_Pa_s);
  if (c.mixed)
    out += fmt::format(" (mixed: {:.0f} cm3, solids volume fraction {:.3f})",
                       1e6 * c.mixed->volume_m3, c.mixed->solids_volume_fraction);
  const char* drag = s.drag == DragLaw::di_felice          ? "Di Felice"
                     : s.drag == DragLaw::schiller_naumann ? "Schiller-Naumann"
                     : s.drag == DragLaw::stokes           ? "Stokes"
                                                           : "no";
  out += fmt::format("; {} drag", drag);
  if (s.flow.kind == FluidFlow::Kind::solid_body)
    out += fmt::format(" against a flow turning at {} of its group's speed", s.flow.speed_fraction);
  else
    out += " in fluid at rest";
  if (s.rotational_drag) out += ", rotational drag";
  if (s.lubricates())
    out += fmt::format(", squeeze films below {:.3g} um (held at {:.3g} um)",
                       1e6 * s.lubrication.outer_gap_m, 1e6 * s.lubrication.inner_gap_m);
  if (s.wet_critical_stokes > 0.0)
    out += fmt::format(", wet restitution e_dry exp(-{:g} / St) at each impact",
                       s.wet_critical_stokes);
  return out + "\n";
}

}  // namespace stirdem
