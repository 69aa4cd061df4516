// SPDX-License-Identifier: MIT
#pragma once

#include <filesystem>
#include <optional>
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
// removed, except one that holds a checkpoint (a run that can be resumed), which only
// `overwrite` removes.
class RunDirectory {
 public:
  static constexpr const char* kMarker = ".stirdem-run";
  static constexpr const char* kCheckpoint = "checkpoint.bin";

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
  // Copies a file or folder of an earlier run's directory (frames/) into this one.
  void copy_in(const std::filesystem::path& from, const std::string& name) const;

  // Where a run into `final_path` left its newest checkpoint: the run directory itself (a run
  // stopped by a signal, or finished), or the staging folder of a process that died.
  static std::optional<std::filesystem::path> resumable(const std::filesystem::path& final_path);
  // Takes a dead process's staging folder for a resume (renamed to this process's name, so
  // that no other run removes it); returns its new path.
  static std::filesystem::path take_up(const std::filesystem::path& stale,
                                       const std::filesystem::path& final_path);
  const std::filesystem::path& final_path() const { return final_; }

 private:
  std::filesystem::path final_;
  std::filesystem::path staging_;
  std::filesystem::path lock_;
  std::vector<std::filesystem::path> made_;  // the folders above it that it made, deepest first
  bool committed_ = false;
};

}  // namespace stirdem
