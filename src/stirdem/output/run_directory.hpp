// SPDX-License-Identifier: MIT
#pragma once

#include <filesystem>
#include <string>

namespace stirdem {

// A run directory written whole or not at all: files go into a staging folder beside the
// final path, which `commit` renames into place. A RunDirectory destroyed without commit
// removes its staging folder, so a failed run leaves nothing behind.
class RunDirectory {
 public:
  // Refuses (InputError) when `final_path` exists, unless `overwrite`.
  RunDirectory(std::filesystem::path final_path, bool overwrite);
  ~RunDirectory();
  RunDirectory(const RunDirectory&) = delete;
  RunDirectory& operator=(const RunDirectory&) = delete;

  // Where a file of the run is written while the run lasts.
  std::filesystem::path staged(const std::string& name) const { return staging_ / name; }
  // Writes a small file whole (temporary name, then rename).
  void write_text(const std::string& name, const std::string& text) const;
  void commit();
  const std::filesystem::path& final_path() const { return final_; }

 private:
  std::filesystem::path final_;
  std::filesystem::path staging_;
  bool overwrite_ = false;
  bool committed_ = false;
};

}  // namespace stirdem
