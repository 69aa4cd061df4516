// SPDX-License-Identifier: MIT
#include "stirdem/case/mill_case.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <initializer_list>
#include <map>
#include <numeric>

#include "stirdem/case/case_reader.hpp"
#include "stirdem/case/scene_case.hpp"
#include "stirdem/case/slurry_options.hpp"
#include "stirdem/core/constants.hpp"
#include "stirdem/particles/stress_energy.hpp"

namespace stirdem {

namespace {

// The random close packing fraction of spheres: a charge takes its solid volume / 0.64 at the
// least (the lab mill's 7 kg of beads fill half the chamber at about 0.6).
constexpr double densest_bulk_fraction = 0.64;

Material built_in_steel() {
  Material m;
  m.name = "steel";
  m.density_kg_m3 = 7800.0;
  m.youngs_modulus_Pa = 2.0e11;
  m.poisson_ratio = 0.3;
  return m;
}

class MillReader {
 public:
  MillReader(const toml::table& root, std::string source)
      : base_(root, std::move(source), CaseKind::mill) {}

  MillCase read() {
    MillCase c;
    c.source = base_.source();
    base_.check_top_level();
    const OptionValues mill = base_.single("mill", true);
    const OptionValues stirrer = base_.single("stirrer", true);
    const OptionValues run = base_.single("run", false);
    const OptionValues output = base_.single("output", false);
    const OptionValues fields = base_.single("fields", false);
    const OptionValues wear = base_.single("wear", false);
    std::vector<OptionValues> species_tables = read_species(c);
    base_.read_materials();
    c.mill = stirred_mill(mill, stirrer);
    for (std::size_t k = 0; k < c.species.size(); ++k)
      if (species_tables[k].has("filling")) {
        Species& s = c.species[k];
        const double free_m3 = c.mill.free_volume_m3();
        s.mass_kg =
            species_tables[k].real("filling") * free_m3 * s.bulk_solid_fraction * s.density_kg_m3;
        if (!(s.mass_kg > 0.0))
          throw InputError(species_tables[k].where("filling") + "expected a filling above 0");
      }
    c.setup.contacts = base_.read_contacts();
    c.setup.materials = base_.materials();
    const MillGeometry geometry = build_stirred_mill(c.mill);
    c.setup.groups = geometry.groups;
    c.setup.shapes = geometry.shapes;
    c.stirrer_group = geometry.stirrer_group;

    c.mode = run.text("mode");
    c.seed = static_cast<unsigned long long>(run.integer("seed"));
    check_charge_can_fit(c, species_tables);
    std::mt19937_64 rng(c.seed);
    for (std::size_t k = 0; k < c.species.size(); ++k) {
      c.diameters_m.push_back(draw_diameters(c.species[k], rng));
      if (c.diameters_m.back().empty())
        throw InputError(species_tables[k].where("") + "the mass is less than one particle");
    }
    check_charge_fits(c, mill);

    c.settings.threads = static_cast<int>(run.integer("threads"));
    c.settings.gravity_m_s2 = run.vector3("gravity_m_s2");
    double d_min = 1e308;
    double mean_bead_mass = 0.0;
    for (std::size_t k = 0; k < c.species.size(); ++k)
      for (double d : c.diameters_m[k]) {
        d_min = std::min(d_min, d);
        mean_bead_mass += c.species[k].density_kg_m3 * pi / 6.0 * d * d * d;
      }
    mean_bead_mass /= static_cast<double>(c.particle_count());
    c.settings.neighbor_skin_m = run.optional_real("neighbor_skin_m").value_or(0.2 * d_min);
    std::optional<OptionValues> slurry;
    if (base_.root().get("slurry") != nullptr) {
      slurry = base_.single("slurry", true);
      double d_max = 0.0;
      for (const std::vector<double>& ds : c.diameters_m)
        for (double d : ds) d_max = std::max(d_max, d);
      c.slurry = read_slurry(*slurry, c.setup.groups, c.stirrer_group, 0.5 * d_min, 0.5 * d_max,
                             base_.source());
      c.settings.slurry = c.slurry->settings;
      if (c.settings.slurry.wet_critical_stokes > 0.0)
        c.setup.contacts = c.setup.contacts.with_wet_restitution(
            c.settings.slurry.viscosity_Pa_s, c.settings.slurry.wet_critical_stokes);
    }
    choose_time_step(c, run);
    if (slurry) {
      double beads_volume = 0.0, d_max = 0.0;
      for (std::size_t k = 0; k < c.species.size(); ++k)
        for (double d : c.diameters_m[k]) {
          beads_volume += pi / 6.0 * d * d * d;
          d_max = std::max(d_max, d);
        }
      solved_flow_grid(*slurry, c.mill, beads_volume, d_min, d_max, c.settings.time_step_s,
                       c.slurry->mixed, c.settings.slurry);
      c.slurry->settings = c.settings.slurry;
    }

    const double revolution_s = c.mill.speed_rpm > 0.0 ? 60.0 / c.mill.speed_rpm : 0.0;
    c.settle_kinetic_J =
        run.optional_real("settle_kinetic_J").value_or(0.5 * mean_bead_mass * 1e-4);
    c.settle_max_s = run.real("settle_max_s");
    c.power_interval_s = output.optional_real("power_interval_s")
                             .value_or(revolution_s > 0.0 ? revolution_s / 32.0 : 0.01);
    read_stages(c, run, revolution_s, d_min);
    if (slurry) {
      // (At the longest step of the run: the soft preparation's, where it has one.)
      double least = 1e308;
      for (std::size_t k = 0; k < c.species.size(); ++k)
        for (double d : c.diameters_m[k])
          least = std::min(least, c.species[k].density_kg_m3 * 0.5 * d);
      check_film_step(*slurry, c.settings.slurry,
                      std::max(c.settings.time_step_s, c.preparation.time_step_s), least);
    }
    c.spectrum_classes =
        output.text("spectrum_classes") == "log" ? SpectrumClasses::log : SpectrumClasses::linear;
    c.classes_per_decade = output.real("classes_per_decade");
    c.class_width_J = output.real("class_width_J");
    c.frame_interval_s = output.optional_real("frame_interval_s").value_or(0.0);
    c.frame_stages = output.choice_list("frame_stages");
    c.frame_warning_bytes = 1e9 * output.real("frame_warning_GB");
    c.figures = output.boolean("figures");
    c.checkpoint_interval_s = 60.0 * output.real("checkpoint_interval_min");
    if (output.has("directory")) c.output_directory = output.text("directory");
    read_recorders(c, fields, wear);

    c.tables = {mill, stirrer};
    for (OptionValues& t : species_tables) c.tables.push_back(std::move(t));
    for (OptionValues& t : base_.tables()) c.tables.push_back(std::move(t));
    c.tables.push_back(run);
    c.tables.push_back(output);
    c.tables.push_back(fields);
    c.tables.push_back(wear);
    if (slurry) c.tables.push_back(std::move(*slurry));
    return c;
  }

