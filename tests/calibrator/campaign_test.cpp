// Calibration campaigns: target checking, parameter mapping, and the proof of
// resumption: a campaign killed with SIGKILL and run again ends with exactly
// the evaluations of an uninterrupted run, none lost, none repeated.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "campaign.hpp"
#include "campaign_cli_fixture.hpp"
#include "core/coefficients.hpp"
#include "core/error.hpp"
#include "library.hpp"
#include "target.hpp"

namespace soilunit {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

TEST(Target, ErrorsNameTheFileAndKey) {
  json t = tiny_target();
  t["free"][0]["name"] = "packing.friction";
  try {
    calibrator::parse_target(with_fractions(t), "bad.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.json: /free/0/name"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("mu_sliding"), std::string::npos) << "lists the allowed keys: " << e.what();
  }
  t = tiny_target();
  t["lab"]["triaxial"]["max_axial_strain"] = 2;
  try {
    calibrator::parse_target(with_fractions(t), "bad.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.json: /lab/triaxial/max_axial_strain: 2 is not allowed"), std::string::npos)
        << e.what();
  }
  t = tiny_target();
  t["optimizer"] = "LD_LBFGS";
  EXPECT_THROW(calibrator::parse_target(with_fractions(t), "bad.json"), InputError) << "gradient-based is refused";
  t = tiny_target();
  t["seeds"]["verification"] = {1};
  EXPECT_THROW(calibrator::parse_target(with_fractions(t), "bad.json"), InputError) << "verification needs fresh seeds";
}

/// tiny_target() in the lammps dialect: the free parameters are LAMMPS's keys.
json tiny_lammps_target() {
  json t = tiny_target();
  t["lab"]["contact_law"] = {{"dialect", "lammps"}, {"damping", "velocity"}};
  const json pairs = {{"kn_N_m", 1e5}, {"eta_n0", 1.0}, {"kt_N_m", 9e4}, {"xgammat", 0.5}, {"mu_s", 0.3}};
  t["lab"]["packing"]["pair_defaults"] = pairs;
  t["lab"]["triaxial"]["pair_defaults"] = pairs;
  t["free"] = {{{"name", "packing.mu_s"}, {"bounds", {0.0, 1.0}}}, {{"name", "test.mu_s"}, {"bounds", {0.1, 1.0}}}};
  return t;
}

