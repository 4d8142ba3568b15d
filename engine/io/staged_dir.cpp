#include "io/staged_dir.hpp"

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>

#include <system_error>
#include <vector>

#include "io/output.hpp"

namespace soilunit {

namespace fs = std::filesystem;

namespace {

std::string host_name() {
  char b[256] = {};
  if (::gethostname(b, sizeof b - 1) != 0) return "unknown-host";
  return b;
}

/// Removes DIR/.partial-<host>-<pid> folders of this host whose process no
/// longer runs: what a killed run left. Another host's (a shared folder, a
/// cluster's scratch space) is never touched: its pids are not ours.
void remove_abandoned_stagings(const fs::path& dir) {
  std::error_code error;
  const std::string prefix = ".partial-" + host_name() + "-";
  std::vector<fs::path> abandoned;
  for (const auto& entry : fs::directory_iterator(dir, error)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(prefix, 0) != 0) continue;
    char* end = nullptr;
    const long pid = std::strtol(name.c_str() + prefix.size(), &end, 10);
    if (pid <= 0 || *end != '\0') continue;
    if (pid == long(::getpid()) || (::kill(pid_t(pid), 0) != 0 && errno == ESRCH)) abandoned.push_back(entry.path());
  }
  for (const fs::path& p : abandoned) fs::remove_all(p, error);
}

}  // namespace

StagedOutputDir::StagedOutputDir(fs::path dir, std::function<bool(const std::string&)> owned)
    : dir_(std::move(dir)), owned_(std::move(owned)) {
  std::error_code error;
  created_dir_ = !fs::exists(dir_);
  fs::create_directories(dir_, error);
  if (error) throw OutputError("cannot create the output folder " + dir_.string() + ": " + error.message());
  remove_abandoned_stagings(dir_);  // killed runs' (ours too, if a dead run had our pid)
  staging_ = dir_ / (".partial-" + host_name() + "-" + std::to_string(::getpid()));
  fs::create_directory(staging_, error);
  if (error) throw OutputError("cannot create " + staging_.string() + ": " + error.message());
}

StagedOutputDir::~StagedOutputDir() {
  if (committed_) return;
  std::error_code ignored;  // cleaning up after a failure; the original error is what matters
  fs::remove_all(staging_, ignored);
  if (created_dir_ && fs::is_empty(dir_, ignored)) fs::remove(dir_, ignored);
}

void StagedOutputDir::commit() {
  std::error_code error;
  // Stale outputs of an earlier run (more snapshots, another confinement)
  // would otherwise mix with ours.
  std::vector<fs::path> stale;
  for (const auto& entry : fs::directory_iterator(dir_)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(".partial-", 0) != 0 && owned_(name)) stale.push_back(entry.path());
  }
  for (const fs::path& p : stale) fs::remove_all(p, error);
  for (const auto& entry : fs::directory_iterator(staging_)) {
    fs::rename(entry.path(), dir_ / entry.path().filename(), error);
    if (error)
      throw OutputError("cannot move " + entry.path().string() + " into " + dir_.string() + ": " + error.message());
  }
  fs::remove(staging_, error);
  committed_ = true;
}

}  // namespace soilunit