 private:
  static void read_recorders(MillCase& c, const OptionValues& fields, const OptionValues& wear) {
    FieldOptions& f = c.fields;
    f.record = fields.boolean("record");
    f.cell_r_m = fields.optional_real("cell_r_m").value_or(c.mill.chamber_diameter_m / 30.0);
    f.cell_z_m = fields.optional_real("cell_z_m").value_or(f.cell_r_m);
    f.theta_cells = static_cast<int>(fields.integer("theta_cells"));
    f.stirrer_theta_cells = static_cast<int>(fields.integer("stirrer_theta_cells"));
    // Particle samples ten of the shortest contacts apart: nearly independent, and cheap.
    f.state_interval_s = fields.optional_real("state_interval_s")
                             .value_or(10.0 * c.time_step_limit.shortest_contact_s);
    if (fields.text("kernel") == "gaussian") {
      double largest_m = 0.0;
      for (const auto& d : c.diameters_m)
        for (double x : d) largest_m = std::max(largest_m, x);
      f.gaussian_width_m = fields.optional_real("kernel_width_m").value_or(0.5 * largest_m);
    } else if (fields.has("kernel_width_m")) {
      throw InputError(fields.where("kernel_width_m") + "a width goes with kernel = \"gaussian\"");
    }
    WearOptions& w = c.wear;
    w.record = wear.boolean("record");
    // (A mesh's map has a cell per triangle; its walls' cells are then a fortieth of the chamber.)
    const double feature_m = c.mill.feature_m();
    w.surface_cell_m = wear.optional_real("surface_cell_m").value_or(0.5 * feature_m);
    w.around_cells = static_cast<int>(wear.integer("around_cells"));
    w.shear_impact_threshold_J = wear.real("shear_impact_threshold_J");
    // Each contact's energy placed at most a twentieth of the finest cell from where it was
    // dissipated: the time in which the stirrer's tips move that far, 1 to 100 steps.
    const double finest_m = std::min(
        {f.cell_r_m, f.cell_z_m, w.surface_cell_m, pi * feature_m / w.around_cells,
         2.0 * pi * c.mill.tip_radius_m() / std::max(f.theta_cells, f.stirrer_theta_cells)});
    const double dt = c.settings.time_step_s;
    f.placement_interval_s =
        fields.optional_real("placement_interval_s")
            .value_or(std::clamp(finest_m / 20.0 / c.mill.tip_speed_m_s(), dt, 100.0 * dt));
  }