TEST(Target, ALammpsDialectTargetFreesTheChosenSubModelsKeys) {
  json t = tiny_lammps_target();
  t["free"].push_back({{"name", "test.mu_s@b"}, {"bounds", {0.0, 0.9}}});
  const calibrator::Target target = calibrator::parse_target(with_fractions(t), "t.json");
  const lab::LabConfig lab =
      calibrator::apply_parameters(target, {{"test.mu_s", 0.64}, {"test.mu_s@b", 0.36}, {"packing.mu_s", 0.2}});
  const auto& pairs = lab.test.dialect_pairs;  // aa, ab, ba, bb; tangential = k_t, x_gamma_t, mu_s
  EXPECT_DOUBLE_EQ(pairs[0].tangential[2], 0.64);
  EXPECT_DOUBLE_EQ(pairs[3].tangential[2], 0.36);
  // An unlike pair re-mixed as the dialect reader (and LAMMPS) mixes: geometric mean.
  EXPECT_DOUBLE_EQ(pairs[1].tangential[2], std::sqrt(0.64 * 0.36));
  EXPECT_DOUBLE_EQ(pairs[1].normal[0], 1e5);
  for (const DialectPairParameters& p : lab.packing.dialect_pairs) EXPECT_DOUBLE_EQ(p.tangential[2], 0.2);
  // The report's keys are not the dialect's.
  t = tiny_lammps_target();
  t["free"][1]["name"] = "test.mu_sliding";
  try {
    calibrator::parse_target(with_fractions(t), "dialect.json");
    ADD_FAILURE() << "a report key was accepted in the lammps dialect";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("dialect.json: /free/1/name"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("lammps sub-models"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("mu_s"), std::string::npos) << "lists the allowed keys: " << e.what();
  }
  // Bounds within the parameter's own allowed values (mu_s >= 0).
  t = tiny_lammps_target();
  t["free"][1]["bounds"] = {-0.1, 1.0};
  EXPECT_THROW(calibrator::parse_target(with_fractions(t), "bad.json"), InputError);
}

TEST(Target, ALiggghtsCrosscheckRefusesFreeingWhatEpsd2CannotFollow) {
  json t = tiny_lammps_target();
  t["lab"]["contact_law"]["rolling"] = "sds";
  for (const char* stage : {"packing", "triaxial"}) {
    json& p = t["lab"][stage]["pair_defaults"];
    p["k_roll_N_m"] = 9e4;  // = k_t, no dashpot: epsd2's form
    p["gamma_roll_N_s_m"] = 0.0;
    p["mu_roll"] = 0.05;
  }
  t["crosscheck"] = {"liggghts"};
  EXPECT_NO_THROW(calibrator::parse_target(with_fractions(t), "t.json"));
  t["free"].push_back({{"name", "test.k_roll_N_m"}, {"bounds", {1e4, 2e5}}});
  try {
    calibrator::parse_target(with_fractions(t), "roll.json");
    ADD_FAILURE() << "a free k_roll was accepted for a LIGGGHTS cross-check";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("roll.json: /crosscheck/0"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("test.k_roll_N_m"), std::string::npos) << e.what();
  }
  t["crosscheck"] = {"lammps"};  // LAMMPS runs sds itself
  EXPECT_NO_THROW(calibrator::parse_target(with_fractions(t), "t.json"));
}

TEST(Target, OnlyTunableCoefficientsMayBeFreed) {
  // The tunable rows of the coefficient table, and nothing else.
  for (const char* key : {"ShearK", "NDAMP", "TDAMP", "mu_sliding", "mu_jamming", "mu_rolling"}) {
    json t = tiny_target();
    t["free"][1] = {{"name", std::string("test.") + key}, {"bounds", {0.1, 0.5}}};
    EXPECT_NO_THROW(calibrator::parse_target(with_fractions(t), "t.json")) << key;
  }
  for (const char* key : {"NormK", "VOL", "GAMMA_N_m", "ANG_deg"}) {
    json t = tiny_target();
    t["free"][1] = {{"name", std::string("test.") + key}, {"bounds", {0.1, 0.5}}};
    try {
      calibrator::parse_target(with_fractions(t), "bad.json");
      ADD_FAILURE() << key << " accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("is not a calibratable key"), std::string::npos) << e.what();
    }
  }
  // Bounds outside the coefficient's allowed values are refused with the rule.
  json t = tiny_target();
  t["free"][1] = {{"name", "test.NDAMP"}, {"bounds", {0.1, 1.5}}};
  try {
    calibrator::parse_target(with_fractions(t), "bad.json");
    ADD_FAILURE() << "NDAMP 1.5 accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/free/1/bounds/1"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("[0, 1]"), std::string::npos) << e.what();
  }
}

