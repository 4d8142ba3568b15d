// `soilunit crosscheck` and `export --deck` end to end through the binary,
// with a stand-in engine (a shell script that answers like LAMMPS) so the
// plumbing is tested without LAMMPS: the row's specimens and tests, the
// engine's curves read back and measured, the record stored whole or not at
// all, and the errors an engine can cause. The real engine: label engines
// (tests/engines/crosscheck_lammps_test.cpp).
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

#include "library.hpp"

namespace soilunit {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

/// A small target (60 spheres, 1% strain): soilunit's side takes a second.
constexpr const char* kTarget = R"({
  "name": "crosscheck-test", "density_state": "loose", "psd": "mono",
  "lab": {
    "specimen": {"particles": 60, "grains": [{"name": "a", "radius_m": 0.0025}]},
    "packing": {"pressure_Pa": 20000, "pair_defaults": {"ShearK": 0.9, "NDAMP": 0.7, "TDAMP": 0.4, "mu_sliding": 0.3}},
    "triaxial": {"confining_Pa": [50000], "max_axial_strain": 0.01,
                 "pair_defaults": {"ShearK": 0.9, "NDAMP": 0.7, "TDAMP": 0.4, "mu_sliding": 0.5}}
  },
  "free": [{"name": "test.mu_sliding", "bounds": [0.1, 1.0]}],
  "goals": {"phi_peak_deg": {"value": 30, "tolerance": 2}},
  "seeds": {"calibration": [1], "verification": [3]}
})";

/// Answers like LAMMPS (or, with FAKE_VERSION, like LIGGGHTS): a version line, then for in.triaxial_<P>Pa a curve
/// whose axial stress rises to 3 P at constant lateral stress P (phi_peak =
/// asin(1/2) = 30 deg exactly), and the deck's end mark.
constexpr const char* kFakeEngine = R"SH(#!/bin/sh
in="$2"; log="$4"; name="${in#in.triaxial_}"; p="${name%Pa}"
echo "${FAKE_VERSION:-LAMMPS (1 Jan 2000 - stand-in)}" > "$log"
if [ -n "$FAKE_ERROR" ]; then echo "ERROR: $FAKE_ERROR (src/fake.cpp:1)" >> "$log"; exit 1; fi
awk -v p="$p" 'BEGIN {
  print "# step lx_m ly_m lz_m sxx_Pa syy_Pa szz_Pa"; print "# consolidation_steps 500"
  for (k = 0; k <= 10; k++) { r = k > 5 ? 5 : k
    printf "%d 0.02 0.02 %.15g %.15g %.15g %.15g\n", 100 * k, 0.02 * (1 - 0.001 * k), p, p, p * (1 + 2 * r / 5) } }' \
  > "curve_$name.txt"
echo "SOILUNIT_DONE" >> "$log"
)SH";

