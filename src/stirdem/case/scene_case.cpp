// SPDX-License-Identifier: MIT
#include "stirdem/case/scene_case.hpp"

#include <fmt/format.h>

#include <toml++/toml.h>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "stirdem/case/case_reader.hpp"
#include "stirdem/case/mesh_file.hpp"
#include "stirdem/case/slurry_options.hpp"
#include "stirdem/core/constants.hpp"

namespace stirdem {

namespace {

class SceneReader {
 public:
  SceneReader(const toml::table& root, std::string source)
      : base_(root, std::move(source), CaseKind::scene) {}

  SceneCase read() {
    SceneCase c;
    c.source = base_.source();
    base_.check_top_level();
    const OptionValues run = base_.single("run", true);
    const OptionValues output = base_.single("output", false);
    base_.read_materials();
    if (base_.materials().empty())
      throw InputError(SourceLocation{c.source}.prefix() +
                       "a case needs at least one [[material]]");
    c.setup.contacts = base_.read_contacts();
    c.setup.materials = base_.materials();
    read_groups(c);
    read_shapes(c);
    read_particles(c);
    if (c.particles.empty())
      throw InputError(location_of(base_.root(), c.source).prefix() +
                       "a scene needs at least one [[particle]]");

    c.duration_s = run.real("duration_s");
    read_bounds(c, run);
    c.settings.threads = static_cast<int>(run.integer("threads"));
    c.settings.gravity_m_s2 = run.vector3("gravity_m_s2");
    double r_min = 1e308;
    for (const ParticleInit& p : c.particles) r_min = std::min(r_min, p.radius_m);
    c.settings.neighbor_skin_m = run.optional_real("neighbor_skin_m").value_or(0.4 * r_min);
    std::optional<OptionValues> slurry;
    if (base_.root().get("slurry") != nullptr) {
      slurry = base_.single("slurry", true);
      double r_max = 0.0;
      for (const ParticleInit& p : c.particles) r_max = std::max(r_max, p.radius_m);
      c.slurry = read_slurry(*slurry, c.setup.groups, -1, r_min, r_max, c.source);
      c.settings.slurry = c.slurry->settings;
      if (c.settings.slurry.wet_critical_stokes > 0.0)
        c.setup.contacts = c.setup.contacts.with_wet_restitution(
            c.settings.slurry.viscosity_Pa_s, c.settings.slurry.wet_critical_stokes);
    }
    choose_time_step(c, run);
    if (slurry) {
      double least = 1e308;
      for (const ParticleInit& p : c.particles)
        least =
            std::min(least, c.setup.materials[static_cast<std::size_t>(p.material)].density_kg_m3 *
                                p.radius_m);
      check_film_step(*slurry, c.settings.slurry, c.settings.time_step_s, least);
    }
    c.trajectory_interval_s =
        output.optional_real("trajectory_interval_s").value_or(c.duration_s / 100);
    c.energy_interval_s = output.optional_real("energy_interval_s").value_or(c.duration_s / 1000);
    if (output.has("directory")) c.output_directory = output.text("directory");

    c.tables.push_back(run);
    c.tables.push_back(output);
    for (OptionValues& t : base_.tables()) c.tables.push_back(std::move(t));
    if (slurry) c.tables.push_back(std::move(*slurry));
    return c;
  }

 private:
  void read_groups(SceneCase& c) {
    for (const OptionValues& v : base_.array(base_.root(), "group", "group")) {
      ShapeGroup g;
      g.name = v.text("name");
      if (group_of_name_.count(g.name))
        throw InputError(v.where("name") + "a second group named \"" + g.name + "\"");
      g.axis_point_m = v.vector3("axis_point_m");
      g.axis = unit_vector(v, "axis");
      g.angular_speed_rad_s = rpm_to_rad_s(v.real("speed_rpm"));
      group_of_name_[g.name] = static_cast<int>(c.setup.groups.size());
      c.setup.groups.push_back(g);
      base_.tables().push_back(v);
    }
  }