  std::vector<OptionValues> read_species(MillCase& c) {
    std::vector<OptionValues> tables = base_.array(base_.root(), "species", "species");
    if (tables.empty())
      throw InputError(SourceLocation{base_.source()}.prefix() +
                       "a mill case needs at least one [[species]]");
    for (const OptionValues& v : tables) {
      Species s;
      s.name = v.text("name");
      s.role = v.text("role") == "media" ? SpeciesRole::media : SpeciesRole::feed;
      s.density_kg_m3 = v.real("density_kg_m3");
      Material m;
      m.name = s.name;
      m.density_kg_m3 = s.density_kg_m3;
      m.youngs_modulus_Pa = v.optional_real("youngs_modulus_Pa").value_or(0.0);
      m.poisson_ratio = v.optional_real("poisson_ratio").value_or(0.0);
      read_wear_properties(m, v);
      s.material = base_.add_material(m, v);
      s.sizes = sizes(v);
      if (int{v.has("mass_kg")} + int{v.has("count")} + int{v.has("filling")} != 1)
        throw InputError(v.where("") + "give one of mass_kg, count or filling");
      s.mass_kg = v.optional_real("mass_kg").value_or(0.0);
      s.bulk_solid_fraction = v.real("bulk_solid_fraction");
      if (v.has("count")) {
        const double n = v.real("count");
        if (n != std::floor(n)) throw InputError(v.where("count") + "expected a whole number");
        if (n > 1e9)
          throw InputError(v.where("count") + fmt::format("{:g} particles: at most 1e9", n));
        s.count = static_cast<long long>(n);
      }
      c.species.push_back(s);
    }
    return tables;
  }

  static SizeDistribution sizes(const OptionValues& v) {
    SizeDistribution d;
    if (v.has("diameter_range_m") == v.has("diameters_m"))
      throw InputError(v.where("") +
                       "give either diameter_range_m = [smallest, largest] or diameters_m");
    if (v.has("diameter_range_m")) {
      const auto& r = v.real_list("diameter_range_m");
      if (r.size() != 2 || r[0] > r[1])
        throw InputError(v.where("diameter_range_m") + "expected [smallest, largest]");
      if (v.has("mass_fractions"))
        throw InputError(v.where("mass_fractions") + "mass fractions go with listed diameters_m");
      d.min_diameter_m = r[0];
      d.max_diameter_m = r[1];
      return d;
    }
    d.listed = true;
    d.diameters_m = v.real_list("diameters_m");
    if (v.has("mass_fractions")) {
      d.mass_fractions = v.real_list("mass_fractions");
      if (d.mass_fractions.size() != d.diameters_m.size())
        throw InputError(fmt::format("{}expected {} fractions, one per diameter, got {}",
                                     v.where("mass_fractions"), d.diameters_m.size(),
                                     d.mass_fractions.size()));
      const double sum = std::accumulate(d.mass_fractions.begin(), d.mass_fractions.end(), 0.0);
      if (std::abs(sum - 1.0) > 1e-6)
        throw InputError(
            fmt::format("{}the fractions sum to {:g}, expected 1", v.where("mass_fractions"), sum));
    } else {
      d.mass_fractions.assign(d.diameters_m.size(),
                              1.0 / static_cast<double>(d.diameters_m.size()));
    }
    return d;
  }

