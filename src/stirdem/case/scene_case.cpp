// SPDX-License-Identifier: MIT
#include "stirdem/case/scene_case.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <toml++/toml.h>

#include "stirdem/case/case_schema.hpp"
#include "stirdem/core/constants.hpp"

namespace stirdem {

namespace {

SourceLocation location_of(const toml::node& node, const std::string& file) {
  const toml::source_position pos = node.source().begin;
  return {file, static_cast<int>(pos.line), static_cast<int>(pos.column)};
}

std::vector<std::string> table_names() {
  std::vector<std::string> names;
  for (const TableSpec& t : case_schema())
    if (t.name.find('.') == std::string::npos) names.push_back(t.name);
  return names;
}

// Reads the contact options of one table into a spec, starting from `base`.
ContactSpec contact_spec(const OptionValues& v, ContactSpec base) {
  if (v.has("law")) base.law = v.text("law") == "linear" ? NormalLaw::linear : NormalLaw::hertz;
  if (v.has("normal_stiffness_N_m")) base.normal_stiffness_N_m = v.real("normal_stiffness_N_m");
  if (v.has("tangential_stiffness_N_m"))
    base.tangential_stiffness_N_m = v.real("tangential_stiffness_N_m");
  if (v.has("tangential_stiffness_ratio"))
    base.tangential_stiffness_ratio = v.real("tangential_stiffness_ratio");
  if (v.has("restitution")) base.restitution = v.real("restitution");
  if (v.has("sliding_friction")) base.sliding_friction = v.real("sliding_friction");
  if (v.has("tangential_damping")) {
    const std::string& t = v.text("tangential_damping");
    base.tangential_damping = t == "from_stiffness" ? TangentialDamping::from_stiffness
                              : t == "equal_normal" ? TangentialDamping::equal_normal
                                                    : TangentialDamping::ratio;
  }
  if (v.has("tangential_damping_ratio"))
    base.tangential_damping_ratio = v.real("tangential_damping_ratio");
  if (v.has("rolling")) {
    const std::string& r = v.text("rolling");
    base.rolling = r == "none"              ? RollingModel::none
                   : r == "constant_torque" ? RollingModel::constant_torque
                                            : RollingModel::epsd;
  }
  if (v.has("rolling_friction")) base.rolling_friction = v.real("rolling_friction");
  if (v.has("rolling_damping_ratio")) base.rolling_damping_ratio = v.real("rolling_damping_ratio");
  if (v.has("limit_normal_force")) base.limit_normal_force = v.boolean("limit_normal_force");
  return base;
}

Vec3 unit_vector(const OptionValues& v, const std::string& key) {
  const Vec3 a = v.vector3(key);
  if (norm(a) == 0.0) throw InputError(v.where(key) + "expected a non-zero direction");
  return normalized(a);
}

class SceneReader {
 public:
  SceneReader(const toml::table& root, std::string source) : root_(root), source_(std::move(source)) {}

  SceneCase read() {
    SceneCase c;
    c.source = source_;
    check_top_level();
    const OptionValues run = single("run", true);
    const OptionValues output = single("output", false);
    read_materials(c);
    read_contacts(c);
    read_groups(c);
    read_shapes(c);
    read_particles(c);
    if (c.particles.empty())
      throw InputError(location_of(root_, source_).prefix() +
                       "a scene needs at least one [[particle]]");

    c.duration_s = run.real("duration_s");
    c.settings.threads = static_cast<int>(run.integer("threads"));
    c.settings.gravity_m_s2 = run.vector3("gravity_m_s2");
    double r_min = 1e308;
    for (const ParticleInit& p : c.particles) r_min = std::min(r_min, p.radius_m);
    c.settings.neighbor_skin_m = run.optional_real("neighbor_skin_m").value_or(0.4 * r_min);
    choose_time_step(c, run);
    c.trajectory_interval_s = output.optional_real("trajectory_interval_s").value_or(c.duration_s / 100);
    c.energy_interval_s = output.optional_real("energy_interval_s").value_or(c.duration_s / 1000);

    c.tables.push_back(run);
    c.tables.push_back(output);
    for (OptionValues& t : tables_) c.tables.push_back(std::move(t));
    return c;
  }

