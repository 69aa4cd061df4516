// SPDX-License-Identifier: MIT
// `stirdem export liggghts`: the deck of a mill and of a scene, and, where LIGGGHTS is installed,
// the deck run by it: a mill's for a few steps, an impact's whole, against stirdem's own run.

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <regex>
#include <sstream>

#include "support/cli.hpp"

namespace stirdem {
namespace {

std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

bool have_liggghts() {
  return test::run_shell("command -v liggghts >/dev/null 2>&1").exit_status == 0;
}

test::CommandResult run_liggghts(const std::filesystem::path& dir) {
  return test::run_shell("cd '" + dir.string() + "' && liggghts -in in.liggghts -echo none 2>&1");
}

// The last snapshot of a LIGGGHTS dump: each atom's columns by name, by id.
std::map<int, std::map<std::string, double>> dump_atoms(const std::filesystem::path& p) {
  std::istringstream in(read_text(p));
  std::string line;
  std::vector<std::string> names;
  std::map<int, std::map<std::string, double>> atoms;
  while (std::getline(in, line)) {
    if (line.rfind("ITEM: ATOMS", 0) == 0) {
      std::istringstream h(line.substr(11));
      names.clear();
      atoms.clear();
      for (std::string n; h >> n;) names.push_back(n);
      continue;
    }
    if (names.empty() || line.rfind("ITEM", 0) == 0) continue;
    std::istringstream l(line);
    std::map<std::string, double> row;
    for (const std::string& n : names) l >> row[n];
    atoms[static_cast<int>(row["id"])] = row;
  }
  return atoms;
}

TEST(ExportCli, TheDemoMillsDeckHoldsItsChargeAndRunsInLiggghts) {
  const auto dir = test::scratch_dir("export_demo");
  const auto r = test::run_stirdem(
      "export liggghts '" + test::example("05_lab_mill_demo") + "' deck --segments 16", dir);
  ASSERT_EQ(r.exit_status, 0) << r.output;
  const std::string deck = read_text(dir / "deck/in.liggghts");
  for (const char* f : {"particles.data", "stirrer_steel.stl", "README.md"})
    EXPECT_TRUE(std::filesystem::exists(dir / "deck" / f)) << f;
  EXPECT_NE(deck.find("zcylinder 0.089999999999999997 0 0"), std::string::npos);
  EXPECT_NE(deck.find("rotate origin 0 0 0 axis 0 0 1 period 0.1485148514851485"),
            std::string::npos);  // 404 rpm counterclockwise about +z
  // The charge as `stirdem check` counts it.
  const auto check = test::run_stirdem("check '" + test::example("05_lab_mill_demo") + "'", dir);
  std::smatch m;
  ASSERT_TRUE(std::regex_search(check.output, m, std::regex(R"((\d+) particles)"))) << check.output;
  EXPECT_NE(read_text(dir / "deck/particles.data").find("\n" + m[1].str() + " atoms\n"),
            std::string::npos);
  if (!have_liggghts()) GTEST_SKIP() << "LIGGGHTS is not installed: the deck was not run";
  // Ten steps of each stage: every command of the deck is taken, no particle is lost.
  std::string short_deck = std::regex_replace(deck, std::regex(R"(\nrun \d+)"), "\nrun 10");
  short_deck = std::regex_replace(short_deck, std::regex(R"(loop \d+)"), "loop 1");
  short_deck =
      std::regex_replace(short_deck, std::regex(R"(ave/time 1 \d+ \d+)"), "ave/time 1 5 5");
  std::ofstream(dir / "deck/in.liggghts") << short_deck;
  const auto run = run_liggghts(dir / "deck");
  ASSERT_EQ(run.exit_status, 0) << run.output;
  EXPECT_EQ(run.output.find("ERROR"), std::string::npos) << run.output;
  EXPECT_EQ(dump_atoms(dir / "deck/final.txt").size(), std::stoul(m[1].str()));
  // The sampling, steps 20-30, averaged every 5.
  EXPECT_NE(read_text(dir / "deck/power.txt").find("\n30 "), std::string::npos);
}

// One alumina sphere on a steel wall, 1 m/s normal and 5 m/s tangential (sliding throughout),
// Hertz-Mindlin e = 0.98, mu = 0.3; and one head-on, at 20 steps per contact.
constexpr const char* kImpact = R"([run]
duration_s = 3e-5
gravity_m_s2 = [0, 0, 0]

[output]
trajectory_interval_s = 3e-5

[[material]]
name = "alumina"
density_kg_m3 = 4000
youngs_modulus_Pa = 3.8e11
poisson_ratio = 0.23

[[material]]
name = "steel"
density_kg_m3 = 7800
youngs_modulus_Pa = 2.1e11
poisson_ratio = 0.3

[contact]
law = "hertz_mindlin"
restitution = 0.98
sliding_friction = 0.3

[[shape]]
name = "floor"
kind = "plane"
point_m = [0, 0, 0]
normal = [0, 0, 1]
material = "steel"

[[particle]]
position_m = [0, 0, 0.002500001]
velocity_m_s = [5, 0, -1]
radius_m = 0.0025
material = "alumina"

[[particle]]
position_m = [0.02, 0, 0.002500001]
velocity_m_s = [0, 0, -1]
radius_m = 0.0025
material = "alumina"
)";

TEST(ExportCli, AHertzImpactReboundsInLiggghtsAsInStirdem) {
  const auto dir = test::scratch_dir("export_impact");
  std::ofstream(dir / "impact.toml") << kImpact;
  ASSERT_EQ(test::run_stirdem("run impact.toml --out run", dir).exit_status, 0);
  const auto r = test::run_stirdem("export liggghts impact.toml deck", dir);
  ASSERT_EQ(r.exit_status, 0) << r.output;
  EXPECT_NE(read_text(dir / "deck/in.liggghts").find("primitive type 2 zplane 0\n"),
            std::string::npos);
  if (!have_liggghts()) GTEST_SKIP() << "LIGGGHTS is not installed: the deck was not run";
  const auto run = run_liggghts(dir / "deck");
  ASSERT_EQ(run.exit_status, 0) << run.output;
  const auto lig = dump_atoms(dir / "deck/final.txt");
  const auto rows = test::read_csv(dir / "run/trajectory.csv");
  ASSERT_EQ(lig.size(), 2u);
  for (int id : {0, 1}) {
    const auto& s = rows[rows.size() - 2 + static_cast<std::size_t>(id)];
    const auto& l = lig.at(id + 1);
    // The same law in both codes (Hertz-Mindlin damps as LIGGGHTS does, and at e = 0.98 the
    // tangential dashpot's conventions hardly differ): measured 2e-4 of each other.
    EXPECT_NEAR(l.at("vz"), std::stod(s.at("vz_m_s")), 1e-3 * 0.98) << id;
    EXPECT_NEAR(l.at("vx"), std::stod(s.at("vx_m_s")), 1e-3 * 5.0) << id;
    EXPECT_NEAR(l.at("omegay") * 0.0025, std::stod(s.at("wy_rad_s")) * 0.0025, 2e-3) << id;
  }
  // Sliding throughout: v_t' = v_t - mu (1 + e) v_n in both.
  EXPECT_NEAR(lig.at(1).at("vx"), 5.0 - 0.3 * (1.0 + 0.98), 2e-3);
}

TEST(ExportCli, WithLiggghtsConventionsStirdemGivesLiggghtsNumbers) {
  // The linear law of the demo mill (e = 0.2, gamma_t = gamma_n, mu = 0.4) in an oblique impact
  // at v_t / v_n = 1, 20 steps per contact, where LIGGGHTS's dashpot beyond the Coulomb limit
  // and its uncorrected scheme change the answer by some percent: stirdem with
  // contact.convention = "liggghts" gives LIGGGHTS's own to round-off (measured 1e-12).
  const auto dir = test::scratch_dir("export_convention");
  std::string impact =
      test::with(kImpact, "law = \"hertz_mindlin\"\nrestitution = 0.98\nsliding_friction = 0.3",
                 "law = \"linear\"\nnormal_stiffness_N_m = 1e7\nrestitution = 0.2\n"
                 "sliding_friction = 0.4");
  impact = test::with(impact, "velocity_m_s = [5, 0, -1]", "velocity_m_s = [1, 0, -1]");
  std::ofstream(dir / "impact.toml") << impact;
  ASSERT_EQ(test::run_stirdem("run impact.toml --out own", dir).exit_status, 0);
  ASSERT_EQ(test::run_stirdem("run impact.toml --out lig --set contact.convention=liggghts", dir)
                .exit_status,
            0);
  ASSERT_EQ(test::run_stirdem("export liggghts impact.toml deck", dir).exit_status, 0);
  if (!have_liggghts()) GTEST_SKIP() << "LIGGGHTS is not installed: the deck was not run";
  ASSERT_EQ(run_liggghts(dir / "deck").exit_status, 0);
  const auto deck = dump_atoms(dir / "deck/final.txt");
  const auto own = test::read_csv(dir / "own/trajectory.csv");
  const auto lig = test::read_csv(dir / "lig/trajectory.csv");
  for (int id : {0, 1}) {
    const std::size_t row = own.size() - 2 + static_cast<std::size_t>(id);
    for (const auto& [column, name] :
         {std::pair{"vx_m_s", "vx"}, std::pair{"vz_m_s", "vz"}, std::pair{"wy_rad_s", "omegay"}}) {
      const double l = deck.at(id + 1).at(name);
      EXPECT_NEAR(std::stod(lig[row].at(column)), l, 1e-9 * (std::abs(l) + 1.0)) << column;
    }
  }
  // stirdem's own conventions: e within 0.1 % of the given 0.2 (LIGGGHTS's depends on where in
  // a step the touch falls); the tangential speed after differs by some percent.
  EXPECT_NEAR(std::stod(own[own.size() - 1].at("vz_m_s")), 0.2, 2e-4);
  EXPECT_GT(std::abs(deck.at(1).at("vx") / std::stod(own[own.size() - 2].at("vx_m_s")) - 1.0),
            0.03);
}

TEST(ExportCli, BadInputIsOneLineAndNothingWritten) {
  const auto dir = test::scratch_dir("export_bad");
  auto r = test::run_stirdem("export liggghts missing.toml deck", dir);
  EXPECT_EQ(r.exit_status, 2) << r.output;
  EXPECT_NE(r.output.find("missing.toml"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "deck"));
  std::ofstream(dir / "impact.toml") << kImpact;
  ASSERT_EQ(test::run_stirdem("export liggghts impact.toml deck", dir).exit_status, 0);
  r = test::run_stirdem("export liggghts impact.toml deck", dir);
  EXPECT_EQ(r.exit_status, 2) << r.output;
  EXPECT_NE(r.output.find("deck"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace stirdem