TEST(Target, StageGoalsNeedFreeParametersOnlyOneWay) {
  // Free parameters without a goal of their stage cannot be calibrated: refused.
  json t = tiny_target();
  t["goals"].erase("D_rel_pct");
  try {
    calibrator::parse_target(with_fractions(t), "bad.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("has free parameters but no goal"), std::string::npos) << e.what();
  }
  // Goals without free parameters are fine (a packing calibrated elsewhere,
  // only verified): the density stage has nothing to optimise.
  t = tiny_target();
  t["free"].erase(0);
  const calibrator::Target target = calibrator::parse_target(with_fractions(t), "t.json");
  EXPECT_TRUE(target.free_in(calibrator::Stage::kPacking).empty());
  EXPECT_FALSE(target.goals_in(calibrator::Stage::kPacking).empty());
}

TEST(Target, PeakStrengthGoalsNameAConfinementOfTheTarget) {
  json t = tiny_target();  // confining_Pa [60000]
  t["goals"]["q_peak_Pa@60000"] = {{"value", 90e3}, {"tolerance", 5e3}};
  const calibrator::Target target = calibrator::parse_target(with_fractions(t), "t.json");
  ASSERT_EQ(target.goals_in(calibrator::Stage::kTest).size(), 2u) << "phi_peak and q_peak at 60 kPa";
  t["goals"]["q_peak_Pa@70000"] = {{"value", 90e3}, {"tolerance", 5e3}};
  try {
    calibrator::parse_target(with_fractions(t), "bad.json");
    FAIL() << "a confinement the target does not test";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("q_peak_Pa@70000"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("q_peak_Pa@60000"), std::string::npos) << "lists the allowed: " << e.what();
  }
}

TEST(Target, EveryPerConfinementPropertyIsAGoal) {
  json t = tiny_target();  // confining_Pa [60000]
  for (const char* key : {"q_ultimate_Pa", "E50_Pa", "poisson_ratio", "psi_max_deg", "phi_cv_deg"})
    t["goals"][std::string(key) + "@60000"] = {{"value", 1.0}, {"tolerance", 1.0}};
  const calibrator::Target target = calibrator::parse_target(with_fractions(t), "t.json");
  EXPECT_EQ(target.goals_in(calibrator::Stage::kTest).size(), 6u) << "phi_peak and five at 60 kPa";
  std::string property;
  EXPECT_EQ(calibrator::confinement_of_goal("E50_Pa@60000", &property), std::optional<std::string>("60000"));
  EXPECT_EQ(property, "E50_Pa");
  EXPECT_EQ(calibrator::confinement_of_goal("phi_peak_deg"), std::nullopt);
  EXPECT_EQ(calibrator::confinement_of_goal("stiffness@60000"), std::nullopt) << "not a per-confinement property";
  t["goals"]["E50_Pa@70000"] = {{"value", 1e7}, {"tolerance", 1e6}};
  try {
    calibrator::parse_target(with_fractions(t), "bad.json");
    FAIL() << "E50 at a confinement the target does not test";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.json: /goals"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("E50_Pa@70000"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("E50_Pa@60000"), std::string::npos) << "lists the allowed: " << e.what();
  }
}

TEST(Target, StartFromTheLibraryNeedsTheGoalsItPredicts) {
  json t = tiny_target();
  t["start"] = "library";
  EXPECT_TRUE(calibrator::parse_target(with_fractions(t), "t.json").start_from_library);
  t["start"] = "surrogate";
  try {
    calibrator::parse_target(with_fractions(t), "bad.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.json: /start: \"surrogate\" is not allowed"), std::string::npos) << e.what();
  }
  t["start"] = "library";
  t["goals"].erase("D_rel_pct");
  t["free"].erase(0);  // no density stage left
  try {
    calibrator::parse_target(with_fractions(t), "bad.json");
    FAIL() << "the surrogate predicts phi_peak and D_rel; a warm start needs both goals";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("D_rel_pct"), std::string::npos) << e.what();
  }
}

TEST(Target, PerSpeciesParameterSetsItsSelfPairAndRemixesUnlikePairs) {
  json t = tiny_target();
  t["free"].push_back({{"name", "test.mu_rolling@b"}, {"bounds", {0.0, 0.4}}});
  const calibrator::Target target = calibrator::parse_target(with_fractions(t), "t.json");
  const lab::LabConfig lab = calibrator::apply_parameters(target, {{"test.mu_rolling@b", 0.36}, {"test.mu_sliding", 0.64}});
  const auto& pairs = lab.test.pair_coefficients;  // 2 x 2: aa, ab, ba, bb
  EXPECT_DOUBLE_EQ(pairs[3].mu_rolling, 0.36);
  EXPECT_DOUBLE_EQ(pairs[0].mu_rolling, 0.0);
  EXPECT_DOUBLE_EQ(pairs[1].mu_rolling, 0.0) << "geometric mean with a rolling-free species";
  for (const PairCoefficients& c : pairs) EXPECT_DOUBLE_EQ(c.mu_sliding, 0.64) << "no @: every pair";
  EXPECT_DOUBLE_EQ(lab.packing.pair_coefficients[0].mu_sliding, 0.3) << "the packing stage is untouched";
}

TEST(Target, ShippedTargetsParseAndMatchTable3431) {
  const fs::path dir = fs::path(SOILUNIT_SOURCE_DIR) / "targets";
  const json table = json::parse(std::ifstream(fs::path(SOILUNIT_SOURCE_DIR) / "tests/data/reference/targets_table_3_4_3_1.json"));
  std::size_t checked = 0;
  for (const json& row : table["rows"]) {
    const std::string name = row["category"].get<std::string>();
    const calibrator::Target t = calibrator::load_target(dir / (name + ".json"));
    EXPECT_EQ(t.density_state, name);
    EXPECT_EQ(t.psd, row["psd"].get<std::string>()) << name;
    for (const calibrator::Goal& g : t.goals) {
      if (g.property == "D_rel_pct") {
        EXPECT_DOUBLE_EQ(g.value, row["relative_density_pct"].get<double>()) << name;
        EXPECT_DOUBLE_EQ(g.tolerance, 3.0) << "issue 4: D_rel within 3 points";
      }
      if (g.property == "phi_peak_deg") {
        // The goal band is the table's range (at least +-1 deg).
        EXPECT_LE(g.value - g.tolerance, row["phi_deg"][0].get<double>() + 1e-9) << name;
        EXPECT_GE(g.value + g.tolerance, row["phi_deg"][1].get<double>() - 1e-9) << name;
      }
    }
    ++checked;
  }
  EXPECT_EQ(checked, 6u);
  EXPECT_NO_THROW(calibrator::load_target(dir / "quickstart.json"));
}

