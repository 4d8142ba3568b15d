// The library's surrogate: Gaussian-process regression against closed-form
// functions, and suggest / query --near on libraries whose evaluations follow
// a known response, so the right answer is known exactly.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <tuple>
#include <filesystem>
#include <random>
#include <sstream>

#include "campaign.hpp"
#include "gaussian_process.hpp"
#include "library.hpp"
#include "suggest.hpp"
#include "soilunit_cli.hpp"
#include "target.hpp"

namespace soilunit {
namespace {

namespace fs = std::filesystem;
using test::soilunit_cli;
using nlohmann::json;

double smooth(double a, double b) { return std::sin(3 * a) + b * b; }

TEST(GaussianProcess, InterpolatesASmoothFunctionFromAGrid) {
  // 6 x 6 samples of sin(3a) + b^2 on [0, 1]^2 (range about 1.9).
  Eigen::MatrixXd x(36, 2);
  Eigen::VectorXd y(36);
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) {
      x.row(6 * i + j) << i / 5.0, j / 5.0;
      y[6 * i + j] = smooth(i / 5.0, j / 5.0);
    }
  const calibrator::GaussianProcess gp = calibrator::GaussianProcess::fit(x, y);
  // Between grid points (spacing 0.2) a Matérn-5/2 interpolant of a function
  // with |f''| <= 9 errs by well under 1% of its range: 0.02 absolute.
  double worst = 0;
  for (double a : {0.1, 0.33, 0.5, 0.77, 0.9})
    for (double b : {0.1, 0.45, 0.9}) {
      Eigen::VectorXd p(2);
      p << a, b;
      worst = std::max(worst, std::abs(gp.predict(p).mean - smooth(a, b)));
    }
  EXPECT_LT(worst, 0.02);
  // The model is sure at its samples and unsure far outside them.
  Eigen::VectorXd at_sample(2), far(2);
  at_sample << 0.4, 0.6;
  far << 3.0, 3.0;
  EXPECT_LT(gp.predict(at_sample).sd, 0.02);
  EXPECT_GT(gp.predict(far).sd, 10 * gp.predict(at_sample).sd);
}

TEST(GaussianProcess, EstimatesTheNoiseOfRepeatedSamples) {
  // A line with Gaussian noise of sd 0.3 (the scatter of single specimens):
  // 80 samples estimate it within about 1/sqrt(2 * 80) = 8% (one sigma); 25% is 3 sigma.
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0.0, 0.3);
  Eigen::MatrixXd x(80, 1);
  Eigen::VectorXd y(80);
  for (int k = 0; k < 80; ++k) {
    x(k, 0) = (k % 10) / 9.0;
    y[k] = 2 * x(k, 0) + noise(rng);
  }
  const calibrator::GaussianProcess gp = calibrator::GaussianProcess::fit(x, y);
  EXPECT_NEAR(gp.noise_sd(), 0.3, 0.075);
  Eigen::VectorXd mid(1);
  mid << 0.5;
  // The mean at 0.5 from 80 samples: within 3 standard errors (3 * 0.3 / sqrt(80) = 0.1).
  EXPECT_NEAR(gp.predict(mid).mean, 1.0, 0.1);
}

TEST(GaussianProcess, RefusesWhatItCannotFit) {
  Eigen::MatrixXd x(3, 1);
  x << 0, 0.5, 1;
  EXPECT_THROW(calibrator::GaussianProcess::fit(x, Eigen::VectorXd::Constant(3, 2.0)), std::invalid_argument);
  EXPECT_THROW(calibrator::GaussianProcess::fit(x.topRows(1), Eigen::VectorXd::Constant(1, 2.0)),
               std::invalid_argument);
}

/// A mono target like the README's quickstart (never run here: its
/// evaluations are written by the test, from a known response).
json mono_target(std::uint64_t particles = 400) {
  json t = json::parse(R"({
    "name": "synthetic", "density_state": "synthetic", "psd": "mono",
    "lab": {
      "specimen": {"particles": 400, "grains": [{"name": "a", "radius_m": 0.0025}]},
      "packing": {"pressure_Pa": 10000, "pair_defaults": {"mu_sliding": 0.3}},
      "triaxial": {"confining_Pa": [100000], "max_axial_strain": 0.1, "pair_defaults": {"mu_sliding": 0.5, "mu_rolling": 0.1}}
    },
    "free": [{"name": "packing.mu_sliding", "bounds": [0.0, 1.0]}, {"name": "test.mu_sliding", "bounds": [0.1, 1.0]}],
    "goals": {"D_rel_pct": {"value": 40, "tolerance": 3}, "phi_peak_deg": {"value": 33, "tolerance": 1}},
    "seeds": {"calibration": [1], "verification": [2, 3]}
  })");
  t["lab"]["specimen"]["particles"] = particles;
  return t;
}

