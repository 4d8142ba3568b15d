// `soilunit pack`, `soilunit triaxial` (periodic and membrane) and `soilunit shear`, end to end through the binary:
// files, summary keys, reuse of a saved specimen, and input errors.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "../cli_fixture.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

class LabCli : public soilunit::test::CliFixture {
 protected:
  LabCli() : CliFixture("soilunit_lab_cli_") {}
};

constexpr const char* kConfig = R"({
  "specimen": {"particles": 200, "seed": 3, "grains": [{"name": "a", "radius_m": 0.0025}]},
  "packing": {"pressure_Pa": 20000, "pair_defaults": {"ShearK": 0.9, "NDAMP": 0.7, "TDAMP": 0.4, "mu_sliding": 0.3}},
  "triaxial": {"confining_Pa": [50000], "max_axial_strain": 0.01,
               "pair_defaults": {"ShearK": 0.9, "NDAMP": 0.7, "TDAMP": 0.4, "mu_sliding": 0.5}}
})";

TEST_F(LabCli, PackThenTriaxialOnTheSavedSpecimen) {
  const std::string config = write("lab.json", kConfig);
  ASSERT_EQ(run("pack \"" + config + "\" --out \"" + (dir_ / "pack").string() + "\""), 0) << log();
  ASSERT_TRUE(fs::exists(dir_ / "pack" / "specimen.json"));
  const json pack = json::parse(std::ifstream(dir_ / "pack" / "pack_summary.json"));
  EXPECT_TRUE(pack["compression"]["converged"].get<bool>());
  EXPECT_GT(pack["void_ratio"].get<double>(), 0.4);

  ASSERT_EQ(run("triaxial \"" + config + "\" --confining 30e3,60e3 --specimen \"" +
                (dir_ / "pack" / "specimen.json").string() + "\" --out \"" + (dir_ / "tx").string() + "\""),
            0)
      << log();
  const json summary = json::parse(std::ifstream(dir_ / "tx" / "summary.json"));
  for (const char* key : {"q_peak_Pa", "q_ultimate_Pa", "phi_peak_deg", "phi_secant_deg", "phi_cv_deg", "psi_max_deg",
                          "strain_at_peak", "e0", "D_rel0", "wall_s"})
    EXPECT_TRUE(summary.contains(key)) << key;
  EXPECT_EQ(summary["tests"].size(), 2u) << "--confining overrides the config's list";
  EXPECT_TRUE(fs::exists(dir_ / "tx" / "curve_30kPa.csv"));
  EXPECT_TRUE(fs::exists(dir_ / "tx" / "curve_60kPa.csv"));
  EXPECT_FALSE(fs::exists(dir_ / "tx" / "specimen.json")) << "a reused specimen is not copied";
  // q rises with confinement (a frictional material).
  EXPECT_GT(summary["q_peak_Pa"]["60000"].get<double>(), summary["q_peak_Pa"]["30000"].get<double>());
}

constexpr const char* kShearConfig = R"({
  "specimen": {"particles": 150, "seed": 4, "initial_solid_fraction": 0.3, "grains": [{"name": "a", "radius_m": 0.0025}]},
  "packing": {"method": "gravity_cylinder", "container": {"radius_m": 0.0125, "height_m": 0.03},
              "pair_defaults": {"ShearK": 0.9, "NDAMP": 0.7, "TDAMP": 0.4, "mu_sliding": 0.3}},
  "direct_shear": {"normal_stress_Pa": [30000, 60000], "max_displacement_m": 0.001, "gap_m": 0.002,
                   "pair_defaults": {"ShearK": 0.9, "NDAMP": 0.7, "TDAMP": 0.4, "mu_sliding": 0.5}}
})";

TEST_F(LabCli, PackInACylinderThenShearTheSavedSpecimen) {
  const std::string config = write("shear.json", kShearConfig);
  ASSERT_EQ(run("pack \"" + config + "\" --out \"" + (dir_ / "pack").string() + "\""), 0) << log();
  const json pack = json::parse(std::ifstream(dir_ / "pack" / "pack_summary.json"));
  EXPECT_EQ(pack["method"], "gravity_cylinder");
  EXPECT_TRUE(pack["deposition"]["converged"].get<bool>());
  for (const char* key : {"void_ratio", "void_ratio_bulk", "specimen_height_m", "fill_fraction", "D_rel"})
    EXPECT_TRUE(pack.contains(key)) << key;

  const std::string specimen = (dir_ / "pack" / "specimen.json").string();
  ASSERT_EQ(run("shear \"" + config + "\" --specimen \"" + specimen + "\" --out \"" + (dir_ / "ds").string() + "\""), 0)
      << log();
  const json summary = json::parse(std::ifstream(dir_ / "ds" / "summary.json"));
  EXPECT_EQ(summary["test"], "direct_shear");
  for (const char* key : {"phi_peak_deg", "cohesion_Pa", "envelope_max", "envelope_final", "tests", "wall_s"})
    EXPECT_TRUE(summary.contains(key)) << key;
  ASSERT_EQ(summary["tests"].size(), 2u);
  for (const json& t : summary["tests"]) {
    EXPECT_EQ(t["escaped_spheres"].get<int>(), 0);
    EXPECT_GT(t["tau_peak_Pa"].get<double>(), 0);
  }
  EXPECT_TRUE(fs::exists(dir_ / "ds" / "curve_30kPa.csv"));
  EXPECT_TRUE(fs::exists(dir_ / "ds" / "curve_60kPa.csv"));

  // The same specimen gives the same numbers whether the test packs it in
  // its own process or reads it from the file: the test starts both without
  // contact history.
  ASSERT_EQ(run("shear \"" + config + "\" --normal 30e3 --out \"" + (dir_ / "fresh").string() + "\""), 0) << log();
  const json fresh = json::parse(std::ifstream(dir_ / "fresh" / "summary.json"));
  EXPECT_EQ(fresh["tests"][0]["tau_peak_Pa"].get<double>(), summary["tests"][0]["tau_peak_Pa"].get<double>());

  // One test per file; the other command says where to go.
  EXPECT_EQ(run("triaxial \"" + config + "\" --out \"" + (dir_ / "tx").string() + "\""), 2);
  EXPECT_NE(log().find("/triaxial: missing"), std::string::npos) << log();
  EXPECT_FALSE(fs::exists(dir_ / "tx"));
}