TEST_F(CampaignCli, KilledCampaignResumesWithoutLosingOrRepeatingEvaluations) {
  // The reference: one uninterrupted campaign.
  ASSERT_EQ(run("whole.db", "whole.log"), 0) << read("whole.log");
  std::vector<library::EvaluationRecord> whole;
  {
    library::Library lib((dir_ / "whole.db").string());
    ASSERT_EQ(lib.campaigns().size(), 1u);
    whole = lib.evaluations(lib.campaigns()[0].id);
  }
  ASSERT_GE(whole.size(), 6u);
  // Each stored objective is its evaluation's against its stage's goals
  // (it was 0 in every row before), the number the table prints.
  const calibrator::Target tiny = calibrator::load_target(dir_ / "tiny.json");
  double largest_objective = 0;
  for (const library::EvaluationRecord& e : whole) {
    EXPECT_EQ(e.objective, calibrator::evaluation_objective(tiny, e)) << e.stage << " " << e.params_key;
    largest_objective = std::max(largest_objective, e.objective);
  }
  EXPECT_GT(largest_objective, 0.0);
  for (const library::EvaluationRecord& e : whole) {
    if (e.stage == "strength") {
      EXPECT_TRUE(e.results.contains("q_peak_Pa@60000")) << "per-confinement peak, for q goals";
      for (const std::string& key : calibrator::kPerConfinementProperties)
        EXPECT_TRUE(e.results.contains(key + "@60000")) << key;
      ASSERT_TRUE(e.results["E50_Pa@60000"].is_number()) << "a loading branch within 3% strain: " << e.results.dump();
      EXPECT_GT(e.results["E50_Pa@60000"].get<double>(), 0.0);
    }
  }

  // The same campaign, killed with SIGKILL after its third stored evaluation.
  const fs::path pid_file = dir_ / "pid";
  std::system(("sh -c '" + command("killed.db") + " > \"" + (dir_ / "first.log").string() + "\" 2>&1 & echo $! > \"" +
               pid_file.string() + "\"'")
                  .c_str());
  pid_t pid = 0;
  std::ifstream(pid_file) >> pid;
  ASSERT_GT(pid, 0);
  std::size_t stored_at_kill = 0;
  for (int k = 0; k < 6000; ++k) {  // up to 60 s
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    if (!fs::exists(dir_ / "killed.db")) continue;
    try {
      library::Library lib((dir_ / "killed.db").string());
      const auto campaigns = lib.campaigns();
      stored_at_kill = campaigns.empty() ? 0 : lib.evaluations(campaigns[0].id).size();
    } catch (const library::LibraryError&) {
      continue;  // the writer holds a lock for a moment
    }
    if (stored_at_kill >= 3) break;
  }
  ASSERT_GE(stored_at_kill, 3u) << read("first.log");
  ::kill(pid, SIGKILL);
  for (int k = 0; k < 500 && ::kill(pid, 0) == 0; ++k) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  library::Library probe((dir_ / "killed.db").string());
  const std::size_t survived = probe.evaluations(probe.campaigns()[0].id).size();
  EXPECT_GE(survived, stored_at_kill) << "stored evaluations survive SIGKILL";
  EXPECT_LT(survived, whole.size()) << "the kill must interrupt the campaign for this test to mean anything";

  // Run again: it must finish the campaign.
  ASSERT_EQ(run("killed.db", "second.log"), 0) << read("second.log");
  library::Library lib((dir_ / "killed.db").string());
  ASSERT_EQ(lib.campaigns().size(), 1u) << "the same target resumes the same campaign";
  EXPECT_EQ(lib.campaigns()[0].status, "done");
  const std::vector<library::EvaluationRecord> resumed = lib.evaluations(lib.campaigns()[0].id);
  ASSERT_EQ(resumed.size(), whole.size()) << "no evaluation lost, none repeated";
  for (std::size_t k = 0; k < whole.size(); ++k) {
    EXPECT_EQ(resumed[k].stage, whole[k].stage) << k;
    EXPECT_EQ(resumed[k].params_key, whole[k].params_key) << k;
    EXPECT_EQ(resumed[k].results, whole[k].results) << "deterministic: the same numbers, evaluation " << k;
  }
  // The second run computed exactly the evaluations not stored, and served the
  // stored ones, plus the points the optimizer revisits (served from the
  // library in the uninterrupted run too: its summary says how many).
  const std::string whole_log = read("whole.log");
  const std::string marker = "evaluations computed, ";
  const std::size_t at = whole_log.find(marker);
  ASSERT_NE(at, std::string::npos) << whole_log;
  const std::size_t revisits = std::stoul(whole_log.substr(at + marker.size()));
  EXPECT_NE(read("second.log").find(std::to_string(whole.size() - survived) + " evaluations computed, " +
                                    std::to_string(survived + revisits) + " served from the library"),
            std::string::npos)
      << read("second.log");
  // And the soil unit is the one the uninterrupted run stored.
  library::Library ref((dir_ / "whole.db").string());
  ASSERT_EQ(lib.soil_units().size(), 1u);
  json a = lib.soil_units()[0].row, b = ref.soil_units()[0].row;
  EXPECT_EQ(a, b);
  // The row records every contact coefficient, in the column and form the
  // coefficient table gives (one number, or one per species).
  for (const PairCoefficientInfo& info : pair_coefficient_table()) {
    ASSERT_TRUE(a.contains(info.row_key)) << info.row_key;
    EXPECT_EQ(a[info.row_key].is_array(), info.row_form == RowForm::kPerSpecies) << info.row_key;
  }
}

