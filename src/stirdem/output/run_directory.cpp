// SPDX-License-Identifier: MIT
#include "stirdem/output/run_directory.hpp"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <fstream>
#include <optional>
#include <string>

#include "stirdem/core/error.hpp"
#include "stirdem/output/file_text.hpp"

namespace stirdem {

namespace fs = std::filesystem;

namespace {

bool process_alive(long pid) {
  return pid > 0 && (kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM);
}

// True when `inner` is `outer` or lies inside it (both made absolute, without symlinks).
bool is_within(const fs::path& inner, const fs::path& outer) {
  const fs::path a = fs::weakly_canonical(fs::absolute(inner));
  const fs::path b = fs::weakly_canonical(fs::absolute(outer));
  auto ia = a.begin();
  for (auto ib = b.begin(); ib != b.end(); ++ib, ++ia)
    if (ia == a.end() || *ia != *ib) return false;
  return true;
}

// Takes the lock file, or says who holds it. A lock of a dead process is taken over.
void take_lock(const fs::path& lock, const fs::path& final) {
  for (int attempt = 0; attempt < 2; ++attempt) {
    const int fd = open(lock.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0644);
    if (fd >= 0) {
      const std::string pid = std::to_string(getpid()) + "\n";
      const bool written = write(fd, pid.data(), pid.size()) == static_cast<ssize_t>(pid.size());
      close(fd);
      if (!written) throw std::runtime_error("cannot write " + lock.string());
      return;
    }
    if (errno != EEXIST)
      throw InputError(final.string() + ": cannot create its lock file " + lock.string() +
                       " (is the directory writable?)");
    long holder = 0;
    std::ifstream(lock) >> holder;
    if (process_alive(holder))
      throw InputError(final.string() + ": another run (process " + std::to_string(holder) +
                       ") is writing this run directory (lock " + lock.string() + ")");
    std::error_code ignored;
    fs::remove(lock, ignored);
  }
  throw InputError(final.string() + ": cannot take the lock " + lock.string());
}

// The folders a process leaves beside a run directory while it writes it: its staging folder
// (`.<name>.partial-<pid>`) and, while it resumes, the staging folder it took up
// (`.<name>.resume-<pid>`). f(path, pid) for each.
template <class F>
void for_each_side_folder(const fs::path& parent, const std::string& name, F&& f) {
  std::error_code ec;
  std::vector<std::pair<fs::path, long>> found;
  for (const auto& entry : fs::directory_iterator(parent, ec)) {
    const std::string file = entry.path().filename().string();
    for (const std::string& prefix : {"." + name + ".partial-", "." + name + ".resume-"}) {
      if (file.rfind(prefix, 0) != 0) continue;
      const std::string pid = file.substr(prefix.size());
      if (pid.empty() || pid.size() > 9 || pid.find_first_not_of("0123456789") != std::string::npos)
        continue;
      found.emplace_back(entry.path(), std::stol(pid));
    }
  }
  for (const auto& [path, pid] : found) f(path, pid);
}

// The folders of processes that died (killed, power cut) are removed; one that holds a
// checkpoint is a run that can go on, removed only by --overwrite.
void remove_stale_staging(const fs::path& parent, const std::string& name, const fs::path& final,
                          bool overwrite) {
  for_each_side_folder(parent, name, [&](const fs::path& path, long pid) {
    if (process_alive(pid)) return;
    if (!overwrite && fs::exists(path / RunDirectory::kCheckpoint))
      throw InputError(final.string() +
                       ": a run into it stopped without finishing and left a "
                       "checkpoint (" +
                       path.string() + "): go on with `stirdem run --resume " + final.string() +
                       "`, or start afresh with --overwrite");
    std::error_code ec;
    fs::remove_all(path, ec);
  });
}

}  // namespace

RunDirectory::RunDirectory(fs::path final_path, bool overwrite, std::vector<fs::path> keep)
    : final_(std::move(final_path)) {
  if (!final_.empty() && final_.filename().empty()) final_ = final_.parent_path();  // "runs/x/"
  const std::string name = final_.filename().string();
  if (final_.empty() || name == "." || name == "..")
    throw InputError("'" + final_.string() +
                     "': the current directory or one above it; give the name of a run directory "
                     "to make");
  if (fs::exists(final_)) {
    if (!overwrite)
      throw InputError(final_.string() +
                       ": the run directory exists (use --overwrite to replace it)");
    if (is_within(fs::current_path(), final_))
      throw InputError(final_.string() +
                       ": is the current directory or holds it; --overwrite replaces only a run "
                       "directory");
    for (const fs::path& k : keep)
      if (!k.empty() && is_within(k, final_))
        throw InputError(final_.string() + ": holds " + k.string() +
                         "; --overwrite would remove it");
    // (A run directory of a stirdem from before the marker: its case.resolved.toml and
    // summary.json.)
    const bool marked =
        fs::exists(final_ / kMarker) ||
        (fs::exists(final_ / "case.resolved.toml") && fs::exists(final_ / "summary.json"));
    if (!fs::is_directory(final_) || !marked)
      throw InputError(final_.string() + ": not a stirdem run directory (it has no " + kMarker +
                       "); --overwrite replaces only those");
  }
  const fs::path parent = final_.has_parent_path() ? final_.parent_path() : fs::path(".");
  // The folders this run makes above it go again if it fails (no empty `runs/` left behind).
  for (fs::path p = parent; !p.empty() && !fs::exists(p); p = p.parent_path()) made_.push_back(p);
  std::error_code ec;
  fs::create_directories(parent, ec);
  if (ec || !fs::is_directory(parent))
    throw InputError(final_.string() + ": cannot make its parent directory " + parent.string());
  try {
    take_lock(parent / ("." + name + ".lock"), final_);
  } catch (...) {
    for (const fs::path& p : made_) fs::remove(p, ec);
    throw;
  }
  lock_ = parent / ("." + name + ".lock");
  try {
    remove_stale_staging(parent, name, final_, overwrite);
  } catch (...) {
    std::error_code ignored;
    fs::remove(lock_, ignored);
    for (const fs::path& p : made_) fs::remove(p, ignored);
    throw;
  }
  staging_ = parent / ("." + name + ".partial-" + std::to_string(getpid()));
  fs::remove_all(staging_);
  fs::create_directory(staging_);
  write_text(kMarker, "a stirdem run directory: `stirdem run --overwrite` may replace it\n");
}

RunDirectory::~RunDirectory() {
  std::error_code ignored;
  if (!committed_) fs::remove_all(staging_, ignored);
  if (!lock_.empty()) fs::remove(lock_, ignored);
  if (!committed_)
    for (const fs::path& p : made_) fs::remove(p, ignored);  // (only while empty)
}

std::optional<fs::path> RunDirectory::resumable(const fs::path& final_path) {
  fs::path final = final_path;
  if (!final.empty() && final.filename().empty()) final = final.parent_path();
  std::optional<fs::path> best;
  fs::file_time_type newest{};
  auto consider = [&](const fs::path& dir) {
    std::error_code ec;
    const fs::path c = dir / kCheckpoint;
    const auto t = fs::last_write_time(c, ec);
    if (ec) return;
    if (!best || t > newest) best = dir, newest = t;
  };
  if (fs::is_directory(final)) consider(final);
  const fs::path parent = final.has_parent_path() ? final.parent_path() : fs::path(".");
  for_each_side_folder(parent, final.filename().string(), [&](const fs::path& path, long pid) {
    if (!process_alive(pid)) consider(path);
  });
  return best;
}

fs::path RunDirectory::take_up(const fs::path& stale, const fs::path& final_path) {
  const fs::path claimed = stale.parent_path() / ("." + final_path.filename().string() +
                                                  ".resume-" + std::to_string(getpid()));
  fs::rename(stale, claimed);
  return claimed;
}

void RunDirectory::copy_in(const fs::path& from, const std::string& name) const {
  if (fs::exists(from / name))
    fs::copy(from / name, staging_ / name,
             fs::copy_options::recursive | fs::copy_options::overwrite_existing);
}

void RunDirectory::write_text(const std::string& name, const std::string& text) const {
  write_whole_file(staging_ / name, text);
}

void RunDirectory::commit() {
  // The old directory steps aside, the new one takes its name, then the old one goes.
  const fs::path old = final_.parent_path() /
                       ("." + final_.filename().string() + ".old-" + std::to_string(getpid()));
  const bool replacing = fs::exists(final_);
  if (replacing) fs::rename(final_, old);
  fs::rename(staging_, final_);
  committed_ = true;
  if (replacing) fs::remove_all(old);
}

}  // namespace stirdem
