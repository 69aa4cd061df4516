// SPDX-License-Identifier: MIT
// The LIGGGHTS deck: the atom types, the per-pair contact coefficients and the walls it writes
// for a case, read back from the deck's own text.

#include "stirdem/output/liggghts_deck.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <sstream>

#include <fmt/format.h>

#include "stirdem/core/constants.hpp"
#include "support/scenes.hpp"

namespace stirdem {
namespace {

const std::string& file(const LiggghtsDeck& d, const std::string& name) {
  for (const auto& [n, text] : d.files)
    if (n == name) return text;
  throw std::runtime_error("no file " + name);
}

bool has_file(const LiggghtsDeck& d, const std::string& name) {
  for (const auto& f : d.files)
    if (f.first == name) return true;
  return false;
}

// The n x n matrix of `fix ... property/global PROPERTY peratomtypepair n`, row by row.
std::vector<std::vector<double>> type_matrix(const std::string& deck, const std::string& property) {
  const std::string head = "property/global " + property + " peratomtypepair ";
  const std::size_t at = deck.find(head);
  if (at == std::string::npos) throw std::runtime_error("no matrix " + property);
  std::istringstream in(deck.substr(at + head.size()));
  int n = 0;
  in >> n;
  std::vector<std::vector<double>> m(static_cast<std::size_t>(n));
  for (auto& row : m)
    while (static_cast<int>(row.size()) < n) {
      std::string word;
      in >> word;
      if (word != "&") row.push_back(std::stod(word));
    }
  return m;
}

struct DataParticle {
  int type = 0;
  double diameter_m = 0.0, density = 0.0;
  Vec3 x;
};

// The Atoms section of particles.data, by id.
std::map<int, DataParticle> data_atoms(const std::string& data) {
  std::map<int, DataParticle> out;
  std::istringstream in(data.substr(data.find("Atoms\n\n") + 7));
  std::string line;
  while (std::getline(in, line) && !line.empty()) {
    std::istringstream l(line);
    int id = 0;
    DataParticle p;
    l >> id >> p.type >> p.diameter_m >> p.density >> p.x.x >> p.x.y >> p.x.z;
    out[id] = p;
  }
  return out;
}

LiggghtsDeckInput gas_in_a_box(const ContactSpec& spec, int size_bins) {
  LiggghtsDeckInput in;
  in.source = "box.toml";
  in.setup = test::setup_with(
      {test::material("glass", 2500, 6e10, 0.25), test::material("steel_beads", 7800, 2e11, 0.3),
       test::material("wall", 7800, 2e11, 0.3)},
      spec, {}, test::box_walls(0.05, 2));
  in.particles = test::random_gas(60, 1e-3, 2e-3, {0, 0, 0}, {0.05, 0.05, 0.05}, 0.5, 7, 0);
  for (ParticleInit p :
       test::random_gas(200, 1.5e-3, 1.5e-3, {0, 0, 0}, {0.05, 0.05, 0.05}, 0.5, 8, 1)) {
    bool free = true;
    for (const ParticleInit& o : in.particles)
      free = free && norm(o.position_m - p.position_m) > o.radius_m + p.radius_m;
    if (free && in.particles.size() < 80) in.particles.push_back(p);
  }
  in.settings = test::settings(1e-5, {0, 0, -9.81});
  in.box = {{0, 0, 0}, {0.05, 0.05, 0.05}};
  in.tessellation.box = in.box;
  in.size_bins = size_bins;
  in.duration_s = 1e-3;
  return in;
}

double own_wall_gamma(const ParticleInit& p, const SceneSetup& s, int wall) {
  const ContactModel& m = s.contacts.get(p.material, wall);
  const double mass = s.materials[static_cast<std::size_t>(p.material)].density_kg_m3 * 4.0 / 3.0 *
                      pi * std::pow(p.radius_m, 3);
  return m.normal_damping_factor * std::sqrt(mass * m.normal_stiffness_N_m);
}

TEST(LiggghtsDeck, TheLinearDashpotOfEveryParticleIsItsOwnWithinTheBinsError) {
  ContactSpec spec;
  spec.normal_stiffness_N_m = 1e5;
  spec.restitution = 0.3;
  double coarse_error = 0.0;
  for (int bins : {4, 32}) {
    const LiggghtsDeckInput in = gas_in_a_box(spec, bins);
    const LiggghtsDeck deck = liggghts_deck(in);
    const std::string& text = file(deck, "in.liggghts");
    const auto gamman = type_matrix(text, "gamman");
    const auto gammat = type_matrix(text, "gammat");
    const auto kn = type_matrix(text, "kn");
    const auto atoms = data_atoms(file(deck, "particles.data"));
    ASSERT_EQ(atoms.size(), in.particles.size());
    const int n = deck.atom_types;
    ASSERT_EQ(static_cast<int>(gamman.size()), n);
    // The glass's bins, the steel beads' one size, the wall's material.
    EXPECT_LE(n, bins + 2);
    EXPECT_GE(n, 4);
    const int wall_type = n - 1;  // 0-based: the last
    double largest = 0.0;
    for (std::size_t i = 0; i < in.particles.size(); ++i) {
      const ParticleInit& p = in.particles[i];
      const DataParticle& a = atoms.at(static_cast<int>(i) + 1);
      // Positions and sizes exactly as given (17 digits).
      EXPECT_EQ(a.x.x, p.position_m.x);
      EXPECT_EQ(a.x.z, p.position_m.z);
      EXPECT_EQ(a.diameter_m, 2.0 * p.radius_m);
      const auto t = static_cast<std::size_t>(a.type - 1);
      EXPECT_EQ(kn[t][static_cast<std::size_t>(wall_type)], 1e5);
      // LIGGGHTS multiplies gamman by the pair's m*, the particle's own mass on a wall.
      const double mass = a.density * 4.0 / 3.0 * pi * std::pow(0.5 * a.diameter_m, 3);
      const double own = own_wall_gamma(p, in.setup, 2);
      const double given = gamman[t][static_cast<std::size_t>(wall_type)] * mass;
      largest = std::max(largest, std::abs(given / own - 1.0));
      EXPECT_EQ(gammat[t][static_cast<std::size_t>(wall_type)],
                gamman[t][static_cast<std::size_t>(wall_type)]);  // equal_normal
      // Symmetric.
      EXPECT_EQ(gamman[t][static_cast<std::size_t>(wall_type)],
                gamman[static_cast<std::size_t>(wall_type)][t]);
    }
    // The dashpot goes as sqrt(m): a particle's own mass in the bin's coefficient gives it
    // sqrt(m_bin / m) of its own. The deck says the largest of these errors.
    EXPECT_NEAR(largest, deck.damping_binning_error, 0.02 * deck.damping_binning_error + 1e-15);
    // Bins in sqrt(m) from r = 1 to 2 mm: sqrt(m) spans 2^1.5, the error at most half a bin.
    EXPECT_LT(deck.damping_binning_error, 0.5 * (std::pow(2.0, 1.5) - 1.0) / bins);
    if (bins == 4) coarse_error = deck.damping_binning_error;
    if (bins == 32) {
      EXPECT_LT(deck.damping_binning_error, 0.2 * coarse_error);
    }
  }
}

TEST(LiggghtsDeck, TheDataFilesTitleIsOneShortLineWhateverTheCasesName) {
  // LIGGGHTS reads the title into 256 characters and the rest as the next header line.
  ContactSpec spec;
  LiggghtsDeckInput in = gas_in_a_box(spec, 4);
  in.source = "case.toml" + std::string(300, 'x') + " --set run.seed=2";
  const LiggghtsDeck deck = liggghts_deck(in);
  const std::string& data = file(deck, "particles.data");
  EXPECT_LT(data.find('\n'), 120u);
  EXPECT_EQ(data.find("seed"), std::string::npos);
}

TEST(LiggghtsDeck, AxisPlanesArePrimitiveWallsATiltedOneAMesh) {
  ContactSpec spec;
  LiggghtsDeckInput in = gas_in_a_box(spec, 4);
  in.setup.shapes.push_back(test::plane_shape({0, 0, 0.04}, {0, 1, -1}, 2));
  const LiggghtsDeck deck = liggghts_deck(in);
  const std::string& text = file(deck, "in.liggghts");
  // (0.05 in 17 digits is 0.050000000000000003.)
  for (const char* wall : {"zplane 0\n", "zplane 0.05", "xplane 0\n", "xplane 0.05", "yplane 0.05"})
    EXPECT_NE(text.find(wall), std::string::npos) << wall;
  ASSERT_TRUE(has_file(deck, "static_wall.stl"));
  EXPECT_NE(text.find("mesh/surface/stress file static_wall.stl"), std::string::npos);
  EXPECT_NE(text.find("mesh n_meshes 1 meshes mesh_static_wall"), std::string::npos);
  EXPECT_EQ(file(deck, "static_wall.stl").rfind("solid", 0), 0u);  // ASCII, as LIGGGHTS reads
}

TEST(LiggghtsDeck, AScenesTurningGroupTurnsFromTheStartUnderIdentifiers) {
  // A paddle turning clockwise about +z (so counterclockwise about -z), its material's name not
  // an identifier; two planes of the same name.
  ContactSpec spec;
  LiggghtsDeckInput in = gas_in_a_box(spec, 4);
  in.setup.materials[2].name = "mild steel-2";
  in.setup.groups.push_back({"paddle-1", {0.025, 0.025, 0}, {0, 0, 1}, -10.0});
  in.setup.shapes.push_back(
      Shape{"blade", Capsule{{0.01, 0.025, 0.01}, {0.04, 0.025, 0.01}, 0.003}, 2, 0});
  const LiggghtsDeck deck = liggghts_deck(in);
  const std::string& text = file(deck, "in.liggghts");
  EXPECT_TRUE(has_file(deck, "paddle_1_mild_steel_2.stl"));
  EXPECT_NE(text.find("fix turn_paddle_1_mild_steel_2 all move/mesh mesh "
                      "mesh_paddle_1_mild_steel_2 rotate origin 0.025000000000000001 "
                      "0.025000000000000001 0 axis 0 0 -1 period 0.62831853071795862\n"),
            std::string::npos)
      << text;
  // Every shape's wall fix has an id of its own (box_walls names all six "plane").
  for (int k = 0; k < 6; ++k)
    EXPECT_NE(text.find(fmt::format("fix wall{}_plane all wall/gran", k)), std::string::npos);
}

TEST(LiggghtsDeck, HertzHasATypePerMaterialAndThePairsRestitution) {
  ContactSpec spec;
  spec.law = NormalLaw::hertz;
  spec.restitution = 0.7;
  LiggghtsDeckInput in = gas_in_a_box(spec, 8);
  ContactSpec wall_spec = spec;
  wall_spec.restitution = 0.4;
  in.setup.contacts = build_contact_table(in.setup.materials, spec, {{0, 2, wall_spec}});
  const LiggghtsDeck deck = liggghts_deck(in);
  EXPECT_EQ(deck.atom_types, 3);  // Hertz damps by m* itself: no bins
  EXPECT_EQ(deck.damping_binning_error, 0.0);
  const std::string& text = file(deck, "in.liggghts");
  const auto e = type_matrix(text, "coefficientRestitution");
  EXPECT_EQ(e[0][2], 0.4);
  EXPECT_EQ(e[2][0], 0.4);
  EXPECT_EQ(e[1][2], 0.7);
  EXPECT_EQ(e[0][1], 0.7);
  EXPECT_NE(text.find("youngsModulus peratomtype 6e+10 2e+11 2e+11\n"), std::string::npos);
  EXPECT_NE(text.find("pair_style gran model hertz tangential history\n"), std::string::npos);
}

TEST(LiggghtsDeck, NoTangentialDashpotAndTheClampedNormalForceAreTheModelsSettings) {
  ContactSpec spec;
  spec.tangential_damping = TangentialDamping::ratio;
  spec.tangential_damping_ratio = 0.0;
  spec.limit_normal_force = true;
  const LiggghtsDeck deck = liggghts_deck(gas_in_a_box(spec, 4));
  const std::string& text = file(deck, "in.liggghts");
  for (const auto& row : type_matrix(text, "gammat"))
    for (double g : row) EXPECT_EQ(g, 0.0);
  EXPECT_NE(text.find("pair_style gran model hooke/stiffness tangential history limitForce on\n"),
            std::string::npos);
  // On a wall, the settings follow the wall.
  EXPECT_NE(text.find(" zplane 0 limitForce on\n"), std::string::npos);
}

// A mill of the box: a paddle turning at 10 rad/s about the vertical through the box's middle,
// its power sampled; the particles spinning.
LiggghtsDeckInput paddle_mill(const ContactSpec& spec) {
  LiggghtsDeckInput in = gas_in_a_box(spec, 4);
  in.setup.groups.push_back({"paddle", {0.025, 0.025, 0}, {0, 0, 1}, 10.0});
  in.setup.shapes.push_back(
      Shape{"blade", Capsule{{0.01, 0.025, 0.01}, {0.04, 0.025, 0.01}, 0.003}, 2, 0});
  for (std::size_t i = 0; i < in.particles.size(); ++i)
    in.particles[i].angular_velocity_rad_s = {0.5 * static_cast<double>(i), -3.25, 1.0 / 3.0};
  in.mill = LiggghtsMillStages{.stirrer_group = 0,
                               .settle_kinetic_J = 1e-9,
                               .settle_max_s = 0.1,
                               .spin_up_s = 0.002,
                               .sampling_s = 0.01,
                               .power_interval_s = 1e-3,
                               .continues = {},
                               .sampling_steps = 0};
  return in;
}

// The vertices of an ASCII STL, in the order written.
std::vector<Vec3> stl_vertices(const std::string& stl) {
  std::vector<Vec3> out;
  std::istringstream in(stl);
  for (std::string word; in >> word;)
    if (word == "vertex") {
      Vec3 v;
      in >> v.x >> v.y >> v.z;
      out.push_back(v);
    }
  return out;
}

TEST(LiggghtsDeck, AContinuedStateHasItsVelocitiesAndItsStirrerTurnedToItsAngle) {
  ContactSpec spec;
  const LiggghtsDeckInput fresh = paddle_mill(spec);
  LiggghtsDeckInput in = fresh;
  const double angle = 2.0 * pi * 3 + 0.7;  // three turns and 0.7 rad
  in.group_angles_rad = {angle};
  in.mill->continues = "run/checkpoint.bin";
  in.mill->spin_up_s = 0.0;
  in.mill->sampling_steps = 1234;
  const LiggghtsDeck deck = liggghts_deck(in);

  // Every particle's velocity and spin, 17 digits: the same numbers.
  const std::string& data = file(deck, "particles.data");
  std::istringstream vel(data.substr(data.find("\nVelocities\n\n") + 13));
  std::size_t rows = 0;
  for (std::string line; std::getline(vel, line) && !line.empty(); ++rows) {
    std::istringstream l(line);
    int id = 0;
    Vec3 v, w;
    l >> id >> v.x >> v.y >> v.z >> w.x >> w.y >> w.z;
    ASSERT_GE(id, 1);
    const ParticleInit& p = in.particles.at(static_cast<std::size_t>(id - 1));
    EXPECT_EQ(v, p.velocity_m_s) << id;
    EXPECT_EQ(w, p.angular_velocity_rad_s) << id;
  }
  EXPECT_EQ(rows, in.particles.size());
  EXPECT_NE(in.particles[3].velocity_m_s, Vec3{});

  // The paddle's STL turned through the angle about its axis: each vertex the fresh deck's,
  // rotated (to the STL's float precision).
  const std::vector<Vec3> at_zero = stl_vertices(file(liggghts_deck(fresh), "paddle_wall.stl"));
  const std::vector<Vec3> turned_so = stl_vertices(file(deck, "paddle_wall.stl"));
  ASSERT_EQ(turned_so.size(), at_zero.size());
  ASSERT_GT(at_zero.size(), 10u);
  const Vec3 o{0.025, 0.025, 0};
  double moved = 0.0;
  for (std::size_t k = 0; k < at_zero.size(); ++k) {
    const Vec3 d = at_zero[k] - o;
    const Vec3 want = o + Vec3{d.x * std::cos(angle) - d.y * std::sin(angle),
                               d.x * std::sin(angle) + d.y * std::cos(angle), d.z};
    EXPECT_NEAR(norm(turned_so[k] - want), 0.0, 1e-7) << k;
    moved = std::max(moved, norm(turned_so[k] - at_zero[k]));
  }
  EXPECT_GT(moved, 0.01);  // the blade's tip, 18 mm out, moved by 2 sin(0.35) of that

  // The stages: no settling, no spin-up (0 s), the sampling in exactly the steps asked, the
  // contacts per particle in the thermo output.
  const std::string& text = file(deck, "in.liggghts");
  EXPECT_EQ(text.find("label settle"), std::string::npos);
  EXPECT_EQ(text.find("settled.txt"), std::string::npos);
  EXPECT_EQ(text.find("spin_up_power"), std::string::npos);
  EXPECT_NE(text.find("fix power all ave/time 1 100 100 v_power_W file power.txt\nrun 1234\n"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("compute touching all contact/atom\n"), std::string::npos);
  EXPECT_NE(text.find("thermo_style custom step time atoms ke c_rotational_ke v_power_W "
                      "c_contacts\n"),
            std::string::npos);
  EXPECT_NE(text.find("continues the state of run/checkpoint.bin"), std::string::npos);
  EXPECT_NE(text.find("rotate origin 0.025000000000000001 0.025000000000000001 0 axis 0 0 1"),
            std::string::npos);
  // A fresh deck settles and spins up, the stirrer at zero.
  const std::string own = file(liggghts_deck(fresh), "in.liggghts");
  EXPECT_NE(own.find("label settle"), std::string::npos);
  EXPECT_NE(own.find("run 200\nunfix spin_up_power\n"), std::string::npos) << own;
  EXPECT_EQ(own.find("contact/atom"), std::string::npos);
}

}  // namespace
}  // namespace stirdem
