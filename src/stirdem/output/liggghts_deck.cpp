// SPDX-License-Identifier: MIT
#include "stirdem/output/liggghts_deck.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <map>
#include <stdexcept>

#include "stirdem/core/constants.hpp"
#include "stirdem/core/error.hpp"
#include "stirdem/output/mesh_writer.hpp"

namespace stirdem {

namespace {

double mass_kg(const ParticleInit& p, const std::vector<Material>& materials) {
  return materials[static_cast<std::size_t>(p.material)].density_kg_m3 * 4.0 / 3.0 * pi *
         p.radius_m * p.radius_m * p.radius_m;
}

// An atom type: a material's particles of one mass bin, or a surfaces' material.
struct AtomType {
  int material = 0;
  bool wall = false;
  double mass_kg = 0.0;  // a particle type's mass for its dashpots (its bin's)
};

// The types of the particles (each material binned by sqrt(mass), which the linear dashpot
// goes with) and the index of each particle's type.
struct Typing {
  std::vector<AtomType> types;
  std::vector<int> particle_type;  // 0-based
  double largest_error = 0.0;      // |sqrt(m / m_bin) - 1|, over the particles
};

bool any_linear(const ContactTable& t, int material) {
  for (int k = 0; k < t.material_count(); ++k)
    if (t.get(material, k).law == NormalLaw::linear) return true;
  return false;
}

Typing particle_types(const LiggghtsDeckInput& in) {
  Typing out;
  out.particle_type.assign(in.particles.size(), -1);
  const auto& mats = in.setup.materials;
  for (int m = 0; m < static_cast<int>(mats.size()); ++m) {
    std::vector<std::size_t> own;
    for (std::size_t i = 0; i < in.particles.size(); ++i)
      if (in.particles[i].material == m) own.push_back(i);
    if (own.empty()) continue;
    double lo = INFINITY, hi = 0.0;
    for (std::size_t i : own) {
      const double s = std::sqrt(mass_kg(in.particles[i], mats));
      lo = std::min(lo, s);
      hi = std::max(hi, s);
    }
    const int bins = any_linear(in.setup.contacts, m) && hi > lo ? std::max(1, in.size_bins) : 1;
    std::vector<double> bin_lo(static_cast<std::size_t>(bins), INFINITY),
        bin_hi(static_cast<std::size_t>(bins), 0.0);
    std::vector<int> count(static_cast<std::size_t>(bins), 0);
    std::vector<int> bin_of(own.size());
    for (std::size_t k = 0; k < own.size(); ++k) {
      const double s = std::sqrt(mass_kg(in.particles[own[k]], mats));
      const int b = hi > lo ? std::min(bins - 1, static_cast<int>((s - lo) / (hi - lo) * bins)) : 0;
      bin_of[k] = b;
      const auto ub = static_cast<std::size_t>(b);
      bin_lo[ub] = std::min(bin_lo[ub], s);
      bin_hi[ub] = std::max(bin_hi[ub], s);
      ++count[ub];
    }
    // Empty bins get no type; the others are numbered in order.
    std::vector<int> type_of_bin(static_cast<std::size_t>(bins), -1);
    for (int b = 0; b < bins; ++b) {
      const auto ub = static_cast<std::size_t>(b);
      if (count[ub] == 0) continue;
      type_of_bin[ub] = static_cast<int>(out.types.size());
      // The middle of the bin's sqrt(mass): the dashpot of every particle in it within half
      // the bin's width of its own.
      const double s = 0.5 * (bin_lo[ub] + bin_hi[ub]);
      out.types.push_back({m, false, s * s});
    }
    for (std::size_t k = 0; k < own.size(); ++k) {
      const int t = type_of_bin[static_cast<std::size_t>(bin_of[k])];
      out.particle_type[own[k]] = t;
      if (!any_linear(in.setup.contacts, m)) continue;  // Hertz's dashpot takes m* itself
      const double s = std::sqrt(mass_kg(in.particles[own[k]], mats));
      out.largest_error =
          std::max(out.largest_error,
                   std::abs(s / std::sqrt(out.types[static_cast<std::size_t>(t)].mass_kg) - 1.0));
    }
  }
  return out;
}

bool axis_aligned(const Vec3& u, int& axis) {
  const double c[3] = {u.x, u.y, u.z};
  for (int k = 0; k < 3; ++k)
    if (std::abs(std::abs(c[k]) - 1.0) < 1e-12) {
      axis = k;
      return true;
    }
  return false;
}

double component(const Vec3& v, int axis) {
  return axis == 0 ? v.x : axis == 1 ? v.y : v.z;
}

// A static plane or cylinder shell along a coordinate axis: a LIGGGHTS primitive wall's
// arguments ("zplane 0.0"); empty when there is none for the shape.
std::string primitive_wall(const Shape& s) {
  static constexpr const char* names = "xyz";
  if (s.group >= 0) return {};
  int a = 0;
  if (const auto* p = std::get_if<Plane>(&s.geometry); p != nullptr && axis_aligned(p->normal, a))
    return fmt::format("{}plane {:.17g}", names[a], component(p->point_m, a));
  if (const auto* c = std::get_if<CylinderShell>(&s.geometry);
      c != nullptr && axis_aligned(c->axis, a)) {
    const int u = (a + 1) % 3, v = (a + 2) % 3;
    const int first = std::min(u, v), second = std::max(u, v);
    return fmt::format("{}cylinder {:.17g} {:.17g} {:.17g}", names[a], c->radius_m,
                       component(c->axis_point_m, first), component(c->axis_point_m, second));
  }
  return {};
}

// A name as a LIGGGHTS identifier and file name: letters, digits and underscores.
std::string identifier(std::string name) {
  for (char& ch : name)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return name;
}

// The fix that turns a meshed surface with its group: a positive period turns it about the
// axis by the right hand, so the sign of the speed goes into the axis.
std::string turning_fix(const std::string& mesh_id, const ShapeGroup& g) {
  // (+ 0: no negative zeros in the deck.)
  const Vec3 axis = g.axis * (g.angular_speed_rad_s >= 0.0 ? 1.0 : -1.0) + Vec3{};
  const Vec3& o = g.axis_point_m;
  return fmt::format(
      "fix turn_{0} all move/mesh mesh mesh_{0} rotate origin {1:.17g} {2:.17g} {3:.17g} axis "
      "{4:.17g} {5:.17g} {6:.17g} period {7:.17g}\n",
      mesh_id, o.x, o.y, o.z, axis.x, axis.y, axis.z, 2.0 * pi / std::abs(g.angular_speed_rad_s));
}

// A (types x types) matrix, row by row, for `fix property/global ... peratomtypepair`.
template <class F>
std::string type_matrix(const std::string& fix, const std::string& property, int n, F value) {
  std::string out =
      fmt::format("fix {} all property/global {} peratomtypepair {}", fix, property, n);
  for (int i = 0; i < n; ++i) {
    out += " &\n   ";
    for (int j = 0; j < n; ++j) out += fmt::format(" {:.10g}", value(i, j));
  }
  return out + "\n";
}

// The atom types: the particles' (particle_types), then a wall type per material of a surface,
// in the order the surfaces name them.
struct AtomTypes {
  Typing typing;
  int particle_types = 0;
  std::map<int, int> wall_type_of_material;  // 0-based
};

AtomTypes atom_types(const LiggghtsDeckInput& in) {
  AtomTypes out{particle_types(in), 0, {}};
  out.particle_types = static_cast<int>(out.typing.types.size());
  for (const Shape& s : in.setup.shapes)
    if (!out.wall_type_of_material.contains(s.material)) {
      out.wall_type_of_material[s.material] = static_cast<int>(out.typing.types.size());
      out.typing.types.push_back({s.material, true, 0.0});
    }
  return out;
}

// A meshed surface: the shapes of a group (or the static ones) of one material that have no
// primitive wall, in one ASCII STL.
struct MeshFile {
  std::string id;
  int group = -1;
  int material = 0;
  SurfaceMesh mesh;
};

// The angle a group has turned through at the deck's start (rad).
double start_angle(const LiggghtsDeckInput& in, int group) {
  if (in.group_angles_rad.empty()) return 0.0;
  if (in.group_angles_rad.size() != in.setup.groups.size())
    throw std::invalid_argument("liggghts_deck: one start angle per shape group expected");
  return in.group_angles_rad[static_cast<std::size_t>(group)];
}

// The surfaces that LIGGGHTS has no primitive wall for, an ASCII STL per group and material (a
// moving group's every shape is a mesh that LIGGGHTS moves, written turned to the group's
// start angle), in the order the shapes name them.
std::vector<MeshFile> mesh_files(const LiggghtsDeckInput& in) {
  std::vector<MeshFile> meshes;
  for (const Shape& s : in.setup.shapes) {
    if (!primitive_wall(s).empty()) continue;
    // One mesh per group and material; its id from their names, made unique where two
    // become the same identifier.
    auto it = std::find_if(meshes.begin(), meshes.end(), [&](const MeshFile& m) {
      return m.group == s.group && m.material == s.material;
    });
    if (it == meshes.end()) {
      std::string id = fmt::format(
          "{}_{}",
          s.group >= 0 ? identifier(in.setup.groups[static_cast<std::size_t>(s.group)].name)
                       : "static",
          identifier(in.setup.materials[static_cast<std::size_t>(s.material)].name));
      if (std::any_of(meshes.begin(), meshes.end(), [&](const MeshFile& m) { return m.id == id; }))
        id += "_" + std::to_string(meshes.size());
      it = meshes.insert(meshes.end(), {id, s.group, s.material, {}});
    }
    SurfaceMesh mesh = tessellate(s.geometry, in.tessellation);
    if (s.group >= 0)
      if (const double angle = start_angle(in, s.group); angle != 0.0)
        mesh = turned(std::move(mesh), in.setup.groups[static_cast<std::size_t>(s.group)], angle);
    it->mesh.append(mesh);
  }
  return meshes;
}

// What the deck's sections are written from: the input, its atom types and meshes; and the
// deck, into whose differences a section puts what it cannot say as stirdem does.
struct DeckBuild {
  const LiggghtsDeckInput& in;
  AtomTypes atoms;
  std::vector<MeshFile> meshes;
  LiggghtsDeck& deck;

