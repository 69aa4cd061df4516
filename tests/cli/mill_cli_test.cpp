// SPDX-License-Identifier: MIT
// `stirdem run`, `check` and `convert` on mill cases: the run directory's files, the legacy
// layouts, and every bad-input case (one line, exit status 2, nothing left behind).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <regex>
#include <set>
#include <sstream>

#include <fstream>
#include <nlohmann/json.hpp>

#include "support/cli.hpp"

namespace stirdem {
namespace {

using test::num;

std::string small_mill() {
  return test::read_text(test::example("08_small_pin_mill"));
}

TEST(MillCli, RunWritesTheRunDirectory) {
  const auto out = test::scratch_dir("mill_run") / "run";
  const auto r =
      test::run_stirdem("run " + test::example("08_small_pin_mill") + " --out " + out.string());
  ASSERT_EQ(r.exit_status, 0) << r.output;
  // The headline numbers.
  EXPECT_NE(r.output.find("power: "), std::string::npos);
  EXPECT_NE(r.output.find("(mean +- standard error)"), std::string::npos);
  EXPECT_NE(r.output.find("normal"), std::string::npos);
  EXPECT_NE(r.output.find("balance over the sampling window: stirrer "), std::string::npos);
  EXPECT_NE(r.output.find("stirrer power by surface (W): shaft "), std::string::npos);
  EXPECT_NE(r.output.find("results in " + out.string()), std::string::npos);
  // Not on a terminal, progress is a line at each stage's start and one every 10 s of wall time.
  const auto summary = nlohmann::json::parse(test::read_text(out / "summary.json"));
  std::size_t progress = 0;
  for (std::size_t at = r.output.find(" s left\n"); at != std::string::npos;
       at = r.output.find(" s left\n", at + 1))
    ++progress;
  EXPECT_GE(progress, 1u);  // (a stage reports after its first second)
  EXPECT_LE(progress, summary["stages"].size() + summary["wall_time_s"].get<double>() / 10.0 + 1);
  for (const char* key :
       {"power_mean_W", "power_std_W", "power_sem_W", "power_max_W", "specific_power_W_kg",
        "energy_balance_error_rel", "particles", "time_step_s", "steps_per_contact", "steps",
        "wall_time_s", "particle_steps_per_second", "events_per_s", "dissipation_W",
        "dissipation_pct_of_power"})
    EXPECT_TRUE(summary.contains(key)) << key;
  EXPECT_EQ(summary["particles"].get<int>(), 400);
  // The run's figures, drawn from the same numbers (their data beside them).
  EXPECT_FALSE(summary.contains("figures_error")) << summary["figures_error"];
  for (const char* figure : {"power", "spectra", "ledger"}) {
    SCOPED_TRACE(figure);
    EXPECT_GT(std::filesystem::file_size(out / (std::string(figure) + ".png")), 10000u);
    const auto spec = nlohmann::json::parse(test::read_text(out / (std::string(figure) + ".json")));
    EXPECT_FALSE(spec["panels"][0]["series"][0]["y"].empty());
  }
  const auto power_spec = nlohmann::json::parse(test::read_text(out / "power.json"));
  EXPECT_DOUBLE_EQ(power_spec["panels"][0]["series"][1]["y"][0].get<double>(),
                   summary["power_mean_W"].get<double>());

  // power.csv: the stirrer's power and where it went, per interval; losses are non-negative.
  const auto power = test::read_csv(out / "power.csv");
  ASSERT_GT(power.size(), 20u);
  double mean = 0;
  for (const auto& row : power) {
    EXPECT_GE(num(row, "normal_damping_W"), 0.0);
    EXPECT_GE(num(row, "sliding_W"), -1e-9);
    EXPECT_NEAR(num(row, "dissipation_W"),
                num(row, "normal_damping_W") + num(row, "tangential_damping_W") +
                    num(row, "sliding_W") + num(row, "rolling_W"),
                1e-9);
    mean += num(row, "power_W") / power.size();
  }
  EXPECT_NEAR(mean / summary["power_mean_W"].get<double>(), 1.0, 1e-9);

  // spectra.csv: the "all" rows of each kind count every event once.
  const auto spectra = test::read_csv(out / "spectra.csv");
  double bead_bead_events = 0;
  for (const auto& row : spectra)
    if (row.at("measure") == "total" && row.at("contact_kind") == "bead_bead" &&
        row.at("species") == "all")
      bead_bead_events += num(row, "events");
  EXPECT_NEAR(bead_bead_events / summary["sampling_s"].get<double>() /
                  summary["events_per_s"]["bead_bead"].get<double>(),
              1.0, 1e-9);

  // The legacy layouts, against the seed program's own files (tests/data/legacy_output/): the
  // same header lines, and every number written as it wrote them.
  const std::string seed_dir = std::string(STIRDEM_SOURCE_DIR) + "/tests/data/legacy_output/";
  const auto lines = [](const std::string& text) {
    std::vector<std::string> v;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) v.push_back(line);
    return v;
  };
  const auto fields = [](const std::string& line) {
    std::vector<std::string> v;
    std::istringstream in(line);
    for (std::string f; std::getline(in, f, ',');) v.push_back(f);
    return v;
  };
  const std::regex number(R"(-?\d\.\d{11}e[+-]\d{3})");
  const auto seed_report = lines(test::read_text(seed_dir + "legacy_output_detailed_excerpt.txt"));
  const auto report = lines(test::read_text(out / "legacy" / "detailed.txt"));
  ASSERT_GT(report.size(), 3u);
  EXPECT_EQ(report[2], seed_report[2]);  // the column header
  EXPECT_EQ(report[0], "Report for size,0.00600,0.00600,Speed,3.00000000000e+002,Speed,0");
  EXPECT_TRUE(std::regex_match(fields(seed_report[1])[1], number)) << seed_report[1];
  EXPECT_EQ(fields(report[1])[0], fields(seed_report[1])[0]);  // "Delta Energy ="
  EXPECT_TRUE(std::regex_match(fields(report[1])[1], number)) << report[1];
  for (std::size_t k = 3; k < report.size(); ++k) {
    const auto f = fields(report[k]);
    ASSERT_EQ(f.size(), fields(seed_report[3]).size()) << report[k];
    for (const std::string& x : f) EXPECT_TRUE(std::regex_match(x, number)) << report[k];
  }
  EXPECT_TRUE(std::regex_match(fields(seed_report[3])[0], number));
  const auto seed_spectrum =
      lines(test::read_text(seed_dir + "legacy_output_spectrum_excerpt.csv"));
  const auto spectrum = lines(test::read_text(out / "legacy" / "spectrum.csv"));
  ASSERT_GE(spectrum.size(), 3u);
  EXPECT_EQ(spectrum[0], seed_spectrum[0]);                        // "joules ,Events"
  EXPECT_EQ(fields(spectrum[1])[0], fields(seed_spectrum[1])[0]);  // "0", the zero class
  for (std::size_t k = 2; k < spectrum.size(); ++k) {
    EXPECT_TRUE(std::regex_match(fields(spectrum[k])[0], number)) << spectrum[k];
    EXPECT_TRUE(std::regex_match(fields(spectrum[k])[1], std::regex(R"(\d+)"))) << spectrum[k];
  }
  EXPECT_TRUE(std::filesystem::exists(out / "case.resolved.toml"));
}

// The ledger a user reads: every term of the balance shown, adding up; the stirrer's power split
// by surface, adding up to it; the dissipation split by contact kind and by surface.
TEST(MillCli, PowerAddsUpByTermAndBySurface) {
  const auto out = test::scratch_dir("mill_ledger") / "run";
  const auto r = test::run_stirdem("run " + test::example("08_small_pin_mill") +
                                   " --threads 1 --out " + out.string());
  ASSERT_EQ(r.exit_status, 0) << r.output;
  const auto summary = nlohmann::json::parse(test::read_text(out / "summary.json"));
  const auto& b = summary["energy_balance_W"];
  const double power = b["power"].get<double>();
  ASSERT_GT(power, 0.0);
  // power = dissipation + change of stored - model work + residual (the residual is what is
  // left, so this checks that each term is the one shown).
  EXPECT_NEAR(b["dissipation"].get<double>() + b["kinetic_change"].get<double>() +
                  b["potential_change"].get<double>() + b["elastic_change"].get<double>() -
                  b["model_work"].get<double>() + b["residual"].get<double>(),
              power, 1e-9 * power);
  EXPECT_LT(std::abs(b["residual"].get<double>()), 1e-2 * power);
  EXPECT_NEAR(b["dissipation"].get<double>(), summary["dissipation_W"]["total"].get<double>(),
              1e-9 * power);

  // By surface: the stirrer's surfaces (shaft and pins) do all of its work, the chamber none.
  double stirrer_W = 0.0, surface_loss_W = 0.0;
  std::set<std::string> names;
  for (const auto& s : summary["surfaces"]) {
    names.insert(s["name"].get<std::string>());
    const double work = s["work_W"].get<double>();
    if (s["kind"] == "bead_stirrer")
      stirrer_W += work;
    else
      EXPECT_EQ(work, 0.0) << s["name"];
    surface_loss_W += s["dissipation_W"]["total"].get<double>();
  }
  EXPECT_EQ(names,
            (std::set<std::string>{"chamber_wall", "floor", "lid", "shaft", "pin1", "pin2"}));
  EXPECT_NEAR(stirrer_W, power, 1e-9 * power);
  // By kind: bead-bead + the surfaces' kinds = all of the dissipation, channel by channel.
  const auto& kinds = summary["dissipation_by_kind_W"];
  EXPECT_NEAR(kinds["bead_bead"]["total"].get<double>() + surface_loss_W,
              summary["dissipation_W"]["total"].get<double>(), 1e-9 * power);
  for (const char* channel : {"normal_damping", "tangential_damping", "sliding", "rolling"}) {
    double sum = 0.0;
    for (const char* kind : {"bead_bead", "bead_wall", "bead_stirrer"})
      sum += kinds[kind][channel].get<double>();
    EXPECT_NEAR(sum, summary["dissipation_W"][channel].get<double>(), 1e-9 * power) << channel;
  }
  EXPECT_GT(kinds["bead_stirrer"]["total"].get<double>(), 0.0);
  EXPECT_GT(kinds["bead_wall"]["total"].get<double>(), 0.0);

  // power.csv, interval by interval: the same balance, and the surfaces' power adds up.
  for (const auto& row : test::read_csv(out / "power.csv")) {
    const double p = num(row, "power_W");
    EXPECT_NEAR(num(row, "dissipation_W") + num(row, "kinetic_change_W") +
                    num(row, "potential_change_W") + num(row, "elastic_change_W") -
                    num(row, "stiffness_work_W") + num(row, "balance_error_W"),
                p, 1e-9 * std::abs(p) + 1e-12);
    EXPECT_NEAR(num(row, "shaft_power_W") + num(row, "pin1_power_W") + num(row, "pin2_power_W"), p,
                1e-9 * std::abs(p) + 1e-12);
    EXPECT_EQ(num(row, "chamber_wall_power_W"), 0.0);
  }
}

TEST(MillCli, ContactsTooSoftStopTheRun) {
  // k_n = 1 N/m: the beads sink through the floor; the watchdog stops the run, names a bead,
  // keeps the files, and the summary says it is not complete.
  const auto dir = test::scratch_dir("too_soft");
  std::ofstream(dir / "case.toml")
      << test::with(small_mill(), "normal_stiffness_N_m = 1e5", "normal_stiffness_N_m = 1");
  const auto r = test::run_stirdem("run " + (dir / "case.toml").string() + " --threads 1 --out " +
                                   (dir / "run").string());
  EXPECT_EQ(r.exit_status, 3) << r.output;
  const std::regex message(
      R"(stirdem: watchdog: blew up at step \d+, t = [0-9.e+-]+ s: particle \d+ \(beads\) is \d+ % of its radius inside (shape "floor"|particle \d+) \(more than 50 %)");
  EXPECT_TRUE(std::regex_search(r.output, message)) << r.output;
  const auto summary = nlohmann::json::parse(test::read_text(dir / "run" / "summary.json"));
  EXPECT_FALSE(summary["complete"].get<bool>());
  EXPECT_EQ(summary["stopped_by"].get<std::string>().rfind("watchdog: blew up", 0), 0u);
}

// (AddressSanitizer reserves more address space than the limit below: the test is skipped there.)
#if defined(__SANITIZE_ADDRESS__)
#define STIRDEM_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define STIRDEM_ASAN 1
#endif
#endif

TEST(MillCli, OutOfMemoryIsOneLine) {
#ifdef STIRDEM_ASAN
  GTEST_SKIP() << "built with AddressSanitizer";
#endif
  // 20 million beads of 0.2 mm fit in the small mill, but not in 600 MB of address space.
  const auto dir = test::scratch_dir("out_of_memory");
  std::ofstream(dir / "case.toml")
      << test::with(test::with(small_mill(), "diameters_m = [0.006]", "diameters_m = [0.0002]"),
                    "count = 400", "count = 20000000");
  const auto r = test::run_stirdem("check case.toml", dir, "ulimit -v 600000; ");
  EXPECT_EQ(r.exit_status, 2) << r.output;
  EXPECT_EQ(r.output,
            "stirdem: error: out of memory (the case or the table asks for more memory "
            "than this machine has)\n");
}

TEST(MillCli, CheckRefusesWhatTheRunWouldRefuse) {
  // One bead of 22 mm: small enough in volume and narrower than the gap between the shaft and
  // the wall, too big to sit clear of the stirrer.
  const auto dir = test::scratch_dir("check_fill");
  std::ofstream(dir / "case.toml")
      << test::with(test::with(small_mill(), "diameters_m = [0.006]", "diameters_m = [0.022]"),
                    "count = 400", "count = 1");
  const auto r = test::run_stirdem("check " + (dir / "case.toml").string());
  EXPECT_EQ(r.exit_status, 2) << r.output;
  EXPECT_NE(r.output.find("cannot place the charge: 0 of its 1 particles fit"), std::string::npos)
      << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
}

TEST(MillCli, CheckPrintsTheResolvedCase) {
  const auto r = test::run_stirdem("check " + test::example("06_lab_mill_real_beads"));
  ASSERT_EQ(r.exit_status, 0) << r.output;
  EXPECT_NE(r.output.find("# particles: 31"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("steps per contact"), std::string::npos);
  EXPECT_NE(r.output.find("tip speed: 2.538 m/s"), std::string::npos);
  EXPECT_NE(r.output.find("beads 6 mm: 0.005567 J"), std::string::npos);  // 0.006^3 4000 2.538^2
  // What the run will cost, and the bed: 7.01 kg / 4000 kg/m3 / 0.6 = 2921 cm3 in bulk, in a
  // chamber of pi 9^2 22.4 = 5700 cm3 less about 200 cm3 of shaft and pins: 0.53.
  EXPECT_NE(r.output.find("# wall time (estimated): settle"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("0.530 of the chamber's free volume"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("preparation: soft, 0.00545 x the stiffness"), std::string::npos);
  EXPECT_EQ(r.output.find("WARNING"), std::string::npos);
}

TEST(MillCli, SetChangesOptionsAsTheFileWould) {
  // Overrides land in the resolved case, named in its header; an array of tables' element by
  // its index (or without one when there is one element); a bare word is a string.
  const auto r = test::run_stirdem("check " + test::example("08_small_pin_mill") +
                                   " --set contact.sliding_friction=0.25 --set species.0.count=300"
                                   " --set run.mode=actual --set stirrer.speed_rpm=450");
  ASSERT_EQ(r.exit_status, 0) << r.output;
  EXPECT_NE(r.output.find("--set contact.sliding_friction=0.25 --set species.0.count=300"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("\nsliding_friction = 0.25\n"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("\nmode = 'actual'\n"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("# particles: 300\n"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("(450 rpm"), std::string::npos) << r.output;
}

// The charge's mass as `check` prints it ("beads (media): N particles, M kg").
double printed_mass_kg(const std::string& output) {
  const auto at = output.find(" particles, ");
  return at == std::string::npos ? 0.0 : std::stod(output.substr(at + 12));
}

TEST(MillCli, AChargeGivenAsAFillingDegree) {
  // filling = 0.4 of the small mill's free volume: the drawn beads fill 0.400 of it in bulk
  // (check recomputes that from the beads), and a looser bed (bulk solid fraction 0.5 instead
  // of 0.6) takes 5/6 of the mass, to within a bead of the 347.
  const auto dir = test::scratch_dir("check-filling");
  const std::string given = test::read_text(test::example("08_small_pin_mill"));
  std::ofstream(dir / "dense.toml") << test::with(given, "count = 400", "filling = 0.4");
  std::ofstream(dir / "loose.toml")
      << test::with(given, "count = 400", "filling = 0.4\nbulk_solid_fraction = 0.5");
  std::ofstream(dir / "both.toml")
      << test::with(given, "count = 400", "count = 400\nfilling = 0.4");
  const auto dense = test::run_stirdem("check dense.toml", dir);
  const auto loose = test::run_stirdem("check loose.toml", dir);
  ASSERT_EQ(dense.exit_status, 0) << dense.output;
  ASSERT_EQ(loose.exit_status, 0) << loose.output;
  EXPECT_NE(dense.output.find("0.400 of the chamber's free volume"), std::string::npos)
      << dense.output;
  EXPECT_NE(loose.output.find("0.400 of the chamber's free volume"), std::string::npos)
      << loose.output;
  EXPECT_NEAR(printed_mass_kg(loose.output) / printed_mass_kg(dense.output), 5.0 / 6.0, 1.0 / 347);
  const auto both = test::run_stirdem("check both.toml", dir);
  EXPECT_EQ(both.exit_status, 2);
  EXPECT_NE(both.output.find("give one of mass_kg, count or filling"), std::string::npos)
      << both.output;
}

TEST(MillCli, CheckSaysPlainlyWhenARunTakesMoreThanADay) {
  const auto dir = test::scratch_dir("check-long");
  std::ofstream(dir / "case.toml")
      << test::with(test::read_text(test::example("08_small_pin_mill")), "sampling_revolutions = 4",
                    "sampling_s = 100000");
  const auto r = test::run_stirdem("check case.toml", dir);
  ASSERT_EQ(r.exit_status, 0) << r.output;
  EXPECT_NE(r.output.find("WARNING: this run takes more than a day"), std::string::npos)
      << r.output;
}

TEST(MillCli, ConvertWritesACaseThatRuns) {
  const auto r = test::run_stirdem("convert " + std::string(STIRDEM_SOURCE_DIR) +
                                   "/examples/07_legacy_input/StirrExp1.dat");
  ASSERT_EQ(r.exit_status, 0) << r.output;
  EXPECT_NE(r.output.find("[mill]\ndiameter_m = 0.18\n"), std::string::npos);
  // The converted case, with a small charge and short stages so that it runs in seconds (all
  // else as converted), runs to the end and uses the legacy file's settings.
  std::string text = test::with(r.output, "mass_kg = 7\n", "mass_kg = 0.1\n");
  text = test::with(text, "mass_kg = 1.7\n", "mass_kg = 0.1\n");
  text = test::with(text, "[run]\n",
                    "[run]\nsettle_max_s = 0.02\nspin_up_s = 0.01\nsampling_s = 0.02\n");
  text = test::with(text, "power_interval_s = 0.5", "power_interval_s = 0.005");
  text = test::with(text, "frame_interval_s = 0.5", "frame_interval_s = 0.01");
  const auto dir = test::scratch_dir("convert");
  std::ofstream(dir / "converted.toml") << text;
  const auto run = test::run_stirdem("run " + (dir / "converted.toml").string() + " --out " +
                                     (dir / "run").string());
  ASSERT_EQ(run.exit_status, 0) << run.output;
  const auto summary = nlohmann::json::parse(test::read_text(dir / "run" / "summary.json"));
  EXPECT_TRUE(summary["complete"].get<bool>());
  EXPECT_EQ(summary["speed_rpm"].get<double>(), 404.0);
  EXPECT_GT(summary["particles"].get<int>(), 100);
  // 0.02 s in intervals of 0.005 s (each ends at the first step past its length, so the last
  // may fall short of one and is not recorded).
  EXPECT_GE(test::read_csv(dir / "run" / "power.csv").size(), 3u);
  EXPECT_TRUE(std::filesystem::exists(dir / "run" / "frames" / "beads_000002.vtu"));
  const std::string resolved = test::read_text(dir / "run" / "case.resolved.toml");
  EXPECT_NE(resolved.find("normal_stiffness_N_m = 10000000"), std::string::npos) << resolved;
  EXPECT_NE(resolved.find("restitution = 0.2"), std::string::npos);
}

TEST(MillCli, BadMillCases) {
  const std::string m = small_mill();
  test::expect_run_refused("pins_hit_wall",
                           test::with(m, "pin_length_m = 0.044", "pin_length_m = 0.062"),
                           "the pins hit the chamber wall");
  test::expect_run_refused("pins_hit_each_other",
                           test::with(m, "pin_spacing_m = 0.012", "pin_spacing_m = 0.004"),
                           "the pins hit each other");
  test::expect_run_refused("shaft_too_long",
                           test::with(m, "shaft_length_m = 0.055", "shaft_length_m = 0.07"),
                           "longer than the chamber");
  test::expect_run_refused("charge_too_big", test::with(m, "count = 400", "count = 4000"),
                           "species[0].count: the charge cannot fit");
  // Refused before anything is drawn (these asked for terabytes, or grew until memory ran out).
  test::expect_run_refused("count_1e12", test::with(m, "count = 400", "count = 1e12"),
                           "species[0].count: 1e+12 particles: at most 1e9");
  test::expect_run_refused(
      "mass_1e9",
      test::with(test::with(m, "count = 400", "mass_kg = 1e9"), "diameters_m = [0.006]",
                 "diameter_range_m = [0.004, 0.006]"),
      "species[0].mass_kg: the charge cannot fit: its solid volume is at least 2.5e+11 cm3");
  test::expect_run_refused(
      "zero_size", test::with(m, "diameters_m = [0.006]", "diameters_m = [0.0]"),
      "species[0].diameters_m: expected an array of numbers > 0, got 0.0 at position 1");
  test::expect_run_refused("negative_density",
                           test::with(m, "density_kg_m3 = 4000", "density_kg_m3 = -4000"),
                           "species[0].density_kg_m3: expected a number > 0, got -4000");
  test::expect_run_refused("unknown_key", test::with(m, "pin_count = 2", "pins_count = 2"),
                           "unknown key (did you mean \"pin_count\"?)");
  test::expect_run_refused("time_step", test::with(m, "[run]", "[run]\ntime_step_s = 1e-4"),
                           "run.time_step_s: 0.0001 s gives");
  test::expect_run_refused("no_species",
                           m.substr(0, m.find("[[species]]")) + m.substr(m.find("[contact]")),
                           "a mill case needs at least one [[species]]");
}

TEST(MillCli, BadLegacyInput) {
  const auto dir = test::scratch_dir("bad_legacy");
  std::string text =
      test::read_text(std::string(STIRDEM_SOURCE_DIR) + "/examples/07_legacy_input/StirrExp1.dat");
  text.replace(text.find("0.0245;"), 6, "0,0245");
  std::ofstream(dir / "bad.dat") << text;
  const auto r = test::run_stirdem("convert " + (dir / "bad.dat").string());
  EXPECT_EQ(r.exit_status, 2);
  EXPECT_NE(
      r.output.find("bad.dat:9: expected the distance between pin centres (m) (a number), got "
                    "\"0,0245\""),
      std::string::npos)
      << r.output;
  // A count too large for any stirrer is named at its own line, not in the converted TOML.
  std::string pins =
      test::read_text(std::string(STIRDEM_SOURCE_DIR) + "/examples/07_legacy_input/StirrExp1.dat");
  pins.replace(pins.find("4 ;Number of Pins"), 1, "1e20");
  std::ofstream(dir / "pins.dat") << pins;
  const auto p = test::run_stirdem("convert " + (dir / "pins.dat").string());
  EXPECT_EQ(p.exit_status, 2);
  EXPECT_NE(p.output.find("pins.dat:7: expected the number of pins (a whole number), got \"1e20\""),
            std::string::npos)
      << p.output;
}

}  // namespace
}  // namespace stirdem
