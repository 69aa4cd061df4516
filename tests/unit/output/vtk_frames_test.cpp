// SPDX-License-Identifier: MIT
// The ParaView frames: what a .vtu holds is the simulation's state, bit for bit (read back from
// its appended binary block the way VTK's reader does), frames.pvd names every frame at its
// time, the contact force is the force less the body forces (dry and wet), and the beads'
// losses add up to the contacts' dissipation in the ledger.

#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>

#include <fmt/format.h>

#include "stirdem/analyze/bead_losses.hpp"
#include "stirdem/output/vtk_frames.hpp"
#include "support/cli.hpp"
#include "support/scenes.hpp"

namespace stirdem {
namespace {

namespace fs = std::filesystem;

// The arrays of a VTK XML file with raw appended data (UInt64 headers), by name.
struct VtkFile {
  std::map<std::string, std::string> bytes;  // an array's bytes
  std::string header;                        // the XML before the appended block
};

VtkFile read_vtk(const fs::path& path) {
  const std::string text = test::read_text(path);
  const std::size_t at = text.find("<AppendedData encoding=\"raw\">");
  EXPECT_NE(at, std::string::npos);
  const std::size_t start = text.find('_', at) + 1;
  VtkFile f;
  f.header = text.substr(0, at);
  const std::regex array("<DataArray type=\"(\\w+)\" Name=\"([^\"]+)\"[^>]*offset=\"(\\d+)\"");
  for (auto it = std::sregex_iterator(f.header.begin(), f.header.end(), array);
       it != std::sregex_iterator(); ++it) {
    const std::size_t offset = std::stoull((*it)[3]);
    std::uint64_t count = 0;
    std::memcpy(&count, text.data() + start + offset, sizeof count);
    f.bytes[(*it)[2]] = text.substr(start + offset + sizeof count, count);
  }
  return f;
}

template <class T>
std::vector<T> as(const std::string& bytes) {
  std::vector<T> v(bytes.size() / sizeof(T));
  if (!v.empty()) std::memcpy(v.data(), bytes.data(), bytes.size());
  return v;
}

TEST(VtkFrames, HoldTheStateBitForBitAndTheCollectionTheirTimes) {
  ContactSpec spec;
  spec.restitution = 0.5;
  spec.sliding_friction = 0.3;
  spec.normal_stiffness_N_m = 1e5;
  Simulation sim = test::stirred_box(300, spec, 1);
  sim.initialize();
  const fs::path dir = test::scratch_dir("frames");
  Tessellation t;
  t.box = {{0, 0, 0}, {0.045, 0.045, 0.045}};
  FrameSeries frames(dir, sim.setup(), t);
  FrameSpecies species{{"small", "large"}, {}};
  for (std::uint32_t id = 0; id < 300; ++id) species.of_id.push_back(static_cast<int>(id % 2));
  std::vector<double> times;
  for (int k = 0; k < 2; ++k) {
    for (int s = 0; s < 200; ++s) sim.step();
    std::vector<double> marker(sim.particles().size());
    for (std::size_t i = 0; i < marker.size(); ++i) marker[i] = 0.5 * static_cast<double>(i);
    frames.write(sim, species, {{"marker", 1, marker}});
    times.push_back(sim.time_s());
  }
  const ParticleStore& p = sim.particles();
  const VtkFile f = read_vtk(dir / "frames" / "beads_000001.vtu");
  EXPECT_NE(f.header.find("NumberOfPoints=\"300\" NumberOfCells=\"300\""), std::string::npos);
  EXPECT_NE(f.header.find(fmt::format(">{}</DataArray>", times[1])), std::string::npos)
      << "TimeValue";
  // "small\0large\0" as the characters' codes.
  EXPECT_NE(f.header.find("115 109 97 108 108 0 108 97 114 103 101 0"), std::string::npos);
  const auto points = as<Vec3>(f.bytes.at("Points"));
  const auto velocity = as<Vec3>(f.bytes.at("velocity_m_s"));
  const auto ids = as<std::uint32_t>(f.bytes.at("id"));
  const auto kind = as<std::int32_t>(f.bytes.at("species"));
  const auto force = as<Vec3>(f.bytes.at("contact_force_N"));
  const auto marker = as<double>(f.bytes.at("marker"));
  const auto types = as<std::uint8_t>(f.bytes.at("types"));
  ASSERT_EQ(points.size(), p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_EQ(points[i], p.position_m[i]);
    EXPECT_EQ(velocity[i], p.velocity_m_s[i]);
    EXPECT_EQ(ids[i], p.id[i]);
    EXPECT_EQ(kind[i], static_cast<int>(p.id[i] % 2));
    EXPECT_EQ(force[i], p.force_N[i] - p.mass_kg[i] * sim.settings().gravity_m_s2);
    EXPECT_EQ(marker[i], 0.5 * static_cast<double>(i));
    EXPECT_EQ(types[i], 1);  // VTK_VERTEX
  }
  // The surfaces at the paddle's angle: the blade's vertices on the blade as the contacts see it.
  const VtkFile s = read_vtk(dir / "frames" / "surfaces_000001.vtp");
  const auto corners = as<Vec3>(s.bytes.at("Points"));
  const auto surface = as<std::int32_t>(s.bytes.at("surface"));
  const auto connectivity = as<std::int64_t>(s.bytes.at("connectivity"));
  ASSERT_EQ(connectivity.size(), 3 * surface.size());
  const std::size_t blade = sim.setup().shapes.size() - 1;
  PlacedShape placed(sim.setup().shapes[blade], &sim.setup().groups[0]);
  placed.set_angle(sim.group_angles_rad()[0]);
  int on_blade = 0;
  for (std::size_t c = 0; c < surface.size(); ++c)
    if (surface[c] == static_cast<int>(blade)) {
      for (std::size_t k = 0; k < 3; ++k, ++on_blade) {
        const Vec3& x = corners[static_cast<std::size_t>(connectivity[3 * c + k])];
        EXPECT_NEAR(placed.query(x).distance_m, 0.0, 1e-15);
      }
    }
  EXPECT_GT(on_blade, 100);
  const std::string pvd = test::read_text(dir / "frames.pvd");
  for (int k = 0; k < 2; ++k) {
    EXPECT_NE(pvd.find(fmt::format("timestep=\"{}\" part=\"0\" name=\"beads\" "
                                   "file=\"frames/beads_{:06d}.vtu\"",
                                   times[k], k)),
              std::string::npos)
        << pvd;
    EXPECT_NE(pvd.find(fmt::format("timestep=\"{}\" part=\"1\" name=\"surfaces\" "
                                   "file=\"frames/surfaces_{:06d}.vtp\"",
                                   times[k], k)),
              std::string::npos);
  }
}

TEST(VtkFrames, BeadLossesAddUpToTheContactsDissipation) {
  ContactSpec spec;
  spec.restitution = 0.3;
  spec.sliding_friction = 0.4;
  spec.normal_stiffness_N_m = 1e5;
  Simulation sim = test::stirred_box(600, spec, 1);
  sim.record_contact_increments(true, 7);
  sim.initialize();
  const double start_J = sim.ledger().dissipated_J();
  BeadLosses losses(sim.time_s());
  double sum_J = 0.0, last_s = sim.time_s();
  for (int k = 0; k < 1200; ++k) {
    sim.step();
    losses.on_step(sim);
    if (k % 400 == 399) {
      for (double w : losses.take_power_W(sim)) {
        EXPECT_GE(w, 0.0);
        sum_J += w * (sim.time_s() - last_s);
      }
      last_s = sim.time_s();
    }
  }
  // The open contacts' energy not placed yet, handed out at the end.
  sim.close_open_contacts();
  for (const ContactIncrement& inc : sim.step_increments()) sum_J += inc.energy_J.losses();
  const double ledger_J = sim.ledger().dissipated_J() - start_J;
  ASSERT_GT(ledger_J, 0.0);
  EXPECT_NEAR(sum_J / ledger_J, 1.0, 1e-9);
}

// One bead in a fluid, falling from rest toward a floor, then resting on it: no contact force in
// the fall (the body force is the whole force while the drag grows), the apparent weight at rest.
TEST(VtkFrames, ContactForceIsTheForceLessTheBodyForces) {
  for (const bool wet : {false, true}) {
    const Material bead = test::material("bead", 6000, 1e8, 0.3);
    ContactSpec spec;
    spec.restitution = 0.2;
    spec.normal_stiffness_N_m = 1e4;
    SimulationSettings settings = test::settings(1e-5, {0, 0, -9.81}, 2e-4);
    if (wet) {
      settings.slurry.present = true;
      settings.slurry.density_kg_m3 = 1400;
      settings.slurry.viscosity_Pa_s = 0.05;
      settings.slurry.drag = DragLaw::stokes;
    }
    Simulation sim(test::setup_with({bead, test::rigid_wall()}, spec, {},
                                    {test::plane_shape({0, 0, 0}, {0, 0, 1}, 1)}),
                   settings);
    const double r = 0.002;
    sim.add_particle({{0, 0, 0.004}, {}, {}, r, 0});
    sim.initialize();
    for (int k = 0; k < 150; ++k) {
      sim.step();
      ASSERT_EQ(sim.active_contacts(), 0u);
      const Vec3 contact = sim.particles().force_N[0] - sim.body_force_N(0);
      EXPECT_LT(norm(contact), 1e-15 * norm(sim.particles().force_N[0]) + 1e-18) << k;
    }
    for (int k = 0; k < 200000 && !(sim.active_contacts() > 0 && k > 100000); ++k) sim.step();
    const double m = sim.particles().mass_kg[0];
    const double apparent_kg = wet ? m - 1400 * 4.0 / 3.0 * pi * r * r * r : m;
    const Vec3 contact = sim.particles().force_N[0] - sim.body_force_N(0);
    EXPECT_NEAR(contact.z / (apparent_kg * 9.81), 1.0, 1e-6) << (wet ? "wet" : "dry");
  }
}

}  // namespace
}  // namespace stirdem
