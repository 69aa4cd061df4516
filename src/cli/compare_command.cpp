// SPDX-License-Identifier: MIT
// stirdem compare: simulated power against measured power.

#include <fmt/format.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "cli/commands.hpp"
#include "stirdem/case/case_reader.hpp"
#include "stirdem/core/error.hpp"
#include "stirdem/lab/mill_log.hpp"
#include "stirdem/lab/table.hpp"

namespace stirdem::cli {

void add_compare_command(CLI::App& app, int& exit_status) {
  auto* cmd =
      app.add_subcommand("compare", "simulated power (summary.json) against measured power");
  auto sims = std::make_shared<std::vector<std::string>>();
  auto measured = std::make_shared<std::string>();
  auto log = std::make_shared<std::string>();
  auto json_out = std::make_shared<bool>(false);
  cmd->add_option("--sim", *sims, "a run's summary.json (or its run directory); repeat for several")
      ->required();
  cmd->add_option("--measured-W", *measured, "measured power(s), one for all runs or one per run");
  cmd->add_option("--log", *log, "a mill log: its steady mean power is the measurement");
  cmd->add_flag("--json", *json_out, "print JSON");
  cmd->callback([=, &exit_status] {
    std::vector<double> exp;
    std::string exp_source;
    if (!log->empty()) {
      const lab::MillLogAnalysis a = lab::analyse_mill_log(lab::read_table(*log), {});
      exp.push_back(a.steady.power_mean_W);
      exp_source = fmt::format("{} (steady mean from {:.0f} s)", *log, a.steady.from_s);
    } else if (!measured->empty()) {
      exp = lab::parse_decimal_list(*measured, "--measured-W");
      exp_source = "--measured-W";
    } else {
      throw InputError("compare: give --measured-W or --log");
    }
    if (exp.size() != 1 && exp.size() != sims->size())
      throw InputError(fmt::format("--measured-W: {} values for {} runs; give one, or one per run",
                                   exp.size(), sims->size()));
    nlohmann::json rows = nlohmann::json::array();
    std::string table = fmt::format("{:<28} {:>12} {:>18} {:>12} {:>16}\n", "run", "measured W",
                                    "simulated W", "deviation %", "not by contacts W");
    for (std::size_t k = 0; k < sims->size(); ++k) {
      std::filesystem::path path = (*sims)[k];
      if (std::filesystem::is_directory(path)) path /= "summary.json";
      nlohmann::json s;
      try {
        s = nlohmann::json::parse(read_file_text(path.string(), "run summary"));
      } catch (const nlohmann::json::exception& e) {
        throw InputError(path.string() + ": not a run summary (JSON): " + e.what());
      }
      if (!s.contains("power_mean_W"))
        throw InputError(path.string() + ": not a mill run's summary (no power_mean_W)");
      const double sim = s["power_mean_W"].get<double>();
      const double sem = s.value("power_sem_W", 0.0);
      const double e = exp.size() == 1 ? exp[0] : exp[k];
      const double deviation = (e - sim) / e * 100.0;
      const std::string label = path.parent_path().filename().string();
      rows.push_back({{"run", label},
                      {"measured_W", e},
                      {"simulated_W", sim},
                      {"simulated_sem_W", sem},
                      {"deviation_pct", deviation},
                      {"not_explained_by_contacts_W", e - sim}});
      table += fmt::format("{:<28} {:>12.4g} {:>10.4g} +- {:<5.2g} {:>12.1f} {:>16.4g}\n", label, e,
                           sim, sem, deviation, e - sim);
    }
    table +=
        "deviation = (measured - simulated) / measured x 100; the power not explained by the "
        "contacts\n"
        "is what the slurry takes when the simulation has none (stirdem does not simulate slurry "
        "yet)\n";
    const nlohmann::json j = {{"measured_from", exp_source}, {"comparisons", rows}};
    fmt::print("{}", *json_out ? j.dump(2) + "\n" : table);
    exit_status = 0;
  });
}

}  // namespace stirdem::cli