// The known response: D_rel falls with the packing friction, phi_peak rises
// with the test friction and a little with the packing one.
double d_rel_of(double mu_packing) { return 80 - 60 * mu_packing; }
double phi_of(double mu_packing, double mu_test) { return 25 + 15 * mu_test + 2 * mu_packing; }

class SuggestLibrary : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = fs::temp_directory_path() / ("soilunit_suggest_" + std::to_string(::getpid()) + ".db");
    fs::remove(path_);
  }
  void TearDown() override {
    for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(path_.string() + suffix);
  }

  /// A campaign of `target` whose packings sample mu_p on a grid and whose
  /// triaxial tests sample (mu_p, mu_t) on a grid, every value from the known response.
  std::int64_t sampled_campaign(library::Library& lib, const json& target, int grid = 5, bool reversed = false) {
    const calibrator::Target t = calibrator::parse_target(target.dump(), "synthetic.json");
    const std::int64_t id = calibrator::open_campaign_of(t, lib).id;
    for (int k = 0; k < grid; ++k) {
      const int i = reversed ? grid - 1 - k : k;
      const double mu_p = 0.1 + 0.8 * i / (grid - 1);
      store(lib, id, "density", {{"seed", 1}, {"packing", {{"packing.mu_sliding", mu_p}}}},
            {{"D_rel_pct", d_rel_of(mu_p)}, {"void_ratio", 0.7}});
      for (int j = 0; j < grid; ++j) {
        const double mu_t = 0.1 + 0.9 * j / (grid - 1);
        store(lib, id, "strength",
              {{"seed", 1}, {"packing", {{"packing.mu_sliding", mu_p}}}, {"test", {{"test.mu_sliding", mu_t}}}},
              {{"phi_peak_deg", phi_of(mu_p, mu_t) + phi_shift_}});
      }
    }
    // The surrogate reads finished campaigns only.
    lib.set_campaign_status(id, "done");
    return id;
  }

  static void store(library::Library& lib, std::int64_t campaign, const char* stage, const json& point,
                    const json& results) {
    library::EvaluationRecord e;
    e.campaign_id = campaign, e.stage = stage, e.params = point, e.params_key = library::canonical(point);
    e.results = results;
    lib.store_evaluation(e);
  }

  static void store_row(library::Library& lib, const char* state, double phi, double d_rel) {
    library::SoilUnitRecord u;
    u.source = "soilunit";
    u.row = {{"density_state", state}, {"psd", "mono"}, {"phi_peak_deg", phi}, {"relative_density_pct", d_rel}};
    lib.store_soil_unit(u, {});
  }

  fs::path path_;
  double phi_shift_ = 0;  ///< added to the known phi response (a library that says otherwise)
};

TEST_F(SuggestLibrary, FindsTheParametersOfAStateBetweenTheSamples) {
  library::Library lib(path_.string());
  const std::int64_t id = sampled_campaign(lib, mono_target());
  calibrator::SuggestRequest r;
  r.phi_peak_deg = 33, r.d_rel_pct = 45;
  const calibrator::Suggestion s = calibrator::suggest(lib, r);
  EXPECT_EQ(s.campaign_ids, std::vector<std::int64_t>{id});
  EXPECT_EQ(s.density_samples, 5u);
  EXPECT_EQ(s.strength_samples, 25u);
  // Closed form: D_rel 45 at mu_p = 35/60; phi 33 at mu_t = (8 - 2 mu_p)/15.
  // The responses are linear and sampled without noise, so the surrogate is
  // nearly exact: 0.01 in each friction is 0.6% D_rel and 0.15 deg.
  const double mu_p = 35.0 / 60, mu_t = (8 - 2 * mu_p) / 15;
  EXPECT_NEAR(s.parameters.at("packing.mu_sliding"), mu_p, 0.01);
  EXPECT_NEAR(s.parameters.at("test.mu_sliding"), mu_t, 0.01);
  EXPECT_NEAR(s.phi_peak_deg.mean, 33, 0.1);
  EXPECT_NEAR(s.d_rel_pct.mean, 45, 0.3);
  // What it did not vary stays as the target fixed it.
  EXPECT_DOUBLE_EQ(s.fixed.at("test.mu_rolling"), 0.1);
  // The confidence box holds the suggestion and lies inside the sampled box.
  for (const auto& [name, v] : s.parameters) {
    const auto [lo, hi] = s.confidence_box.at(name);
    EXPECT_LE(lo, v);
    EXPECT_GE(hi, v);
    EXPECT_GE(lo, s.sampled_box.at(name).first);
    EXPECT_LE(hi, s.sampled_box.at(name).second);
    EXPECT_LT(hi - lo, s.sampled_box.at(name).second - s.sampled_box.at(name).first) << name << ": a box that shrank";
  }
}