 private:
  void check_top_level() {
    const std::vector<std::string> names = table_names();
    for (const auto& [key, node] : root_) {
      const std::string k(key.str());
      if (std::find(names.begin(), names.end(), k) != names.end()) continue;
      const std::string near = nearest_key(k, names);
      const SourceLocation loc{source_, static_cast<int>(key.source().begin.line),
                               static_cast<int>(key.source().begin.column)};
      throw InputError(fmt::format("{}unknown table \"{}\"{}", loc.prefix(), k,
                                   near.empty() ? "" : " (did you mean \"" + near + "\"?)"));
    }
  }

  OptionValues single(const std::string& name, bool required) {
    const TableSpec& spec = case_table(name);
    const toml::node* node = root_.get(name);
    if (node == nullptr) {
      if (required)
        throw InputError(fmt::format("{}missing table [{}]", SourceLocation{source_}.prefix(), name));
      return read_options(toml::table{}, spec, source_, name);
    }
    if (!node->is_table())
      throw InputError(fmt::format("{}{}: expected a table [{}]", location_of(*node, source_).prefix(), name, name));
    return read_options(*node->as_table(), spec, source_, name);
  }

  std::vector<OptionValues> array(const toml::table& parent, const std::string& key,
                                  const std::string& spec_name) {
    std::vector<OptionValues> out;
    const toml::node* node = parent.get(key);
    if (node == nullptr) return out;
    const toml::array* arr = node->as_array();
    if (arr == nullptr || !arr->is_array_of_tables())
      throw InputError(fmt::format("{}{}: expected an array of tables [[{}]]",
                                   location_of(*node, source_).prefix(), spec_name, spec_name));
    std::size_t k = 0;
    for (const toml::node& element : *arr)
      out.push_back(read_options(*element.as_table(), case_table(spec_name), source_,
                                 fmt::format("{}[{}]", spec_name, k++)));
    return out;
  }

  int material_index(const OptionValues& v, const std::string& key, const std::string& name) const {
    const auto it = material_of_name_.find(name);
    if (it == material_of_name_.end())
      throw InputError(v.where(key) + "no [[material]] named \"" + name + "\"");
    return it->second;
  }

  void read_materials(SceneCase& c) {
    for (const OptionValues& v : array(root_, "material", "material")) {
      Material m;
      m.name = v.text("name");
      if (material_of_name_.count(m.name))
        throw InputError(v.where("name") + "a second material named \"" + m.name + "\"");
      m.density_kg_m3 = v.real("density_kg_m3");
      m.youngs_modulus_Pa = v.optional_real("youngs_modulus_Pa").value_or(0.0);
      m.poisson_ratio = v.optional_real("poisson_ratio").value_or(0.0);
      m.hardness_Pa = v.optional_real("hardness_Pa");
      m.fracture_toughness_Pa_sqrt_m = v.optional_real("fracture_toughness_Pa_sqrt_m");
      material_of_name_[m.name] = static_cast<int>(c.setup.materials.size());
      c.setup.materials.push_back(m);
      material_tables_.push_back(v);
      tables_.push_back(v);
    }
    if (c.setup.materials.empty())
      throw InputError(SourceLocation{source_}.prefix() + "a case needs at least one [[material]]");
  }

  void read_contacts(SceneCase& c) {
    toml::table contact;
    const toml::node* node = root_.get("contact");
    if (node != nullptr) {
      if (!node->is_table())
        throw InputError(location_of(*node, source_).prefix() + "contact: expected a table [contact]");
      contact = *node->as_table();
    }
    toml::table without_pairs = contact;
    without_pairs.erase("pair");
    const OptionValues defaults = read_options(without_pairs, case_table("contact"), source_, "contact");
    tables_.push_back(defaults);
    const ContactSpec base = contact_spec(defaults, ContactSpec{});
    std::vector<ContactOverride> overrides;
    for (const OptionValues& v : array(contact, "pair", "contact.pair")) {
      const auto [a, b] = v.text_pair("materials");
      overrides.push_back({material_index(v, "materials", a), material_index(v, "materials", b),
                           contact_spec(v, base)});
      tables_.push_back(v);
    }
    c.setup.contacts = build_contact_table(c.setup.materials, base, overrides);
    // One normal law per run, and the Hertz law needs elastic constants.
    const NormalLaw law = base.law;
    for (const ContactOverride& o : overrides)
      if (o.spec.law != law)
        throw InputError(defaults.where("law") + "every pair must use the same law in one run");
    if (law == NormalLaw::hertz) {
      for (std::size_t m = 0; m < c.setup.materials.size(); ++m) {
        const OptionValues& v = material_tables_[m];
        if (!v.has("youngs_modulus_Pa") || !v.has("poisson_ratio"))
          throw InputError(v.where("") + "the Hertz-Mindlin law needs youngs_modulus_Pa and poisson_ratio");
      }
    }
  }