  StirredMill stirred_mill(const OptionValues& mill, const OptionValues& stirrer) {
    StirredMill m;
    m.chamber_diameter_m = mill.real("diameter_m");
    m.chamber_height_m = mill.real("height_m");
    m.lid = mill.boolean("lid");
    m.horizontal = mill.text("axis") == "horizontal";
    const std::string kind = stirrer.text("kind");
    // The keys a stirrer of this kind cannot do without.
    const std::string noun = kind == "pins" ? "pin" : kind == "discs" ? "disc" : kind;
    auto needs = [&](std::initializer_list<const char*> keys) {
      for (const char* key : keys)
        if (!stirrer.has(key))
          throw InputError(stirrer.where("") + "a " + noun + " stirrer needs " + key);
    };
    // A key of another kind of stirrer is refused (a case that changed its kind and kept it),
    // unless it holds its default (as a resolved case writes every key).
    auto set_apart = [&](const char* key) {
      const OptionSpec* o = stirrer.spec().find(key);
      return stirrer.has(key) &&
             !(o != nullptr && o->default_value && *o->default_value == stirrer.values().at(key));
    };
    const std::map<std::string, std::vector<const char*>> keys_of{
        {"pins",
         {"pin_count", "pin_diameter_m", "pin_length_m", "first_pin_from_top_m", "pin_spacing_m",
          "pin_phase_deg"}},
        {"discs",
         {"disc_count", "disc_diameter_m", "disc_thickness_m", "first_disc_from_top_m",
          "disc_spacing_m", "disc_holes", "hole_inner_diameter_m", "hole_outer_diameter_m",
          "hole_angle_deg", "hole_phase_deg"}},
        {"screw",
         {"flight_diameter_m", "flight_pitch_m", "flight_turns", "flight_thickness_m",
          "first_flight_from_top_m", "flight_hand"}},
        {"mesh", {"file", "units", "rotate_deg", "translate_m"}}};
    for (const auto& [other, keys] : keys_of)
      for (const char* key : keys)
        if (other != kind && set_apart(key))
          throw InputError(stirrer.where(key) + "a key of kind = \"" + other +
                           "\", not of this stirrer's kind = \"" + kind + "\"");
    if (kind == "mesh")
      for (const char* key : {"shaft_diameter_m", "shaft_length_m", "segments"})
        if (set_apart(key))
          throw InputError(stirrer.where(key) +
                           "a mesh stirrer has no shaft: the mesh is all of it");
    if (kind == "mesh") {
      m.stirrer = StirrerKind::mesh;
      needs({"file"});
      m.stirrer_mesh = read_mesh_shape(stirrer, base_.source());
    } else {
      needs({"shaft_diameter_m", "shaft_length_m"});
      m.shaft_diameter_m = stirrer.real("shaft_diameter_m");
      m.shaft_length_m = stirrer.real("shaft_length_m");
      m.segments = static_cast<int>(stirrer.integer("segments"));
    }
    if (kind == "pins") {
      needs({"pin_diameter_m", "pin_length_m", "first_pin_from_top_m"});
      m.pin_count = static_cast<int>(stirrer.integer("pin_count"));
      m.pin_diameter_m = stirrer.real("pin_diameter_m");
      m.pin_length_m = stirrer.real("pin_length_m");
      m.first_pin_from_top_m = stirrer.real("first_pin_from_top_m");
      if (m.pin_count > 1 && !stirrer.has("pin_spacing_m"))
        throw InputError(stirrer.where("pin_spacing_m") + "needed for 2 or more pins");
      m.pin_spacing_m = stirrer.optional_real("pin_spacing_m").value_or(0.0);
      m.pin_phase_rad = stirrer.real("pin_phase_deg") * pi / 180.0;
    } else if (kind == "discs") {
      m.stirrer = StirrerKind::discs;
      needs({"disc_diameter_m", "disc_thickness_m", "first_disc_from_top_m"});
      m.disc_count = static_cast<int>(stirrer.integer("disc_count"));
      m.disc_diameter_m = stirrer.real("disc_diameter_m");
      m.disc_thickness_m = stirrer.real("disc_thickness_m");
      m.first_disc_from_top_m = stirrer.real("first_disc_from_top_m");
      if (m.disc_count > 1 && !stirrer.has("disc_spacing_m"))
        throw InputError(stirrer.where("disc_spacing_m") + "needed for 2 or more discs");
      m.disc_spacing_m = stirrer.optional_real("disc_spacing_m").value_or(0.0);
      m.disc_holes = static_cast<int>(stirrer.integer("disc_holes"));
      if (m.disc_holes > 0) {
        needs({"hole_inner_diameter_m", "hole_outer_diameter_m", "hole_angle_deg"});
        m.hole_inner_diameter_m = stirrer.real("hole_inner_diameter_m");
        m.hole_outer_diameter_m = stirrer.real("hole_outer_diameter_m");
        m.hole_angle_rad = stirrer.real("hole_angle_deg") * pi / 180.0;
        m.hole_phase_rad = stirrer.real("hole_phase_deg") * pi / 180.0;
      }
    } else if (kind == "screw") {
      m.stirrer = StirrerKind::screw;
      needs({"flight_diameter_m", "flight_pitch_m", "flight_turns", "flight_thickness_m",
             "first_flight_from_top_m"});
      m.flight_diameter_m = stirrer.real("flight_diameter_m");
      m.flight_pitch_m = stirrer.real("flight_pitch_m");
      m.flight_turns = stirrer.real("flight_turns");
      m.flight_thickness_m = stirrer.real("flight_thickness_m");
      m.first_flight_from_top_m = stirrer.real("first_flight_from_top_m");
      m.flight_hand = stirrer.text("flight_hand") == "right" ? 1 : -1;
    }
    m.counter_pin_rows = static_cast<int>(mill.integer("counter_pin_rows"));
    if (m.counter_pin_rows > 0) {
      for (const char* key :
           {"counter_pin_diameter_m", "counter_pin_length_m", "first_counter_pin_from_top_m"})
        if (!mill.has(key))
          throw InputError(mill.where("counter_pin_rows") + "counter-pins need " + key);
      if (m.counter_pin_rows > 1 && !mill.has("counter_pin_spacing_m"))
        throw InputError(mill.where("counter_pin_rows") +
                         "counter-pins in 2 or more rows need counter_pin_spacing_m");
      m.counter_pins_per_row = static_cast<int>(mill.integer("counter_pins_per_row"));
      m.counter_pin_diameter_m = mill.real("counter_pin_diameter_m");
      m.counter_pin_length_m = mill.real("counter_pin_length_m");
      m.counter_pin_first_from_top_m = mill.real("first_counter_pin_from_top_m");
      m.counter_pin_spacing_m = mill.optional_real("counter_pin_spacing_m").value_or(0.0);
      m.counter_pin_phase_rad = mill.real("counter_pin_phase_deg") * pi / 180.0;
    }
    m.speed_rpm = stirrer.real("speed_rpm");
    m.direction = stirrer.text("direction") == "counterclockwise" ? 1 : -1;
    const std::string wall = mill.text("wall_material");
    const std::string stirrer_material = stirrer.text("material");
    if (wall == "steel" || stirrer_material == "steel") base_.ensure_material(built_in_steel());
    m.wall_material = base_.material_index(mill, "wall_material", wall);
    m.stirrer_material = base_.material_index(stirrer, "material", stirrer_material);
    const std::string problem = stirred_mill_problem(m);
    if (!problem.empty()) throw InputError(stirrer.where("") + problem);
    return m;
  }

