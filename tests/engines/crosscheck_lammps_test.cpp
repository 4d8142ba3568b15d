// The periodic triaxial test in LAMMPS against soilunit's own (label
// engines): `soilunit crosscheck --config` writes the deck, runs Debian's
// lmp, reads its curves back and measures both alike (docs/decks.md).
//
// Tolerances. Both engines start from the same packed spheres under the same
// law, but a granular assembly is chaotic: rounding differences (and the
// deck's servo, which is not soilunit's) part the runs once contacts
// rearrange, so they compare as two closely related realisations of one
// soil. Measured on these 400-sphere tests (seeds 1-3 in both laws, and on
// two ranks; 2026-12-18, the deck of 2ffe590; the final deck's seed 1 in
// the lammps dialect: -0.17 deg): |dphi_peak| <= 0.45 deg, |de0| <= 0.0002, against
// a seed-to-seed scatter of phi_peak of about 1.5 deg at this size. The
// bounds, 1.5 deg and 0.002, are the scatter of one seed and ten times the
// e0 differences: a deck that
// lost a coefficient, a unit or the stress servo fails them (a servo twenty
// times slower let the lateral stress reach 2.4 P and moved phi_peak by
// 2.7 deg on 2,000 spheres at I = 4e-3; expect_servo_held checks the
// stress itself).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

class CrosscheckLammps : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("soilunit_crosscheck_lammps_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }

  /// configs/<name> at 400 spheres, one confinement, 8% strain.
  std::string small_config(const std::string& name) {
    std::ifstream in(std::string(SOILUNIT_SOURCE_DIR) + "/configs/" + name);
    json c = json::parse(in);
    c["specimen"]["particles"] = 400;
    c["triaxial"]["confining_Pa"] = {70000};
    c["triaxial"]["max_axial_strain"] = 0.08;
    const fs::path path = dir_ / name;
    std::ofstream(path) << c.dump(1);
    return path.string();
  }
  json crosscheck(const std::string& config, const std::string& extra = "") {
    const std::string command = "cd \"" + dir_.string() + "\" && OMP_NUM_THREADS=1 \"" + SOILUNIT_BINARY +
                                "\" crosscheck --config \"" + config + "\" --work work " + extra + " > log.txt 2>&1";
    const int status = std::system(command.c_str());
    std::ifstream in(dir_ / "log.txt");
    std::string line, last, all;
    while (std::getline(in, line)) all += line + "\n", last = line.empty() ? last : line;
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << all;
    return json::parse(last);
  }
  /// The engine held the confinement: every point's lateral stresses.
  void expect_servo_held(const fs::path& curve, double confining_Pa) {
    std::ifstream in(curve);
    std::size_t rows = 0;
    for (std::string line; std::getline(in, line);) {
      if (line.empty() || line[0] == '#') continue;
      std::istringstream row(line);
      double step, lx, ly, lz, sxx, syy, szz;
      ASSERT_TRUE(row >> step >> lx >> ly >> lz >> sxx >> syy >> szz) << line;
      // Consolidated to the config's 1%; then within 5% while shearing (400
      // spheres at I = 5e-4: within 0.3% measured; 2,000 at 4e-3: 8% early on).
      const double allowed = rows == 0 ? 0.01 : 0.05;
      EXPECT_NEAR(sxx / confining_Pa, 1.0, allowed) << curve << " row " << rows;
      EXPECT_NEAR(syy / confining_Pa, 1.0, allowed) << curve << " row " << rows;
      ++rows;
    }
    EXPECT_GT(rows, 20u);
  }
  fs::path dir_;
};

TEST_F(CrosscheckLammps, LammpsDialectGivesTheSameSoilInLammps) {
  const json r = crosscheck(small_config("triaxial_periodic_lammps.json"));
  EXPECT_EQ(r["engine_version"].get<std::string>().rfind("LAMMPS ", 0), 0u) << r.dump();
  EXPECT_LE(std::abs(r["delta_phi_peak_deg"].get<double>()), 1.5) << r.dump();
  EXPECT_LE(std::abs(r["delta_e0"].get<double>()), 0.002) << r.dump();
  expect_servo_held(dir_ / "work" / "seed_1" / "curve_70000Pa.txt", 70000);
}

TEST_F(CrosscheckLammps, ReportLawConvertedGivesTheSameSoilInLammpsAlsoOnTwoRanks) {
  const std::string config = small_config("triaxial_periodic.json");
  const json one = crosscheck(config);
  EXPECT_LE(std::abs(one["delta_phi_peak_deg"].get<double>()), 1.5) << one.dump();
  EXPECT_LE(std::abs(one["delta_e0"].get<double>()), 0.002) << one.dump();
  expect_servo_held(dir_ / "work" / "seed_1" / "curve_70000Pa.txt", 70000);
  // The same deck on two MPI ranks: another summation order, the same soil.
  const json two = crosscheck(config, "--np 2");
  EXPECT_EQ(two["ranks"], 2);
  EXPECT_LE(std::abs(two["delta_phi_peak_deg"].get<double>()), 1.5) << two.dump();
  EXPECT_LE(std::abs(two["delta_e0"].get<double>()), 0.002) << two.dump();
}

}  // namespace
