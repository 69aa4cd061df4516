// SPDX-License-Identifier: MIT
// `stirdem export liggghts`: the deck of a mill and of a scene, and, where LIGGGHTS is installed,
// the deck run by it: a mill's for a few steps, an impact's whole, against stirdem's own run.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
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

// The deck of `dir` cut to ten steps a stage (its averages every 5, its loops once) and run.
test::CommandResult run_short_deck(const std::filesystem::path& dir, const std::string& deck) {
  std::string short_deck = std::regex_replace(deck, std::regex(R"(\nrun \d+)"), "\nrun 10");
  short_deck = std::regex_replace(short_deck, std::regex(R"(loop \d+)"), "loop 1");
  short_deck =
      std::regex_replace(short_deck, std::regex(R"(ave/time 1 \d+ \d+)"), "ave/time 1 5 5");
  std::ofstream(dir / "in.liggghts") << short_deck;
  return run_liggghts(dir);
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
  const auto run = run_short_deck(dir / "deck", deck);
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

// A stirred state of the small pin mill in about a second (bench/'s run of it, no figures).
constexpr const char* kShortRun =
    " --set run.settle_max_s=0.05 --set run.soft_spin_up_revolutions=0.1"
    " --set run.rise_revolutions=0.05 --set run.spin_up_revolutions=0.05"
    " --set run.sampling_revolutions=0.05 --set output.figures=false";

// The vertices of an ASCII STL, in the order written.
std::vector<std::array<double, 3>> stl_vertices(const std::filesystem::path& p) {
  std::vector<std::array<double, 3>> out;
  std::istringstream in(read_text(p));
  for (std::string word; in >> word;)
    if (word == "vertex") {
      std::array<double, 3> v{};
      in >> v[0] >> v[1] >> v[2];
      out.push_back(v);
    }
  return out;
}

// The stirrer's STL of a deck (the small mill's one mesh).
std::filesystem::path stirrer_stl(const std::filesystem::path& deck) {
  std::vector<std::filesystem::path> found;
  for (const auto& e : std::filesystem::directory_iterator(deck))
    if (e.path().extension() == ".stl") found.push_back(e.path());
  EXPECT_EQ(found.size(), 1u);
  return found.empty() ? deck / "none.stl" : found[0];
}

TEST(ExportCli, ADeckContinuesARunsStateWithItsStirrerWhereItStood) {
  const auto dir = test::scratch_dir("export_from");
  const std::string small = "'" + test::example("08_small_pin_mill") + "'";
  const auto run = test::run_stirdem("run " + small + " --out run" + kShortRun, dir);
  ASSERT_EQ(run.exit_status, 0) << run.output;
  ASSERT_EQ(test::run_stirdem("export liggghts " + small + " fresh", dir).exit_status, 0);
  const auto r =
      test::run_stirdem("export liggghts " + small + " deck --from run --steps 500", dir);
  ASSERT_EQ(r.exit_status, 0) << r.output;
  EXPECT_NE(r.output.find("differs: the deck continues the last state of run/checkpoint.bin"),
            std::string::npos)
      << r.output;

  // The angle it reports is the run's: its speed times the time it stirred (every stage but
  // the settling, at 300 rpm).
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.output, m, std::regex(R"(the stirrer turned through (\S+) rad)")))
      << r.output;
  const double angle = std::stod(m[1].str());
  const auto summary = nlohmann::json::parse(read_text(dir / "run/summary.json"));
  double stirred_s = 0.0;
  for (const auto& st : summary["stages"])
    if (st["name"] != "settle") stirred_s += st["simulated_s"].get<double>();
  EXPECT_GT(stirred_s, 0.0);
  EXPECT_NEAR(angle, 2.0 * M_PI * 300.0 / 60.0 * stirred_s, 1e-6 * std::abs(angle));

  // The stirrer's STL turned through it about the axis (+z: the angle by the right hand about
  // it, whichever way the stirrer turns): each vertex the fresh deck's, rotated.
  const std::string deck = read_text(dir / "deck/in.liggghts");
  ASSERT_TRUE(
      std::regex_search(deck, m, std::regex(R"(rotate origin (\S+) (\S+) \S+ axis \S+ \S+ \S+ )")))
      << deck;
  const double ox = std::stod(m[1].str()), oy = std::stod(m[2].str());
  const auto at_zero = stl_vertices(stirrer_stl(dir / "fresh"));
  const auto turned = stl_vertices(stirrer_stl(dir / "deck"));
  ASSERT_EQ(turned.size(), at_zero.size());
  ASSERT_FALSE(at_zero.empty());
  for (std::size_t k = 0; k < at_zero.size(); k += 7) {
    const double dx = at_zero[k][0] - ox, dy = at_zero[k][1] - oy;
    EXPECT_NEAR(turned[k][0], ox + dx * std::cos(angle) - dy * std::sin(angle), 1e-6) << k;
    EXPECT_NEAR(turned[k][1], oy + dx * std::sin(angle) + dy * std::cos(angle), 1e-6) << k;
    EXPECT_NEAR(turned[k][2], at_zero[k][2], 1e-6) << k;
  }

  // The run's particles, moving; no settling; the sampling exactly the steps asked.
  const std::string data = read_text(dir / "deck/particles.data");
  EXPECT_NE(data.find("\n400 atoms\n"), std::string::npos);
  std::istringstream vel(data.substr(data.find("\nVelocities\n\n") + 13));
  int rows = 0;
  double fastest = 0.0;
  for (std::string line; std::getline(vel, line) && !line.empty(); ++rows) {
    std::istringstream l(line);
    double id = 0, vx = 0, vy = 0, vz = 0;
    l >> id >> vx >> vy >> vz;
    fastest = std::max(fastest, std::sqrt(vx * vx + vy * vy + vz * vz));
  }
  EXPECT_EQ(rows, 400);
  EXPECT_GT(fastest, 0.01);
  EXPECT_EQ(deck.find("label settle"), std::string::npos);
  EXPECT_NE(deck.find("file power.txt\nrun 500\n"), std::string::npos) << deck;
  EXPECT_NE(
      read_text(dir / "deck/README.md")
          .find("It continues the last state of a `stirdem run` of this case, run/checkpoint.bin"),
      std::string::npos);
  if (!have_liggghts()) GTEST_SKIP() << "LIGGGHTS is not installed: the deck was not run";
  // Ten steps of each stage: the beads clear of the stirrer where it stood (none lost, none
  // flung off it), the contacts per bead in the thermo output.
  const auto lig = run_short_deck(dir / "deck", deck);
  ASSERT_EQ(lig.exit_status, 0) << lig.output;
  EXPECT_EQ(lig.output.find("ERROR"), std::string::npos) << lig.output;
  EXPECT_TRUE(
      std::regex_search(lig.output, std::regex(R"(Step +Time +Atoms .* power_W +contacts)")))
      << lig.output;
  const auto atoms = dump_atoms(dir / "deck/final.txt");
  EXPECT_EQ(atoms.size(), 400u);
  for (const auto& [id, a] : atoms)
    EXPECT_LT(std::hypot(a.at("vx"), a.at("vy"), a.at("vz")), 5.0) << id;  // tip: 0.7 m/s
}

