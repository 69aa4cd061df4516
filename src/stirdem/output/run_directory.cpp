// SPDX-License-Identifier: MIT
#include "stirdem/output/run_directory.hpp"

#include <unistd.h>

#include <fstream>

#include "stirdem/core/error.hpp"

namespace stirdem {

namespace fs = std::filesystem;

RunDirectory::RunDirectory(fs::path final_path, bool overwrite)
    : final_(std::move(final_path)), overwrite_(overwrite) {
  if (fs::exists(final_) && !overwrite_)
    throw InputError(final_.string() +
                     ": the run directory exists (use --overwrite to replace it)");
  const fs::path parent = final_.has_parent_path() ? final_.parent_path() : fs::path(".");
  fs::create_directories(parent);
  staging_ = parent / ("." + final_.filename().string() + ".partial-" + std::to_string(getpid()));
  fs::remove_all(staging_);
  fs::create_directory(staging_);
}

RunDirectory::~RunDirectory() {
  if (!committed_) {
    std::error_code ignored;
    fs::remove_all(staging_, ignored);
  }
}

void RunDirectory::write_text(const std::string& name, const std::string& text) const {
  const fs::path tmp = staging_ / (name + ".tmp");
  {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    if (!out) throw std::runtime_error("cannot write " + tmp.string());
  }
  fs::rename(tmp, staging_ / name);
}

void RunDirectory::commit() {
  if (fs::exists(final_)) fs::remove_all(final_);
  fs::rename(staging_, final_);
  committed_ = true;
}

}  // namespace stirdem
