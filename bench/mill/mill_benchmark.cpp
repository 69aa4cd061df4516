// SPDX-License-Identifier: MIT
// The real-bead lab mill (examples/06_lab_mill_real_beads) and geometrically similar mills of
// other sizes, timed in the sampling stage exactly as `stirdem run` steps it: contacts with the
// energy ledger and contact events, walls and the rotating stirrer, integration, and the
// recorders of power and spectra.
//
//   build/release/bench/stirdem-bench                      # 8k, 31.5k, 250k beads; 1 and 2 threads
//   build/release/bench/stirdem-bench --sizes 31500 --threads 2 --json
//
// A mill of N beads is the lab mill with every length scaled by s = (N / N_lab)^(1/3), the
// speed by 1/s (the same tip speed) and the charge mass by s^3: the same beads, the same
// packing, the same kind of flow (--grow similar, the default). With --grow wide only the
// chamber, the shaft and the pins are widened, by s = (N / N_lab)^(1/2), at the same height,
// pin levels and bed depth, the speed by 1/s and the mass by s^2: a larger bed that is no
// deeper (a deeper bed is denser, and its contacts cost more per bead). Its settled, stirred
// state is prepared once and cached (--cache): filled, settled for 0.15 s and stirred for one
// revolution with the contact stiffness divided by 256 (a 16 times longer step, the same
// restitution), then brought to the real stiffness in steps of 4, and kept as a checkpoint
// (output/checkpoint_file.hpp: the whole simulation, contacts included). The timed windows start
// after
// --warmup steps at the real stiffness, so that the contacts are the real ones.
//
// Each measurement runs in its own child process, so that its peak memory is its own.

#include <fmt/format.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <toml++/toml.h>
#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>

#include "stirdem/analyze/sampling_recorders.hpp"
#include "stirdem/app/mill_job.hpp"
#include "stirdem/core/byte_stream.hpp"
#include "stirdem/core/constants.hpp"
#include "stirdem/core/error.hpp"
#include "stirdem/geometry/contact_mesh.hpp"
#include "stirdem/geometry/surface_mesh.hpp"
#include "stirdem/output/checkpoint_file.hpp"

namespace stirdem {
namespace {

using Clock = std::chrono::steady_clock;
namespace fs = std::filesystem;

// The preparation of a state: the stiffness factor to start from; the settling time (the
// fill's layers are 0.1 % of a diameter apart, so the kinetic energy stays small while the bed
// sinks into place: settle for a fixed time, by which the contact count has levelled off); the
// stirring, in revolutions, so that every size reaches the same flow state.
constexpr double kSoftening = 1.0 / 256.0;
constexpr double kSettleS = 0.15;
constexpr double kStirRevolutions = 1.0;

struct Options {
  std::vector<long> sizes{8000, 31500, 250000};
  std::vector<int> threads{1, 2};
  double particle_steps = 2e8;  // per measurement: steps = particle_steps / beads
  long warmup_steps = 500;
  int repeat = 3;
  std::string grow = "similar";  // or "wide"
  std::string cache_dir = "bench-cache";
  std::string lab_case =
      std::string(STIRDEM_SOURCE_DIR) + "/examples/06_lab_mill_real_beads/case.toml";
  bool json = false;
  std::string wear_recorders = "off";  // the fields and wear recorders: off, on, or both
  std::string slurry = "off";          // the lab's slurry (examples/10): off, on, or both
  std::string stirrer = "pins";        // the pins analytic, as a mesh, or both
  // Runs' checkpoints to time beside the sizes, each in its own case: "size" -1 the first,
  // -2 the second, ...
  std::vector<std::string> states;
};

// The slurry of the lab mill wet (examples/10_lab_mill_wet): the seed's 850 g of silica sand in
// 850 g of water, turning with the stirrer at half its speed; drag, rotational drag and films.
constexpr const char* kLabSlurry = R"(
[slurry]
solids_mass_kg = 0.85
solids_density_kg_m3 = 2670
water_mass_kg = 0.85
flow = "solid_body"
flow_speed_fraction = 0.5
rotational_drag = true
)";
// ... and with its flow solved (--slurry solved): the grid and coupling interval a case gets by
// default.
constexpr const char* kLabSolvedSlurry = R"(
[slurry]
solids_mass_kg = 0.85
solids_density_kg_m3 = 2670
water_mass_kg = 0.85
flow = "solved"
rotational_drag = true
)";