// The suggestion depends on what the library holds, not on the order it was
// stored in: campaigns finished in another order, or their evaluations
// stored in another order, give the same bits.
TEST_F(SuggestLibrary, TheSuggestionDoesNotDependOnTheOrderOfStorage) {
  calibrator::SuggestRequest r;
  r.phi_peak_deg = 33, r.d_rel_pct = 45;
  calibrator::Suggestion first;
  {
    library::Library lib(path_.string());
    sampled_campaign(lib, mono_target(), 5, false);
    first = calibrator::suggest(lib, r);
  }
  TearDown();
  library::Library lib(path_.string());
  sampled_campaign(lib, mono_target(), 5, true);
  const calibrator::Suggestion second = calibrator::suggest(lib, r);
  EXPECT_EQ(first.parameters, second.parameters);
  EXPECT_EQ(first.phi_peak_deg.mean, second.phi_peak_deg.mean);
  EXPECT_EQ(first.phi_peak_deg.sd, second.phi_peak_deg.sd);
  EXPECT_EQ(first.d_rel_pct.mean, second.d_rel_pct.mean);
}

TEST_F(SuggestLibrary, RefusesARequestOutsideTheSampledResponsesWithTheNearestRows) {
  library::Library lib(path_.string());
  sampled_campaign(lib, mono_target());
  store_row(lib, "near", 39, 50);
  store_row(lib, "far", 30, 20);
  calibrator::SuggestRequest r;
  r.phi_peak_deg = 50, r.d_rel_pct = 45;  // sampled phi: 25 + 15 mu_t + 2 mu_p over [0.1, 1] x [0.1, 0.9]
  try {
    calibrator::suggest(lib, r);
    FAIL() << "phi_peak 50 deg lies beyond every sample";
  } catch (const calibrator::CannotSuggest& e) {
    EXPECT_NE(std::string(e.what()).find("sampled phi_peak 26.7-41.8 deg only"), std::string::npos) << e.what();
    ASSERT_EQ(e.nearest.size(), 2u);
    EXPECT_EQ(e.nearest[0].unit.row["density_state"], "near");
  }
  r.phi_peak_deg = 33, r.d_rel_pct = 95;  // sampled D_rel: 26-74%
  EXPECT_THROW(calibrator::suggest(lib, r), calibrator::CannotSuggest);
  r.d_rel_pct = 45, r.psd = "binary";  // no binary campaign at all
  EXPECT_THROW(calibrator::suggest(lib, r), calibrator::CannotSuggest);
}

TEST_F(SuggestLibrary, DoesNotMixSpecimensOfAnotherSize) {
  library::Library lib(path_.string());
  sampled_campaign(lib, mono_target(400));
  // A 2,000-sphere campaign with too few samples of its own: not pooled with the 400-sphere one.
  const std::int64_t big = sampled_campaign(lib, mono_target(2000), 2);
  calibrator::SuggestRequest r;
  r.phi_peak_deg = 33, r.d_rel_pct = 45;
  const calibrator::Suggestion s = calibrator::suggest(lib, r);
  EXPECT_EQ(s.particles, 400u);
  EXPECT_EQ(std::count(s.campaign_ids.begin(), s.campaign_ids.end(), big), 0);
}

TEST_F(SuggestLibrary, PinnedParametersAreHeldNotSearched) {
  library::Library lib(path_.string());
  sampled_campaign(lib, mono_target());
  calibrator::SuggestRequest r;
  r.phi_peak_deg = 33, r.d_rel_pct = 45;
  r.pinned = {{"packing.mu_sliding", 0.5}};  // D_rel 50 there: 5% off 45, within the widened tolerance
  r.d_rel_tolerance_pct = 6;
  const calibrator::Suggestion s = calibrator::suggest(lib, r);
  EXPECT_EQ(s.parameters.count("packing.mu_sliding"), 0u);
  EXPECT_DOUBLE_EQ(s.fixed.at("packing.mu_sliding"), 0.5);
  EXPECT_NEAR(s.parameters.at("test.mu_sliding"), (8 - 2 * 0.5) / 15, 0.01);
  EXPECT_NEAR(s.d_rel_pct.mean, 50, 0.3);
}

