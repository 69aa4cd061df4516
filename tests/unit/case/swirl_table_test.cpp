// SPDX-License-Identifier: MIT
// A slurry's swirl table (flow = "table"): bilinear between its nodes, held beyond them; a
// table of a solid body's swirl is that flow, velocity, rotation and centripetal push; a
// malformed table file is refused in one line naming the file and line.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "stirdem/case/slurry_options.hpp"
#include "stirdem/core/error.hpp"
#include "stirdem/dynamics/slurry_body.hpp"
#include "support/cli.hpp"
#include "support/scenes.hpp"

namespace stirdem {
namespace {

namespace fs = std::filesystem;

// A table of u(r, z) on the nodes rs x zs.
SwirlTable table_of(const std::vector<double>& rs, const std::vector<double>& zs,
                    double (*u)(double, double)) {
  std::vector<double> values;
  for (double r : rs)
    for (double z : zs) values.push_back(u(r, z));
  return SwirlTable(rs, zs, values);
}

TEST(SwirlTable, BilinearBetweenNodesHeldBeyond) {
  // A bilinear field is reproduced exactly, on an uneven grid; its r-slope is the cell's.
  auto field = [](double r, double z) { return 0.3 + 2.0 * r - 1.5 * z + 40.0 * r * z; };
  const SwirlTable t = table_of({0.0, 0.01, 0.035, 0.06}, {0.0, 0.02, 0.05}, field);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> r(0.0, 0.06), z(0.0, 0.05);
  for (int k = 0; k < 100; ++k) {
    const double a = r(rng), b = z(rng);
    EXPECT_NEAR(t.at(a, b).u_m_s, field(a, b), 1e-14);
    EXPECT_NEAR(t.at(a, b).du_dr_1_s, 2.0 + 40.0 * b, 1e-12);
  }
  // Beyond the outermost nodes: their values, no slope.
  EXPECT_NEAR(t.at(0.08, 0.07).u_m_s, field(0.06, 0.05), 1e-15);
  EXPECT_EQ(t.at(0.08, 0.01).du_dr_1_s, 0.0);
  EXPECT_NEAR(t.at(0.03, -0.01).u_m_s, field(0.03, 0.0), 1e-15);
}

TEST(SwirlTable, ASolidBodysSwirlIsThatFlow) {
  // u = f Omega r on the nodes: the table's flow is the solid body's at f, at any speed of its
  // group (the table is at the reference speed, scaled with the group's).
  SlurrySettings solid, table;
  solid.present = table.present = true;
  solid.density_kg_m3 = table.density_kg_m3 = 1460;
  solid.rotational_drag = table.rotational_drag = true;
  solid.viscosity_Pa_s = table.viscosity_Pa_s = 5e-3;
  const double omega0 = 42.3, f = 0.45;
  const Vec3 axis_point{0.01, -0.02, 0.0}, axis = normalized(Vec3{0.0, 0.3, 1.0});
  solid.flow = test::flow_about(FluidFlow::Kind::solid_body, f, axis_point, axis);
  table.flow = test::flow_about(FluidFlow::Kind::table, 1.0, axis_point, axis);
  static double fo = 0.0;  // (the field's factor f Omega0, for the plain function)
  fo = f * omega0;
  table.flow.swirl = std::make_shared<const SwirlTable>(
      table_of({0.0, 0.02, 0.05, 0.2}, {-0.1, 0.0, 0.3}, [](double r, double) { return fo * r; }));
  table.flow.reference_speed_rad_s = omega0;
  for (double speed : {omega0, -0.5 * omega0}) {
    SlurryBody a{.settings = &solid, .gravity_m_s2 = {0, 0, -9.81}, .flow_speed_rad_s = f * speed};
    SlurryBody b{.settings = &table, .gravity_m_s2 = {0, 0, -9.81}, .flow_speed_rad_s = speed};
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-0.05, 0.05);
    for (int k = 0; k < 100; ++k) {
      const Vec3 x = axis_point + Vec3{u(rng), u(rng), u(rng) + 0.1};
      const SlurryBody::FlowAt p = a.flow_at(0, x, 1e-7), q = b.flow_at(0, x, 1e-7);
      EXPECT_LT(norm(p.velocity_m_s - q.velocity_m_s), 1e-13) << speed;
      EXPECT_LT(norm(p.angular_velocity_rad_s - q.angular_velocity_rad_s), 1e-12) << speed;
      EXPECT_LT(norm(p.turning_N - q.turning_N), 1e-16) << speed;
      EXPECT_GT(norm(q.velocity_m_s), 0.0);
    }
    // Standing, the table's flow stands.
    SlurryBody still{.settings = &table, .gravity_m_s2 = {0, 0, -9.81}, .flow_speed_rad_s = 0.0};
    EXPECT_EQ(norm(still.flow_at(0, axis_point + Vec3{0.03, 0, 0}, 1e-7).velocity_m_s), 0.0);
  }
}

// `text` written as a table file; read_swirl_table's message (empty when it reads).
std::string refusal(const std::string& name, const std::string& text) {
  const fs::path path = test::scratch_dir("swirl_" + name) / "swirl.csv";
  std::ofstream(path) << text;
  try {
    read_swirl_table(path.string());
  } catch (const InputError& e) {
    return e.what();
  }
  return {};
}

TEST(SwirlTable, AMalformedFileIsOneLineNamingWhere) {
  const std::string header = "r_m,z_m,u_theta_m_s\n";
  EXPECT_EQ(refusal("good", header + "0,0,0\n0.05,0,1\n0,0.1,0\n0.05,0.1,1.5\n"), "");
  // (Any order, tabs, decimal commas: a lab table.)
  EXPECT_EQ(
      refusal("tabs", "r_m\tz_m\tu_theta_m_s\n0,05\t0,1\t1,5\n0\t0\t0\n0,05\t0\t1\n0\t0,1\t0\n"),
      "");
  const std::string hole = refusal("hole", header + "0,0,0\n0.05,0,1\n0,0.1,0\n");
  EXPECT_NE(hole.find("swirl.csv: expected every radius with every height (a full grid); r = "
                      "0.05 m, z = 0.1 m is missing"),
            std::string::npos)
      << hole;
  const std::string again =
      refusal("again", header + "0,0,0\n0.05,0,1\n0,0.1,0\n0.05,0.1,1\n0,0,2\n");
  EXPECT_NE(again.find("swirl.csv:6: column \"r_m\": r = 0 m, z = 0 m is given again (first on "
                       "line 2)"),
            std::string::npos)
      << again;
  const std::string text = refusal("text", header + "0,0,0\n0.05,0,fast\n");
  EXPECT_NE(text.find("swirl.csv:3: column \"u_theta_m_s\""), std::string::npos) << text;
  const std::string negative = refusal("negative", header + "-0.01,0,0\n0.05,0,1\n");
  EXPECT_NE(negative.find("expected a radius >= 0, got -0.01"), std::string::npos) << negative;
  const std::string line = refusal("line", header + "0,0,0\n0.05,0,1\n");
  EXPECT_NE(line.find("expected a grid of at least two radii and two heights, got 2 and 1"),
            std::string::npos)
      << line;
  const std::string columns = refusal("columns", "r,z,u\n0,0,0\n");
  EXPECT_NE(columns.find("expected a header row with the columns r_m, z_m, u_theta_m_s"),
            std::string::npos)
      << columns;
  for (const std::string& m : {hole, again, text, negative, line, columns})
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
}

}  // namespace
}  // namespace stirdem