// The lab case text grown (or shrunk) to about `beads` beads: every length scaled, or, wide,
// only the lengths across the axis.
std::string scaled_case(const std::string& lab_text, long beads, const std::string& grow) {
  const bool wide = grow == "wide";
  const double volume = static_cast<double>(beads) / 31500.0;
  const double scale = wide ? std::sqrt(volume) : std::cbrt(volume);
  toml::table t = toml::parse(lab_text);
  auto times = [](toml::table& s, const std::string& key, double factor) {
    s.insert_or_assign(key, s[key].value<double>().value() * factor);
  };
  for (const char* section : {"mill", "stirrer"}) {
    toml::table& s = *t[section].as_table();
    std::vector<std::string> lengths;
    for (auto&& [key, value] : s)
      if (key.str().ends_with("_m") && value.is_number() &&
          (!wide || key.str() == "diameter_m" || key.str() == "shaft_diameter_m" ||
           key.str() == "pin_length_m"))
        lengths.emplace_back(key.str());
    for (const std::string& key : lengths) times(s, key, scale);
  }
  times(*t["stirrer"].as_table(), "speed_rpm", 1.0 / scale);
  const double mass_factor = wide ? scale * scale : scale * scale * scale;
  for (auto&& sp : *t["species"].as_array()) times(*sp.as_table(), "mass_kg", mass_factor);
  std::ostringstream out;
  out << t;
  return out.str();
}

// Fill, settle and stir at the softened stiffness, then raise the stiffness in steps of 4 (each
// rise leaves the beads near the bottom a little energy, 4x less than the one before, which
// the contacts damp within a few contact times), and save.
void prepare(const MillCase& case_in, const fs::path& path, int threads) {
  MillCase c = case_in;
  c.settings.threads = threads;
  const double omega =
      c.setup.groups[static_cast<std::size_t>(c.stirrer_group)].angular_speed_rad_s;
  const auto t0 = Clock::now();
  std::fprintf(stderr, "preparing %s (%zu beads) in %s\n", c.source.c_str(), c.particle_count(),
               path.string().c_str());
  std::unique_ptr<Simulation> last;
  for (double factor = kSoftening; factor < 1.5; factor *= 4.0) {
    factor = std::min(factor, 1.0);
    auto sim = mill_simulation(c, factor, c.settings.time_step_s / std::sqrt(factor), last.get());
    const double n = static_cast<double>(c.particle_count());
    if (!last) {
      sim->set_group_speed(c.stirrer_group, 0.0);
      fill_mill(*sim, c);
      sim->initialize();
      while (sim->time_s() < kSettleS) sim->step();
      std::fprintf(stderr, "  settled for %.3g s at %.3g x the stiffness: %.2f contacts per bead\n",
                   sim->time_s(), factor, static_cast<double>(sim->active_contacts()) / n);
      sim->set_group_speed(c.stirrer_group, omega);
      const double until = sim->time_s() + kStirRevolutions * 2.0 * pi / std::abs(omega);
      while (sim->time_s() < until) sim->step();
    } else {
      for (int k = 0; k < 400; ++k) sim->step();
    }
    std::fprintf(stderr,
                 "  %.3g x the stiffness: t = %.4g s, %.2f contacts per bead, %.3g s wall\n",
                 factor, sim->time_s(), static_cast<double>(sim->active_contacts()) / n,
                 std::chrono::duration<double>(Clock::now() - t0).count());
    last = std::move(sim);
  }
  fs::create_directories(path.parent_path());
  ByteWriter state;
  last->save(state);
  write_checkpoint(path, state.bytes());
}

