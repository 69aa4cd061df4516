// SPDX-License-Identifier: MIT
#include "stirdem/case/case_schema.hpp"

#include <stdexcept>

#include <fmt/format.h>

#include "stirdem/contact/contact_law_registry.hpp"
#include "stirdem/dynamics/time_step.hpp"

namespace stirdem {

namespace {

constexpr double inf = 1e308;

OptionSpec real(std::string key, std::optional<double> def, std::string unit, double min,
                double max, std::string help, bool min_exclusive = false) {
  OptionSpec o;
  o.key = std::move(key);
  o.type = OptionType::real;
  if (def) o.default_value = *def;
  o.optional = !def.has_value();
  o.unit = std::move(unit);
  o.min = min;
  o.max = max;
  o.min_exclusive = min_exclusive;
  o.help = std::move(help);
  return o;
}

OptionSpec positive(std::string key, std::optional<double> def, std::string unit,
                    std::string help) {
  return real(std::move(key), def, std::move(unit), 0.0, inf, std::move(help), true);
}

OptionSpec required(OptionSpec o) {
  o.optional = false;
  o.default_value.reset();
  return o;
}

OptionSpec other(std::string key, OptionType type, std::optional<OptionValue> def, std::string unit,
                 std::string help, std::vector<std::string> choices = {}) {
  OptionSpec o;
  o.key = std::move(key);
  o.type = type;
  o.default_value = std::move(def);
  o.optional = !o.default_value.has_value();
  o.unit = std::move(unit);
  o.choices = std::move(choices);
  o.help = std::move(help);
  return o;
}

std::vector<OptionSpec> contact_options(bool with_defaults) {
  auto d = [&](OptionValue v) -> std::optional<OptionValue> {
    if (with_defaults) return v;
    return std::nullopt;
  };
  auto dr = [&](double v) -> std::optional<double> {
    if (with_defaults) return v;
    return std::nullopt;
  };
  return {
      other("law", OptionType::choice, d(std::string("linear")), "",
            "normal contact law: linear spring-dashpot or Hertz-Mindlin no-slip",
            law_keywords("law")),
      positive("normal_stiffness_N_m", dr(1e7), "N/m", "linear law: normal spring stiffness k_n"),
      positive("tangential_stiffness_N_m", std::nullopt, "N/m",
               "linear law: tangential stiffness k_t (default: tangential_stiffness_ratio * k_n)"),
      positive("tangential_stiffness_ratio", std::nullopt, "",
               "k_t / k_n (linear: default 2/7; Hertz: unset = Mindlin 8 G* a, set = ratio * S_n)"),
      real("restitution", dr(0.5), "", 0.0, 1.0,
           "coefficient of restitution e of a normal impact (sets the normal dashpot)"),
      real("sliding_friction", dr(0.5), "", 0.0, inf, "Coulomb friction coefficient mu"),
      other("tangential_damping", OptionType::choice, std::nullopt, "",
            "tangential dashpot: from_stiffness (EDEM; default for Hertz), equal_normal "
            "(LIGGGHTS hooke; default for linear) or ratio (tangential_damping_ratio * gamma_n)",
            law_keywords("tangential_damping")),
      real("tangential_damping_ratio", dr(1.0), "", 0.0, inf,
           "gamma_t / gamma_n when tangential_damping = \"ratio\" (0: no tangential dashpot)"),
      other("rolling", OptionType::choice, d(std::string("none")), "",
            "rolling resistance: none, constant_torque (Ai et al. 2011 model A, EDEM's default) or "
            "epsd (elastic-plastic spring-dashpot, model C)",
            law_keywords("rolling")),
      real("rolling_friction", dr(0.0), "", 0.0, inf, "rolling friction coefficient mu_r"),
      real("rolling_damping_ratio", dr(0.3), "", 0.0, inf,
           "EPSD: rolling dashpot as a fraction of critical"),
      other("limit_normal_force", OptionType::boolean, d(false), "",
            "clamp the normal force at zero (no pull at the end of a damped contact; e then "
            "comes out a little higher than given)"),
      other("convention", OptionType::choice, d(std::string("stirdem")), "",
            "where codes differ: stirdem (the Coulomb limit on the whole tangential force, the "
            "scheme's restitution corrected) or liggghts (LIGGGHTS 3.8's: the limit on the "
            "spring only, the tangential dashpot added while sticking, so |F_t| can exceed "
            "mu F_n; for matching published LIGGGHTS results; docs/validation.md)",
            law_keywords("convention")),
  };
}

OptionSpec hardness_option() {
  return positive("hardness_Pa", std::nullopt, "Pa",
                  "hardness H of Archard's wear law V = K F_n s / H (wear maps and bead wear)");
}

OptionSpec archard_option() {
  return positive("archard_coefficient", std::nullopt, "",
                  "dimensionless wear coefficient K of Archard's law (with hardness_Pa)");
}

TableSpec material_table() {
  return {"material",
          true,
          {
              other("name", OptionType::text, std::nullopt, "", "name other tables refer to"),
              required(positive("density_kg_m3", std::nullopt, "kg/m3", "density")),
              positive("youngs_modulus_Pa", std::nullopt, "Pa",
                       "Young's modulus E (needed by the Hertz law)"),
              real("poisson_ratio", std::nullopt, "", -1.0, 0.5,
                   "Poisson ratio (needed by the Hertz law)", true),
              hardness_option(),
              archard_option(),
          },
          "what particles and walls are made of"};
}

TableSpec contact_table() {
  return {"contact", false, contact_options(true),
          "the contact law of every pair of materials not listed in [[contact.pair]]"};
}

TableSpec contact_pair_table() {
  TableSpec pair{"contact.pair", true, contact_options(false),
                 "a pair of materials whose contact differs from [contact]; keys not given "
                 "are taken from [contact]"};
  OptionSpec materials = other("materials", OptionType::text_pair, std::nullopt, "",
                               "the two material names, e.g. [\"bead\", \"steel\"]");
  materials.optional = false;
  pair.options.insert(pair.options.begin(), materials);
  return pair;
}

OptionSpec integer(std::string key, long long def, double min, double max, std::string help) {
  OptionSpec o = real(std::move(key), static_cast<double>(def), "", min, max, std::move(help));
  o.type = OptionType::integer;
  o.default_value = def;
  return o;
}

OptionSpec list(std::string key, std::string unit, std::string help) {
  OptionSpec o = positive(std::move(key), std::nullopt, std::move(unit), std::move(help));
  o.type = OptionType::real_list;
  return o;
}

OptionSpec steps_per_contact_option() {
  return real("steps_per_contact", std::nullopt, "", 1.0, 1e6,
              fmt::format("the step as the shortest contact's duration over this (default {:g}, "
                          "or {:g} x the dashpots' stability limit if more; fewer than that is "
                          "refused: docs/performance.md, \"The step chosen by accuracy\"); not "
                          "with time_step_s",
                          default_steps_per_contact, stability_margin));
}

OptionSpec allow_any_step_option() {
  return other("allow_any_step", OptionType::boolean, false, "",
               "accept a step below the least, an unstable one too (to measure a step's bias: "
               "validation/step_accuracy.py)");
}

OptionSpec threads_option() {
  return integer("threads", 1, 1, 256, "OpenMP threads");
}

OptionSpec gravity_option() {
  return other("gravity_m_s2", OptionType::vector3, Vec3{0, 0, -9.81}, "m/s2",
               "gravitational acceleration");
}

TableSpec slurry_table(CaseKind kind) {
  const bool mill = kind == CaseKind::mill;
  std::vector<OptionSpec> o{
      positive("density_kg_m3", std::nullopt, "kg/m3",
               "the slurry's density (or give its recipe: solids_mass_kg, solids_density_kg_m3, "
               "water_mass_kg)"),
      positive("viscosity_Pa_s", std::nullopt, "Pa s",
               "the slurry's dynamic viscosity, if measured (default: Krieger-Dougherty from the "
               "recipe)"),
      positive("solids_mass_kg", std::nullopt, "kg", "recipe: mass of the solids"),
      positive("solids_density_kg_m3", std::nullopt, "kg/m3",
               "recipe: density of the solids (silica sand 2650-2670)"),
      positive("water_mass_kg", std::nullopt, "kg", "recipe: mass of the water"),
      positive("water_density_kg_m3", 998.2, "kg/m3", "recipe: water at 20 C"),
      positive("water_viscosity_Pa_s", 1.002e-3, "Pa s", "recipe: water at 20 C"),
      real("max_packing", 0.6, "", 0.0, 1.0,
           "recipe: the solids' maximum volume fraction phi_max of Krieger-Dougherty", true),
      positive("intrinsic_viscosity", 2.5, "",
               "recipe: intrinsic viscosity [eta] of Krieger-Dougherty (2.5 for spheres)"),
      other("flow", OptionType::choice, std::string("rest"), "",
            "the fluid's motion: assumed at rest, turning as a solid body about the " +
                std::string(mill ? "stirrer's axis" : "flow_group's axis") +
                " at flow_speed_fraction of its angular speed, or swirling about it as "
                "flow_file's table says; or solved (mill cases): the locally averaged "
                "equations on a grid of the chamber, driven by the stirrer and the beads "
                "(docs/theory/fluid.md)",
            {"rest", "solid_body", "table", "solved"}),
      positive("volume_m3", std::nullopt, "m3",
               "solved: the slurry's volume, which with the beads' sets its level (default: the "
               "recipe's)"),
      positive("fluid_cell_m", std::nullopt, "m",
               "solved: the grid's cell size in r, along the arc at mid-radius and in z "
               "(default: 1.5 largest bead diameters)"),
      positive("kernel_width_m", std::nullopt, "m",
               "solved: the half-width of the raised-cosine kernel that smooths the beads onto "
               "the grid (default: 2 largest bead diameters)"),
      integer("coupling_steps", 0, 0, 1e9,
              "solved: DEM steps per fluid step (0: chosen from the drag's relaxation and the "
              "beads' travel in a step, printed by check)"),
      real("flow_speed_fraction", 0.5, "", 0.0, 1.0,
           "solid_body: the fluid's angular speed / the " +
               std::string(mill ? "stirrer's" : "group's")),
      other("flow_file", OptionType::text, std::nullopt, "",
            "table: a CSV (or tab- or semicolon-separated) table with columns r_m, z_m, "
            "u_theta_m_s on a full grid of r and z (a CFD result): the swirl at r from the axis "
            "and z along it from " +
                std::string(mill ? "the floor" : "the group's axis point") + ", in the sense the " +
                std::string(mill ? "stirrer" : "group") +
                " turns, at its speed in the case; scaled with that speed as it changes, "
                "bilinear between nodes, held beyond them; relative to the case file"),
      other("drag", OptionType::choice, std::string("di_felice"), "",
            "drag law: di_felice (Di Felice 1994, the local voidage from cells), gidaspow "
            "(Gidaspow 1994: Ergun's below a voidage of 0.8, Wen-Yu's above), "
            "schiller_naumann (a single sphere), stokes (Re << 1) or none",
            {"di_felice", "gidaspow", "schiller_naumann", "stokes", "none"}),
      positive("voidage_cell_m", std::nullopt, "m",
               "edge of the cubic cells the voidage is averaged over (default: 4 largest "
               "diameters)"),
      integer("drag_refresh_steps", 50, 1, 1e6,
              "steps between updates of each bead's drag coefficient (and of the voidage)"),
      other("rotational_drag", OptionType::boolean, false, "",
            "the torque 8 pi mu R^3 (Omega_fluid - omega) on spinning beads"),
      other("closure", OptionType::choice, std::string("lubrication"), "",
            "what the slurry does to impacts: lubrication (squeeze films between approaching "
            "surfaces), restitution (each impact's normal dashpot set for e_dry exp(-St_c / St), "
            "St = m* v / (6 pi mu R*^2) of its impact speed) or none",
            {"lubrication", "restitution", "none"}),
      positive("critical_stokes", 35.0, "",
               "restitution: St_c, the Stokes number of e_wet / e_dry = 1/e (Legendre et al. "
               "2006)"),
      positive("film_gap_m", std::nullopt, "m",
               "lubrication: the gap below which a film acts (default: 0.1 of the smallest "
               "radius)"),
      positive("roughness_m", std::nullopt, "m",
               "lubrication: the gap the film force is held at below it, the surfaces' "
               "roughness (default: 0.001 of the smallest radius)"),
      other("tangential_films", OptionType::boolean, false, "",
            "lubrication: the films' shear too, 6 pi mu R* (8/15) ln(R*/h) against the "
            "surfaces' sliding past each other (spin included), with its torques"),
  };
  if (!mill)
    o.insert(o.begin() + 15,
             other("flow_group", OptionType::text, std::nullopt, "",
                   "solid_body, table: the [[group]] whose axis and speed the flow follows"));
  return {"slurry", false, std::move(o),
          "the fluid between the beads (its motion assumed, one-way coupled, or solved, two-way "
          "coupled); without this table the run is dry"};
}

// A meshed surface's file and its placement (a scene's mesh shape, a mill's mesh stirrer).
std::vector<OptionSpec> mesh_file_options(const std::string& file_help) {
  return {other("file", OptionType::text, std::nullopt, "",
                "mesh: STL (ASCII or binary) or another format Assimp reads" + file_help +
                    "; relative to the case file"),
          other("units", OptionType::choice, std::string("m"), "",
                "mesh: the length unit of the file's coordinates", {"m", "mm", "cm", "in"}),
          other("rotate_deg", OptionType::vector3, Vec3{}, "deg",
                "mesh: turned about x, then y, then z (after the units, before translate_m)"),
          other("translate_m", OptionType::vector3, Vec3{}, "m", "mesh: then moved by")};
}

std::vector<TableSpec> scene_schema() {
  std::vector<TableSpec> s;
  s.push_back({"run",
               false,
               {
                   required(positive("duration_s", std::nullopt, "s", "simulated time of a scene")),
                   positive("time_step_s", std::nullopt, "s",
                            "time step (default: from steps_per_contact; a step that gives fewer "
                            "steps per contact than that key's least is refused)"),
                   steps_per_contact_option(),
                   allow_any_step_option(),
                   threads_option(),
                   gravity_option(),
                   positive("neighbor_skin_m", std::nullopt, "m",
                            "Verlet skin (default: 0.4 x the smallest radius)"),
                   positive("max_impact_speed_m_s", 10.0, "m/s",
                            "Hertz law: the largest impact speed expected, for the time step"),
                   other("bounds_min_m", OptionType::vector3, std::nullopt, "m",
                         "lower corner of the box the particles must stay in (with "
                         "bounds_max_m; the watchdog stops a run whose particle leaves it)"),
                   other("bounds_max_m", OptionType::vector3, std::nullopt, "m",
                         "upper corner of that box"),
               },
               "how long and how finely to simulate"});
  s.push_back({"output",
               false,
               {
                   other("directory", OptionType::text, std::nullopt, "",
                         "run directory (relative to the working directory; --out overrides it; "
                         "default: runs/<case name>)"),
                   positive("trajectory_interval_s", std::nullopt, "s",
                            "interval between rows of trajectory.csv (default: duration / 100)"),
                   positive("energy_interval_s", std::nullopt, "s",
                            "interval between rows of energy.csv (default: duration / 1000)"),
               },
               "what the run directory records"});
  s.push_back(material_table());
  s.push_back(contact_table());
  s.push_back(contact_pair_table());
  s.push_back({"group",
               true,
               {
                   other("name", OptionType::text, std::nullopt, "", "name shapes refer to"),
                   other("axis_point_m", OptionType::vector3, Vec3{0, 0, 0}, "m",
                         "a point on the rotation axis"),
                   other("axis", OptionType::vector3, Vec3{0, 0, 1}, "",
                         "direction of the rotation axis (right hand)"),
                   real("speed_rpm", 0.0, "rpm", -1e6, 1e6, "rotation speed"),
               },
               "shapes that move together, rotating about an axis"});
  s.push_back(
      {"shape",
       true,
       {
           other("name", OptionType::text, std::nullopt, "", "label in outputs"),
           other("kind", OptionType::choice, std::nullopt, "",
                 "plane (point_m, normal), cylinder_shell (inside of; axis_point_m, "
                 "axis, radius_m), capsule or cylinder (start_m, end_m, radius_m), mesh "
                 "(file; particles on the side its normals point to)",
                 {"plane", "cylinder_shell", "capsule", "cylinder", "mesh"}),
           other("material", OptionType::text, std::nullopt, "", "material name"),
           other("group", OptionType::text, std::nullopt, "",
                 "the group that moves it (default: static)"),
           other("point_m", OptionType::vector3, std::nullopt, "m", "plane: a point on it"),
           other("normal", OptionType::vector3, std::nullopt, "",
                 "plane: normal toward the particles"),
           other("axis_point_m", OptionType::vector3, std::nullopt, "m",
                 "cylinder_shell: a point on the axis"),
           other("axis", OptionType::vector3, std::nullopt, "", "cylinder_shell: axis direction"),
           positive("radius_m", std::nullopt, "m", "cylinder_shell, capsule, cylinder: radius"),
           other("start_m", OptionType::vector3, std::nullopt, "m",
                 "capsule, cylinder: axis start"),
           other("end_m", OptionType::vector3, std::nullopt, "m", "capsule, cylinder: axis end"),
       },
       "a wall or a stirrer part"});
  for (OptionSpec& o : mesh_file_options("")) s.back().options.push_back(std::move(o));
  s.push_back({"particle",
               true,
               {
                   other("position_m", OptionType::vector3, std::nullopt, "m", "centre"),
                   other("velocity_m_s", OptionType::vector3, Vec3{}, "m/s", "velocity"),
                   other("angular_velocity_rad_s", OptionType::vector3, Vec3{}, "rad/s",
                         "angular velocity"),
                   required(positive("radius_m", std::nullopt, "m", "radius")),
                   other("material", OptionType::text, std::nullopt, "", "material name"),
               },
               "one sphere of a scene"});
  s.push_back(slurry_table(CaseKind::scene));
  return s;
}

// A part that the stirrer or the chamber has several of (pins, discs, counter-pins): how many,
// their size, how deep the first is and how far apart they are, and how each is turned from the
// one before. Its keys follow one pattern from the part's stem: <stem>_diameter_m,
// <stem>_<size>_m, first_<stem>_from_top_m, <stem>_spacing_m, <stem>_phase_deg; the count's key
// is its own (pin_count, counter_pin_rows).
struct PartOptions {
  std::string stem{};                   // pin, disc, counter_pin
  std::string lead{};                   // before each help text: the stirrer kind ("pins: ")
  OptionSpec count{};                   // how many
  std::vector<OptionSpec> per_count{};  // after the count (counter_pins_per_row)
  std::string size = "length";          // the second size's word: length, thickness
  std::string diameter_help{};
  std::string size_help{};
  std::string first_help{};
  std::string spacing_help{};
  std::optional<double> phase_deg{};  // the phase's default (none: no phase)
  std::string phase_help{};
  std::vector<std::string> old_first_keys{};  // earlier spellings of first_<stem>_from_top_m
};

std::vector<OptionSpec> part_options(const PartOptions& p) {
  std::vector<OptionSpec> o{p.count};
  o.insert(o.end(), p.per_count.begin(), p.per_count.end());
  for (OptionSpec& given : o) given.help = p.lead + given.help;
  o.push_back(positive(p.stem + "_diameter_m", std::nullopt, "m", p.lead + p.diameter_help));
  o.push_back(positive(p.stem + "_" + p.size + "_m", std::nullopt, "m", p.lead + p.size_help));
  o.push_back(
      positive("first_" + p.stem + "_from_top_m", std::nullopt, "m", p.lead + p.first_help));
  o.back().old_keys = p.old_first_keys;
  o.push_back(positive(p.stem + "_spacing_m", std::nullopt, "m", p.lead + p.spacing_help));
  if (p.phase_deg)
    o.push_back(
        real(p.stem + "_phase_deg", *p.phase_deg, "deg", -360.0, 360.0, p.lead + p.phase_help));
  return o;
}

void append(std::vector<OptionSpec>& options, const std::vector<OptionSpec>& more) {
  options.insert(options.end(), more.begin(), more.end());
}

// [mill]: the chamber, and the counter-pins in its wall.
TableSpec mill_table() {
  const std::vector<OptionSpec> counter_pins = part_options({
      .stem = "counter_pin",
      .count = integer("counter_pin_rows", 0, 0, 1000,
                       "rows of counter-pins: flat-ended pins fixed in the wall, pointing "
                       "at the axis (wall material)"),
      .per_count = {integer("counter_pins_per_row", 4, 1, 1000,
                            "counter-pins in each row, evenly around")},
      .diameter_help = "counter-pin diameter",
      .size_help = "how far a counter-pin reaches in from the wall",
      .first_help = "depth of the uppermost row's axis below the top",
      .spacing_help = "distance between rows along the axis (needed for 2 or more)",
      .phase_deg = 45.0,
      .phase_help = "angle of each row's first counter-pin from +x about the axis",
      .old_first_keys = {"counter_pin_first_from_top_m"},
  });
  std::vector<OptionSpec> mill{
      required(positive("diameter_m", std::nullopt, "m", "chamber inner diameter")),
      required(positive("height_m", std::nullopt, "m",
                        "chamber height: along the axis from the floor (a horizontal "
                        "chamber's length)")),
      other("axis", OptionType::choice, std::string("vertical"), "",
            "vertical (along z, the floor at z = 0) or horizontal (along x, the closed "
            "end at x = 0, the drive end, the top, at x = height_m; gravity stays along "
            "-z). The chamber's and stirrer's keys are in the chamber's frame: depths "
            "from the top, angles about the axis",
            {"vertical", "horizontal"}),
      other("lid", OptionType::boolean, true, "",
            "a flat lid at the top (a horizontal chamber needs it)"),
      other("wall_material", OptionType::text, std::string("steel"), "",
            "material of the chamber wall, floor and lid"),
  };
  append(mill, counter_pins);
  return {"mill", false, std::move(mill),
          "the chamber: a cylinder, vertical or horizontal, its axis through the origin"};
}

// [stirrer]: the shaft and its pins, discs or screw, or a mesh.
TableSpec stirrer_table() {
  const std::vector<OptionSpec> pins = part_options({
      .stem = "pin",
      .lead = "pins: ",
      .count = integer("pin_count", 4, 0, 1000, "number of pins"),
      .diameter_help = "pin diameter",
      .size_help = "pin length, through the axis (tips sweep half of it)",
      .first_help = "depth of the uppermost pin's centre below the top",
      .spacing_help = "distance between pin centres along the axis (needed for 2 or more)",
      .phase_deg = 90.0,
      .phase_help = "angle between successive pins about the axis",
  });
  const std::vector<OptionSpec> discs = part_options({
      .stem = "disc",
      .lead = "discs: ",
      .count = integer("disc_count", 1, 1, 1000, "number of discs"),
      .size = "thickness",
      .diameter_help = "disc diameter",
      .size_help = "disc thickness",
      .first_help = "depth of the uppermost disc's mid-plane below the top",
      .spacing_help = "distance between disc mid-planes (needed for 2 or more)",
  });
  std::vector<OptionSpec> stirrer{
      other("kind", OptionType::choice, std::string("pins"), "",
            "pins, discs or screw on a shaft (the shaft_ keys and those of its parts), or "
            "mesh (a stirrer drawn in CAD: file; it turns about the chamber's axis)",
            {"pins", "discs", "screw", "mesh"}),
      positive("shaft_diameter_m", std::nullopt, "m", "pins, discs, screw: shaft diameter"),
      positive("shaft_length_m", std::nullopt, "m",
               "pins, discs, screw: how far the shaft reaches down from the top"),
  };
  append(stirrer, pins);
  append(stirrer, discs);
  append(stirrer,
         {
             integer("disc_holes", 0, 0, 100,
                     "discs: slots through each disc, evenly around (0: flat discs, analytic "
                     "shapes; more: each disc a generated mesh)"),
             positive("hole_inner_diameter_m", std::nullopt, "m",
                      "discs: the slots reach from this diameter"),
             positive("hole_outer_diameter_m", std::nullopt, "m", "discs: to this diameter"),
             real("hole_angle_deg", std::nullopt, "deg", 0.0, 360.0,
                  "discs: how wide each slot is about the axis (an annular sector)", true),
             real("hole_phase_deg", 0.0, "deg", -360.0, 360.0,
                  "discs: each disc's slots turned from the one above's; the first disc's first "
                  "slot is centred on +x"),
             positive("flight_diameter_m", std::nullopt, "m", "screw: flight diameter"),
             positive("flight_pitch_m", std::nullopt, "m",
                      "screw: how far the flight descends per turn"),
             positive("flight_turns", std::nullopt, "", "screw: turns of the flight"),
             positive("flight_thickness_m", std::nullopt, "m",
                      "screw: the flight's thickness along the axis"),
             positive("first_flight_from_top_m", std::nullopt, "m",
                      "screw: depth below the top where the flight's mid-surface starts (at +x)"),
             other("flight_hand", OptionType::choice, std::string("right"), "",
                   "screw: right-handed (rising, the flight winds counterclockwise seen from the "
                   "top) or left-handed",
                   {"right", "left"}),
             integer("segments", 64, 8, 4096,
                     "discs with slots, screw: segments around a circle (a turn) of their mesh"),
             required(real("speed_rpm", std::nullopt, "rpm", 0.0, 1e5, "stirrer speed")),
             other("direction", OptionType::choice, std::string("counterclockwise"), "",
                   "sense of rotation seen from the top (above; a horizontal mill's drive end)",
                   {"counterclockwise", "clockwise"}),
             other("material", OptionType::text, std::string("steel"), "",
                   "material of the shaft and its parts (or of the mesh)"),
         });
  TableSpec t = {
      "stirrer", false, std::move(stirrer),
      "the stirrer: a shaft on the axis from the top with pins, discs or a screw's flight on "
      "it, or a mesh"};
  for (OptionSpec& o : mesh_file_options(", a closed surface with its normals out"))
    t.options.push_back(std::move(o));
  return t;
}

// [[species]]: a kind of particle in the charge.
TableSpec species_table() {
  return {
      "species",
      true,
      {
          other("name", OptionType::text, std::nullopt, "", "name (also its material's name)"),
          other("role", OptionType::choice, std::string("media"), "",
                "grinding media, or feed (the material being ground)", {"media", "feed"}),
          required(positive("density_kg_m3", std::nullopt, "kg/m3", "particle density")),
          positive("youngs_modulus_Pa", std::nullopt, "Pa", "Young's modulus (Hertz law)"),
          real("poisson_ratio", std::nullopt, "", -1.0, 0.5, "Poisson ratio (Hertz law)", true),
          hardness_option(),
          archard_option(),
          list("diameter_range_m", "m", "diameters uniformly distributed in [smallest, largest]"),
          list("diameters_m", "m", "listed diameters, e.g. [0.004, 0.005, 0.006]"),
          list("mass_fractions", "",
               "mass fraction of each listed diameter (default: equal masses)"),
          positive("mass_kg", std::nullopt, "kg", "total mass of the species"),
          positive("count", std::nullopt, "", "number of particles (instead of mass_kg)"),
          real("filling", std::nullopt, "", 0.0, 1.0,
               "fraction of the chamber's volume free of the stirrer that the species fills in "
               "bulk (instead of mass_kg or count): mass = filling * free volume * "
               "bulk_solid_fraction * density_kg_m3"),
          real("bulk_solid_fraction", 0.6, "", 0.3, 0.74,
               "solid fraction of the species' bed, bulk density / density (beads settle at "
               "about 0.6)"),
      },
      "a kind of particle in the charge"};
}

// [run] of a mill.
TableSpec mill_run_table() {
  return {"run",
          false,
          {
              other("mode", OptionType::choice, std::string("demo"), "",
                    "demo (short spin-up and sampling) or actual (the study's lengths)",
                    {"demo", "actual"}),
              threads_option(),
              integer("seed", 1, 0, 1e15, "random seed of the fill"),
              gravity_option(),
              positive("time_step_s", std::nullopt, "s",
                       "time step (default: from steps_per_contact; a step that gives fewer "
                       "steps per contact than that key's least is refused)"),
              steps_per_contact_option(),
              allow_any_step_option(),
              positive("neighbor_skin_m", std::nullopt, "m",
                       "Verlet skin (default: 0.4 x the smallest radius)"),
              positive("max_impact_speed_m_s", std::nullopt, "m/s",
                       "Hertz law: largest impact speed (default: twice the tip speed)"),
              positive("settle_kinetic_J", std::nullopt, "J",
                       "settled when the mean kinetic energy per particle is below this "
                       "(default: that of the mean bead at 1 cm/s)"),
              positive("settle_max_s", 2.0, "s", "longest settling allowed"),
              other("preparation", OptionType::choice, std::string("soft"), "",
                    "soft: settle and stir at a softened stiffness with a longer step, then "
                    "raise it to the case's before the spin-up; full: all at the case's",
                    {"soft", "full"}),
              real("soft_stiffness_factor", std::nullopt, "", 0.0, 1.0,
                   "the soft stiffness / the case's (default: from soft_overlap_fraction, "
                   "at least 1/256)",
                   true),
              real("soft_overlap_fraction", 0.05, "", 0.0, 0.5,
                   "the deepest overlap of an impact at the tip speed at the soft "
                   "stiffness, as a fraction of the smallest radius",
                   true),
              real("soft_spin_up_revolutions", std::nullopt, "", 0.0, 1e6,
                   "revolutions stirred at the soft stiffness (default 3)"),
              real("soft_spin_up_s", std::nullopt, "s", 0.0, 1e6,
                   "or seconds stirred at the soft stiffness"),
              integer("rise_steps", 400, 1, 1e7,
                      "the least steps at each stiffness (x4 each) of the rise from the soft one"),
              real("rise_revolutions", std::nullopt, "", 0.0, 1e6,
                   "revolutions stirred in the whole rise, the same number of steps at "
                   "each stiffness (at least rise_steps; default 1)"),
              real("rise_s", std::nullopt, "s", 0.0, 1e6, "or seconds stirred in the whole rise"),
              real("spin_up_revolutions", std::nullopt, "", 0.0, 1e6,
                   "a fixed spin-up before sampling, in revolutions (default: until the "
                   "power has settled)"),
              real("spin_up_s", std::nullopt, "s", 0.0, 1e6, "or in seconds"),
              real("min_spin_up_revolutions", std::nullopt, "", 0.0, 1e6,
                   "the least spin-up when it ends on the settled power (default 0.5)"),
              real("min_spin_up_s", std::nullopt, "s", 0.0, 1e6, "or in seconds"),
              real("max_spin_up_revolutions", std::nullopt, "", 0.0, 1e6,
                   "the most spin-up (default: demo 2, actual 10)"),
              real("max_spin_up_s", std::nullopt, "s", 0.0, 1e6, "or in seconds"),
              real("sampling_revolutions", std::nullopt, "", 0.0, 1e7,
                   "a fixed sampling window, in revolutions (default: until the power's "
                   "standard error reaches target_sem_rel)"),
              real("sampling_s", std::nullopt, "s", 0.0, 1e6, "or in seconds"),
              real("target_sem_rel", 0.02, "", 0.0, 1.0,
                   "sampling ends when the standard error of the mean power is this "
                   "fraction of the mean (0: at the most)"),
              other("standard_error", OptionType::choice, std::string("blocking"), "",
                    "the estimator of the mean power's standard error, for target_sem_rel and "
                    "the summary: initial_sequence (Geyer's initial monotone sequence on the "
                    "measured autocovariances) or blocking (block averaging's largest level)",
                    {"initial_sequence", "blocking"}),
              other("window_from_settled_spin_up", OptionType::boolean, true, "",
                    "where the spin-up ends on the settled power and the sampling on its standard "
                    "error, the sampling window starts where MSER-5 cut the spin-up's power "
                    "series, not at the spin-up's end"),
              real("min_sampling_revolutions", std::nullopt, "", 0.0, 1e7,
                   "the least sampling (default 1, and at least 32 power intervals)"),
              real("min_sampling_s", std::nullopt, "s", 0.0, 1e6, "or in seconds"),
              real("max_sampling_revolutions", std::nullopt, "", 0.0, 1e7,
                   "the most sampling (default: demo 8, actual 40)"),
              real("max_sampling_s", std::nullopt, "s", 0.0, 1e6, "or in seconds"),
          },
          "the stages: fill, settle, spin-up, sampling"};
}

// [output] of a mill.
TableSpec mill_output_table() {
  return {
      "output",
      false,
      {
          other("directory", OptionType::text, std::nullopt, "",
                "run directory (relative to the working directory; --out overrides it; "
                "default: runs/<case name>)"),
          positive("power_interval_s", std::nullopt, "s",
                   "interval of the rows of power.csv (default: 1/32 revolution)"),
          other("spectrum_classes", OptionType::choice, std::string("log"), "",
                "energy classes of spectra.csv: log (per decade) or linear (of width "
                "class_width_J)",
                {"log", "linear"}),
          positive("classes_per_decade", 5.0, "", "log classes per decade"),
          positive("class_width_J", 0.05, "J", "width of linear classes (the legacy energy scale)"),
          positive("frame_interval_s", std::nullopt, "s",
                   "interval of the ParaView frames, frames/*.vtu and the stirrer's "
                   "and chamber's *.vtp in frames.pvd (default: none)"),
          other("frame_stages", OptionType::choice_list, std::vector<std::string>{"sampling"}, "",
                "the stages that write frames",
                {"settle", "soft_spin_up", "rise", "spin_up", "sampling"}),
          positive("frame_warning_GB", 2.0, "GB",
                   "check and run warn when the frames would take more"),
          other("figures", OptionType::boolean, true, "",
                "draw the run's figures (power, spectra, ledger, the field and wear "
                "maps) as PNG and SVG beside their data (matplotlib)"),
          real("checkpoint_interval_min", 10.0, "min", 0.0, 1e6,
               "wall time between checkpoints (checkpoint.bin; also at each stage's "
               "end and when stopped; 0: only then)"),
      },
      "what the run directory records"};
}

// [fields]: the fields recorded over the sampling window.
TableSpec fields_table() {
  return {"fields",
          false,
          {
              other("record", OptionType::boolean, false, "",
                    "record the fields of the sampling window (fields/*.vtr, *.csv, *.png)"),
              positive("cell_r_m", std::nullopt, "m",
                       "radial cell size (default: the chamber radius / 15)"),
              positive("cell_z_m", std::nullopt, "m", "axial cell size (default: as cell_r_m)"),
              integer("theta_cells", 1, 1, 3600,
                      "cells around the axis in the lab frame (1: averaged around the axis)"),
              integer("stirrer_theta_cells", 36, 1, 3600,
                      "cells around the axis in the stirrer's frame (theta from pin 1)"),
              other("kernel", OptionType::choice, std::string("bins"), "",
                    "bins (each contact's energy in the cell of its contact point, each bead in "
                    "its centre's cell) or gaussian (coarse graining: spread with a Gaussian)",
                    {"bins", "gaussian"}),
              positive("kernel_width_m", std::nullopt, "m",
                       "width w of the Gaussian (cut at 3 w; default: the largest bead radius)"),
              positive("state_interval_s", std::nullopt, "s",
                       "interval of the particle samples (solid fraction, velocity, granular "
                       "temperature; default: 10 durations of the shortest contact)"),
              positive("placement_interval_s", std::nullopt, "s",
                       "how often each open contact's energy since it was last placed is placed at "
                       "its contact point, for the fields and the wear maps (and when it ends; "
                       "default: the time in which the stirrer's tips move a twentieth of the "
                       "finest cell, 1 to 100 time steps; rounded to whole steps)"),
          },
          "time-averaged fields: dissipation by channel and kind, collisions, solid fraction, "
          "velocity, granular temperature"};
}

// [wear]: the bead wear recorded over the sampling window.
TableSpec wear_table() {
  return {"wear",
          false,
          {
              other("record", OptionType::boolean, false, "",
                    "record bead wear (wear/beads.csv, classes.csv) and surface maps "
                    "(surfaces/*.vtp, *.csv, *.png)"),
              positive("surface_cell_m", std::nullopt, "m",
                       "surface map cell size along a surface (default: the pin diameter / 2)"),
              integer("around_cells", 24, 1, 3600, "surface map cells around an axis"),
              real("shear_impact_threshold_J", 0.0, "J", 0.0, inf,
                   "shear impact energies at or below this are left out of the shear impact "
                   "model's sum"),
          },
          "bead wear sums and wear maps of the surfaces, over the sampling window"};
}

std::vector<TableSpec> mill_schema() {
  return {mill_table(),
          stirrer_table(),
          species_table(),
          material_table(),
          contact_table(),
          contact_pair_table(),
          mill_run_table(),
          mill_output_table(),
          fields_table(),
          wear_table(),
          slurry_table(CaseKind::mill)};
}

}  // namespace

namespace {
// Keys that are required although they have no default value.
std::vector<TableSpec> with_required_names(std::vector<TableSpec> schema) {
  for (TableSpec& t : schema)
    for (OptionSpec& o : t.options)
      if ((o.key == "name" && t.name != "shape") || (o.key == "kind" && t.name == "shape") ||
          (o.key == "material" && (t.name == "shape" || t.name == "particle")) ||
          o.key == "position_m")
        o.optional = false;
  return schema;
}
}  // namespace

const std::vector<TableSpec>& case_schema(CaseKind kind) {
  static const std::vector<TableSpec> scene = with_required_names(scene_schema());
  static const std::vector<TableSpec> mill = with_required_names(mill_schema());
  return kind == CaseKind::scene ? scene : mill;
}

const TableSpec& case_table(CaseKind kind, const std::string& name) {
  for (const TableSpec& t : case_schema(kind))
    if (t.name == name) return t;
  throw std::logic_error("no case table " + name);
}

}  // namespace stirdem
