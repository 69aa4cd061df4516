// SPDX-License-Identifier: MIT
#include "stirdem/case/case_reader.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include "stirdem/case/mesh_file.hpp"
#include "stirdem/contact/contact_law_registry.hpp"

namespace stirdem {

SourceLocation location_of(const toml::node& node, const std::string& file) {
  const toml::source_position pos = node.source().begin;
  return {file, static_cast<int>(pos.line), static_cast<int>(pos.column)};
}

toml::table parse_toml(std::string_view text, const std::string& source) {
  try {
    return toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    const SourceLocation loc{source, static_cast<int>(e.source().begin.line),
                             static_cast<int>(e.source().begin.column)};
    throw InputError(loc.prefix() + "not valid TOML: " + std::string(e.description()));
  }
}

Vec3 unit_vector(const OptionValues& v, const std::string& key) {
  const Vec3 a = v.vector3(key);
  if (norm(a) == 0.0) throw InputError(v.where(key) + "expected a non-zero direction");
  return normalized(a);
}

std::filesystem::path case_directory(const std::string& source) {
  // (A source with overrides reads "case.toml --set key=value ...".)
  return std::filesystem::path(source.substr(0, source.find(" --set "))).parent_path();
}

MeshShape read_mesh_shape(const OptionValues& v, const std::string& case_path) {
  const std::string& file = v.text("file");
  const std::filesystem::path path = case_directory(case_path) / std::filesystem::path(file);
  MeshPlacement how;
  how.scale = metres_per_unit(v.text("units"));
  how.rotation_deg = v.vector3("rotate_deg");
  how.translation_m = v.vector3("translate_m");
  try {
    SurfaceMesh mesh = placed(read_mesh_file(path.lexically_normal().string()), how);
    const Vec3 lo = mesh.points_m.front();
    double extent = 0.0;
    for (const Vec3& x : mesh.points_m) extent = std::max(extent, norm(x - lo));
    // (Vertices closer than a billionth of the mesh are one: a file's rounding.)
    return MeshShape{std::make_shared<const ContactMesh>(mesh, 1e-9 * extent), file};
  } catch (const InputError& e) {
    throw InputError(v.where("file") + e.what());
  }
}

namespace {

// Reads the contact options of one table into a spec, starting from `base`.
ContactSpec contact_spec(const OptionValues& v, ContactSpec base) {
  const auto slot_value = [&](const char* option) {
    return law_entry(option, v.text(option)).value;
  };
  if (v.has("law")) base.law = static_cast<NormalLaw>(slot_value("law"));
  if (v.has("normal_stiffness_N_m")) base.normal_stiffness_N_m = v.real("normal_stiffness_N_m");
  if (v.has("tangential_stiffness_N_m"))
    base.tangential_stiffness_N_m = v.real("tangential_stiffness_N_m");
  if (v.has("tangential_stiffness_ratio"))
    base.tangential_stiffness_ratio = v.real("tangential_stiffness_ratio");
  if (v.has("restitution")) base.restitution = v.real("restitution");
  if (v.has("sliding_friction")) base.sliding_friction = v.real("sliding_friction");
  if (v.has("tangential_damping"))
    base.tangential_damping = static_cast<TangentialDamping>(slot_value("tangential_damping"));
  if (v.has("tangential_damping_ratio"))
    base.tangential_damping_ratio = v.real("tangential_damping_ratio");
  if (v.has("rolling")) base.rolling = static_cast<RollingModel>(slot_value("rolling"));
  if (v.has("rolling_friction")) base.rolling_friction = v.real("rolling_friction");
  if (v.has("rolling_damping_ratio")) base.rolling_damping_ratio = v.real("rolling_damping_ratio");
  if (v.has("limit_normal_force")) base.limit_normal_force = v.boolean("limit_normal_force");
  if (v.has("convention"))
    base.convention = static_cast<ContactConvention>(slot_value("convention"));
  return base;
}

}  // namespace

CaseReader::CaseReader(const toml::table& root, std::string source, CaseKind kind)
    : root_(root), source_(std::move(source)), kind_(kind) {}

void CaseReader::check_top_level() const {
  std::vector<std::string> names;
  for (const TableSpec& t : case_schema(kind_))
    if (t.name.find('.') == std::string::npos) names.push_back(t.name);
  for (const auto& [key, node] : root_) {
    const std::string k(key.str());
    if (std::find(names.begin(), names.end(), k) != names.end()) continue;
    const std::string near = nearest_key(k, names);
    const SourceLocation loc{source_, static_cast<int>(key.source().begin.line),
                             static_cast<int>(key.source().begin.column)};
    throw InputError(fmt::format("{}unknown table \"{}\"{}", loc.prefix(), k,
                                 near.empty() ? "" : " (did you mean \"" + near + "\"?)"));
  }
}

OptionValues CaseReader::single(const std::string& name, bool required) {
  const TableSpec& spec = case_table(kind_, name);
  const toml::node* node = root_.get(name);
  if (node == nullptr) {
    if (required)
      throw InputError(fmt::format("{}missing table [{}]", SourceLocation{source_}.prefix(), name));
    return read_options(toml::table{}, spec, source_, name);
  }
  if (!node->is_table())
    throw InputError(fmt::format("{}{}: expected a table [{}]",
                                 location_of(*node, source_).prefix(), name, name));
  return read_options(*node->as_table(), spec, source_, name);
}

std::vector<OptionValues> CaseReader::array(const toml::table& parent, const std::string& key,
                                            const std::string& spec_name) {
  std::vector<OptionValues> out;
  const toml::node* node = parent.get(key);
  if (node == nullptr) return out;
  const toml::array* arr = node->as_array();
  if (arr == nullptr || !arr->is_array_of_tables())
    throw InputError(fmt::format("{}{}: expected an array of tables [[{}]]",
                                 location_of(*node, source_).prefix(), spec_name, spec_name));
  std::size_t k = 0;
  for (const toml::node& element : *arr)
    out.push_back(read_options(*element.as_table(), case_table(kind_, spec_name), source_,
                               fmt::format("{}[{}]", spec_name, k++)));
  return out;
}

int CaseReader::add_material(const Material& m, const OptionValues& v) {
  if (material_of_name_.count(m.name))
    throw InputError(v.where("name") + "a second material named \"" + m.name + "\"");
  const int index = static_cast<int>(materials_.size());
  material_of_name_[m.name] = index;
  materials_.push_back(m);
  material_tables_.push_back(v);
  return index;
}

int CaseReader::ensure_material(const Material& m) {
  const auto it = material_of_name_.find(m.name);
  if (it != material_of_name_.end()) return it->second;
  const int index = static_cast<int>(materials_.size());
  material_of_name_[m.name] = index;
  materials_.push_back(m);
  OptionValues built_in(&case_table(kind_, "material"), SourceLocation{source_});
  built_in.set("youngs_modulus_Pa", m.youngs_modulus_Pa, {});
  built_in.set("poisson_ratio", m.poisson_ratio, {});
  material_tables_.push_back(built_in);
  return index;
}

void read_wear_properties(Material& m, const OptionValues& v) {
  m.hardness_Pa = v.optional_real("hardness_Pa").value_or(0.0);
  m.archard_coefficient = v.optional_real("archard_coefficient").value_or(0.0);
}

void CaseReader::read_materials() {
  for (const OptionValues& v : array(root_, "material", "material")) {
    Material m;
    m.name = v.text("name");
    m.density_kg_m3 = v.real("density_kg_m3");
    m.youngs_modulus_Pa = v.optional_real("youngs_modulus_Pa").value_or(0.0);
    m.poisson_ratio = v.optional_real("poisson_ratio").value_or(0.0);
    read_wear_properties(m, v);
    add_material(m, v);
    tables_.push_back(v);
  }
}

int CaseReader::material_index(const OptionValues& v, const std::string& key,
                               const std::string& name) const {
  const auto it = material_of_name_.find(name);
  if (it == material_of_name_.end())
    throw InputError(v.where(key) + "no material named \"" + name + "\"");
  return it->second;
}

ContactTable CaseReader::read_contacts() {
  toml::table contact;
  if (const toml::node* node = root_.get("contact")) {
    if (!node->is_table())
      throw InputError(location_of(*node, source_).prefix() +
                       "contact: expected a table [contact]");
    contact = *node->as_table();
  }
  toml::table without_pairs = contact;
  without_pairs.erase("pair");
  const OptionValues defaults =
      read_options(without_pairs, case_table(kind_, "contact"), source_, "contact");
  tables_.push_back(defaults);
  const ContactSpec base = contact_spec(defaults, ContactSpec{});
  std::vector<ContactOverride> overrides;
  for (const OptionValues& v : array(contact, "pair", "contact.pair")) {
    const auto [a, b] = v.text_pair("materials");
    overrides.push_back({material_index(v, "materials", a), material_index(v, "materials", b),
                         contact_spec(v, base)});
    if (overrides.back().spec.law != base.law)
      throw InputError(v.where("law") + "every pair must use the same law in one run");
    tables_.push_back(v);
  }
  if (base.law == NormalLaw::hertz) {
    for (std::size_t m = 0; m < materials_.size(); ++m) {
      const OptionValues& v = material_tables_[m];
      if (!v.has("youngs_modulus_Pa") || !v.has("poisson_ratio"))
        throw InputError(v.where("") +
                         "the Hertz-Mindlin law needs youngs_modulus_Pa and "
                         "poisson_ratio of \"" +
                         materials_[m].name + "\"");
    }
  }
  return build_contact_table(materials_, base, overrides);
}

std::string format_resolved_tables(const std::vector<OptionValues>& tables,
                                   const std::map<std::string, std::string>& filled) {
  std::string out;
  for (const OptionValues& t : tables) {
    const TableSpec& spec = t.spec();
    out +=
        spec.is_array ? fmt::format("\n[[{}]]\n", spec.name) : fmt::format("\n[{}]\n", spec.name);
    for (const OptionSpec& o : spec.options) {
      std::string value;
      if (t.has(o.key)) {
        value = format_option_value(t.values().at(o.key));
      } else if (const auto it = filled.find(spec.name + "." + o.key); it != filled.end()) {
        value = it->second;
      } else {
        continue;
      }
      out += fmt::format("{} = {}{}\n", o.key, value, o.unit.empty() ? "" : "  # " + o.unit);
    }
  }
  return out;
}

}  // namespace stirdem