  int types() const { return static_cast<int>(atoms.typing.types.size()); }
  const AtomType& type(int i) const { return atoms.typing.types[static_cast<std::size_t>(i)]; }
  const Material& material(int m) const { return in.setup.materials[static_cast<std::size_t>(m)]; }
  // The atom type (1-based) of a surface of the material.
  int wall_type(int material) const { return atoms.wall_type_of_material.at(material) + 1; }
  const ContactModel& pair_model(int i, int j) const {
    return in.setup.contacts.get(type(i).material, type(j).material);
  }
  // The law's settings are one for all pairs in LIGGGHTS: those of the first particles' own.
  const ContactModel& first() const { return pair_model(0, 0); }
  bool hertz() const { return first().law == NormalLaw::hertz; }
  // The pair's effective mass: a wall has none (m* = m_i); two walls never meet.
  double effective_mass(int i, int j) const {
    const AtomType& a = type(i);
    const AtomType& b = type(j);
    if (a.wall && b.wall) return 1.0;
    if (a.wall) return b.mass_kg;
    if (b.wall) return a.mass_kg;
    return a.mass_kg * b.mass_kg / (a.mass_kg + b.mass_kg);
  }
  // The pair style's model and its options ("model hertz tangential history").
  std::string gran() const {
    std::string model =
        std::string("model ") + (hertz() ? "hertz" : "hooke/stiffness") + " tangential history";
    if (first().rolling != RollingModel::none)
      model += first().rolling == RollingModel::epsd ? " rolling_friction epsd"
                                                     : " rolling_friction cdt";
    return model;
  }
  // The models' settings: after the model on pair_style, after the walls on wall/gran.
  std::string settings() const {
    std::string s;
    if (first().limit_normal_force) s += " limitForce on";
    if (hertz() && first().tangential_damping == TangentialDamping::ratio &&
        first().tangential_damping_ratio == 0.0)
      s += " tangential_damping off";
    return s;
  }
  long long steps(double t_s) const {
    return static_cast<long long>(std::llround(t_s / in.settings.time_step_s));
  }
};

// A section of a deck's file: its text, from the build (and into the deck's differences).
using DeckSection = std::string (*)(DeckBuild&);

template <std::size_t N>
std::string composed(const std::array<DeckSection, N>& sections, DeckBuild& b) {
  std::string text;
  for (const DeckSection section : sections) text += section(b);
  return text;
}

// The particles' state, every column at full precision (the format is the whole line's in
// LIGGGHTS 3.8), for `dump` and `write_dump`: the columns, then the format.
constexpr const char* kColumns = "id type radius mass x y z vx vy vz omegax omegay omegaz";
std::string line_format() {
  std::string format = "sort id format \"%d %d";
  for (int k = 0; k < 11; ++k) format += " %.17g";
  return format + "\"";
}

// LIGGGHTS takes one law for all pairs: where the case's pairs differ, the deck says so.
void note_one_law(DeckBuild& b) {
  const ContactModel& first = b.first();
  bool mixed = false;
  for (int i = 0; i < b.types(); ++i)
    for (int j = 0; j < b.types(); ++j) {
      const ContactModel& m = b.pair_model(i, j);
      mixed = mixed || m.law != first.law || m.limit_normal_force != first.limit_normal_force ||
              m.rolling != first.rolling || m.tangential_damping != first.tangential_damping;
    }
  if (mixed)
    b.deck.differences.push_back(
        "pairs of materials differ in law, limit_normal_force, rolling model or tangential "
        "damping; LIGGGHTS takes one for all: the deck has those of the first particles' own "
        "pair");
}

// in.liggghts

std::string preamble(DeckBuild& b) {
  double smallest_r = INFINITY;
  for (const ParticleInit& p : b.in.particles) smallest_r = std::min(smallest_r, p.radius_m);
  const double skin =
      b.in.settings.neighbor_skin_m > 0.0 ? b.in.settings.neighbor_skin_m : 0.2 * smallest_r;
  const std::string continues =
      b.in.mill && b.in.mill->continued()
          ? fmt::format(
                "# It continues the state of {}: the particles as they were, the\n"
                "# stirrer's mesh turned to where it stood.\n",
                b.in.mill->continues)
          : std::string();
  return fmt::format(
      "# LIGGGHTS 3.8 input deck written by `stirdem export liggghts` from {}.\n{}"
      "# Run: liggghts -in in.liggghts (README.md says what differs from stirdem's run).\n"
      "# SI units. Atom types 1-{}: particles (a material's mass bin); {}-{}: surfaces.\n\n"
      "atom_style granular\natom_modify map array\nboundary f f f\nnewton off\n"
      "communicate single vel yes\nunits si\n{}\nread_data particles.data\n"
      "neighbor {:.10g} bin\nneigh_modify delay 0\n"
      "# The case's moduli as given (LIGGGHTS refuses E > 1e9 Pa without this).\n"
      "hard_particles yes\n\n",
      b.in.source, continues, b.atoms.particle_types, b.atoms.particle_types + 1, b.types(),
      b.in.mill
          ? "# Ranks side by side, never one above another: the bed lies at the bottom, and "
            "a cut\n# across gravity would leave the upper rank nearly idle.\nprocessors * * 1\n"
          : "",
      skin);
}

// Hertz's law: the moduli per type, the restitution per pair.
std::string hertz_properties(DeckBuild& b) {
  if (!b.hertz()) return {};
  std::string e = "fix youngs all property/global youngsModulus peratomtype",
              nu = "fix poisson all property/global poissonsRatio peratomtype";
  for (const AtomType& t : b.atoms.typing.types) {
    e += fmt::format(" {:.10g}", b.material(t.material).youngs_modulus_Pa);
    nu += fmt::format(" {:.10g}", b.material(t.material).poisson_ratio);
  }
  const ContactModel& first = b.first();
  if (first.tangential_damping == TangentialDamping::equal_normal ||
      (first.tangential_damping == TangentialDamping::ratio &&
       first.tangential_damping_ratio != 0.0))
    b.deck.differences.push_back(
        "LIGGGHTS's Hertz law damps the tangential spring as from_stiffness (or not at all): "
        "the case's tangential_damping is not in the deck");
  if (!first.mindlin)
    b.deck.differences.push_back(
        "LIGGGHTS's Hertz law has Mindlin's k_t = 8 G* a: the case's "
        "tangential_stiffness_ratio is not in the deck");
  return e + "\n" + nu + "\n" +
         type_matrix("restitution", "coefficientRestitution", b.types(),
                     [&](int i, int j) { return b.pair_model(i, j).restitution; });
}

// The linear law: the springs and dashpots per pair. hooke/stiffness without absolute_damping
// takes gamma / m*: the dashpot per unit mass.
std::string linear_properties(DeckBuild& b) {
  if (b.hertz()) return {};
  const int n = b.types();
  auto gamma_n = [&](int i, int j) {
    const ContactModel& m = b.pair_model(i, j);
    const double meff = b.effective_mass(i, j);
    return m.normal_damping_factor * std::sqrt(meff * m.normal_stiffness_N_m) / meff;
  };
  return type_matrix("kn", "kn", n,
                     [&](int i, int j) { return b.pair_model(i, j).normal_stiffness_N_m; }) +
         type_matrix("kt", "kt", n,
                     [&](int i, int j) { return b.pair_model(i, j).tangential_stiffness_N_m; }) +
         type_matrix("gamman", "gamman", n, gamma_n) +
         type_matrix("gammat", "gammat", n, [&](int i, int j) {
           const ContactModel& m = b.pair_model(i, j);
           switch (m.tangential_damping) {
             case TangentialDamping::equal_normal:
               return gamma_n(i, j);
             case TangentialDamping::ratio:
               return m.tangential_damping_ratio * gamma_n(i, j);
             case TangentialDamping::from_stiffness:
               break;
           }
           const double meff = b.effective_mass(i, j);
           return m.normal_damping_factor * std::sqrt(meff * m.tangential_stiffness_N_m) / meff;
         });
}

std::string friction_properties(DeckBuild& b) {
  return type_matrix("friction", "coefficientFriction", b.types(),
                     [&](int i, int j) { return b.pair_model(i, j).sliding_friction; });
}

// The rolling resistance, where the law has one (the model's option in DeckBuild::gran).
std::string rolling_properties(DeckBuild& b) {
  const RollingModel rolling = b.first().rolling;
  if (rolling == RollingModel::none) return {};
  std::string text = type_matrix("rolling", "coefficientRollingFriction", b.types(),
                                 [&](int i, int j) { return b.pair_model(i, j).rolling_friction; });
  if (rolling == RollingModel::epsd) {
    text += type_matrix("rolling_damping", "coefficientRollingViscousDamping", b.types(),
                        [&](int i, int j) { return b.pair_model(i, j).rolling_damping_ratio; });
    b.deck.differences.push_back(
        "LIGGGHTS's EPSD damps the rolling spring with 1.4 m_i R*^2 for the inertia, stirdem "
        "with the pair's reduced I + m c^2");
  }
  return text;
}

std::string pair_style(DeckBuild& b) {
  return fmt::format("\npair_style gran {}{}\npair_coeff * *\ntimestep {:.17g}\n\n", b.gran(),
                     b.settings(), b.in.settings.time_step_s);
}

std::string gravity(DeckBuild& b) {
  const Vec3 g = b.in.settings.gravity_m_s2;
  const double gn = norm(g);
  if (!(gn > 0.0)) return {};
  return fmt::format("fix gravity all gravity {:.17g} vector {:.17g} {:.17g} {:.17g}\n", gn,
                     g.x / gn, g.y / gn, g.z / gn);
}

// The surfaces LIGGGHTS has a primitive wall for.
std::string primitive_walls(DeckBuild& b) {
  std::string walls;
  for (std::size_t k = 0; k < b.in.setup.shapes.size(); ++k) {
    const Shape& s = b.in.setup.shapes[k];
    if (const std::string prim = primitive_wall(s); !prim.empty())
      walls +=
          fmt::format("fix wall{}_{} all wall/gran {} primitive type {} {}{}\n", k,
                      identifier(s.name), b.gran(), b.wall_type(s.material), prim, b.settings());
  }
  return walls;
}

// The others, from their STL files.
std::string mesh_walls(DeckBuild& b) {
  if (b.meshes.empty()) return {};
  std::string walls, mesh_ids;
  for (const MeshFile& m : b.meshes) {
    std::string ref;
    if (m.group >= 0) {
      const Vec3& o = b.in.setup.groups[static_cast<std::size_t>(m.group)].axis_point_m;
      ref = fmt::format(" reference_point {:.17g} {:.17g} {:.17g}", o.x, o.y, o.z);
    }
    walls += fmt::format(
        "fix mesh_{0} all mesh/surface/stress file {0}.stl type {1} curvature_tolerant yes{2}\n",
        m.id, b.wall_type(m.material), ref);
    mesh_ids += " mesh_" + m.id;
  }
  return walls + fmt::format("fix meshes all wall/gran {} mesh n_meshes {} meshes{}{}\n", b.gran(),
                             b.meshes.size(), mesh_ids, b.settings());
}

// The meshes of the groups that turn from the start (a mill's stirrer turns after settling).
std::string turning_meshes(DeckBuild& b) {
  std::string turning;
  for (const MeshFile& m : b.meshes) {
    if (m.group < 0) continue;
    const ShapeGroup& g = b.in.setup.groups[static_cast<std::size_t>(m.group)];
    if (g.is_moving() && !(b.in.mill && m.group == b.in.mill->stirrer_group))
      turning += turning_fix(m.id, g);
  }
  return turning;
}

std::string integration(DeckBuild&) {
  return "fix integrate all nve/sphere\n"
         "compute rotational_ke all erotate/sphere\n"
         "thermo_style custom step time atoms ke c_rotational_ke\n"
         "thermo_modify lost ignore norm no\n";
}

// A scene's run: for its duration, the trajectory every dump interval.
std::string scene_run(DeckBuild& b) {
  if (b.in.mill) return {};
  const long long total = b.steps(b.in.duration_s);
  std::string text = fmt::format("thermo {}\n\n", std::max(1LL, total / 20));
  if (b.in.dump_interval_s > 0.0)
    text +=
        fmt::format("dump trajectory all custom {} trajectory.txt {}\ndump_modify trajectory {}\n",
                    std::max(1LL, b.steps(b.in.dump_interval_s)), kColumns, line_format());
  return text + fmt::format("run {}\nwrite_dump all custom final.txt {} modify {}\n", total,
                            kColumns, line_format());
}

// A mill's settling, the stirrer at rest: checked every 0.01 s (at least a step); none where
// the deck continues a run's state.
std::string mill_settling(DeckBuild& b) {
  if (!b.in.mill || b.in.mill->continued()) return {};
  const LiggghtsMillStages& st = *b.in.mill;
  const long long check = std::max(1LL, b.steps(0.01));
  const long long checks = std::max(1LL, b.steps(st.settle_max_s) / check);
  return fmt::format(
      "thermo {0}\n\n"
      "# Settle: the stirrer at rest until the mean kinetic energy per particle is under\n"
      "# {1:.6g} J (checked every {0} steps), at most {2:.6g} s.\n"
      "variable kinetic_mean_J equal (ke+c_rotational_ke)/atoms\n"
      "variable settle_check loop {3}\nlabel settle\nrun {0}\n"
      "if \"${{kinetic_mean_J}} < {1:.10g}\" then \"jump SELF settled\"\n"
      "next settle_check\njump SELF settle\nlabel settled\n"
      "write_dump all custom settled.txt {4} modify {5}\n\n",
      check, st.settle_kinetic_J, st.settle_max_s, checks, kColumns, line_format());
}

// A mill's spin-up and sampling: the stirrer turning, its power into power.txt. Continuing a
// run's state, the thermo output also has the mean number of particles each particle touches
// (`compute contact/atom`, which lists the neighbours anew each time it is asked: so only every
// tenth of the sampling), and a spin-up of no steps is left out.
std::string mill_power(DeckBuild& b) {
  if (!b.in.mill) return {};
  const LiggghtsMillStages& st = *b.in.mill;
  const ShapeGroup& stirrer = b.in.setup.groups.at(static_cast<std::size_t>(st.stirrer_group));
  const long long interval = std::max(1LL, b.steps(st.power_interval_s));
  const long long spin_up = b.steps(st.spin_up_s);
  const long long sampling = st.sampling_steps > 0 ? st.sampling_steps : b.steps(st.sampling_s);
  const Vec3 axis = stirrer.axis * (stirrer.angular_speed_rad_s >= 0.0 ? 1.0 : -1.0);
  const double omega = std::abs(stirrer.angular_speed_rad_s);
  std::string text;
  std::string torque;  // the particles' torque on the stirrer about its axis of turning
  for (const MeshFile& m : b.meshes) {
    if (m.group != st.stirrer_group) continue;
    text += turning_fix(m.id, stirrer);
    const double a[3] = {axis.x, axis.y, axis.z};
    for (int k = 0; k < 3; ++k)
      if (a[k] != 0.0)
        torque +=
            fmt::format("{}f_mesh_{}[{}]*({:.17g})", torque.empty() ? "" : "+", m.id, 4 + k, a[k]);
  }
  if (torque.empty())
    throw InputError(b.in.source + ": the stirrer has no surface to write into the deck");
  // What the drive pays: minus the beads' torque on the stirrer times its speed.
  text += fmt::format("variable power_W equal -({})*{:.17g}\n", torque, omega);
  std::string columns = "step time atoms ke c_rotational_ke v_power_W";
  long long thermo = interval;
  if (st.continued()) {
    // (The thermo output heads the column with the compute's id, its first 8 characters.)
    text +=
        "# The mean number of particles each particle touches (a pair counted for both).\n"
        "compute touching all contact/atom\ncompute contacts all reduce ave c_touching\n";
    columns += " c_contacts";
    thermo = std::max(interval, sampling / 10);
  }
  text += fmt::format("thermo_style custom {}\nthermo_modify lost ignore norm no\nthermo {}\n\n",
                      columns, thermo);
  const std::string window = st.sampling_steps > 0 ? fmt::format("{} steps", sampling)
                                                   : fmt::format("{:.6g} s", st.sampling_s);
  if (spin_up > 0)
    text += fmt::format(
        "# Spin-up, {:.6g} s; then the sampling, {}: the power averaged over every step of\n"
        "# each {:.6g} s into power.txt.\n"
        "fix spin_up_power all ave/time 1 {} {} v_power_W file spin_up_power.txt\n"
        "run {}\nunfix spin_up_power\n",
        st.spin_up_s, window, st.power_interval_s, interval, interval, spin_up);
  else
    text += fmt::format(
        "# No spin-up; the sampling, {}: the power averaged over every step of each {:.6g} s\n"
        "# into power.txt.\n",
        window, st.power_interval_s);
  text += fmt::format(
      "fix power all ave/time 1 {} {} v_power_W file power.txt\n"
      "run {}\nwrite_dump all custom final.txt {} modify {}\n",
      interval, interval, sampling, kColumns, line_format());
  return text;
}

// particles.data

std::string data_header(DeckBuild& b) {
  const ViewBox& box = b.in.box;
  return fmt::format(
      // (The title line says no more: LIGGGHTS reads it into 256 characters and takes what is
      // left over, a long case name with its --set values, for the next header line.)
      "LIGGGHTS data file written by stirdem export liggghts (in.liggghts names the case)\n\n"
      "{} atoms\n{} atom types\n\n"
      "{:.17g} {:.17g} xlo xhi\n{:.17g} {:.17g} ylo yhi\n{:.17g} {:.17g} zlo zhi\n\n",
      b.in.particles.size(), b.types(), box.lo_m.x, box.hi_m.x, box.lo_m.y, box.hi_m.y, box.lo_m.z,
      box.hi_m.z);
}

std::string data_atoms(DeckBuild& b) {
  std::string text = "Atoms\n\n";
  for (std::size_t i = 0; i < b.in.particles.size(); ++i) {
    const ParticleInit& p = b.in.particles[i];
    text += fmt::format("{} {} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g}\n", i + 1,
                        b.atoms.typing.particle_type[i] + 1, 2.0 * p.radius_m,
                        b.material(p.material).density_kg_m3, p.position_m.x, p.position_m.y,
                        p.position_m.z);
  }
  return text;
}

std::string data_velocities(DeckBuild& b) {
  std::string text = "\nVelocities\n\n";
  for (std::size_t i = 0; i < b.in.particles.size(); ++i) {
    const ParticleInit& p = b.in.particles[i];
    text +=
        fmt::format("{} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g}\n", i + 1, p.velocity_m_s.x,
                    p.velocity_m_s.y, p.velocity_m_s.z, p.angular_velocity_rad_s.x,
                    p.angular_velocity_rad_s.y, p.angular_velocity_rad_s.z);
  }
  return text;
}

// The deck's files section by section, in order: a feature of the deck is a function and a row.
constexpr auto kInputScript = std::to_array<DeckSection>({
    preamble,
    hertz_properties,
    linear_properties,
    friction_properties,
    rolling_properties,
    pair_style,
    gravity,
    primitive_walls,
    mesh_walls,
    turning_meshes,
    integration,
    scene_run,
    mill_settling,
    mill_power,
});
constexpr auto kDataFile = std::to_array<DeckSection>({data_header, data_atoms, data_velocities});

}  // namespace

LiggghtsDeck liggghts_deck(const LiggghtsDeckInput& in) {
  if (in.particles.empty()) throw InputError(in.source + ": a LIGGGHTS deck needs particles");
  LiggghtsDeck deck;
  DeckBuild b{in, atom_types(in), mesh_files(in), deck};
  deck.damping_binning_error = b.atoms.typing.largest_error;
  deck.atom_types = b.types();
  note_one_law(b);
  const std::string script = composed(kInputScript, b);
  const std::string data = composed(kDataFile, b);
  for (const MeshFile& m : b.meshes) deck.files.emplace_back(m.id + ".stl", ascii_stl(m.mesh));
  deck.files.emplace_back("in.liggghts", script);
  deck.files.emplace_back("particles.data", data);
  return deck;
}

}  // namespace stirdem