  void read_groups(SceneCase& c) {
    for (const OptionValues& v : array(root_, "group", "group")) {
      ShapeGroup g;
      g.name = v.text("name");
      if (group_of_name_.count(g.name))
        throw InputError(v.where("name") + "a second group named \"" + g.name + "\"");
      g.axis_point_m = v.vector3("axis_point_m");
      g.axis = unit_vector(v, "axis");
      g.angular_speed_rad_s = rpm_to_rad_s(v.real("speed_rpm"));
      group_of_name_[g.name] = static_cast<int>(c.setup.groups.size());
      c.setup.groups.push_back(g);
      tables_.push_back(v);
    }
  }

  void read_shapes(SceneCase& c) {
    std::size_t k = 0;
    for (const OptionValues& v : array(root_, "shape", "shape")) {
      Shape s;
      s.name = v.has("name") ? v.text("name") : fmt::format("shape{}", k);
      s.material = material_index(v, "material", v.text("material"));
      if (v.has("group")) {
        const auto it = group_of_name_.find(v.text("group"));
        if (it == group_of_name_.end())
          throw InputError(v.where("group") + "no [[group]] named \"" + v.text("group") + "\"");
        s.group = it->second;
      }
      const std::string& kind = v.text("kind");
      auto need = [&](std::initializer_list<const char*> keys) {
        for (const char* key : keys)
          if (!v.has(key))
            throw InputError(v.where("kind") + "a " + kind + " needs " + key);
      };
      if (kind == "plane") {
        need({"point_m", "normal"});
        s.geometry = Plane{v.vector3("point_m"), unit_vector(v, "normal")};
      } else if (kind == "cylinder_shell") {
        need({"axis_point_m", "axis", "radius_m"});
        s.geometry = CylinderShell{v.vector3("axis_point_m"), unit_vector(v, "axis"), v.real("radius_m")};
      } else {
        need({"start_m", "end_m", "radius_m"});
        const Vec3 a = v.vector3("start_m");
        const Vec3 b = v.vector3("end_m");
        if (kind == "cylinder" && norm(b - a) == 0.0)
          throw InputError(v.where("end_m") + "a cylinder needs end_m different from start_m");
        if (kind == "capsule")
          s.geometry = Capsule{a, b, v.real("radius_m")};
        else
          s.geometry = FiniteCylinder{a, b, v.real("radius_m")};
      }
      c.setup.shapes.push_back(s);
      tables_.push_back(v);
      ++k;
    }
  }

  void read_particles(SceneCase& c) {
    for (const OptionValues& v : array(root_, "particle", "particle")) {
      ParticleInit p;
      p.position_m = v.vector3("position_m");
      p.velocity_m_s = v.vector3("velocity_m_s");
      p.angular_velocity_rad_s = v.vector3("angular_velocity_rad_s");
      p.radius_m = v.real("radius_m");
      p.material = material_index(v, "material", v.text("material"));
      c.particles.push_back(p);
      tables_.push_back(v);
    }
  }

