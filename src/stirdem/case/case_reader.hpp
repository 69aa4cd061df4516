// SPDX-License-Identifier: MIT
#pragma once

// What reading a scene and a mill case share: the top-level tables, [[material]], [contact]
// and [[contact.pair]], and the resolved-case writer. Internal to case/.

#include <toml++/toml.h>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include <filesystem>
#include "stirdem/case/case_schema.hpp"
#include "stirdem/case/option_table.hpp"
#include "stirdem/contact/contact_model.hpp"
#include "stirdem/core/text_file.hpp"
#include "stirdem/geometry/shape.hpp"
#include "stirdem/particles/material.hpp"

namespace stirdem {

SourceLocation location_of(const toml::node& node, const std::string& file);
toml::table parse_toml(std::string_view text, const std::string& source);
Vec3 unit_vector(const OptionValues& v, const std::string& key);
// The folder of the case file a source names: the files a case names are relative to it.
std::filesystem::path case_directory(const std::string& source);
// A meshed shape from a table's file (relative to the case file `case_path`), units,
// rotate_deg and translate_m: an error in the file names the key's line and the file.
MeshShape read_mesh_shape(const OptionValues& v, const std::string& case_path);
// A material's Archard constants (hardness_Pa, archard_coefficient), where given.
void read_wear_properties(Material& m, const OptionValues& v);

class CaseReader {
 public:
  CaseReader(const toml::table& root, std::string source, CaseKind kind);

  // Every top-level key names a table of this kind of case.
  void check_top_level() const;
  OptionValues single(const std::string& name, bool required);
  std::vector<OptionValues> array(const toml::table& parent, const std::string& key,
                                  const std::string& spec_name);
  // A material for particles or walls; `v` is where it was defined (for messages).
  int add_material(const Material& m, const OptionValues& v);
  // Adds a material of this name if none has it (built-in defaults such as steel).
  int ensure_material(const Material& m);
  void read_materials();
  int material_index(const OptionValues& v, const std::string& key, const std::string& name) const;
  // Reads [contact] and [[contact.pair]] and resolves the contact table.
  ContactTable read_contacts();

  const std::vector<Material>& materials() const { return materials_; }
  const std::string& source() const { return source_; }
  const toml::table& root() const { return root_; }
  // The tables read so far, in file order, for the resolved case.
  std::vector<OptionValues>& tables() { return tables_; }

 private:
  const toml::table& root_;
  std::string source_;
  CaseKind kind_;
  std::vector<Material> materials_;
  std::vector<OptionValues> material_tables_;
  std::map<std::string, int> material_of_name_;
  std::vector<OptionValues> tables_;
};

// TOML of the option tables, every option as used; `filled` supplies values the reader
// worked out for options left unset (the time step, a skin), keyed "table.key".
std::string format_resolved_tables(const std::vector<OptionValues>& tables,
                                   const std::map<std::string, std::string>& filled);

}  // namespace stirdem