  // Before anything is drawn: the charge's solid volume, at the least (a count of the smallest
  // size, or the mass over the density), against the chamber's free volume in bulk. A charge of
  // 1e12 beads or 1e9 kg is refused here instead of by running out of memory.
  static void check_charge_can_fit(const MillCase& c, const std::vector<OptionValues>& tables) {
    const double free_m3 = c.mill.free_volume_m3();
    double solid_m3 = 0.0;
    // A bead wider than the gap between the shaft and the wall fits nowhere.
    const double gap_m = 0.5 * (c.mill.chamber_diameter_m - c.mill.shaft_diameter_m);
    for (std::size_t k = 0; k < c.species.size(); ++k)
      if (!(c.species[k].sizes.largest_m() < std::min(gap_m, c.mill.chamber_height_m)))
        throw InputError(fmt::format(
            "{}a bead of {:.4g} m does not fit between the shaft and the wall ({:.4g} m)",
            tables[k].where(tables[k].has("diameters_m") ? "diameters_m" : "diameter_range_m"),
            c.species[k].sizes.largest_m(), gap_m));
    for (std::size_t k = 0; k < c.species.size(); ++k) {
      const Species& s = c.species[k];
      const double d = s.sizes.smallest_m();
      const double species_m3 = s.count > 0 ? static_cast<double>(s.count) * pi / 6.0 * d * d * d
                                            : s.mass_kg / s.density_kg_m3;
      solid_m3 += species_m3;
      if (solid_m3 / densest_bulk_fraction > free_m3)
        throw InputError(fmt::format(
            "{}the charge cannot fit: its solid volume is at least {:.4g} cm3, {:.4g} cm3 in bulk "
            "(at a packing of {:g}); the chamber has {:.4g} cm3 free of the stirrer",
            tables[k].where(s.count > 0 ? "count" : "mass_kg"), 1e6 * solid_m3,
            1e6 * solid_m3 / densest_bulk_fraction, densest_bulk_fraction, 1e6 * free_m3));
    }
  }

  static void check_charge_fits(const MillCase& c, const OptionValues& mill) {
    double solid_m3 = 0.0;
    for (const auto& ds : c.diameters_m)
      for (double d : ds) solid_m3 += pi / 6.0 * d * d * d;
    const double free_m3 = c.mill.free_volume_m3();
    if (solid_m3 / densest_bulk_fraction > free_m3)
      throw InputError(fmt::format(
          "{}the charge cannot fit: {} particles of {:.4g} cm3 need at least {:.4g} cm3 in bulk "
          "(at a packing of {:g}); the chamber has {:.4g} cm3 free of the stirrer",
          mill.where(""), c.particle_count(), 1e6 * solid_m3,
          1e6 * solid_m3 / densest_bulk_fraction, densest_bulk_fraction, 1e6 * free_m3));
  }

  static double duration(const OptionValues& run, const std::string& stage, double revolution_s,
                         double default_revolutions) {
    const bool by_rev = run.has(stage + "_revolutions");
    const bool by_time = run.has(stage + "_s");
    if (by_rev && by_time)
      throw InputError(run.where(stage + "_s") + "give " + stage + "_revolutions or " + stage +
                       "_s, not both");
    if (by_time) return run.real(stage + "_s");
    const double revolutions = by_rev ? run.real(stage + "_revolutions") : default_revolutions;
    if (revolution_s == 0.0 && revolutions > 0.0)
      throw InputError(run.where(stage + "_revolutions") +
                       "a stirrer at rest makes no revolutions; give " + stage + "_s");
    return revolutions * revolution_s;
  }