class Crosscheck : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("soilunit_crosscheck_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    fake_ = (dir_ / "fake_lmp").string();
    std::ofstream(fake_) << kFakeEngine;
    fs::permissions(fake_, fs::perms::owner_all);
  }
  void TearDown() override { fs::remove_all(dir_); }

  int run(const std::string& env, const std::string& arguments) {
    const std::string command = "cd \"" + dir_.string() + "\" && OMP_NUM_THREADS=1 " + env + " \"" + SOILUNIT_BINARY +
                                "\" " + arguments + " > log.txt 2>&1";
    const int status = std::system(command.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  std::string log() const {
    std::ifstream in(dir_ / "log.txt");
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
  json last_line() const {
    std::istringstream in(log());
    std::string line, last;
    while (std::getline(in, line))
      if (!line.empty()) last = line;
    return json::parse(last);
  }
  /// A campaign's soil unit as a campaign stores it: the target, one
  /// verification point, the row.
  std::int64_t calibrated_row() {
    library::Library lib(db());
    const json target = json::parse(kTarget);
    const library::CampaignRecord c = lib.open_campaign("crosscheck-test", library::hash_text(target.dump()), target);
    library::EvaluationRecord e;
    e.campaign_id = c.id, e.stage = "verify";
    e.params = {{"seed", 3}, {"packing", json::object()}, {"test", {{"test.mu_sliding", 0.6}}}};
    e.params_key = library::canonical(e.params);
    e.results = {{"phi_peak_deg", 25.0}};
    lib.store_evaluation(e);
    library::SoilUnitRecord u;
    u.campaign_id = c.id, u.source = "soilunit";
    u.row = {{"density_state", "loose"}, {"psd", "mono"}, {"phi_peak_deg", 25.0}, {"radius_1_m", 0.0025},
             {"young_1_Pa", 1.724e8}};
    return lib.store_soil_unit(u, {});
  }
  std::string db() const { return (dir_ / "lib.db").string(); }
  std::string lammps() const { return "SOILUNIT_LAMMPS=\"" + fake_ + "\""; }
  std::string liggghts() const {
    return "SOILUNIT_LIGGGHTS=\"" + fake_ + "\" FAKE_VERSION='LIGGGHTS (Version LIGGGHTS-PUBLIC 9.9.9, compiled "
           "2000-01-01 by stand-in)'";
  }

  fs::path dir_;
  std::string fake_;
};

TEST_F(Crosscheck, StoresTheEnginesDifferencesWithTheRow) {
  const std::int64_t id = calibrated_row();
  ASSERT_EQ(run(lammps(), "crosscheck " + std::to_string(id) + " --db lib.db --work work"), 0) << log();
  const json r = last_line();
  for (const char* key : {"engine", "delta_phi_peak_deg", "delta_phi_cv_deg", "delta_e0", "wall_s"})
    EXPECT_TRUE(r.contains(key)) << key << " missing from " << r.dump();
  EXPECT_EQ(r["engine"], "lammps");
  EXPECT_EQ(r["engine_version"], "LAMMPS 1 Jan 2000 - stand-in");
  EXPECT_EQ(r["seeds"], json::array({3}));
  EXPECT_EQ(r["parameters"]["test.mu_sliding"], 0.6);
  // The stand-in's curve: sigma_1 / sigma_3 = 3 at peak, phi = asin(1/2);
  // e0 from its first row's cell, 0.02^3, over the packed spheres' volume.
  const json& engine = r["per_seed"][0]["engine"];
  EXPECT_NEAR(engine["phi_peak_deg"].get<double>(), 30.0, 1e-9);
  EXPECT_NEAR(r["delta_phi_peak_deg"].get<double>(),
              engine["phi_peak_deg"].get<double>() - r["per_seed"][0]["soilunit"]["phi_peak_deg"].get<double>(), 1e-12);
  EXPECT_GT(engine["e0"][0].get<double>(), 0.0);
  EXPECT_EQ(engine["particle_steps"].get<double>(), 60.0 * (500 + 1000));
  // Stored, shown, queried, exported.
  library::Library lib(db());
  const std::vector<library::CrosscheckRecord> checks = lib.crosschecks(id);
  ASSERT_EQ(checks.size(), 1u);
  EXPECT_EQ(checks[0].engine_version, "LAMMPS 1 Jan 2000 - stand-in");
  EXPECT_DOUBLE_EQ(checks[0].delta_phi_peak_deg, r["delta_phi_peak_deg"].get<double>());
  EXPECT_EQ(checks[0].deck_hash, r["deck_hash"]);
  ASSERT_EQ(run("", "query --db lib.db --verified lammps"), 0) << log();
  EXPECT_NE(log().find("1 soil unit"), std::string::npos) << log();
  ASSERT_EQ(run("", "show " + std::to_string(id) + " --db lib.db"), 0) << log();
  EXPECT_NE(log().find("cross-check 1"), std::string::npos) << log();
  ASSERT_EQ(run("", "export --format markdown --db lib.db"), 0) << log();
  EXPECT_NE(log().find("| verified in another engine | LAMMPS 1 Jan 2000 - stand-in: dphi_peak"), std::string::npos)
      << log();
  // The decks and the engine's files stay for a look.
  EXPECT_TRUE(fs::exists(dir_ / "work" / "seed_3" / "in.triaxial_50000Pa"));
  EXPECT_TRUE(fs::exists(dir_ / "work" / "seed_3" / "curve_50000Pa.txt"));
}

TEST_F(Crosscheck, AFailingEngineStoresNothingAndNamesItsLastError) {
  const std::int64_t id = calibrated_row();
  const int code = run(lammps() + " FAKE_ERROR=\"Unrecognized pair style 'granular'\"",
                       "crosscheck " + std::to_string(id) + " --db lib.db --work work");
  EXPECT_EQ(code, 6) << log();
  EXPECT_NE(log().find("ERROR: Unrecognized pair style 'granular' (src/fake.cpp:1)"), std::string::npos) << log();
  EXPECT_NE(log().find("in.triaxial_50000Pa"), std::string::npos) << log();
  library::Library lib(db());
  EXPECT_TRUE(lib.crosschecks(id).empty());
  ASSERT_EQ(run("", "query --db lib.db --verified lammps"), 0) << log();
  EXPECT_NE(log().find("0 soil units"), std::string::npos) << log();
}

TEST_F(Crosscheck, AMissingEngineOrARowWithoutCampaignIsAClearError) {
  const std::int64_t id = calibrated_row();
  EXPECT_EQ(run("SOILUNIT_LAMMPS=/nonexistent/lmp", "crosscheck " + std::to_string(id) + " --db lib.db"), 6) << log();
  EXPECT_NE(log().find("lammps: /nonexistent/lmp is not on PATH"), std::string::npos) << log();
  std::int64_t report_row = 0;
  {
    library::Library lib(db());
    library::SoilUnitRecord u;
    u.source = "report";
    u.row = {{"density_state", "dense"}, {"psd", "mono"}};
    report_row = lib.store_soil_unit(u, {});
  }
  EXPECT_EQ(run(lammps(), "crosscheck " + std::to_string(report_row) + " --db lib.db"), 1) << log();
  EXPECT_NE(log().find("soil unit " + std::to_string(report_row) + " has no campaign"), std::string::npos) << log();
  EXPECT_EQ(run(lammps(), "crosscheck 99 --db lib.db"), 1) << log();
  EXPECT_NE(log().find("soil unit 99 does not exist"), std::string::npos) << log();
  library::Library lib(db());
  EXPECT_TRUE(lib.crosschecks(id).empty());
}

TEST_F(Crosscheck, EachEngineIsStoredAndQueriedByItsName) {
  const std::int64_t id = calibrated_row();
  ASSERT_EQ(run(liggghts(), "crosscheck " + std::to_string(id) + " --engine liggghts --db lib.db --work work"), 0)
      << log();
  const json r = last_line();
  EXPECT_EQ(r["engine"], "liggghts");
  EXPECT_EQ(r["engine_version"], "LIGGGHTS-PUBLIC 9.9.9");
  EXPECT_NEAR(r["per_seed"][0]["engine"]["phi_peak_deg"].get<double>(), 30.0, 1e-9);
  // The deck it ran is LIGGGHTS's.
  std::ifstream in(dir_ / "work" / "seed_3" / "in.triaxial_50000Pa");
  std::stringstream deck;
  deck << in.rdbuf();
  EXPECT_NE(deck.str().find("pair_style gran model hooke/stiffness tangential history"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir_ / "work" / "seed_3" / "log_50000Pa.liggghts"));
  ASSERT_EQ(run("", "query --db lib.db --verified liggghts"), 0) << log();
  EXPECT_NE(log().find("1 soil unit"), std::string::npos) << log();
  ASSERT_EQ(run("", "query --db lib.db --verified lammps"), 0) << log();
  EXPECT_NE(log().find("0 soil units"), std::string::npos) << log();
  ASSERT_EQ(run(lammps(), "crosscheck " + std::to_string(id) + " --db lib.db --work work2"), 0) << log();
  ASSERT_EQ(run("", "export --format markdown --db lib.db"), 0) << log();
  EXPECT_NE(log().find("LAMMPS 1 Jan 2000 - stand-in: dphi_peak"), std::string::npos) << log();
  EXPECT_NE(log().find("LIGGGHTS-PUBLIC 9.9.9: dphi_peak"), std::string::npos) << log();
  library::Library lib(db());
  EXPECT_EQ(lib.crosschecks(id).size(), 2u);
}

TEST_F(Crosscheck, ATargetAsksForTheCrosscheckAsItsLastStageOncePerEngine) {
  json target = json::parse(kTarget);
  target["budget"] = {{"density_evaluations", 1}, {"strength_evaluations", 2}};
  std::ofstream(dir_ / "plain.json") << target.dump();
  target["crosscheck"] = {"lammps"};
  std::ofstream(dir_ / "checked.json") << target.dump();
  ASSERT_EQ(run(lammps(), "calibrate plain.json --db lib.db"), 0) << log();
  // The same campaign (crosscheck is not part of its identity): only the cross-check runs.
  ASSERT_EQ(run(lammps(), "calibrate checked.json --db lib.db"), 0) << log();
  EXPECT_NE(log().find("LAMMPS 1 Jan 2000 - stand-in: dphi_peak"), std::string::npos) << log();
  ASSERT_EQ(run(lammps(), "calibrate checked.json --db lib.db"), 0) << log();
  EXPECT_NE(log().find("already cross-checked in lammps"), std::string::npos) << log();
  library::Library lib(db());
  EXPECT_EQ(lib.campaigns().size(), 1u);
  const std::vector<library::SoilUnitRecord> units = lib.soil_units();
  ASSERT_EQ(units.size(), 1u);
  EXPECT_EQ(lib.crosschecks(units[0].id).size(), 1u);
  target["crosscheck"] = {"ls-dyna"};
  std::ofstream(dir_ / "bad.json") << target.dump();
  EXPECT_EQ(run(lammps(), "calibrate bad.json --db lib.db"), 2) << log();
  EXPECT_NE(log().find("bad.json: /crosscheck/0"), std::string::npos) << log();
}

TEST_F(Crosscheck, ExportDeckWritesTheRowsSpecimenAndTest) {
  const std::int64_t id = calibrated_row();
  ASSERT_EQ(run("", "export " + std::to_string(id) + " --deck triaxial --format lammps --out deck --db lib.db"), 0)
      << log();
  for (const char* f : {"specimen.data", "in.triaxial_50000Pa", "README.txt"}) EXPECT_TRUE(fs::exists(dir_ / "deck" / f)) << f;
  std::ifstream data(dir_ / "deck" / "specimen.data");
  std::string title, blank, atoms;
  std::getline(data, title), std::getline(data, blank), std::getline(data, atoms);
  EXPECT_EQ(atoms, "60 atoms");
  EXPECT_NE(title.find("seed 3"), std::string::npos) << title;  // the row's verification seed
  ASSERT_EQ(run("", "export " + std::to_string(id) + " --deck specimen --format lammps --out spec --db lib.db"), 0)
      << log();
  EXPECT_TRUE(fs::exists(dir_ / "spec" / "in.specimen"));
  // A deck needs a row, a folder and a format soilunit writes decks in.
  EXPECT_EQ(run("", "export --deck triaxial --format lammps --out d2 --db lib.db"), 2) << log();
  EXPECT_EQ(run("", "export " + std::to_string(id) + " --deck triaxial --format csv --out d2 --db lib.db"), 2) << log();
  EXPECT_NE(log().find("--format lammps, liggghts or lsdyna"), std::string::npos) << log();
  // LS-DYNA's triaxial deck is the membrane apparatus: this row's 60 spheres
  // are too few to carve a cylinder from, and nothing is written.
  EXPECT_EQ(run("", "export " + std::to_string(id) + " --deck triaxial --format lsdyna --out d2 --db lib.db"), 2) << log();
  EXPECT_NE(log().find("too small for a membrane test (LS-DYNA's triaxial deck is the membrane apparatus"),
            std::string::npos)
      << log();
  EXPECT_FALSE(fs::exists(dir_ / "d2"));
  ASSERT_EQ(run("", "export " + std::to_string(id) + " --deck specimen --format lsdyna --out dyna --db lib.db"), 0)
      << log();
  EXPECT_TRUE(fs::exists(dir_ / "dyna" / "specimen.k"));
  ASSERT_EQ(run("", "export " + std::to_string(id) + " --deck triaxial --format liggghts --out lig --db lib.db"), 0)
      << log();
  std::ifstream readme(dir_ / "lig" / "README.txt");
  std::stringstream text;
  text << readme.rdbuf();
  EXPECT_NE(text.str().find("liggghts -in in.triaxial_50000Pa"), std::string::npos) << text.str();
}

}  // namespace
}  // namespace soilunit