TEST_F(SuggestLibrary, LeavesUnfinishedCampaignsOut) {
  library::Library lib(path_.string());
  const std::int64_t id = sampled_campaign(lib, mono_target());
  lib.set_campaign_status(id, "running");  // killed, or still running
  calibrator::SuggestRequest r;
  r.phi_peak_deg = 33, r.d_rel_pct = 45;
  EXPECT_THROW(calibrator::suggest(lib, r), calibrator::CannotSuggest);
}

TEST_F(SuggestLibrary, RefusesAHeldValueItNeverSampled) {
  library::Library lib(path_.string());
  sampled_campaign(lib, mono_target());  // test.mu_rolling always 0.1; packing.mu_sliding 0.1-0.9
  calibrator::SuggestRequest r;
  r.phi_peak_deg = 33, r.d_rel_pct = 45;
  r.pinned = {{"test.mu_rolling", 0.3}};
  try {
    calibrator::suggest(lib, r);
    FAIL() << "a rolling resistance the library never ran";
  } catch (const calibrator::CannotSuggest& e) {
    EXPECT_NE(std::string(e.what()).find("holds test.mu_rolling at 0.3, which its campaigns sampled only at 0.1"),
              std::string::npos) << e.what();
  }
  r.pinned = {{"packing.mu_sliding", 0.95}};
  EXPECT_THROW(calibrator::suggest(lib, r), calibrator::CannotSuggest) << "beyond the sampled 0.1-0.9";
}

TEST_F(SuggestLibrary, APackingsTestValuesAreNotSamples) {
  library::Library lib(path_.string());
  // The lab config's test friction is 0.5 but the triaxial tests sampled 0.1-1.0;
  // with start values inside, a packing's 0.5 would not widen the box, so move the lab's outside.
  json t = mono_target();
  t["lab"]["triaxial"]["pair_defaults"]["mu_sliding"] = 0.05;
  t["free"][1]["bounds"] = {0.05, 1.0};
  sampled_campaign(lib, t);
  calibrator::SuggestRequest r;
  r.phi_peak_deg = 33, r.d_rel_pct = 45;
  const calibrator::Suggestion s = calibrator::suggest(lib, r);
  EXPECT_DOUBLE_EQ(s.sampled_box.at("test.mu_sliding").first, 0.1) << "the packings' 0.05 was never tested";
}

TEST_F(SuggestLibrary, RanksRowsByDistanceInToleranceUnits) {
  library::Library lib(path_.string());
  store_row(lib, "a", 35, 50);  // (2/1, 5/3): 2.60
  store_row(lib, "b", 33, 54);  // (0, 9/3): 3.00
  store_row(lib, "c", 34, 46);  // (1, 1/3): 1.05
  const std::vector<calibrator::RankedUnit> ranked = calibrator::rank_units_near(lib, 33, 45, 1, 3);
  ASSERT_EQ(ranked.size(), 3u);
  EXPECT_EQ(ranked[0].unit.row["density_state"], "c");
  EXPECT_EQ(ranked[1].unit.row["density_state"], "a");
  EXPECT_EQ(ranked[2].unit.row["density_state"], "b");
  EXPECT_NEAR(ranked[0].distance, std::sqrt(1 + 1.0 / 9), 1e-12);
  EXPECT_NEAR(ranked[2].distance, 3.0, 1e-12);
}

TEST_F(SuggestLibrary, TheSuggestionBecomesATargetThatStartsThere) {
  library::Library lib(path_.string());
  sampled_campaign(lib, mono_target());
  calibrator::SuggestRequest r;
  r.phi_peak_deg = 33, r.d_rel_pct = 45;
  const calibrator::Suggestion s = calibrator::suggest(lib, r);
  const json t = calibrator::target_from_suggestion(s, r, s.confidence_box, {11, 12, 13}, "suggested");
  const calibrator::Target target = calibrator::parse_target(t.dump(), "suggested.json");
  ASSERT_EQ(target.free.size(), 2u);
  for (const calibrator::FreeParameter& p : target.free) {
    EXPECT_DOUBLE_EQ(p.start, s.parameters.at(p.name));
    EXPECT_DOUBLE_EQ(p.lower, s.confidence_box.at(p.name).first);
  }
  EXPECT_EQ(target.verification_seeds, (std::vector<std::uint64_t>{11, 12, 13}));
  EXPECT_EQ(calibrator::compatibility_key(target), s.group_key) << "the same lab: its evaluations join the group";
}


