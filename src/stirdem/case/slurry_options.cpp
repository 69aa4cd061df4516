// SPDX-License-Identifier: MIT
#include "stirdem/case/slurry_options.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <memory>

#include "stirdem/case/case_reader.hpp"
#include "stirdem/core/error.hpp"
#include "stirdem/coupling/assumed_slurry.hpp"
#include "stirdem/coupling/solved_slurry.hpp"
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
  for (const char* key : {"volume_m3", "fluid_cell_m", "kernel_width_m"})
    if (flow != "solved" && t.has(key))
      throw InputError(t.where(key) + "goes with flow = \"solved\"");
  if (flow == "solved" && flow_group < 0)
    throw InputError(t.where("flow") +
                     "a solved flow needs a mill case: its grid is the mill's chamber");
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
    } else if (flow == "solved") {
      // (Its grid is the chamber's: placed by the mill case, solved_flow_grid.)
      s.flow.kind = FluidFlow::Kind::solved;
      s.flow.speed_fraction = 1.0;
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
           : drag == "gidaspow"         ? DragLaw::gidaspow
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
                     : s.drag == DragLaw::gidaspow         ? "Gidaspow (Ergun, Wen-Yu)"
                     : s.drag == DragLaw::schiller_naumann ? "Schiller-Naumann"
                     : s.drag == DragLaw::stokes           ? "Stokes"
                                                           : "no";
  out += fmt::format("; {} drag", drag);
  switch (s.flow.kind) {
    case FluidFlow::Kind::solid_body:
      out +=
          fmt::format(" against a flow turning at {} of its group's speed", s.flow.speed_fraction);
      break;
    case FluidFlow::Kind::table:
      out += fmt::format(" against a swirl from a table of {} radii x {} heights",
                         s.flow.swirl->r_m().size(), s.flow.swirl->z_m().size());
      break;
    case FluidFlow::Kind::solved:
      out += " against the solved flow";
      break;
    case FluidFlow::Kind::rest:
      out += " in fluid at rest";
      break;
  }
  if (s.rotational_drag) out += ", rotational drag";
  if (s.lubricates())
    out += fmt::format(", {} films below {:.3g} um (held at {:.3g} um)",
                       s.lubrication.tangential ? "squeeze and shear" : "squeeze",
                       1e6 * s.lubrication.outer_gap_m, 1e6 * s.lubrication.inner_gap_m);
  if (s.wet_critical_stokes > 0.0)
    out += fmt::format(", wet restitution e_dry exp(-{:g} / St) at each impact",
                       s.wet_critical_stokes);
  out += "\n";
  if (s.flow.kind == FluidFlow::Kind::solved) {
    const SolvedFlow& f = s.solved;
    const double dr = (f.r_outer_m - f.r_inner_m) / f.cells_r;
    const double arc = 0.5 * (f.r_inner_m + f.r_outer_m) * 2.0 * pi / f.cells_theta;
    out += fmt::format(
        "solved flow: grid {} x {} x {} (r, theta, z) = {} cells of {:.3g} x {:.3g} x {:.3g} mm "
        "from the shaft (r = {:.4g} m) to the wall (r = {:.4g} m), the slurry's level "
        "{:.4g} m above the floor (a free-slip lid); kernel half-width {:.3g} mm; one fluid "
        "step every {} DEM steps\n",
        f.cells_r, f.cells_theta, f.cells_z, f.cells_r * f.cells_theta * f.cells_z, 1e3 * dr,
        1e3 * arc, 1e3 * f.fill_height_m / f.cells_z, f.r_inner_m, f.r_outer_m, f.fill_height_m,
        1e3 * f.kernel_width_m, f.coupling_steps);
  }
  return out;
}

