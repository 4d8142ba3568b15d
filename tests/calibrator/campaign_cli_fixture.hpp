// The tiny campaign the campaign tests run, and a fixture that runs the
// `calibrate` command on targets written into a scratch folder.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

namespace soilunit {

inline nlohmann::json tiny_target() {
  return nlohmann::json::parse(R"({
    "name": "tiny",
    "density_state": "loose",
    "lab": {
      "specimen": {"particles": 150, "grains": [{"name": "a", "radius_m": 0.0025},
                                                 {"name": "b", "radius_m": 0.0015625, "volume_fraction": 0.2}]},
      "packing": {"pressure_Pa": 20000, "pair_defaults": {"ShearK": 0.9, "NDAMP": 0.7, "TDAMP": 0.4, "mu_sliding": 0.3}},
      "triaxial": {"confining_Pa": [60000], "max_axial_strain": 0.03, "record_every_strain": 0.002,
                   "pair_defaults": {"ShearK": 0.9, "NDAMP": 0.7, "TDAMP": 0.4, "mu_sliding": 0.5}}
    },
    "free": [{"name": "packing.mu_sliding", "bounds": [0.0, 1.0]}, {"name": "test.mu_sliding", "bounds": [0.1, 1.0]}],
    "goals": {"D_rel_pct": {"value": 20, "tolerance": 0.5}, "phi_peak_deg": {"value": 30, "tolerance": 0.2}},
    "budget": {"density_evaluations": 5, "strength_evaluations": 4},
    "seeds": {"calibration": [1], "verification": [7]}
  })");
}
// (The primary class gets volume_fraction 0.8 from the config below.)

inline std::string with_fractions(nlohmann::json t) {
  t["lab"]["specimen"]["grains"][0]["volume_fraction"] = 0.8;
  return t.dump();
}

/// Runs the `calibrate` command on targets written into a scratch folder.
class CampaignCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("soilunit_resume_" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    std::ofstream(dir_ / "tiny.json") << with_fractions(tiny_target());
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  /// `env`: extra environment settings ("SOILUNIT_FAULT_AT=unit-stored").
  std::string command(const std::string& db, const std::string& target = "tiny.json",
                      const std::string& env = "", const char* exec = "") const {
    return "OMP_NUM_THREADS=1 " + env + " " + exec + " \"" + SOILUNIT_BINARY + "\" calibrate \"" +
           (dir_ / target).string() + "\" --db \"" + (dir_ / db).string() + "\"";
  }
  /// The exit code; -1 if the process was killed (by the signal killed_by).
  int run(const std::string& db, const std::string& log, const std::string& target = "tiny.json",
          const std::string& env = "", int* killed_by = nullptr) const {
    // exec: the shell becomes the program, so a signal that kills it shows.
    const int status =
        std::system((command(db, target, env, "exec") + " > \"" + (dir_ / log).string() + "\" 2>&1").c_str());
    if (killed_by) *killed_by = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  std::string read(const std::string& name) const {
    std::ifstream in(dir_ / name);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
  std::filesystem::path dir_;
};


}  // namespace soilunit