TEST_F(LabCli, BadConfigExitsWithInputErrorAndWritesNothing) {
  std::string text = kConfig;
  text.replace(text.find("0.0025"), 6, "-0.0025");
  const std::string config = write("bad.json", text);
  EXPECT_EQ(run("triaxial \"" + config + "\" --out \"" + (dir_ / "tx").string() + "\""), 2);
  EXPECT_NE(log().find(config + ": /specimen/grains/0/radius_m: -0.0025 is not allowed"), std::string::npos) << log();
  EXPECT_FALSE(fs::exists(dir_ / "tx"));
}

TEST_F(LabCli, StudyWritesOneRowPerSettingAndRefusesBadSweeps) {
  const std::string config = write("lab.json", kConfig);
  const std::string out = (dir_ / "study").string();
  ASSERT_EQ(run("study \"" + config + "\" --sweep rate=2e-3,4e-3 --seeds 1,2 --out \"" + out + "\""), 0) << log();
  for (const char* name : {"runs.csv", "study.csv", "study.json"}) EXPECT_TRUE(fs::exists(dir_ / "study" / name)) << name;
  const json study = json::parse(std::ifstream(dir_ / "study" / "study.json"));
  ASSERT_EQ(study["rows"].size(), 2u);
  EXPECT_DOUBLE_EQ(study["rows"][0]["inertial_number"].get<double>(), 2e-3) << "the finest (slowest) setting first";
  EXPECT_DOUBLE_EQ(study["rows"][0]["error_phi_peak_deg"].get<double>(), 0.0);
  EXPECT_EQ(study["rows"][1]["seeds"].get<int>(), 2);
  EXPECT_EQ(study["noise_floor"]["seeds"].get<int>(), 2);
  std::ifstream runs(dir_ / "study" / "runs.csv");
  int lines = 0;
  for (std::string line; std::getline(runs, line);) ++lines;
  EXPECT_EQ(lines, 1 + 2 * 2) << "header + settings x seeds";

  EXPECT_EQ(run("study \"" + config + "\" --sweep speed=2 --out \"" + (dir_ / "bad").string() + "\""), 2);
  EXPECT_NE(log().find("allowed: particles, rate, dt_factor, damping"), std::string::npos) << log();
  EXPECT_FALSE(fs::exists(dir_ / "bad"));
}

constexpr const char* kMembraneConfig = R"({
  "specimen": {"particles": 600, "seed": 3, "cell_aspect": 2.0, "grains": [{"name": "a", "radius_m": 0.0025}]},
  "packing": {"pressure_Pa": 10000, "pair_defaults": {"ShearK": 0.9, "NDAMP": 0.7, "TDAMP": 0.4, "mu_sliding": 0.3}},
  "triaxial": {"apparatus": "membrane", "membrane": {"sphere_radius_m": 0.00125},
               "confining_Pa": [70000], "max_axial_strain": 0.005, "inertial_number": 2e-3,
               "pair_defaults": {"ShearK": 0.9, "NDAMP": 0.7, "TDAMP": 0.4, "mu_sliding": 0.5}}
})";

TEST_F(LabCli, MembraneTriaxialWritesTheBarrelAndItsSnapshots) {
  const std::string config = write("membrane.json", kMembraneConfig);
  const fs::path out = dir_ / "membrane";
  ASSERT_EQ(run("triaxial \"" + config + "\" --out \"" + out.string() + "\""), 0) << log();
  const json summary = json::parse(std::ifstream(out / "summary.json"));
  EXPECT_EQ(summary["test"], "triaxial_membrane");
  const json& m = summary["tests"][0]["membrane"];
  EXPECT_GT(m["membrane_spheres"].get<int>(), m["specimen_spheres"].get<int>());
  for (const char* name : {"barrel_70kPa.csv", "membrane_70kPa_consolidated.vtk", "membrane_70kPa_final.vtk",
                           "curve_70kPa.csv", "specimen.json"})
    EXPECT_TRUE(fs::exists(out / name)) << name;
  // One barrel row per ring: the header and as many lines as rings (at least 3).
  std::ifstream barrel(out / "barrel_70kPa.csv");
  std::string line;
  int rows = 0;
  while (std::getline(barrel, line)) ++rows;
  EXPECT_GT(rows, 4);
  // Every sphere, grains and membrane, is in the final snapshot.
  std::ifstream vtk(out / "membrane_70kPa_final.vtk");
  std::string word;
  long points = -1;
  while (vtk >> word)
    if (word == "POINTS") {
      vtk >> points;
      break;
    }
  EXPECT_EQ(points, m["membrane_spheres"].get<long>() + m["specimen_spheres"].get<long>());
}

}  // namespace