struct Result {
  long beads = 0;
  bool wear_recorders = false;  // the fields and wear recorders on
  bool slurry = false;          // the lab's slurry on
  bool mesh = false;            // the stirrer as a triangle mesh of its own pins
  std::string grow;
  long steps = 0;
  int threads = 0;
  double wall_s = 0.0;
  PhaseTimes phases;
  double recorders_s = 0.0;
  std::size_t simulation_bytes = 0;
  long peak_rss_bytes = 0;
  double contacts_per_bead = 0.0;  // open contacts (bead-bead and bead-wall) at the end
  double pair_entries_per_bead = 0.0;
  double wall_entries_per_bead = 0.0;
  double steps_per_build = 0.0;
  double particle_steps_per_second() const { return beads * static_cast<double>(steps) / wall_s; }
};

nlohmann::json to_json(const Result& r) {
  const double wall = r.wall_s;
  const double rest = std::max(0.0, wall - r.phases.total() - r.recorders_s);  // step bookkeeping
  return {{"beads", r.beads},
          {"fields_and_wear", r.wear_recorders},
          {"slurry", r.slurry},
          {"mesh_stirrer", r.mesh},
          {"grow", r.grow},
          {"steps", r.steps},
          {"threads", r.threads},
          {"wall_s", wall},
          {"particle_steps_per_second", r.particle_steps_per_second()},
          {"phase_share",
           {{"neighbor_build", r.phases.neighbor_s / wall},
            {"bead_bead_contacts", r.phases.pair_contacts_s / wall},
            {"bead_wall_contacts", r.phases.wall_contacts_s / wall},
            {"integration", r.phases.integration_s / wall},
            {"coupling", r.phases.coupling_s / wall},
            {"recorders", r.recorders_s / wall},
            {"other", rest / wall}}},
          {"contacts_per_bead", r.contacts_per_bead},
          {"pair_entries_per_bead", r.pair_entries_per_bead},
          {"wall_entries_per_bead", r.wall_entries_per_bead},
          {"steps_per_neighbor_build", r.steps_per_build},
          {"peak_rss_bytes", r.peak_rss_bytes},
          {"simulation_bytes", r.simulation_bytes},
          {"simulation_bytes_per_bead", static_cast<double>(r.simulation_bytes) / r.beads}};
}

fs::path cache_path(const Options& o, long beads) {
  return fs::path(o.cache_dir) /
         fmt::format("mill_{}{}.checkpoint", o.grow == "wide" ? "wide_" : "", beads);
}

MillCase grown_case(const Options& o, long beads, bool wet = false) {
  const std::string lab_text = [&] {
    std::ifstream f(o.lab_case);
    if (!f) throw std::runtime_error("cannot read " + o.lab_case);
    return std::string(std::istreambuf_iterator<char>(f), {});
  }();
  const char* slurry = !wet ? "" : o.slurry == "solved" ? kLabSolvedSlurry : kLabSlurry;
  return parse_mill_case(scaled_case(lab_text, beads, o.grow) + slurry,
                         fmt::format("lab mill grown {} to {} beads", o.grow, beads));
}

// The case with its stirrer's shapes (shaft and pins) drawn as one triangle mesh, 64 segments
// around each, as `stirdem geometry` writes it: the mesh contacts' cost against the analytic.
MillCase with_mesh_stirrer(MillCase c) {
  Tessellation t = stirred_mill_tessellation(c.mill);
  t.segments = 64;
  SurfaceMesh joined;
  std::vector<Shape> shapes;
  for (const Shape& s : c.setup.shapes) {
    if (s.group == c.stirrer_group)
      joined.append(tessellate(s.geometry, t));
    else
      shapes.push_back(s);
  }
  shapes.push_back(Shape{"stirrer",
                         MeshShape{std::make_shared<const ContactMesh>(joined, 1e-12), "pins"},
                         c.mill.stirrer_material, c.stirrer_group});
  c.setup.shapes = shapes;
  return c;
}

// The case with the fields and the wear recorders on (their default cells) or off.
MillCase with_recorders(MillCase c, bool on) {
  c.fields.record = on;
  c.wear.record = on;
  return c;
}

// The settings to time of an off/on/both option: off, on, or each (side by side).
std::vector<bool> settings_of(const std::string& option) {
  if (option == "both") return {false, true};
  return {option == "on" || option == "solved"};
}

