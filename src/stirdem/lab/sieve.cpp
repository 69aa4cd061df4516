// SPDX-License-Identifier: MIT
#include "stirdem/lab/sieve.hpp"

#include <fmt/format.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "stirdem/core/error.hpp"

namespace stirdem::lab {

namespace {

// "1180µm", "1180 um", "600 microns" -> 1180; "Under 38µm", "Pan", "-38um" -> pan.
struct SieveHeader {
  bool sieve = false;
  bool pan = false;
  double size_um = 0.0;
};

SieveHeader sieve_header(const std::string& cell) {
  SieveHeader h;
  std::string n = normalized_name(cell);
  if (n == "pan" || n.rfind("under", 0) == 0 || n.rfind("-", 0) == 0 || n.rfind("<", 0) == 0) {
    h.pan = n == "pan" || n.find("m") != std::string::npos;
    return h;
  }
  std::size_t digits = 0;
  while (digits < n.size() && (std::isdigit(static_cast<unsigned char>(n[digits])) ||
                               n[digits] == '.' || n[digits] == ','))
    ++digits;
  if (digits == 0) return h;
  std::string unit = n.substr(digits);
  if (!unit.empty() && unit.front() == ' ') unit.erase(unit.begin());
  if (unit != "µm" && unit != "um" && unit != "micron" && unit != "microns" && unit != "μm")
    return h;
  const auto v = parse_decimal(n.substr(0, digits));
  if (!v) return h;
  h.sieve = true;
  h.size_um = *v;
  return h;
}

bool is_sieve_cell(const std::string& cell) {
  return sieve_header(cell).sieve;
}

double mass_at(const Table& t, std::size_t row, std::size_t col, const std::string& name) {
  const double m = number_at(t, row, col, name);
  if (m < 0.0)
    throw InputError(fmt::format("{}expected a mass >= 0, got {}", cell_where(t, row, name), m));
  return m;
}

}  // namespace

std::vector<SieveTest> read_sieve_tests(const Table& t) {
  std::vector<SieveTest> tests;
  const std::size_t h = t.find_header_row(is_sieve_cell, 2);
  if (h < t.rows.size()) {
    const auto& header = t.rows[h];
    std::vector<std::size_t> sieve_cols;
    std::vector<double> sizes;
    int pan_col = -1;
    for (std::size_t c = 0; c < header.size(); ++c) {
      const SieveHeader s = sieve_header(header[c]);
      if (s.sieve) {
        if (pan_col >= 0)
          throw InputError(
              fmt::format("{}:{}: column \"{}\": a sieve after the pan; the pan comes last", t.file,
                          t.lines[h], header[c]));
        if (!sizes.empty() && s.size_um >= sizes.back())
          throw InputError(
              fmt::format("{}:{}: column \"{}\": sieves out of order: {:g} um after {:g} um, "
                          "expected the coarsest first",
                          t.file, t.lines[h], header[c], s.size_um, sizes.back()));
        sieve_cols.push_back(c);
        sizes.push_back(s.size_um);
      } else if (s.pan) {
        pan_col = static_cast<int>(c);
      }
    }
    if (pan_col < 0)
      throw InputError(
          fmt::format("{}:{}: no pan column (\"Under {:g}um\" or \"Pan\") after the finest sieve",
                      t.file, t.lines[h], sizes.back()));
    const int label_col = find_column(header, {"Test Number", "test", "sample"});
    const int energy_col = [&] {
      for (std::size_t c = 0; c < header.size(); ++c)
        if (normalized_name(header[c]).find("kwh/t") != std::string::npos)
          return static_cast<int>(c);
      return -1;
    }();
    const int feed_col = [&] {
      for (std::size_t c = 0; c < header.size(); ++c)
        if (normalized_name(header[c]).rfind("feed", 0) == 0) return static_cast<int>(c);
      return -1;
    }();
    for (std::size_t r = h + 1; r < t.rows.size(); ++r) {
      SieveTest test;
      test.label = label_col >= 0 && static_cast<std::size_t>(label_col) < t.rows[r].size()
                       ? t.rows[r][static_cast<std::size_t>(label_col)]
                       : std::to_string(tests.size() + 1);
      if (feed_col >= 0 && static_cast<std::size_t>(feed_col) < t.rows[r].size())
        test.feed = t.rows[r][static_cast<std::size_t>(feed_col)];
      if (energy_col >= 0) test.energy_kWh_t = number_at(t, r, energy_col, header[energy_col]);
      test.sizes_um = sizes;
      for (std::size_t c : sieve_cols) test.retained_g.push_back(mass_at(t, r, c, header[c]));
      test.pan_g = mass_at(t, r, static_cast<std::size_t>(pan_col), header[pan_col]);
      tests.push_back(test);
    }
  } else {
    // One test as two columns: size (um) and mass retained (g), the pan last.
    const auto& header = t.rows.front();
    if (header.size() < 2 || parse_decimal(header[0]))
      throw InputError(
          t.file + ":" + std::to_string(t.lines.front()) +
          ": expected a header: sieve columns (\"1180um\" ...) or two columns (size, mass)");
    SieveTest test;
    test.label = "1";
    for (std::size_t r = 1; r < t.rows.size(); ++r) {
      const std::string size_cell = t.rows[r].empty() ? "" : t.rows[r][0];
      const SieveHeader pan = sieve_header(size_cell);
      const bool is_pan =
          pan.pan || normalized_name(size_cell) == "pan" || parse_decimal(size_cell) == 0.0;
      const double mass = mass_at(t, r, 1, header[1]);
      if (is_pan) {
        if (r + 1 != t.rows.size())
          throw InputError(cell_where(t, r, header[0]) + "the pan must be the last row");
        test.pan_g = mass;
        break;
      }
      const double size = number_at(t, r, 0, header[0]);
      if (!test.sizes_um.empty() && size >= test.sizes_um.back())
        throw InputError(
            fmt::format("{}sieves out of order: {:g} um after {:g} um, expected the coarsest first",
                        cell_where(t, r, header[0]), size, test.sizes_um.back()));
      test.sizes_um.push_back(size);
      test.retained_g.push_back(mass);
      if (r + 1 == t.rows.size())
        throw InputError(fmt::format("{}:{}: no pan row (\"Pan\" or 0) after the finest sieve",
                                     t.file, t.lines[r]));
    }
    tests.push_back(test);
  }
  if (tests.empty() || tests.front().sizes_um.empty())
    throw InputError(
        fmt::format("{}:{}: a header and no sieve rows (expected a row per test, or "
                    "a row per sieve and the pan)",
                    t.file, t.lines.back()));
  for (std::size_t k = 0; k < tests.size(); ++k) {
    double total = tests[k].pan_g;
    for (double m : tests[k].retained_g) total += m;
    // (a test's own row in the many-test layout; the last row in the two-column one)
    const int line = h < t.rows.size() ? t.lines[h + 1 + k] : t.lines.back();
    if (!(total > 0.0))
      throw InputError(
          fmt::format("{}:{}: test {}: the masses sum to zero", t.file, line, tests[k].label));
  }
  return tests;
}

std::optional<double> size_at_passing(const std::vector<double>& sizes_um,
                                      const std::vector<double>& passing_pct, double percent,
                                      Interpolation interpolation) {
  for (std::size_t k = 0; k + 1 < sizes_um.size(); ++k) {
    const double p_hi = passing_pct[k], p_lo = passing_pct[k + 1];
    if (percent > p_hi || percent < p_lo || p_hi == p_lo) continue;
    const double f = (percent - p_lo) / (p_hi - p_lo);
    if (interpolation == Interpolation::linear)
      return sizes_um[k + 1] + f * (sizes_um[k] - sizes_um[k + 1]);
    return std::exp(std::log(sizes_um[k + 1]) +
                    f * (std::log(sizes_um[k]) - std::log(sizes_um[k + 1])));
  }
  return std::nullopt;
}

SieveResult analyse_sieve_test(const SieveTest& test, Interpolation interpolation) {
  SieveResult r;
  r.test = test;
  r.total_g = test.pan_g;
  for (double m : test.retained_g) r.total_g += m;
  double retained = 0.0;
  for (double m : test.retained_g) {
    r.retained_pct.push_back(100.0 * m / r.total_g);
    retained += m;
    r.passing_pct.push_back(100.0 * (1.0 - retained / r.total_g));
  }
  r.retained_pct.push_back(100.0 * test.pan_g / r.total_g);
  r.d10_um = size_at_passing(test.sizes_um, r.passing_pct, 10.0, interpolation);
  r.d50_um = size_at_passing(test.sizes_um, r.passing_pct, 50.0, interpolation);
  r.d80_um = size_at_passing(test.sizes_um, r.passing_pct, 80.0, interpolation);
  std::vector<double> lx, rr_y, ggs_y;
  for (std::size_t k = 0; k < test.sizes_um.size(); ++k) {
    const double p = r.passing_pct[k] / 100.0;
    if (p <= 0.0 || p >= 1.0) continue;
    lx.push_back(std::log(test.sizes_um[k]));
    rr_y.push_back(std::log(-std::log(1.0 - p)));
    ggs_y.push_back(std::log(p));
  }
  // ln(-ln(1 - P)) = n ln x - n ln x';  ln P = m ln x - m ln k.
  const LineFit rr = fit_line(lx, rr_y);
  const LineFit ggs = fit_line(lx, ggs_y);
  if (rr.points >= 2 && rr.slope != 0.0) {
    r.rr_exponent = rr.slope;
    r.rr_size_um = std::exp(-rr.intercept / rr.slope);
    r.rr_r_squared = rr.r_squared;
  }
  if (ggs.points >= 2 && ggs.slope != 0.0) {
    r.ggs_exponent = ggs.slope;
    r.ggs_size_um = std::exp(-ggs.intercept / ggs.slope);
    r.ggs_r_squared = ggs.r_squared;
  }
  return r;
}

std::string sieve_json(const std::vector<SieveResult>& results, Interpolation interpolation) {
  using nlohmann::json;
  auto opt = [](const std::optional<double>& v) { return v ? json(*v) : json(nullptr); };
  json tests = json::array();
  for (const SieveResult& r : results) {
    json passing = json::object();
    json retained = json::object();
    for (std::size_t k = 0; k < r.test.sizes_um.size(); ++k) {
      passing[fmt::format("{:g}", r.test.sizes_um[k])] = r.passing_pct[k];
      retained[fmt::format("{:g}", r.test.sizes_um[k])] = r.retained_pct[k];
    }
    retained["pan"] = r.retained_pct.back();
    tests.push_back(
        {{"test", r.test.label},
         {"feed", r.test.feed},
         {"energy_kWh_t", opt(r.test.energy_kWh_t)},
         {"total_g", r.total_g},
         {"d10_um", opt(r.d10_um)},
         {"d50_um", opt(r.d50_um)},
         {"d80_um", opt(r.d80_um)},
         {"passing_pct", passing},
         {"retained_pct", retained},
         {"rosin_rammler",
          {{"size_um", r.rr_size_um}, {"exponent", r.rr_exponent}, {"r_squared", r.rr_r_squared}}},
         {"gates_gaudin_schuhmann",
          {{"size_um", r.ggs_size_um},
           {"exponent", r.ggs_exponent},
           {"r_squared", r.ggs_r_squared}}}});
  }
  const json j = {{"interpolation", interpolation == Interpolation::linear ? "linear" : "log"},
                  {"tests", tests}};
  return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

}  // namespace stirdem::lab