TEST_F(SuggestLibrary, TheCommandLineAnswersRefusesAndRanks) {
  {
    library::Library lib(path_.string());
    sampled_campaign(lib, mono_target());
    store_row(lib, "near", 34, 46);
  }
  const fs::path log = path_.string() + ".log";
  const std::string db = " --db \"" + path_.string() + "\"";
  auto [code, out] = soilunit_cli("suggest --phi-peak 33 --drel 45 --json" + db, log);
  ASSERT_EQ(code, 0) << out;
  const json s = json::parse(out);
  EXPECT_NEAR(s["predicted"]["phi_peak_deg"]["mean"].get<double>(), 33, 0.1);
  EXPECT_NEAR(s["parameters"]["packing.mu_sliding"].get<double>(), 35.0 / 60, 0.01);
  std::tie(code, out) = soilunit_cli("suggest --phi-peak 60 --drel 45" + db, log);
  EXPECT_EQ(code, 8) << "the library cannot answer: " << out;
  EXPECT_NE(out.find("sampled phi_peak 26.7-41.8 deg only"), std::string::npos) << out;
  EXPECT_NE(out.find("soil unit 1 (near, mono, soilunit): phi_peak 34.0 deg, D_rel 46.0%"), std::string::npos) << out;
  std::tie(code, out) = soilunit_cli("suggest --phi-peak 33 --drel 45 --phi-tolerance 0" + db, log);
  EXPECT_EQ(code, 2) << "a tolerance must be positive: " << out;
  std::tie(code, out) = soilunit_cli("suggest --phi-peak 33 --drel 45 --db \"" + path_.string() + ".missing\"", log);
  EXPECT_EQ(code, 2) << out;
  std::tie(code, out) = soilunit_cli("query --near 33,45" + db, log);
  ASSERT_EQ(code, 0) << out;
  EXPECT_NE(out.find("    1.05 1"), std::string::npos) << "distance sqrt(1 + 1/9) first: " << out;
  std::tie(code, out) = soilunit_cli("query --near 33" + db, log);
  EXPECT_EQ(code, 2) << "--near takes PHI,DREL: " << out;
  fs::remove(log);
}

/// mono_target on a small, fast specimen: the samples are synthetic, only
/// the warm-started campaigns run.
json fast_target() {
  json t = mono_target(150);
  t["lab"]["triaxial"]["max_axial_strain"] = 0.02;
  t["lab"]["triaxial"]["record_every_strain"] = 0.002;
  return t;
}

/// `base` asking D_rel 45 +- 3 and phi_peak 33 +- 1 from the library, one
/// evaluation per stage: NLopt's first point, which is the start.
json warm_target(const json& base) {
  json warm = base;
  warm["name"] = "warm";
  warm["start"] = "library";
  warm["goals"] = {{"D_rel_pct", {{"value", 45}, {"tolerance", 3}}}, {"phi_peak_deg", {{"value", 33}, {"tolerance", 1}}}};
  warm["budget"] = {{"density_evaluations", 1}, {"strength_evaluations", 1}};
  warm["seeds"] = {{"calibration", {1}}, {"verification", {2}}};
  return warm;
}

TEST_F(SuggestLibrary, AWarmStartedCampaignStartsFromTheSuggestion) {
  library::Library lib(path_.string());
  const json base = fast_target();
  sampled_campaign(lib, base);
  const json warm = warm_target(base);
  const calibrator::Target target = calibrator::parse_target(warm.dump(), "warm.json");
  calibrator::SuggestRequest r;
  r.phi_peak_deg = 33, r.d_rel_pct = 45, r.psd = "mono", r.group_key = calibrator::compatibility_key(target);
  r.pinned = {{"test.mu_rolling", 0.1}};
  const calibrator::Suggestion expected = calibrator::suggest(lib, r);

  std::ostringstream log;
  const calibrator::CampaignResult first = calibrator::run_campaign(target, lib, log);
  EXPECT_NE(log.str().find("warm start from the library"), std::string::npos) << log.str();
  std::map<std::string, double> started;
  std::size_t warm_records = 0;
  for (const library::EvaluationRecord& e : lib.evaluations(first.campaign_id)) {
    warm_records += e.stage == "warm-start";
    if (e.stage == "density" && !started.count("packing.mu_sliding"))
      started["packing.mu_sliding"] = e.params["packing"]["packing.mu_sliding"].get<double>();
    if (e.stage == "strength" && !started.count("test.mu_sliding"))
      started["test.mu_sliding"] = e.params["test"]["test.mu_sliding"].get<double>();
  }
  EXPECT_EQ(warm_records, 1u);
  ASSERT_EQ(started.size(), 2u) << log.str();
  // The campaign's points are rounded to 12 digits (its cache keys).
  for (const auto& [name, v] : started) EXPECT_NEAR(v, expected.parameters.at(name), 1e-9) << name;

  // Run again: a finished campaign only reports its unit (the resumption of
  // a killed one: AKilledWarmStartResumesFromItsStoredSuggestion).
  std::ostringstream again;
  const calibrator::CampaignResult second = calibrator::run_campaign(target, lib, again);
  EXPECT_EQ(second.computed, 0u) << again.str();
  EXPECT_EQ(second.soil_unit_id, first.soil_unit_id);
}

