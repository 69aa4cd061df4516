// SPDX-License-Identifier: MIT
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace stirdem {

// A run directory written whole or not at all: files go into a staging folder beside the
// final path, which `commit` renames into place. A RunDirectory destroyed without commit
// removes its staging folder, so a failed run leaves nothing behind.
//
// Safe to point anywhere: every run directory holds a marker file (kMarker), and `overwrite`
// replaces only a directory that has one (or, made before the marker, a case.resolved.toml and
// a summary.json), never the current directory or one above it, nor one
// that holds a path in `keep` (the case file). The new directory is complete before the old one
// goes. A lock file beside it (`.<name>.lock`, with the writer's process id) refuses a second
// run into the same place while the first lives; the staging folders of dead processes are
// removed.
class RunDirectory {
 public:
  static constexpr const char* kMarker = ".stirdem-run";

  // Refuses (InputError) when `final_path` exists, unless `overwrite` and it is a run directory
  // that may be replaced.
  RunDirectory(std::filesystem::path final_path, bool overwrite,
               std::vector<std::filesystem::path> keep = {});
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
  std::filesystem::path lock_;
  std::vector<std::filesystem::path> made_;  // the folders above it that it made, deepest first
  bool committed_ = false;
};

}  // namespace stirdem