// The penalty path end to end, with a failure the engine raises mid-run (no
// input within the allowed bounds makes the integrator produce a NaN: dt
// follows the stiffest spring and dashpot): 40 spheres sheared to 50% axial
// strain shorten the periodic cell below twice the interaction range at about
// 33%, and the neighbour search stops the run with a SimulationError. Every
// strength evaluation is then unstable: each must be stored whole with the
// engine's message and scored the finite penalty, the optimizer must go on to
// its budget, and the verification must end the campaign with a clear error,
// status "failed" and no soil unit.
TEST_F(CampaignCli, ALammpsDialectCampaignStoresItsOwnParametersAndExportsThem) {
  json t = tiny_lammps_target();
  t["budget"] = {{"density_evaluations", 2}, {"strength_evaluations", 2}};
  std::ofstream(dir_ / "lammps.json") << with_fractions(t);
  ASSERT_EQ(run("lammps.db", "lammps.log", "lammps.json"), 0) << read("lammps.log");
  library::Library lib((dir_ / "lammps.db").string());
  const std::vector<library::SoilUnitRecord> units = lib.soil_units();
  ASSERT_EQ(units.size(), 1u);
  const json& row = units[0].row;
  EXPECT_EQ(row["contact_law"]["dialect"], "lammps");
  EXPECT_EQ(row["contact_law"]["damping"], "velocity");
  ASSERT_EQ(row["dialect_pairs"].size(), 4u);
  EXPECT_FALSE(row.contains("sliding_friction")) << "the report's columns do not apply";
  // The calibrated mu_s is the verification point's.
  double mu_s = -1;
  for (const library::EvaluationRecord& e : lib.evaluations(*units[0].campaign_id))
    if (e.stage == "verify" && e.params.contains("test")) mu_s = e.params["test"]["test.mu_s"].get<double>();
  EXPECT_DOUBLE_EQ(row["dialect_pairs"][0]["mu_s"].get<double>(), mu_s);
  // Exported in its own law; the report's cards refuse it.
  const std::string id = std::to_string(units[0].id);
  const std::string exe = std::string("\"") + SOILUNIT_BINARY + "\" ";
  const std::string db = " --db \"" + (dir_ / "lammps.db").string() + "\"";
  const std::string out = " > \"" + (dir_ / "export.txt").string() + "\" 2>&1";
  ASSERT_EQ(std::system((exe + "export " + id + " --format lammps" + db + out).c_str()), 0) << read("export.txt");
  char mu[32];
  std::snprintf(mu, sizeof mu, " %.17g", mu_s);
  EXPECT_NE(read("export.txt").find("pair_coeff 1 2 hooke 100000 1 damping velocity tangential linear_history 90000 0.5"),
            std::string::npos) << read("export.txt");
  EXPECT_NE(read("export.txt").find(mu), std::string::npos) << mu << "\n" << read("export.txt");
  EXPECT_NE(std::system((exe + "export " + id + " --format lsdyna" + db + out).c_str()), 0);
  EXPECT_NE(read("export.txt").find("calibrated in the lammps dialect"), std::string::npos) << read("export.txt");
}