void solved_flow_grid(const OptionValues& t, const StirredMill& mill, double beads_volume_m3,
                      double d_min_m, double d_max_m, double time_step_s,
                      const std::optional<SlurryProperties>& mixed, SlurrySettings& s) {
  if (s.flow.kind != FluidFlow::Kind::solved) return;
  if (mill.horizontal)
    throw InputError(t.where("flow") +
                     "a solved flow is built for vertical chambers (its grid's axis the "
                     "chamber's, gravity along it); this chamber is horizontal");
  SolvedFlow& f = s.solved;
  f.r_inner_m = 0.5 * mill.shaft_diameter_m;
  f.r_outer_m = 0.5 * mill.chamber_diameter_m;
  f.bottom_z_m = 0.0;
  f.shaft_from_z_m = std::max(0.0, mill.chamber_height_m - mill.shaft_length_m);
  // The level: the slurry and the beads fill the annulus from the floor, less the stirrer's
  // parts below it (the stirrer's volume in proportion to the height, fixed-point).
  const std::optional<double> volume =
      t.has("volume_m3") ? std::optional<double>(t.real("volume_m3"))
                         : (mixed ? std::optional<double>(mixed->volume_m3) : std::nullopt);
  if (!volume)
    throw InputError(t.where("volume_m3") +
                     "a solved flow needs the slurry's volume: volume_m3, or the recipe");
  const double area = pi * (f.r_outer_m * f.r_outer_m - f.r_inner_m * f.r_inner_m);
  const double parts =
      mill.stirrer_volume_m3() - pi * f.r_inner_m * f.r_inner_m * mill.shaft_length_m;
  double level = (*volume + beads_volume_m3) / area;
  for (int k = 0; k < 20; ++k)
    level =
        (*volume + beads_volume_m3 + parts * std::min(1.0, level / mill.chamber_height_m)) / area;
  if (!(level <= mill.chamber_height_m))
    throw InputError(fmt::format(
        "{}the slurry ({:.4g} m3) and the beads ({:.4g} m3) fill the chamber to {:.4g} m, above "
        "its height {:.4g} m",
        t.where(t.has("volume_m3") ? "volume_m3" : "water_mass_kg"), *volume, beads_volume_m3,
        level, mill.chamber_height_m));
  f.fill_height_m = level;
  const double cell = t.optional_real("fluid_cell_m").value_or(1.5 * d_max_m);
  f.cells_r = std::max(1, static_cast<int>(std::lround((f.r_outer_m - f.r_inner_m) / cell)));
  f.cells_theta =
      std::max(3, static_cast<int>(std::lround(pi * (f.r_inner_m + f.r_outer_m) / cell)));
  f.cells_z = std::max(1, static_cast<int>(std::lround(level / cell)));
  f.kernel_width_m = t.optional_real("kernel_width_m").value_or(2.0 * d_max_m);
  // A grid too coarse for the stirrer: two cells at least from the shaft to the tips, and the
  // stirrer's levels (pins, discs) in cells of their own.
  const double dr = (f.r_outer_m - f.r_inner_m) / f.cells_r, dz = level / f.cells_z;
  const double reach = mill.tip_radius_m() - f.r_inner_m;
  const double spacing = mill.stirrer == StirrerKind::pins    ? mill.pin_spacing_m
                         : mill.stirrer == StirrerKind::discs ? mill.disc_spacing_m
                                                              : 0.0;
  if (f.cells_r < 2 || f.cells_z < 2 || 2.0 * dr > reach || (spacing > 0.0 && 2.0 * dz > spacing))
    throw InputError(fmt::format(
        "{}cells of {:.3g} m (dr {:.3g} m, dz {:.3g} m) are too coarse for the stirrer: it needs "
        "two cells from the shaft to the tips ({:.3g} m){} and two cells across the slurry",
        t.where("fluid_cell_m"), cell, dr, dz, reach,
        spacing > 0.0 ? fmt::format(" and two between its levels ({:.3g} m)", spacing) : ""));
  const long long given = t.integer("coupling_steps");
  f.coupling_steps = given > 0 ? static_cast<int>(given)
                               : SolvedSlurry::default_coupling_steps(s, time_step_s, 0.5 * d_min_m,
                                                                      mill.tip_speed_m_s());
  f.coupling_interval_s = f.coupling_steps * time_step_s;
  if (const std::optional<CouplingProblem> p =
          SolvedSlurry::check(s, time_step_s, 0.5 * d_min_m, mill.tip_speed_m_s()))
    throw InputError(t.where(p->key) + p->what);
}

}  // namespace stirdem