  // The stages' lengths: fixed, or between a least and a most, ending on what is measured.
  static void read_stages(MillCase& c, const OptionValues& run, double revolution_s, double d_min) {
    const bool demo = c.mode == "demo";
    const double dt = c.settings.time_step_s;
    check_step_count(c.settle_max_s, dt, run, "settle_max_s");
    // Fixed (spin_up_s) or ending on the measure (min_/max_spin_up_s); a stirrer at rest has no
    // revolutions to count and no power to watch, so its stages are fixed.
    auto stage = [&](const std::string& name, double least_rev, double most_rev, double& least,
                     double& most) {
      const bool fixed = run.has(name + "_s") || run.has(name + "_revolutions");
      for (const char* bound : {"min_", "max_"})
        for (const char* unit : {"_s", "_revolutions"})
          if (fixed && run.has(bound + name + unit))
            throw InputError(run.where(bound + name + unit) + "give " + name +
                             "_s (a fixed length) or its least and most, not both");
      if (fixed || revolution_s == 0.0) {
        least = most = duration(run, name, revolution_s, most_rev);
      } else {
        least = duration(run, "min_" + name, revolution_s, least_rev);
        most = duration(run, "max_" + name, revolution_s, most_rev);
        if (least > most)
          throw InputError(
              run.where("min_" + name + (run.has("min_" + name + "_s") ? "_s" : "_revolutions")) +
              fmt::format("{:g} s is longer than the most, {:g} s", least, most));
      }
      check_step_count(most, dt, run, name + "_s");
    };
    stage("spin_up", 0.5, demo ? 2.0 : 10.0, c.min_spin_up_s, c.spin_up_s);
    stage("sampling", 1.0, demo ? 8.0 : 40.0, c.min_sampling_s, c.sampling_s);
    c.target_sem_rel = c.min_sampling_s < c.sampling_s ? run.real("target_sem_rel") : 0.0;
    c.standard_error = run.text("standard_error") == "initial_sequence"
                           ? ErrorEstimator::initial_sequence
                           : ErrorEstimator::blocking;
    c.window_from_spin_up = run.boolean("window_from_settled_spin_up") &&
                            c.min_spin_up_s < c.spin_up_s && c.min_sampling_s < c.sampling_s;

    // The soft stiffness: an impact at the tip speed overlaps at most soft_overlap_fraction of
    // the smallest radius, whose depth is about v t_c / pi (linear; Hertz 2.94 for pi), and a
    // contact lasts at most 16 times longer.
    Preparation& p = c.preparation;
    p.rise_steps = static_cast<int>(run.integer("rise_steps"));
    if (run.text("preparation") != "soft") return;
    const ContactTable& table = c.setup.contacts;
    double factor = 1.0;
    if (run.has("soft_stiffness_factor")) {
      factor = run.real("soft_stiffness_factor");
    } else {
      const double v = std::max(c.mill.tip_speed_m_s(), 0.5);
      const double longest_s = pi * run.real("soft_overlap_fraction") * 0.5 * d_min / v;
      const double lengthening = std::clamp(longest_s / c.time_step_limit.shortest_contact_s, 1.0,
                                            table.duration_factor(1.0 / 256));
      // duration_factor falls as the factor rises: bisect on its logarithm.
      double lo = std::log(1.0 / 256);
      double hi = 0.0;
      for (int k = 0; k < 60; ++k) {
        const double mid = 0.5 * (lo + hi);
        (table.duration_factor(std::exp(mid)) > lengthening ? lo : hi) = mid;
      }
      factor = std::exp(hi);
    }
    if (factor > 0.99) return;  // (soft enough already)
    p.soft = true;
    p.stiffness_factor = factor;
    p.time_step_s = dt * table.duration_factor(factor);
    p.stir_s = revolution_s > 0.0 ? duration(run, "soft_spin_up", revolution_s, 3.0)
                                  : run.optional_real("soft_spin_up_s").value_or(0.0);
    check_step_count(c.settle_max_s, p.time_step_s, run, "settle_max_s");
    check_step_count(p.stir_s, p.time_step_s, run, "soft_spin_up_s");
    p.rise_s = revolution_s > 0.0 ? duration(run, "rise", revolution_s, 1.0)
                                  : run.optional_real("rise_s").value_or(0.0);
    check_step_count(p.rise_s, dt * table.duration_factor(4.0 * factor), run, "rise_s");
  }

  void choose_time_step(MillCase& c, const OptionValues& run) {
    std::vector<MaterialSizes> sizes(c.setup.materials.size());
    for (std::size_t k = 0; k < c.species.size(); ++k) {
      MaterialSizes& s = sizes[static_cast<std::size_t>(c.species[k].material)];
      for (double d : c.diameters_m[k]) {
        s.min_radius_m = s.count == 0 ? 0.5 * d : std::min(s.min_radius_m, 0.5 * d);
        s.max_radius_m = std::max(s.max_radius_m, 0.5 * d);
        ++s.count;
      }
    }
    const double impact = run.optional_real("max_impact_speed_m_s")
                              .value_or(std::max(2.0 * c.mill.tip_speed_m_s(), 1.0));
    c.time_step_limit = time_step_limit(c.setup.materials, c.setup.contacts, sizes,
                                        {c.mill.wall_material, c.mill.stirrer_material}, impact,
                                        run.optional_real("steps_per_contact"));
    c.settings.time_step_s = resolve_time_step(c.time_step_limit, run, 1e-5);
    c.steps_per_contact = c.time_step_limit.shortest_contact_s / c.settings.time_step_s;
    c.setup.contacts =
        c.setup.contacts.with_step_correction_at(correction_steps(c.steps_per_contact));
  }

