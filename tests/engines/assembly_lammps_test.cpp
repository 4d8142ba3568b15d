// The hand-over of a megascopic body to LAMMPS (issue 25, item 4): one
// assembly of about 20,000 spheres settled by soilunit and, from the deck
// `assemble --export lammps` writes, by LAMMPS on two ranks and on one, each
// read back by `soilunit geostatic`: the same porosity and K0.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

class AssemblyLammps : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("soilunit_assembly_lammps_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }
  int shell(const std::string& command, const std::string& log) {
    const int status = std::system(("cd \"" + dir_.string() + "\" && " + command + " > \"" + log + "\" 2>&1").c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  std::string soilunit(const std::string& args) const {
    std::string command = "\"";  // built piece by piece (GCC 12 misreads "x" + std::string as an overlapping copy)
    command += SOILUNIT_BINARY;
    command += "\" ";
    command += args;
    return command;
  }
  std::string read(const std::string& name) const {
    std::ifstream in(dir_ / name);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
  json geostatic(const std::string& out) const { return json::parse(std::ifstream(dir_ / out / "summary.json"))["geostatic"]; }
  fs::path dir_;
};

/// K0 of the slab of grid cells 1..8 of 10 (the floor's cell, whose floor
/// contacts LAMMPS's per-atom stress leaves out, and the surface's cell
/// aside): sum of sigma_h over sum of sigma_v.
double slab_k0(const json& g) {
  double h = 0, v = 0;
  for (int k = 1; k <= 8; ++k) h += g["grid"][k]["sigma_xx_Pa"].get<double>() + g["grid"][k]["sigma_yy_Pa"].get<double>(),
                               v += g["grid"][k]["sigma_zz_Pa"].get<double>();
  return 0.5 * h / v;
}

TEST_F(AssemblyLammps, ABodySettledByLammpsOnOneAndTwoRanksHasSoilunitsPorosityAndK0) {
  // Soft grains (Table 3.4.1.2) packed at 2 kPa; 4 x 4 tiles of 500 spheres, 0.1 m deep: 20,400 spheres.
  std::ofstream(dir_ / "unit.json") << R"({
    "specimen": {"particles": 500, "seed": 3, "grains": [{"name": "a", "radius_m": 0.0025}]},
    "packing": {"pressure_Pa": 2000, "pair_defaults": {"ShearK": 0.9, "NDAMP": 0.7, "TDAMP": 0.4, "mu_sliding": 0.3}},
    "triaxial": {"confining_Pa": [50000], "max_axial_strain": 0.01,
                 "pair_defaults": {"ShearK": 0.9, "NDAMP": 0.7, "TDAMP": 0.4, "mu_sliding": 0.5}}
  })";
  std::ofstream(dir_ / "scene.json") << R"({
    "container": {"shape": "periodic_box", "tiles_x": 4, "tiles_y": 4},
    "regions": [{"name": "sand", "z_m": [0, 0.1], "unit": {"lab_config": "unit.json", "phi_peak_deg": 30}}],
    "revs": {"radius_m": 0.03, "height_m": 0.02},
    "grid": {"cells": [1, 1, 10]}
  })";
  ASSERT_EQ(shell(soilunit("assemble scene.json --threads 2 --out soilunit"), "soilunit.log"), 0) << read("soilunit.log");
  ASSERT_EQ(shell(soilunit("assemble scene.json --export lammps --out deck"), "export.log"), 0) << read("export.log");
  const json own_summary = json::parse(std::ifstream(dir_ / "soilunit" / "summary.json"));
  const json& own = own_summary["geostatic"];
  ASSERT_GT(own["particles"].get<int>(), 19000);
  const char* lmp = std::getenv("SOILUNIT_LAMMPS") ? std::getenv("SOILUNIT_LAMMPS") : "lmp";
  for (int ranks : {2, 1}) {
    const std::string run = "np" + std::to_string(ranks);
    fs::copy(dir_ / "deck", dir_ / run, fs::copy_options::recursive);
    const auto started = std::chrono::steady_clock::now();
    ASSERT_EQ(shell("cd " + run + " && mpirun --allow-run-as-root --oversubscribe -np " + std::to_string(ranks) + " " +
                        lmp + " -in in.settle -log log.lammps",
                    run + ".log"),
              0)
        << read(run + ".log");
    const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    std::istringstream settle(read(run + "/settle.txt"));
    long long steps = 0;
    double ufr = 0, froude2 = 0;
    int converged = 0;
    settle >> steps >> ufr >> froude2 >> converged;
    EXPECT_EQ(converged, 1) << run << ": " << read(run + "/settle.txt");
    ASSERT_EQ(shell(soilunit("geostatic " + run + "/body.dump --scene scene.json --out geo_" + run), run + "_geo.log"), 0)
        << read(run + "_geo.log");
    const json theirs = geostatic("geo_" + run);
    EXPECT_EQ(theirs["particles"], own["particles"]);
    const double dn = theirs["porosity"].get<double>() - own["porosity"].get<double>();
    const double dn_region =
        theirs["regions"][0]["porosity"].get<double>() - own["regions"][0]["porosity"].get<double>();
    const double dk = slab_k0(theirs) - slab_k0(own);
    std::printf("  [measured] %d rank(s): %lld steps in %.1f s (soilunit %lld in %.1f s); porosity %.4f against %.4f, region %.4f "
                "against %.4f; slab K0 %.4f against %.4f\n",
                ranks, steps, wall_s, own_summary["settle"]["steps"].get<long long>(),
                own_summary["settle"]["wall_s"].get<double>(), theirs["porosity"].get<double>(),
                own["porosity"].get<double>(), theirs["regions"][0]["porosity"].get<double>(),
                own["regions"][0]["porosity"].get<double>(), slab_k0(theirs), slab_k0(own));
    // Issue 25's goals: porosity within 0.005 and K0 within 0.03 (measured on
    // 2026-12-22 with two ranks: 0.0003, 0.0002 and 0.004). The two engines
    // run the same law to rounding (docs/physics.md 8.4) from the same
    // spheres; they part only by the summation order, and the packed body
    // settles little, so its state is close in both.
    EXPECT_LE(std::abs(dn), 0.005) << run;
    EXPECT_LE(std::abs(dn_region), 0.005) << run;
    EXPECT_LE(std::abs(dk), 0.03) << run;
    // The stresses themselves, sign and scale: each inner cell's sigma_v
    // against soilunit's within 5% (measured within 1%; a cell of two
    // diameters holds a few hundred force chains).
    for (int k = 1; k <= 8; ++k)
      EXPECT_NEAR(theirs["grid"][k]["sigma_zz_Pa"].get<double>(), own["grid"][k]["sigma_zz_Pa"].get<double>(),
                  0.05 * own["grid"][k]["sigma_zz_Pa"].get<double>())
          << run << " cell " << k;
  }
}

}  // namespace