std::vector<bool> stirrers_of(const std::string& option) {
  return option == "both" ? std::vector<bool>{false, true} : std::vector<bool>{option == "mesh"};
}

// The slurry and stirrer settings to time a mill in: a run's state (beads < 0) only in its own.
std::vector<bool> slurries_of(const Options& o, long beads) {
  return beads < 0 ? std::vector<bool>{false} : settings_of(o.slurry);
}
std::vector<bool> stirrers_of(const Options& o, long beads) {
  return beads < 0 ? std::vector<bool>{false} : stirrers_of(o.stirrer);
}

// A grown mill loaded from its cached state and warmed up, ready for timed windows.
class TimedMill {
 public:
  TimedMill(const Options& o, long beads, int threads, bool wear_recorders, bool wet, bool mesh) {
    if (beads < 0) {
      const std::string& path = o.states.at(static_cast<std::size_t>(-beads - 1));
      // A run's own state, in its own case and stage (a stirred one: the flow it samples).
      SavedRunState saved = read_run_state(read_checkpoint(path), threads);
      if (!saved.stirred)
        throw std::runtime_error(path + ": the state of its " + saved.stage +
                                 " stage, not a stirred one");
      case_ = with_recorders(saved.run_case, wear_recorders);
      sim_ = std::move(saved.sim);
    } else {
      case_ = with_recorders(
          mesh ? with_mesh_stirrer(grown_case(o, beads, wet)) : grown_case(o, beads, wet),
          wear_recorders);
      sim_ = std::make_unique<Simulation>(case_.setup, settings(threads));
      load_prepared(o, beads, threads, wet, mesh);
    }
    Simulation& sim = *sim_;
    recorders_ = std::make_unique<SamplingRecorders>(sim, case_);
    for (long k = 0; k < o.warmup_steps; ++k) {
      sim.step();
      recorders_->on_step(sim);
    }
    result_.beads = static_cast<long>(sim.particles().size());
    result_.wear_recorders = wear_recorders;
    result_.slurry = beads < 0 ? case_.settings.slurry.present : wet;
    result_.mesh = mesh;
    result_.grow = beads < 0 ? "a run's state" : o.grow;
    result_.threads = threads;
  }

  long beads() const { return result_.beads; }

  // Times `steps` steps as `stirdem run` takes them (step, then the recorders). With `add`, the
  // window adds to the result; otherwise it replaces it where it is faster.
  void window(long steps, bool add) {
    Simulation& sim = *sim_;
    const PhaseTimes before = sim.phase_times();
    double recorders_s = 0.0;
    const auto t0 = Clock::now();
    for (long k = 0; k < steps; ++k) {
      sim.step();
      const auto t_rec = Clock::now();
      recorders_->on_step(sim);
      recorders_s += std::chrono::duration<double>(Clock::now() - t_rec).count();
    }
    const double wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
    const PhaseTimes phases = sim.phase_times() - before;
    Result& r = result_;
    if (add) {
      r.steps += steps;
      r.wall_s += wall_s;
      r.recorders_s += recorders_s;
      r.phases += phases;
    } else if (r.steps == 0 || wall_s < r.wall_s) {
      r = Result{.beads = r.beads,
                 .wear_recorders = r.wear_recorders,
                 .slurry = r.slurry,
                 .mesh = r.mesh,
                 .grow = r.grow,
                 .steps = steps,
                 .threads = r.threads,
                 .wall_s = wall_s,
                 .phases = phases,
                 .recorders_s = recorders_s};
    }
  }

  // The result with the counts at the end of the windows.
  Result result() const {
    const Simulation& sim = *sim_;
    Result r = result_;
    r.simulation_bytes = sim.memory_bytes();
    r.contacts_per_bead = static_cast<double>(sim.active_contacts()) / r.beads;
    r.pair_entries_per_bead = static_cast<double>(sim.list_entries().first) / r.beads;
    r.wall_entries_per_bead = static_cast<double>(sim.list_entries().second) / r.beads;
    r.steps_per_build = static_cast<double>(sim.step_count()) / sim.neighbor_builds();
    return r;
  }

 private:
  SimulationSettings settings(int threads) const {
    SimulationSettings s = case_.settings;
    s.threads = threads;
    return s;
  }

