// SPDX-License-Identifier: MIT
#include "stirdem/case/legacy_input.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <sstream>
#include <vector>

#include "stirdem/core/error.hpp"

namespace stirdem {

namespace {

enum class Kind { number, integer, text };

struct Field {
  const char* what;  // as the seed's comment names it
  Kind kind;
};

// The lines of legacy_input_StirrExp1.dat, in order.
constexpr Field fields[] = {
    {"crusher diameter (m)", Kind::number},
    {"crusher height (m)", Kind::number},
    {"shaft diameter (m)", Kind::number},
    {"shaft length (m)", Kind::number},
    {"pin length (m)", Kind::number},
    {"pin diameter (m)", Kind::number},
    {"number of pins", Kind::integer},
    {"distance of the uppermost pin from the top (m)", Kind::number},
    {"distance between pin centres (m)", Kind::number},
    {"pin phase angle difference (deg)", Kind::number},
    {"rotation speed (rpm)", Kind::number},
    {"media mass (kg)", Kind::number},
    {"feed sample mass (kg)", Kind::number},
    {"upper media diameter (m)", Kind::number},
    {"lower media diameter (m)", Kind::number},
    {"media density (kg/m3)", Kind::number},
    {"upper particle diameter (m)", Kind::number},
    {"lower particle diameter (m)", Kind::number},
    {"particle density (kg/m3)", Kind::number},
    {"energy scale (J)", Kind::number},
    {"energy sampling interval (s)", Kind::number},
    {"frame sampling interval (s)", Kind::number},
    {"experiment run time (s)", Kind::number},
    {"general coefficient of restitution", Kind::number},
    {"ball friction", Kind::number},
    {"wall friction", Kind::number},
    {"file name", Kind::text},
    {"type (0 demo, 1 actual)", Kind::integer},
};
constexpr std::size_t field_count = sizeof(fields) / sizeof(fields[0]);

std::string trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(" \t\r");
  return std::string(s.substr(b, e - b + 1));
}

// Parses the whole text as a number, without the locale ("0.2", ".180", "404").
bool parse_number(const std::string& text, double& value) {
  if (text.empty()) return false;
  const char* begin = text.data();
  const char* end = begin + text.size();
  const auto r = std::from_chars(begin, end, value);
  return r.ec == std::errc() && r.ptr == end && std::isfinite(value);
}

}  // namespace

std::string convert_legacy_input(std::string_view text, const std::string& source) {
  std::size_t read = 0;  // fields read so far
  std::istringstream in{std::string(text)};
  std::string line;
  std::size_t line_number = 0;
  std::vector<double> numbers(field_count, 0.0);
  std::string file_name;
  while (std::getline(in, line) && read < field_count) {
    ++line_number;
    if (trim(line).empty()) {
      throw InputError(fmt::format("{}:{}: expected the {}, got an empty line", source, line_number,
                                   fields[line_number - 1].what));
    }
    const std::string value = trim(std::string_view(line).substr(0, line.find(';')));
    const Field& f = fields[read];
    if (f.kind == Kind::text) {
      if (value.empty())
        throw InputError(fmt::format("{}:{}: expected the {}, got nothing before ';'", source,
                                     line_number, f.what));
      file_name = value;
    } else {
      double v = 0.0;
      // (A whole number fits a 32-bit count: 1e20 pins is a typo, not a stirrer.)
      if (!parse_number(value, v) || !std::isfinite(v) ||
          (f.kind == Kind::integer && (v != std::floor(v) || std::abs(v) > 2147483647.0)))
        throw InputError(
            fmt::format("{}:{}: expected the {} ({}), got \"{}\"", source, line_number, f.what,
                        f.kind == Kind::integer ? "a whole number" : "a number", value));
      numbers[read] = v;
    }
    ++read;
  }
  if (read < field_count)
    throw InputError(fmt::format("{}:{}: the file ends here; expected line {} with the {}", source,
                                 line_number, read + 1, fields[read].what));
  const auto& n = numbers;
  const int type = static_cast<int>(n[27]);
  if (type != 0 && type != 1)
    throw InputError(
        fmt::format("{}:{}: expected the type (0 demo, 1 actual), got {}", source, 28, type));
  const bool actual = type == 1;

  std::string out = fmt::format(
      "# Converted by `stirdem convert` from {} (run \"{}\").\n"
      "# Not in the legacy input and set here: the lid (on), the normal stiffness (the study's\n"
      "# 1e7 N/m) and steel for the chamber and the stirrer.\n",
      source, file_name);
  out += fmt::format(
      "\n[mill]\ndiameter_m = {}\nheight_m = {}\nlid = true\nwall_material = \"steel\"\n", n[0],
      n[1]);
  out += fmt::format(
      "\n[stirrer]\nkind = \"pins\"\nshaft_diameter_m = {}\nshaft_length_m = {}\npin_count = {}\n"
      "pin_diameter_m = {}\npin_length_m = {}\nfirst_pin_from_top_m = {}\npin_spacing_m = {}\n"
      "pin_phase_deg = {}\nspeed_rpm = {}\nmaterial = \"steel\"\n",
      n[2], n[3], static_cast<long long>(n[6]), n[5], n[4], n[7], n[8], n[9], n[10]);
  out += fmt::format(
      "\n[[species]]\nname = \"media\"\nrole = \"media\"\ndensity_kg_m3 = {}\n"
      "diameter_range_m = [{}, {}]\nmass_kg = {}\n",
      n[15], n[14], n[13], n[11]);
  if (n[12] > 0.0)
    out += fmt::format(
        "\n[[species]]\nname = \"feed\"\nrole = \"feed\"\ndensity_kg_m3 = {}\n"
        "diameter_range_m = [{}, {}]\nmass_kg = {}\n",
        n[18], n[17], n[16], n[12]);
  out += fmt::format(
      "\n[contact]\nlaw = \"linear\"\nnormal_stiffness_N_m = 1e7\nrestitution = {}\n"
      "sliding_friction = {}\n",
      n[23], n[24]);
  for (const char* species : {"media", "feed"}) {
    if (std::string(species) == "feed" && n[12] <= 0.0) continue;
    out +=
        fmt::format("\n[[contact.pair]]\nmaterials = [\"{}\", \"steel\"]\nsliding_friction = {}\n",
                    species, n[25]);
  }
  out += fmt::format("\n[run]\nmode = \"{}\"\n", actual ? "actual" : "demo");
  if (actual)
    out += fmt::format("sampling_s = {}\n", n[22]);
  else
    out += fmt::format("# experiment run time {} s: a demo run samples its default revolutions\n",
                       n[22]);
  out += fmt::format(
      "\n[output]\nspectrum_classes = \"linear\"\nclass_width_J = {}\npower_interval_s = {}\n"
      "frame_interval_s = {}\n",
      n[19], n[20], n[21]);
  return out;
}

}  // namespace stirdem