TEST_F(CampaignCli, AMembraneTargetsRowNamesTheMembraneTest) {
  // The row's provenance said "triaxial_periodic" whatever the apparatus.
  json t = tiny_target();
  t["name"] = "tiny-membrane";
  t["lab"]["specimen"] = {{"particles", 150}, {"cell_aspect", 2},
                          {"grains", json::array({{{"name", "a"}, {"radius_m", 0.0025}}})}};
  t["lab"]["triaxial"]["apparatus"] = "membrane";
  t["lab"]["triaxial"]["max_axial_strain"] = 0.02;
  t["free"] = json::array({{{"name", "test.mu_sliding"}, {"bounds", {0.1, 1.0}}}});
  t["goals"] = {{"phi_peak_deg", {{"value", 30}, {"tolerance", 5}}}};
  t["budget"] = {{"density_evaluations", 1}, {"strength_evaluations", 1}};
  std::ofstream(dir_ / "membrane.json") << t.dump();
  ASSERT_EQ(run("membrane.db", "membrane.log", "membrane.json"), 0) << read("membrane.log");
  library::Library lib((dir_ / "membrane.db").string());
  ASSERT_EQ(lib.soil_units().size(), 1u);
  EXPECT_EQ(lib.soil_units()[0].row["provenance"]["test"], "triaxial_membrane");
  // The periodic campaign's row keeps its own name.
  ASSERT_EQ(run("periodic.db", "periodic.log"), 0) << read("periodic.log");
  library::Library periodic((dir_ / "periodic.db").string());
  EXPECT_EQ(periodic.soil_units()[0].row["provenance"]["test"], "triaxial_periodic");
}

TEST_F(CampaignCli, UnstableRunsArePenalisedAndNoSoilUnitIsStoredFromThem) {
  json t = tiny_target();
  t["name"] = "too-small";
  t["lab"]["specimen"] = {{"particles", 40}, {"grains", json::array({{{"name", "a"}, {"radius_m", 0.0025}}})}};
  t["lab"]["triaxial"]["max_axial_strain"] = 0.5;
  t["lab"]["triaxial"]["record_every_strain"] = 0.01;
  t["goals"]["D_rel_pct"]["tolerance"] = 5;
  t["goals"]["phi_peak_deg"]["tolerance"] = 2;
  t["budget"] = {{"density_evaluations", 2}, {"strength_evaluations", 3}};
  t["seeds"]["verification"] = json::array({2});
  std::ofstream(dir_ / "small.json") << t.dump();
  const int code = run("small.db", "small.log", "small.json");
  const std::string log = read("small.log");
  EXPECT_EQ(code, 3) << "the exit code of a simulation error (commands.hpp)\n" << log;
  EXPECT_NE(log.find("[unstable: penalty]"), std::string::npos) << log;
  EXPECT_NE(log.find("verification seed 2"), std::string::npos) << log;
  EXPECT_NE(log.find("no soil unit stored"), std::string::npos) << log;

  library::Library lib((dir_ / "small.db").string());
  ASSERT_EQ(lib.campaigns().size(), 1u);
  EXPECT_EQ(lib.campaigns()[0].status, "failed");
  EXPECT_TRUE(lib.soil_units().empty()) << "no soil unit from unstable runs";
  std::size_t density = 0, strength = 0;
  for (const library::EvaluationRecord& e : lib.evaluations(lib.campaigns()[0].id)) {
    if (e.results.contains("D_rel_pct")) {  // packings of 40 spheres are stable
      EXPECT_EQ(e.status, "ok") << e.params_key;
      ++density;
      continue;
    }
    ++strength;
    EXPECT_EQ(e.status, "unstable") << e.params_key;
    EXPECT_EQ(e.objective, calibrator::kUnstablePenalty) << "stored as the optimizer scored it";
    EXPECT_NE(e.results.value("error", std::string()).find("periodic cell width"), std::string::npos)
        << "the engine's own message is stored: " << e.results.dump();
    EXPECT_FALSE(e.results.contains("phi_peak_deg")) << "no half-measured properties";
  }
  EXPECT_GE(density, 2u) << "density evaluations and the verification packing";
  EXPECT_GE(strength, 2u) << "strength evaluations and the verification test";
  EXPECT_NE(log.find("strength 3/3"), std::string::npos) << "the finite penalty keeps the optimizer going to its budget\n"
                                                         << log;
}

}  // namespace
}  // namespace soilunit