  // The cached state of the grown mill into sim_.
  void load_prepared(const Options& o, long beads, int threads, bool wet, bool mesh) {
    const std::string state = read_checkpoint(cache_path(o, beads));
    ByteReader in(state, cache_path(o, beads).string());
    if (!mesh) {
      sim_->load(in);
      return;
    }
    // The cached state is of the analytic stirrer: its beads go into the mesh's mill (their
    // contacts start anew; the warm-up steps settle them).
    const MillCase analytic = grown_case(o, beads, wet);
    Simulation prepared(analytic.setup, settings(threads));
    prepared.load(in);
    const ParticleStore& p = prepared.particles();
    for (std::size_t i = 0; i < p.size(); ++i)
      sim_->add_particle({p.position_m[i], p.velocity_m_s[i], p.angular_velocity_rad_s[i],
                          p.radius_m[i], p.material[i]});
  }

  MillCase case_;
  std::unique_ptr<Simulation> sim_;
  std::unique_ptr<SamplingRecorders> recorders_;
  Result result_;
};

// A cached state this build can read (one of another stirdem version, say, is prepared anew).
bool cache_is_usable(const fs::path& path) {
  if (!fs::exists(path)) return false;
  try {
    (void)read_checkpoint(path);
    return true;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s; preparing it anew\n", e.what());
    return false;
  }
}

long window_steps(const Options& o, long beads) {
  return std::max(100L, static_cast<long>(o.particle_steps / static_cast<double>(beads)));
}

// One measurement (in the child process).
Result measure(const Options& o, long beads, int threads, bool wear_recorders, bool wet,
               bool mesh) {
  TimedMill mill(o, beads, threads, wear_recorders, wet, mesh);
  // The machine is shared (a virtual machine): the best of --repeat windows is the one least
  // disturbed.
  for (int k = 0; k < o.repeat; ++k) mill.window(window_steps(o, mill.beads()), false);
  return mill.result();
}

// The sizes side by side in one process: each loaded and warmed up, then windows of each in
// turn, the order reversed every round, added up. The machine's speed changes (a shared virtual
// machine's cores run faster and slower for minutes at a time) then fall on every size alike,
// so the costs per particle-step compare where separate runs minutes apart do not.
std::vector<Result> measure_side_by_side(const Options& o, int threads) {
  std::vector<std::unique_ptr<TimedMill>> mills;
  for (long beads : o.sizes)
    for (bool on : settings_of(o.wear_recorders))
      for (bool wet : slurries_of(o, beads))
        for (bool mesh : stirrers_of(o, beads))
          mills.push_back(std::make_unique<TimedMill>(o, beads, threads, on, wet, mesh));
  for (int round = 0; round < o.repeat; ++round)
    for (std::size_t k = 0; k < mills.size(); ++k) {
      TimedMill& m = *mills[round % 2 == 0 ? k : mills.size() - 1 - k];
      m.window(window_steps(o, m.beads()), true);
    }
  std::vector<Result> results;
  for (const auto& m : mills) results.push_back(m->result());
  return results;
}

Result from_json(const nlohmann::json& j) {
  Result r;
  r.beads = j["beads"];
  r.wear_recorders = j["fields_and_wear"];
  r.slurry = j["slurry"];
  r.mesh = j["mesh_stirrer"];
  r.grow = j["grow"];
  r.steps = j["steps"];
  r.threads = j["threads"];
  r.wall_s = j["wall_s"];
  const auto& s = j["phase_share"];
  r.phases = {s["neighbor_build"].get<double>() * r.wall_s,
              s["bead_bead_contacts"].get<double>() * r.wall_s,
              s["bead_wall_contacts"].get<double>() * r.wall_s,
              s["integration"].get<double>() * r.wall_s, s.value("coupling", 0.0) * r.wall_s};
  r.recorders_s = s["recorders"].get<double>() * r.wall_s;
  r.simulation_bytes = j["simulation_bytes"];
  r.contacts_per_bead = j["contacts_per_bead"];
  r.pair_entries_per_bead = j["pair_entries_per_bead"];
  r.wall_entries_per_bead = j["wall_entries_per_bead"];
  r.steps_per_build = j["steps_per_neighbor_build"];
  return r;
}