  void read_shapes(SceneCase& c) {
    std::size_t k = 0;
    for (const OptionValues& v : base_.array(base_.root(), "shape", "shape")) {
      Shape s;
      s.name = v.has("name") ? v.text("name") : fmt::format("shape{}", k);
      s.material = base_.material_index(v, "material", v.text("material"));
      if (v.has("group")) {
        const auto it = group_of_name_.find(v.text("group"));
        if (it == group_of_name_.end())
          throw InputError(v.where("group") + "no [[group]] named \"" + v.text("group") + "\"");
        s.group = it->second;
      }
      const std::string& kind = v.text("kind");
      auto need = [&](std::initializer_list<const char*> keys) {
        for (const char* key : keys)
          if (!v.has(key)) throw InputError(v.where("kind") + "a " + kind + " needs " + key);
      };
      if (kind == "plane") {
        need({"point_m", "normal"});
        s.geometry = Plane{v.vector3("point_m"), unit_vector(v, "normal")};
      } else if (kind == "mesh") {
        need({"file"});
        s.geometry = read_mesh_shape(v, c.source);
      } else if (kind == "cylinder_shell") {
        need({"axis_point_m", "axis", "radius_m"});
        s.geometry =
            CylinderShell{v.vector3("axis_point_m"), unit_vector(v, "axis"), v.real("radius_m")};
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
      base_.tables().push_back(v);
      ++k;
    }
  }

  static void read_bounds(SceneCase& c, const OptionValues& run) {
    if (run.has("bounds_min_m") != run.has("bounds_max_m"))
      throw InputError(run.where(run.has("bounds_min_m") ? "bounds_min_m" : "bounds_max_m") +
                       "give bounds_min_m and bounds_max_m together");
    if (!run.has("bounds_min_m")) return;
    const Vec3 lo = run.vector3("bounds_min_m"), hi = run.vector3("bounds_max_m");
    if (!(lo.x < hi.x && lo.y < hi.y && lo.z < hi.z))
      throw InputError(run.where("bounds_max_m") + "expected above bounds_min_m in x, y and z");
    for (std::size_t k = 0; k < c.particles.size(); ++k)
      if (!inside_box(c.particles[k].position_m, lo, hi))
        throw InputError(run.where("bounds_min_m") +
                         fmt::format("particle[{}] starts outside the bounds", k));
    c.bounds_m = std::make_pair(lo, hi);
  }

  void read_particles(SceneCase& c) {
    for (const OptionValues& v : base_.array(base_.root(), "particle", "particle")) {
      ParticleInit p;
      p.position_m = v.vector3("position_m");
      p.velocity_m_s = v.vector3("velocity_m_s");
      p.angular_velocity_rad_s = v.vector3("angular_velocity_rad_s");
      p.radius_m = v.real("radius_m");
      p.material = base_.material_index(v, "material", v.text("material"));
      c.particles.push_back(p);
      base_.tables().push_back(v);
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
    c.time_step_limit =
        time_step_limit(c.setup.materials, c.setup.contacts, sizes, wall_materials,
                        run.real("max_impact_speed_m_s"), run.optional_real("steps_per_contact"));
    c.settings.time_step_s = resolve_time_step(c.time_step_limit, run, c.duration_s / 1000);
    c.steps_per_contact = c.time_step_limit.shortest_contact_s > 0.0
                              ? c.time_step_limit.shortest_contact_s / c.settings.time_step_s
                              : 0.0;
    if (c.steps_per_contact > 0.0)
      c.setup.contacts =
          c.setup.contacts.with_step_correction_at(correction_steps(c.steps_per_contact));
    check_step_count(c.duration_s, c.settings.time_step_s, run, "duration_s", true);
  }

  CaseReader base_;
  std::map<std::string, int> group_of_name_;
};

// Refuses a step beyond the dashpots' stability limit, or fewer steps per contact than the
// least that was measured accurate.
void check_steps(const TimeStepLimit& lim, double dt, const OptionValues& run,
                 const std::string& key) {
  if (run.boolean("allow_any_step")) return;
  const double steps = lim.shortest_contact_s / dt;
  const std::string given =
      fmt::format("{}{}{:.4g} steps per contact (shortest contact {:.4g} s, {})", run.where(key),
                  key == "time_step_s" ? fmt::format("{:g} s gives ", dt) : "", steps,
                  lim.shortest_contact_s, lim.limiting_pair);
  if (lim.stable_time_step_s > 0.0 && dt > lim.stable_time_step_s * (1.0 + 1e-12))
    throw InputError(fmt::format(
        "{}: the {} dashpot is unstable below {:.4g} (its damping times the step exceeds the "
        "contact point's mass; docs/theory/contact-laws.md, \"Time step\")",
        given, lim.stability_dashpot, lim.stable_steps_per_contact()));
  if (lim.max_time_step_s > 0.0 && dt > lim.max_time_step_s * (1.0 + 1e-12))
    throw InputError(fmt::format(
        "{}: fewer than the least, {:.4g} ({:g}, or {:g} x the dashpots' stability limit {:.4g}; "
        "docs/performance.md, \"The step chosen by accuracy\"): at most {:.4g} s",
        given, lim.shortest_contact_s / lim.max_time_step_s, min_steps_per_contact,
        stability_margin, lim.stable_steps_per_contact(), lim.max_time_step_s));
}

}  // namespace

double resolve_time_step(const TimeStepLimit& lim, const OptionValues& run, double fallback_s) {
  // A contact that lasts no finite, positive time (a modulus of 1e-300, a Poisson ratio at its
  // limit) gives no usable step.
  if (!std::isfinite(lim.shortest_contact_s) || lim.shortest_contact_s < 0.0 ||
      !std::isfinite(lim.recommended_s))
    throw InputError(fmt::format(
        "{}the {} contact lasts {:g} s: no time step follows from it (check the materials' "
        "Young's modulus and Poisson ratio, the stiffness and the restitution)",
        run.where(""), lim.limiting_pair, lim.shortest_contact_s));
  if (run.has("time_step_s")) {
    if (run.has("steps_per_contact"))
      throw InputError(fmt::format("{}give the time step or the steps per contact, not both",
                                   run.where("steps_per_contact")));
    const double dt = run.real("time_step_s");
    check_steps(lim, dt, run, "time_step_s");
    return dt;
  }
  if (!(lim.recommended_s > 0.0)) return fallback_s;
  check_steps(lim, lim.recommended_s, run, "steps_per_contact");
  return lim.recommended_s;
}

void check_step_count(double duration_s, double time_step_s, const OptionValues& run,
                      const std::string& key, bool at_least_one) {
  const double steps = duration_s / time_step_s;
  if (!(time_step_s > 0.0) || !std::isfinite(time_step_s))
    throw InputError(fmt::format("{}the time step {:g} s is not a finite positive number",
                                 run.where("time_step_s"), time_step_s));
  if (at_least_one && !(steps >= 1.0))
    throw InputError(fmt::format("{}{:g} s is shorter than one time step of {:.3g} s",
                                 run.where(key), duration_s, time_step_s));
  if (!(steps <= kMaxSteps))
    throw InputError(
        fmt::format("{}{:g} s is {:.3g} steps of {:.3g} s: more than the {:g} a run "
                    "can take",
                    run.where(key), duration_s, steps, time_step_s, kMaxSteps));
}

SceneCase parse_scene_case(std::string_view toml_text, const std::string& source) {
  const toml::table root = parse_toml(toml_text, source);
  return SceneReader(root, source).read();
}

SceneCase read_scene_case(const std::string& path) {
  return parse_scene_case(read_file_text(path, "case file"), path);
}

std::string resolved_case_toml(const SceneCase& c) {
  const std::string header = fmt::format(
      "# stirdem resolved case, from {}\n# time step {:.6g} s = shortest contact ({}) / {:.2f}\n",
      c.source, c.settings.time_step_s, c.time_step_limit.limiting_pair, c.steps_per_contact);
  std::map<std::string, std::string> filled{
      {"run.neighbor_skin_m", fmt::format("{}", c.settings.neighbor_skin_m)},
      {"output.trajectory_interval_s", fmt::format("{}", c.trajectory_interval_s)},
      {"output.energy_interval_s", fmt::format("{}", c.energy_interval_s)}};
  const auto run = std::find_if(c.tables.begin(), c.tables.end(),
                                [](const OptionValues& t) { return t.spec().name == "run"; });
  if (run == c.tables.end() || !run->has("steps_per_contact"))  // the step follows from that key
    filled["run.time_step_s"] = fmt::format("{}", c.settings.time_step_s);
  return header + format_resolved_tables(c.tables, filled);
}

ViewBox scene_box(const SceneCase& c) {
  if (c.bounds_m) return {c.bounds_m->first, c.bounds_m->second};
  Vec3 lo = c.particles.front().position_m, hi = lo;
  double r = 0.0;
  for (const ParticleInit& p : c.particles) {
    lo = {std::min(lo.x, p.position_m.x), std::min(lo.y, p.position_m.y),
          std::min(lo.z, p.position_m.z)};
    hi = {std::max(hi.x, p.position_m.x), std::max(hi.y, p.position_m.y),
          std::max(hi.z, p.position_m.z)};
    r = std::max(r, p.radius_m);
  }
  return {lo - Vec3{10 * r, 10 * r, 10 * r}, hi + Vec3{10 * r, 10 * r, 10 * r}};
}

}  // namespace stirdem
