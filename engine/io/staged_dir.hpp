// An output folder with all-or-nothing semantics: a command writes its files
// into DIR/.partial-<host>-<pid> and moves them into DIR only when it has finished,
// so a failed run leaves DIR as it was (and a killed one only a hidden folder).
#pragma once

#include <filesystem>
#include <functional>
#include <string>

namespace soilunit {

class StagedOutputDir {
 public:
  /// owned(name) says whether an entry of DIR (file or folder) is an output of
  /// this kind of command: those are replaced by the new run's at commit().
  StagedOutputDir(std::filesystem::path dir, std::function<bool(const std::string&)> owned);
  ~StagedOutputDir();
  StagedOutputDir(const StagedOutputDir&) = delete;
  StagedOutputDir& operator=(const StagedOutputDir&) = delete;

  /// Where to write `name` (a path relative to DIR) before commit().
  std::filesystem::path file(const std::string& name) const { return staging_ / name; }
  const std::filesystem::path& final_dir() const { return dir_; }

  /// Replaces the outputs of any earlier run in DIR with this run's entries.
  void commit();

 private:
  std::filesystem::path dir_;
  std::filesystem::path staging_;
  std::function<bool(const std::string&)> owned_;
  bool created_dir_ = false;
  bool committed_ = false;
};

}  // namespace soilunit