// Runs `work` in a child process; the results' peak resident memory is the child's (wait4).
template <class Work>
std::vector<Result> in_child(Work&& work) {
  int fds[2];
  if (pipe(fds) != 0) throw std::runtime_error("pipe failed");
  const pid_t pid = fork();
  if (pid == 0) {
    close(fds[0]);
    int status = 0;
    std::string text;
    try {
      nlohmann::json all = nlohmann::json::array();
      for (const Result& r : work()) all.push_back(to_json(r));
      text = all.dump();
    } catch (const std::exception& e) {
      text = nlohmann::json{{"error", e.what()}}.dump();
      status = 1;
    }
    const ssize_t written = write(fds[1], text.data(), text.size());
    _exit(written == static_cast<ssize_t>(text.size()) ? status : 1);
  }
  close(fds[1]);
  std::string text;
  char buf[4096];
  for (ssize_t k; (k = read(fds[0], buf, sizeof buf)) > 0;)
    text.append(buf, static_cast<std::size_t>(k));
  close(fds[0]);
  int status = 0;
  rusage usage{};
  wait4(pid, &status, 0, &usage);
  const nlohmann::json j = nlohmann::json::parse(text.empty() ? "{}" : text);
  if (!j.is_array())
    throw std::runtime_error(j.value("error", std::string("the measurement process failed")));
  std::vector<Result> results;
  for (const nlohmann::json& one : j) {
    results.push_back(from_json(one));
    results.back().peak_rss_bytes = usage.ru_maxrss * 1024L;  // KiB on Linux
  }
  return results;
}