  void choose_time_step(SceneCase& c, const OptionValues& run) {
    std::vector<MaterialSizes> sizes(c.setup.materials.size());
    for (const ParticleInit& p : c.particles) {
      MaterialSizes& s = sizes[static_cast<std::size_t>(p.material)];
      s.min_radius_m = s.count == 0 ? p.radius_m : std::min(s.min_radius_m, p.radius_m);
      s.max_radius_m = std::max(s.max_radius_m, p.radius_m);
      ++s.count;
    }
    std::vector<int> wall_materials;
    for (const Shape& s : c.setup.shapes) wall_materials.push_back(s.material);
    c.time_step_limit = time_step_limit(c.setup.materials, c.setup.contacts, sizes, wall_materials,
                                        run.real("max_impact_speed_m_s"));
    const TimeStepLimit& lim = c.time_step_limit;
    if (run.has("time_step_s")) {
      const double dt = run.real("time_step_s");
      if (lim.max_time_step_s > 0.0 && dt > lim.max_time_step_s * (1.0 + 1e-12))
        throw InputError(fmt::format(
            "{}{:g} s gives {:.1f} steps per contact (shortest contact {:.4g} s, {}); at most "
            "{:.4g} s keeps {:g} steps per contact",
            run.where("time_step_s"), dt, lim.shortest_contact_s / dt, lim.shortest_contact_s,
            lim.limiting_pair, lim.max_time_step_s, min_steps_per_contact));
      c.settings.time_step_s = dt;
    } else {
      c.settings.time_step_s = lim.recommended_s > 0.0 ? lim.recommended_s : c.duration_s / 1000;
    }
    c.steps_per_contact = lim.shortest_contact_s > 0.0 ? lim.shortest_contact_s / c.settings.time_step_s : 0.0;
  }

  const toml::table& root_;
  std::string source_;
  std::map<std::string, int> material_of_name_;
  std::map<std::string, int> group_of_name_;
  std::vector<OptionValues> material_tables_;
  std::vector<OptionValues> tables_;
};

}  // namespace

SceneCase parse_scene_case(std::string_view toml_text, const std::string& source) {
  toml::table root;
  try {
    root = toml::parse(toml_text, source);
  } catch (const toml::parse_error& e) {
    const SourceLocation loc{source, static_cast<int>(e.source().begin.line),
                             static_cast<int>(e.source().begin.column)};
    throw InputError(loc.prefix() + "not valid TOML: " + std::string(e.description()));
  }
  return SceneReader(root, source).read();
}

SceneCase read_scene_case(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open the case file");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_scene_case(text.str(), path);
}

void check_initial_overlaps(const SceneCase& c, const Simulation& sim, double max_fraction) {
  const Simulation::Overlap o = sim.deepest_overlap();
  if (o.fraction <= max_fraction) return;
  const std::string partner =
      o.with_shape ? fmt::format("shape \"{}\"", c.setup.shapes[o.partner].name)
                   : fmt::format("particle[{}]", o.partner);
  throw InputError(fmt::format(
      "{}: particle[{}] starts {:.0f} % of its radius inside {} (at most {:.0f} % is accepted)",
      c.source, o.particle_id, 100 * o.fraction, partner, 100 * max_fraction));
}

std::string resolved_case_toml(const SceneCase& c) {
  std::string out = fmt::format(
      "# stirdem resolved case, from {}\n# time step {:.6g} s = shortest contact ({}) / {:.2f}\n",
      c.source, c.settings.time_step_s, c.time_step_limit.limiting_pair, c.steps_per_contact);
  for (const OptionValues& t : c.tables) {
    const TableSpec& spec = t.spec();
    out += spec.is_array ? fmt::format("\n[[{}]]\n", spec.name) : fmt::format("\n[{}]\n", spec.name);
    for (const OptionSpec& o : spec.options) {
      std::string value;
      if (t.has(o.key)) {
        value = format_option_value(t.values().at(o.key));
      } else if (spec.name == "run" && o.key == "time_step_s") {
        value = fmt::format("{}", c.settings.time_step_s);
      } else if (spec.name == "run" && o.key == "neighbor_skin_m") {
        value = fmt::format("{}", c.settings.neighbor_skin_m);
      } else if (spec.name == "output" && o.key == "trajectory_interval_s") {
        value = fmt::format("{}", c.trajectory_interval_s);
      } else if (spec.name == "output" && o.key == "energy_interval_s") {
        value = fmt::format("{}", c.energy_interval_s);
      } else {
        continue;
      }
      out += fmt::format("{} = {}{}\n", o.key, value, o.unit.empty() ? "" : "  # " + o.unit);
    }
  }
  return out;
}

}  // namespace stirdem