TEST_F(SuggestLibrary, AKilledWarmStartResumesFromItsStoredSuggestion) {
  const json base = fast_target();
  const json warm = warm_target(base);
  const fs::path target_file = path_.string() + ".warm.json";
  std::ofstream(target_file) << warm.dump();
  calibrator::SuggestRequest r;
  r.phi_peak_deg = 33, r.d_rel_pct = 45, r.psd = "mono";
  {
    library::Library lib(path_.string());
    sampled_campaign(lib, base);
    r.group_key = calibrator::compatibility_key(calibrator::parse_target(warm.dump(), "warm.json"));
  }
  library::Library before(path_.string());
  const calibrator::Suggestion expected = calibrator::suggest(before, r);
  const fs::path log = path_.string() + ".log";
  const std::string command = "calibrate \"" + target_file.string() + "\" --db \"" + path_.string() + "\"";
  // Killed once its first packing is stored (the warm start's record is stored before it).
  auto [code, out] = soilunit_cli(command, log, "SOILUNIT_FAULT_AT=evaluation-stored:1");
  ASSERT_NE(code, 0) << out;
  {
    // Meanwhile another campaign finishes whose triaxial tests read 3 deg higher: a
    // surrogate fitted now would move the test friction by about 0.2.
    library::Library lib(path_.string());
    phi_shift_ = 3;
    json other = base;
    other["name"] = "other";  // the same lab, so the same group
    sampled_campaign(lib, other);
  }
  std::tie(code, out) = soilunit_cli(command, log);
  ASSERT_EQ(code, 0) << out;
  library::Library lib(path_.string());
  std::int64_t warm_id = 0;
  for (const library::CampaignRecord& c : lib.campaigns())
    if (c.name == "warm") warm_id = c.id;
  std::size_t warm_records = 0, packings = 0;
  double test_start = -1;
  for (const library::EvaluationRecord& e : lib.evaluations(warm_id)) {
    warm_records += e.stage == "warm-start";
    packings += e.stage == "density";
    if (e.stage == "strength" && test_start < 0) test_start = e.params["test"]["test.mu_sliding"].get<double>();
  }
  EXPECT_EQ(warm_records, 1u);
  EXPECT_EQ(packings, 1u) << "the packing stored before the kill was served, not redone";
  EXPECT_NEAR(test_start, expected.parameters.at("test.mu_sliding"), 1e-9) << out;
  fs::remove(target_file);
  fs::remove(log);
}

TEST_F(SuggestLibrary, AWarmStartWithoutSamplesStartsCold) {
  library::Library lib(path_.string());
  json t = fast_target();
  t["start"] = "library";
  t["budget"] = {{"density_evaluations", 1}, {"strength_evaluations", 1}};
  std::ostringstream log;
  const calibrator::Target target = calibrator::parse_target(t.dump(), "cold.json");
  calibrator::run_campaign(target, lib, log);
  EXPECT_NE(log.str().find("warm start: the library cannot suggest"), std::string::npos) << log.str();
  const std::vector<library::EvaluationRecord> e = lib.evaluations(lib.campaigns()[0].id);
  ASSERT_FALSE(e.empty());
  EXPECT_EQ(e[0].stage, "warm-start");
  EXPECT_EQ(e[0].status, "cold");
  // Cold: the given start values.
  EXPECT_DOUBLE_EQ(e[1].params["packing"]["packing.mu_sliding"].get<double>(), 0.3);
}

}  // namespace
}  // namespace soilunit