int run(int argc, char** argv) {
  Options o;
  CLI::App app{"stirdem-bench: the lab pin mill's sampling stage, particle-steps per second"};
  app.add_option("--sizes", o.sizes, "bead counts (the lab mill scaled to each)")->delimiter(',');
  app.add_option("--grow", o.grow,
                 "how the mill grows: similar (every length) or wide (across the axis only, "
                 "the same bed depth)")
      ->check(CLI::IsMember({"similar", "wide"}));
  app.add_option("--threads", o.threads, "thread counts")->delimiter(',');
  app.add_option("--particle-steps", o.particle_steps,
                 "work per measurement: steps = this / beads");
  app.add_option("--warmup", o.warmup_steps, "untimed steps at the real stiffness first");
  app.add_option("--repeat", o.repeat, "timed windows, one after another; the fastest is reported")
      ->check(CLI::PositiveNumber);
  app.add_option("--cache", o.cache_dir, "directory of the prepared states");
  app.add_option("--case", o.lab_case, "the lab mill case the sizes are scaled from");
  bool side_by_side = false;
  app.add_flag("--side-by-side", side_by_side,
               "all sizes in one process, timed in alternating windows (--repeat of each, "
               "added up), so that they compare on the same machine speed");
  app.add_flag("--json", o.json, "print JSON (one object per measurement, in an array)");
  app.add_option("--fields-and-wear", o.wear_recorders,
                 "the fields and wear recorders ([fields] and [wear] record = true, default "
                 "cells): off, on, or both (each timed; side by side, in alternating windows)")
      ->check(CLI::IsMember({"off", "on", "both"}));
  app.add_option("--slurry", o.slurry,
                 "the lab's slurry (examples/10_lab_mill_wet's [slurry]: drag, rotational drag, "
                 "squeeze films): off, on, or both (each timed; side by side, in alternating "
                 "windows), or solved (the same slurry, its flow solved on the chamber's grid: "
                 "the coupling's share is its phase)")
      ->check(CLI::IsMember({"off", "on", "both", "solved"}));
  app.add_option("--state", o.states,
                 "a run's checkpoint (checkpoint.bin of `stirdem run`, in its spin-up or "
                 "sampling; may be given more than once): time that state too, in the run's own "
                 "case, after the --sizes' (--sizes 0: the states alone)");
  app.add_option("--stirrer", o.stirrer,
                 "the stirrer: pins (analytic), mesh (its shaft and pins as 64-segment "
                 "triangle meshes, as `stirdem geometry` writes them), or both (side by side)")
      ->check(CLI::IsMember({"pins", "mesh", "both"}));
  CLI11_PARSE(app, argc, argv);
  std::erase(o.sizes, 0L);
  for (std::size_t k = 0; k < o.states.size(); ++k) o.sizes.push_back(-static_cast<long>(k) - 1);

  nlohmann::json all = nlohmann::json::array();
  if (!o.json)
    std::printf("%8s %7s %3s %8s %12s %7s %7s %7s %7s %7s %7s %9s %10s %9s\n", "beads", "steps",
                "thr", "wall_s", "p-steps/s", "neigh", "pairs", "walls", "integr", "record",
                "other", "contacts", "peak_MiB", "sim_B/bead");
  for (long beads : o.sizes) {
    // Prepared in a process of its own, so that the measurements' peak memory is theirs.
    if (beads > 0 && !cache_is_usable(cache_path(o, beads))) {
      const int threads = *std::max_element(o.threads.begin(), o.threads.end());
      in_child([&] {
        prepare(grown_case(o, beads), cache_path(o, beads), threads);
        return std::vector<Result>{};
      });
    }
  }
  auto report = [&](const Result& r) {
    nlohmann::json j = to_json(r);
    j["side_by_side"] = side_by_side;
    all.push_back(j);
    if (o.json) return;
    const auto& s = j["phase_share"];
    std::printf(
        "%8ld %7ld %3d %8.2f %12.4g %6.1f%% %6.1f%% %6.1f%% %6.1f%% %6.1f%% %6.1f%% %9.2f %10.1f "
        "%9.0f\n",
        r.beads, r.steps, r.threads, r.wall_s, r.particle_steps_per_second(),
        100 * s["neighbor_build"].get<double>(), 100 * s["bead_bead_contacts"].get<double>(),
        100 * s["bead_wall_contacts"].get<double>(), 100 * s["integration"].get<double>(),
        100 * s["recorders"].get<double>(), 100 * s["other"].get<double>(), r.contacts_per_bead,
        r.peak_rss_bytes / 1048576.0, j["simulation_bytes_per_bead"].get<double>());
    std::printf(
        "%8s per bead: %.2f pair and %.2f shape list entries; a rebuild every %.0f steps (grown "
        "%s)%s%s%s%s\n",
        "", r.pair_entries_per_bead, r.wall_entries_per_bead, r.steps_per_build, r.grow.c_str(),
        r.wear_recorders ? "; fields and wear recorded" : "", r.slurry ? "; wet" : "",
        r.mesh ? "; mesh stirrer" : "",
        r.phases.coupling_s > 0.0
            ? (std::string("; the coupling (a solved slurry's fluid) ") +
               std::to_string(100.0 * s["coupling"].get<double>()).substr(0, 5) + "%")
                  .c_str()
            : "");
    std::fflush(stdout);
  };
  for (int threads : o.threads) {
    if (!side_by_side) {
      for (long beads : o.sizes)
        for (bool on : settings_of(o.wear_recorders))
          for (bool wet : slurries_of(o, beads))
            for (bool mesh : stirrers_of(o, beads))
              report(in_child(
                  [&] { return std::vector{measure(o, beads, threads, on, wet, mesh)}; })[0]);
      continue;
    }
    const std::vector<Result> results = in_child([&] { return measure_side_by_side(o, threads); });
    for (const Result& r : results) report(r);
    if (o.json) continue;
    std::printf(
        "%8s side by side, %d windows each (peak_MiB: all sizes in one process); time a "
        "particle-step:",
        "", o.repeat);
    for (const Result& r : results)
      std::printf(" %.1f ns (%.2fx)", 1e9 / r.particle_steps_per_second(),
                  results[0].particle_steps_per_second() / r.particle_steps_per_second());
    std::printf("\n");
    std::fflush(stdout);
  }
  if (o.json) std::printf("%s\n", all.dump(2).c_str());
  return 0;
}

}  // namespace
}  // namespace stirdem

int main(int argc, char** argv) {
  try {
    return stirdem::run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "stirdem-bench: %s\n", e.what());
    return 1;
  }
}