TEST(ExportCli, ARunDirectoryWithoutAStateOrOfAnotherChargeIsRefused) {
  const auto dir = test::scratch_dir("export_from_bad");
  const std::string small = test::read_text(test::example("08_small_pin_mill"));
  std::ofstream(dir / "small.toml") << small;
  std::ofstream(dir / "fewer.toml") << test::with(small, "count = 400", "count = 300");
  std::filesystem::create_directories(dir / "empty");
  auto refused = [&](const std::string& args, const std::string& says) {
    const auto r = test::run_stirdem("export liggghts " + args + " deck", dir);
    EXPECT_EQ(r.exit_status, 2) << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
    EXPECT_NE(r.output.find(says), std::string::npos) << r.output;
    EXPECT_FALSE(std::filesystem::exists(dir / "deck"));
  };
  refused("small.toml --from empty", "empty/checkpoint.bin: no such state");
  refused("small.toml --from nowhere", "nowhere/checkpoint.bin: no such state");
  ASSERT_EQ(test::run_stirdem("run small.toml --out run" + std::string(kShortRun), dir).exit_status,
            0);
  refused("fewer.toml --from run", "cannot continue run/checkpoint.bin: another charge");
  // A scene has no run to continue.
  std::ofstream(dir / "impact.toml") << kImpact;
  refused("impact.toml --from run", "a mill case's");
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