  CaseReader base_;
};

}  // namespace

std::vector<double> Preparation::rise_factors() const {
  std::vector<double> rise;
  if (soft)
    for (double f = 4.0 * stiffness_factor; f < 0.999; f *= 4.0) rise.push_back(f);
  return rise;
}

std::uint64_t rise_steps_each(const MillCase& c) {
  const Preparation& p = c.preparation;
  double one_each_s = 0.0;  // one step at each stiffness
  for (double f : p.rise_factors())
    one_each_s += c.settings.time_step_s * c.setup.contacts.duration_factor(f);
  const double steps = one_each_s > 0.0 ? std::ceil(p.rise_s / one_each_s - 1e-9) : 0.0;
  return std::max(static_cast<std::uint64_t>(p.rise_steps), static_cast<std::uint64_t>(steps));
}

double MillCase::filling() const {
  double bulk_m3 = 0.0;
  for (std::size_t k = 0; k < species.size(); ++k)
    for (double d : diameters_m[k])
      bulk_m3 += pi / 6.0 * d * d * d / species[k].bulk_solid_fraction;
  return bulk_m3 / mill.free_volume_m3();
}

std::size_t MillCase::particle_count() const {
  std::size_t n = 0;
  for (const auto& d : diameters_m) n += d.size();
  return n;
}

double MillCase::media_mass_kg() const {
  double m = 0.0;
  for (std::size_t k = 0; k < species.size(); ++k) {
    if (species[k].role != SpeciesRole::media) continue;
    for (double d : diameters_m[k]) m += species[k].density_kg_m3 * pi / 6.0 * d * d * d;
  }
  return m;
}

bool is_mill_case(std::string_view toml_text, const std::string& source) {
  const toml::table root = parse_toml(toml_text, source);
  return root.contains("mill") || root.contains("stirrer") || root.contains("species");
}

MillCase parse_mill_case(std::string_view toml_text, const std::string& source) {
  const toml::table root = parse_toml(toml_text, source);
  return MillReader(root, source).read();
}

MillCase read_mill_case(const std::string& path) {
  return parse_mill_case(read_file_text(path, "case file"), path);
}

std::string resolved_case_toml(const MillCase& c) {
  const std::string header = fmt::format(
      "# stirdem resolved case, from {}\n# time step {:.6g} s = shortest contact ({}) / {:.2f}\n",
      c.source, c.settings.time_step_s, c.time_step_limit.limiting_pair, c.steps_per_contact);
  std::map<std::string, std::string> filled{
      {"run.neighbor_skin_m", fmt::format("{}", c.settings.neighbor_skin_m)},
      {"run.settle_kinetic_J", fmt::format("{}", c.settle_kinetic_J)},
      {"output.power_interval_s", fmt::format("{}", c.power_interval_s)},
      {"fields.cell_r_m", fmt::format("{}", c.fields.cell_r_m)},
      {"fields.cell_z_m", fmt::format("{}", c.fields.cell_z_m)},
      {"fields.state_interval_s", fmt::format("{}", c.fields.state_interval_s)},
      {"fields.placement_interval_s", fmt::format("{}", c.fields.placement_interval_s)},
      {"wear.surface_cell_m", fmt::format("{}", c.wear.surface_cell_m)}};
  // The stages' lengths in seconds, where the case gave neither form.
  const OptionValues& run =
      *std::find_if(c.tables.begin(), c.tables.end(),
                    [](const OptionValues& t) { return t.spec().name == "run"; });
  if (!run.has("steps_per_contact"))  // the step follows from that key
    filled["run.time_step_s"] = fmt::format("{}", c.settings.time_step_s);
  auto fill_length = [&](const std::string& key, double value_s) {
    if (!run.has(key + "_revolutions")) filled["run." + key + "_s"] = fmt::format("{}", value_s);
  };
  if (c.min_spin_up_s == c.spin_up_s) {
    fill_length("spin_up", c.spin_up_s);
  } else {
    fill_length("min_spin_up", c.min_spin_up_s);
    fill_length("max_spin_up", c.spin_up_s);
  }
  if (c.min_sampling_s == c.sampling_s) {
    fill_length("sampling", c.sampling_s);
  } else {
    fill_length("min_sampling", c.min_sampling_s);
    fill_length("max_sampling", c.sampling_s);
  }
  if (c.preparation.soft) {
    filled["run.soft_stiffness_factor"] = fmt::format("{}", c.preparation.stiffness_factor);
    fill_length("soft_spin_up", c.preparation.stir_s);
  }
  if (c.fields.gaussian_width_m > 0.0)
    filled["fields.kernel_width_m"] = fmt::format("{}", c.fields.gaussian_width_m);
  return header + format_resolved_tables(c.tables, filled);
}

std::string describe_mill_case(const MillCase& c) {
  std::string out = fmt::format("particles: {}\n", c.particle_count());
  for (std::size_t k = 0; k < c.species.size(); ++k) {
    const Species& s = c.species[k];
    double mass = 0.0;
    for (double d : c.diameters_m[k]) mass += s.density_kg_m3 * pi / 6.0 * d * d * d;
    out +=
        fmt::format("  {} ({}): {} particles, {:.4g} kg\n", s.name,
                    s.role == SpeciesRole::media ? "media" : "feed", c.diameters_m[k].size(), mass);
  }
  out +=
      fmt::format("time step: {:.4g} s, {:.4g} steps per contact (shortest contact {:.4g} s, {})\n",
                  c.settings.time_step_s, c.steps_per_contact, c.time_step_limit.shortest_contact_s,
                  c.time_step_limit.limiting_pair);
  out += describe_step_accuracy(c.time_step_limit, c.steps_per_contact);
  const double v_t = c.mill.tip_speed_m_s();
  out += fmt::format("tip speed: {:.4g} m/s ({:g} rpm, tip radius {:g} m)\n", v_t, c.mill.speed_rpm,
                     c.mill.tip_radius_m());
  out += "stress energy SE = d^3 rho v_t^2 (Kwade; exponent 2 on the tip speed):\n";
  for (const Species& s : c.species)
    for (std::size_t k = 0; k < s.sizes.class_count(); ++k) {
      const double d = s.sizes.listed ? s.sizes.diameters_m[k]
                                      : 0.5 * (s.sizes.min_diameter_m + s.sizes.max_diameter_m);
      out += fmt::format("  {} {}: {:.4g} J\n", s.name, s.sizes.class_name(k),
                         media_stress_energy_J(d, s.density_kg_m3, v_t));
    }
  const Preparation& p = c.preparation;
  if (p.soft) {
    std::string rise;
    for (double f : p.rise_factors()) rise += fmt::format("{}{:.3g}", rise.empty() ? "" : ", ", f);
    out += fmt::format(
        "preparation: soft, {:.3g} x the stiffness with a {:.3g} x longer step ({:.4g} s): "
        "settle (at most {:g} s), stir {:.4g} s, {} steps at each of {} x the stiffness\n",
        p.stiffness_factor, p.time_step_s / c.settings.time_step_s, p.time_step_s, c.settle_max_s,
        p.stir_s, rise_steps_each(c), rise.empty() ? "none" : rise);
  } else {
    out += fmt::format("preparation: full stiffness: settle (at most {:g} s)\n", c.settle_max_s);
  }
  auto stage = [](double least, double most, const std::string& until) {
    return least == most ? fmt::format("{:.4g} s", most)
                         : fmt::format("{:.4g} to {:.4g} s, {}", least, most, until);
  };
  out += fmt::format(
      "spin-up: {}\nsampling: {}\nsteps at the case's stiffness: {:.0f} to {:.0f}\n",
      stage(c.min_spin_up_s, c.spin_up_s, "until the power has settled (MSER-5)"),
      stage(c.min_sampling_s, c.sampling_s,
            c.target_sem_rel > 0.0
                ? fmt::format("until the standard error of the mean power is {:g} % of the mean",
                              100.0 * c.target_sem_rel)
                : "to the most"),
      std::ceil((c.min_spin_up_s + least_sampling_steps_s(c)) / c.settings.time_step_s),
      std::ceil((c.spin_up_s + c.sampling_s) / c.settings.time_step_s));
  if (c.slurry) {
    out += describe_slurry(*c.slurry);
    // How wet the impacts are: the Stokes number of the lightest bead meeting a wall at the tip
    // speed, and the restitution it would keep by Legendre et al. (2006).
    double m_min = 1e308, r_of_min = 0.0;
    for (std::size_t k = 0; k < c.species.size(); ++k)
      for (double d : c.diameters_m[k]) {
        const double m = c.species[k].density_kg_m3 * pi / 6.0 * d * d * d;
        if (m < m_min) m_min = m, r_of_min = 0.5 * d;
      }
    const double st = impact_stokes_number(m_min, c.mill.tip_speed_m_s(),
                                           c.settings.slurry.viscosity_Pa_s, r_of_min);
    out += fmt::format(
        "slurry impacts: the lightest bead meeting a wall at the tip speed has St = {:.3g}, at a "
        "tenth of it {:.3g} (e wet/dry about {:.3f} and {:.3f} by Legendre et al. 2006){}\n",
        st, 0.1 * st, wet_restitution_ratio(st), wet_restitution_ratio(0.1 * st),
        c.settings.slurry.lubricates() ? "; the squeeze films resolve them, at about the cost of "
                                         "the dry step (docs/performance.md)"
                                       : "");
    if (c.slurry->mixed) {
      // The charge's bed holds solids / bulk fraction of volume, the rest between the beads.
      double voids_m3 = 0.0;
      for (const Species& s : c.species)
        voids_m3 += s.mass_kg / s.density_kg_m3 * (1.0 / s.bulk_solid_fraction - 1.0);
      const double v = c.slurry->mixed->volume_m3;
      out += fmt::format(
          "slurry level: {:.0f} cm3 of slurry, {:.0f} cm3 between the beads of the settled "
          "bed: {}\n",
          1e6 * v, 1e6 * voids_m3,
          v >= voids_m3
              ? fmt::format("the bed is under {:.3g} cm3 of clear slurry", 1e6 * (v - voids_m3))
              : fmt::format("only {:.0f} % of the bed is wet; the model treats every "
                            "bead as immersed",
                            100.0 * v / voids_m3));
    }
  }
  return out;
}

}  // namespace stirdem
