// SPDX-License-Identifier: MIT
#include "stirdem/case/slurry_options.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <memory>

#include "stirdem/case/case_reader.hpp"
#include "stirdem/core/error.hpp"
#include "stirdem/coupling/assumed_slurry.hpp"
#include "stirdem/lab/table.hpp"

namespace stirdem {

SwirlTable read_swirl_table(const std::string& path) {
  const lab::Table t = lab::read_table(path);
  const std::size_t h = t.find_header_row(
      [](const std::string& cell) {
        const std::string n = lab::normalized_name(cell);
        return n == lab::normalized_name("r_m") || n == lab::normalized_name("z_m") ||
               n == lab::normalized_name("u_theta_m_s");
      },
      3);
  if (h == t.rows.size())
    throw InputError(path + ": expected a header row with the columns r_m, z_m, u_theta_m_s");
  const std::vector<std::string>& header = t.rows[h];
  const int cols[3] = {lab::find_column(header, {"r_m"}), lab::find_column(header, {"z_m"}),
                       lab::find_column(header, {"u_theta_m_s"})};
  struct Node {
    double r, z, u;
    std::size_t row;
  };
  std::vector<Node> nodes;
  std::vector<double> rs, zs;
  for (std::size_t row = h + 1; row < t.rows.size(); ++row) {
    Node n{lab::number_at(t, row, static_cast<std::size_t>(cols[0]), "r_m"),
           lab::number_at(t, row, static_cast<std::size_t>(cols[1]), "z_m"),
           lab::number_at(t, row, static_cast<std::size_t>(cols[2]), "u_theta_m_s"), row};
    if (n.r < 0.0)
      throw InputError(
          fmt::format("{}expected a radius >= 0, got {}", lab::cell_where(t, row, "r_m"), n.r));
    nodes.push_back(n);
    rs.push_back(n.r);
    zs.push_back(n.z);
  }
  for (std::vector<double>* v : {&rs, &zs}) {
    std::sort(v->begin(), v->end());
    v->erase(std::unique(v->begin(), v->end()), v->end());
  }
  if (rs.size() < 2 || zs.size() < 2)
    throw InputError(
        fmt::format("{}: expected a grid of at least two radii and two heights, got "
                    "{} and {}",
                    path, rs.size(), zs.size()));
  // Every (r, z) of the grid once.
  std::vector<double> u(rs.size() * zs.size(), 0.0);
  std::vector<std::size_t> seen(u.size(), 0);
  for (const Node& n : nodes) {
    const auto i =
        static_cast<std::size_t>(std::lower_bound(rs.begin(), rs.end(), n.r) - rs.begin());
    const auto j =
        static_cast<std::size_t>(std::lower_bound(zs.begin(), zs.end(), n.z) - zs.begin());
    const std::size_t k = i * zs.size() + j;
    if (seen[k] != 0)
      throw InputError(fmt::format("{}r = {:g} m, z = {:g} m is given again (first on line {})",
                                   lab::cell_where(t, n.row, "r_m"), n.r, n.z,
                                   t.lines[seen[k] - 1]));
    seen[k] = n.row + 1;
    u[k] = n.u;
  }
  for (std::size_t k = 0; k < u.size(); ++k)
    if (seen[k] == 0)
      throw InputError(fmt::format(
          "{}: expected every radius with every height (a full grid); r = {:g} m, z = {:g} m "
          "is missing",
          path, rs[k / zs.size()], zs[k % zs.size()]));
  return SwirlTable(rs, zs, u);
}

CaseSlurry read_slurry(const OptionValues& t, const std::vector<ShapeGroup>& groups, int flow_group,
                       double r_min_m, double r_max_m, const std::string& case_source) {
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
  if (flow != "table" && t.has("flow_file"))
    throw InputError(t.where("flow_file") + "goes with flow = \"table\"");
  if (flow != "rest") {
    int g = flow_group;
    if (t.has("flow_group")) {
      const std::string& name = t.text("flow_group");
      g = -1;
      for (std::size_t k = 0; k < groups.size(); ++k)
        if (groups[k].name == name) g = static_cast<int>(k);
      if (g < 0) throw InputError(t.where("flow_group") + "no [[group]] named \"" + name + "\"");
    }
    if (g < 0 || g >= static_cast<int>(groups.size()))
      throw InputError(t.where("flow") + "a " + flow +
                       " flow needs flow_group, the [[group]] whose axis and speed it follows");
    const ShapeGroup& group = groups[static_cast<std::size_t>(g)];
    s.flow.group = g;
    s.flow.axis_point_m = group.axis_point_m;
    s.flow.axis = group.axis;
    if (flow == "solid_body") {
      s.flow.kind = FluidFlow::Kind::solid_body;
      s.flow.speed_fraction = t.real("flow_speed_fraction");
    } else {
      if (!t.has("flow_file")) throw InputError(t.where("flow") + "a table flow needs flow_file");
      if (group.angular_speed_rad_s == 0.0)
        throw InputError(t.where("flow_file") +
                         "the table is the swirl at its group's speed, and the group stands");
      s.flow.kind = FluidFlow::Kind::table;
      s.flow.speed_fraction = 1.0;
      s.flow.reference_speed_rad_s = group.angular_speed_rad_s;
      const std::filesystem::path file = case_directory(case_source) / t.text("flow_file");
      try {
        s.flow.swirl = std::make_shared<const SwirlTable>(read_swirl_table(file.string()));
      } catch (const InputError& e) {
        throw InputError(t.where("flow_file") + e.what());
      }
    }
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
    s.lubrication.tangential = t.boolean("tangential_films");
  } else if (t.boolean("tangential_films")) {
    throw InputError(t.where("tangential_films") + "goes with closure = \"lubrication\"");
  }
  return c;
}

void check_film_step(const OptionValues& t, const SlurrySettings& s, double dt,
                     double min_density_radius) {
  if (const std::optional<CouplingProblem> p = AssumedSlurry::check(s, dt, min_density_radius))
    throw InputError(t.where(p->key) + p->what);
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
  if (s.flow.kind == FluidFlow::Kind::table)
    out += fmt::format(" against a swirl from a table of {} radii x {} heights",
                       s.flow.swirl->r_m().size(), s.flow.swirl->z_m().size());
  else
    out += " in fluid at rest";
  if (s.rotational_drag) out += ", rotational drag";
  if (s.lubricates())
    out += fmt::format(", {} films below {:.3g} um (held at {:.3g} um)",
                       s.lubrication.tangential ? "squeeze and shear" : "squeeze",
                       1e6 * s.lubrication.outer_gap_m, 1e6 * s.lubrication.inner_gap_m);
  if (s.wet_critical_stokes > 0.0)
    out += fmt::format(", wet restitution e_dry exp(-{:g} / St) at each impact",
                       s.wet_critical_stokes);
  return out + "\n";
}

}  // namespace stirdem
