#include "io/staged_dir.hpp"

#include <unistd.h>

#include <system_error>
#include <vector>

#include "io/output.hpp"

namespace soilunit {

namespace fs = std::filesystem;

StagedOutputDir::StagedOutputDir(fs::path dir, std::function<bool(const std::string&)> owned)
    : dir_(std::move(dir)), owned_(std::move(owned)) {
  std::error_code error;
  created_dir_ = !fs::exists(dir_);
  fs::create_directories(dir_, error);
  if (error) throw OutputError("cannot create the output folder " + dir_.string() + ": " + error.message());
  staging_ = dir_ / (".partial-" + std::to_string(::getpid()));
  fs::remove_all(staging_, error);  // left over by a killed run with the same pid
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
