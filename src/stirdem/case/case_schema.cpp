// SPDX-License-Identifier: MIT
#include "stirdem/case/case_schema.hpp"

#include <stdexcept>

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

OptionSpec other(std::string key, OptionType type, std::optional<OptionValue> def,
                 std::string unit, std::string help, std::vector<std::string> choices = {}) {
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
            {"linear", "hertz_mindlin"}),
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
            {"from_stiffness", "equal_normal", "ratio"}),
      real("tangential_damping_ratio", dr(1.0), "", 0.0, inf,
           "gamma_t / gamma_n when tangential_damping = \"ratio\" (0: no tangential dashpot)"),
      other("rolling", OptionType::choice, d(std::string("none")), "",
            "rolling resistance: none, constant_torque (Ai et al. 2011 model A, EDEM's default) or "
            "epsd (elastic-plastic spring-dashpot, model C)",
            {"none", "constant_torque", "epsd"}),
      real("rolling_friction", dr(0.0), "", 0.0, inf, "rolling friction coefficient mu_r"),
      real("rolling_damping_ratio", dr(0.3), "", 0.0, inf,
           "EPSD: rolling dashpot as a fraction of critical"),
      other("limit_normal_force", OptionType::boolean, d(false), "",
            "clamp the normal force at zero (no pull at the end of a damped contact; e then "
            "comes out a little higher than given)"),
  };
}

std::vector<TableSpec> build_schema() {
  std::vector<TableSpec> s;
  s.push_back({"run", false,
               {
                   required(positive("duration_s", std::nullopt, "s", "simulated time of a scene")),
                   positive("time_step_s", std::nullopt, "s",
                            "time step (default: the 20-steps-per-contact rule; a larger step is "
                            "refused)"),
                   [] {
                     OptionSpec o = real("threads", 1.0, "", 1, 256, "OpenMP threads");
                     o.type = OptionType::integer;
                     o.default_value = 1LL;
                     return o;
                   }(),
                   other("gravity_m_s2", OptionType::vector3, Vec3{0, 0, -9.81}, "m/s2",
                         "gravitational acceleration"),
                   positive("neighbor_skin_m", std::nullopt, "m",
                            "Verlet skin (default: 0.4 x the smallest radius)"),
                   positive("max_impact_speed_m_s", 10.0, "m/s",
                            "Hertz law: the largest impact speed expected, for the time step"),
               },
               "how long and how finely to simulate"});
  s.push_back({"output", false,
               {
                   positive("trajectory_interval_s", std::nullopt, "s",
                            "interval between rows of trajectory.csv (default: duration / 100; "
                            "0 steps: every step if smaller than the step)"),
                   positive("energy_interval_s", std::nullopt, "s",
                            "interval between rows of energy.csv (default: duration / 1000)"),
               },
               "what the run directory records"});
  s.push_back({"material",
               true,
               {
                   other("name", OptionType::text, std::nullopt, "", "name other tables refer to"),
                   required(positive("density_kg_m3", std::nullopt, "kg/m3", "density")),
                   positive("youngs_modulus_Pa", std::nullopt, "Pa",
                            "Young's modulus E (needed by the Hertz law)"),
                   real("poisson_ratio", std::nullopt, "", -1.0, 0.5, "Poisson ratio (needed by the Hertz law)"),
                   positive("hardness_Pa", std::nullopt, "Pa", "Vickers hardness (wear models)"),
                   positive("fracture_toughness_Pa_sqrt_m", std::nullopt, "Pa m^0.5",
                            "fracture toughness K_Ic (wear models)"),
               },
               "what particles and walls are made of"});
  s.push_back({"contact", false, contact_options(true),
               "the contact law of every pair of materials not listed in [[contact.pair]]"});
  {
    TableSpec pair{"contact.pair", true, contact_options(false),
                   "a pair of materials whose contact differs from [contact]; keys not given "
                   "are taken from [contact]"};
    pair.options.insert(pair.options.begin(),
                        other("materials", OptionType::text_pair, std::nullopt, "",
                              "the two material names, e.g. [\"bead\", \"steel\"]"));
    pair.options.front().optional = false;
    s.push_back(std::move(pair));
  }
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
  s.push_back({"shape",
               true,
               {
                   other("name", OptionType::text, std::nullopt, "", "label in outputs"),
                   other("kind", OptionType::choice, std::nullopt, "",
                         "plane (point_m, normal), cylinder_shell (inside of; axis_point_m, "
                         "axis, radius_m), capsule or cylinder (start_m, end_m, radius_m)",
                         {"plane", "cylinder_shell", "capsule", "cylinder"}),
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
                   other("start_m", OptionType::vector3, std::nullopt, "m", "capsule, cylinder: axis start"),
                   other("end_m", OptionType::vector3, std::nullopt, "m", "capsule, cylinder: axis end"),
               },
               "a wall or a stirrer part"});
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
  for (TableSpec& t : s)
    for (OptionSpec& o : t.options)
      if ((o.key == "name" && t.name != "shape") || o.key == "kind" ||
          (o.key == "material" && t.name != "material") || o.key == "position_m")
        o.optional = false;
  return s;
}

}  // namespace

const std::vector<TableSpec>& case_schema() {
  static const std::vector<TableSpec> schema = build_schema();
  return schema;
}

const TableSpec& case_table(const std::string& name) {
  for (const TableSpec& t : case_schema())
    if (t.name == name) return t;
  throw std::logic_error("no case table " + name);
}

}  // namespace stirdem
