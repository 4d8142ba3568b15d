// `calibrate --dry-run`'s estimate: the evaluations a campaign can still
// compute, counted from its budget and what the library holds, and their
// core-hours at the library's stored costs. Every expected number below is
// counted by hand from the target and the records the test stores.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "campaign.hpp"
#include "campaign_estimate.hpp"
#include "library.hpp"
#include "soilunit_cli.hpp"
#include "target.hpp"

namespace soilunit {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// Two calibration seeds, three verification seeds, budgets 10 and 12.
json target_json(int particles, const std::string& name) {
  return json::parse(R"({
    "name": "estimate", "psd": "mono",
    "lab": {
      "specimen": {"particles": 400, "grains": [
        {"name": "primary", "radius_m": 0.0025, "density_kg_m3": 2650, "youngs_modulus_Pa": 1.724e8, "poisson_ratio": 0.17}]},
      "packing": {"pressure_Pa": 10000, "pair_defaults": {"NormK": 1.0, "ShearK": 0.9, "NDAMP": 0.7, "TDAMP": 0.4, "mu_sliding": 0.3}},
      "triaxial": {"confining_Pa": [100000], "max_axial_strain": 0.10,
        "pair_defaults": {"NormK": 1.0, "ShearK": 0.9, "NDAMP": 0.7, "TDAMP": 0.4, "mu_sliding": 0.5, "mu_rolling": 0.1}}
    },
    "free": [{"name": "packing.mu_sliding", "bounds": [0.0, 1.0]}, {"name": "test.mu_sliding", "bounds": [0.1, 1.0]}],
    "goals": {"D_rel_pct": {"value": 40, "tolerance": 3}, "phi_peak_deg": {"value": 33, "tolerance": 2}},
    "budget": {"density_evaluations": 10, "strength_evaluations": 12},
    "seeds": {"calibration": [1, 2], "verification": [3, 4, 5]}
  })")
      .patch(json::array({{{"op", "replace"}, {"path", "/lab/specimen/particles"}, {"value", particles}},
                          {{"op", "replace"}, {"path", "/name"}, {"value", name}}}));
}

calibrator::Target target(int particles = 400, const std::string& name = "estimate") {
  return calibrator::parse_target(target_json(particles, name).dump(), name + ".json");
}

class CampaignEstimate : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = (fs::temp_directory_path() / ("soilunit_estimate_" + std::to_string(::getpid()) + "_" +
                                          ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".db"))
                .string();
    clean();
  }
  void TearDown() override { clean(); }
  void clean() {
    for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(path_ + suffix);
  }
  /// One stored evaluation: a packing (no "test" in its point) or a triaxial.
  static void store(library::Library& lib, std::int64_t campaign, const std::string& stage, bool triaxial, int seed,
                    std::int64_t particles, double wall_s, std::int64_t threads, const std::string& status = "ok") {
    library::EvaluationRecord e;
    e.campaign_id = campaign, e.stage = stage, e.status = status;
    e.params = {{"seed", seed}, {"packing", {{"packing.mu_sliding", 0.1 * seed}}}};
    if (triaxial) e.params["test"] = {{"test.mu_sliding", 0.5}};
    e.params_key = library::canonical(e.params);
    e.results = json::object();
    e.particles = particles, e.wall_s = wall_s, e.threads = threads, e.steps = 1000;
    lib.store_evaluation(e);
  }
  std::string path_;
};

TEST_F(CampaignEstimate, ANewCampaignNeedsItsWholeBudgetAndHasNoCostInAnEmptyLibrary) {
  const calibrator::CampaignEstimate e = calibrator::estimate_campaign(target(), nullptr);
  EXPECT_FALSE(e.campaign_id);
  // 10 density calls x 2 seeds + 3 verification packings; 12 x 2 + 3 triaxials;
  // the specimens of the 2 calibration and 3 verification seeds.
  EXPECT_EQ(e.packings, 23u);
  EXPECT_EQ(e.triaxials, 27u);
  EXPECT_EQ(e.specimens, 5u);
  EXPECT_EQ(e.evaluations(), 50u);
  EXPECT_FALSE(e.core_hours) << "no stored cost: no estimate";
}

TEST_F(CampaignEstimate, EachStartMaySpendTheStagesBudget) {
  json three = target_json(400, "three starts");
  three["budget"]["starts"] = 3;
  const calibrator::CampaignEstimate e = calibrator::estimate_campaign(calibrator::parse_target(three.dump(), "t.json"), nullptr);
  // 3 searches x 10 density calls x 2 seeds + 3 verification packings; 3 x 12 x 2 + 3 triaxials.
  EXPECT_EQ(e.packings, 63u);
  EXPECT_EQ(e.triaxials, 75u);
  EXPECT_EQ(e.specimens, 5u) << "the same seeds' specimens";
}

TEST_F(CampaignEstimate, CostsComeFromTheSameSurfaceFirstAndAnotherSpecimensScaledPerSphere) {
  library::Library lib(path_);
  // Another specimen size (800 spheres) only: its costs scaled to 400 spheres.
  const std::int64_t other = calibrator::open_campaign_of(target(800, "other"), lib).id;
  store(lib, other, "density", false, 1, 800, 40.0, 2);   // 80 core-s at 800: 40 at 400
  store(lib, other, "strength", true, 1, 800, 100.0, 1);  // 100 core-s at 800: 50 at 400
  store(lib, other, "strength", true, 2, 800, 1.0, 1, "unstable");  // not a cost: it stopped early
  const std::size_t campaigns = lib.campaigns().size();
  calibrator::CampaignEstimate e = calibrator::estimate_campaign(target(), &lib);
  EXPECT_EQ(lib.campaigns().size(), campaigns) << "the estimate opens no campaign";
  EXPECT_FALSE(e.packing_cost.compatible);
  EXPECT_EQ(e.packing_cost.samples, 1u);
  EXPECT_DOUBLE_EQ(e.packing_cost.core_s, 40.0);
  EXPECT_EQ(e.triaxial_cost.samples, 1u);
  EXPECT_DOUBLE_EQ(e.triaxial_cost.core_s, 50.0);
  ASSERT_TRUE(e.core_hours);
  EXPECT_DOUBLE_EQ(*e.core_hours, ((23 + 5) * 40.0 + 27 * 50.0) / 3600);

  // A campaign of the same specimen (another name, another target) now
  // stands for the surface, and the other size no longer counts.
  const std::int64_t same = calibrator::open_campaign_of(target(400, "sibling"), lib).id;
  store(lib, same, "density", false, 1, 400, 10.0, 2);
  store(lib, same, "verify", false, 3, 400, 30.0, 1);
  store(lib, same, "verify", true, 3, 400, 60.0, 1);
  e = calibrator::estimate_campaign(target(), &lib);
  EXPECT_TRUE(e.packing_cost.compatible);
  EXPECT_EQ(e.packing_cost.samples, 2u);
  EXPECT_DOUBLE_EQ(e.packing_cost.core_s, 25.0);  // (20 + 30) / 2
  EXPECT_DOUBLE_EQ(e.triaxial_cost.core_s, 60.0);
  EXPECT_DOUBLE_EQ(*e.core_hours, ((23 + 5) * 25.0 + 27 * 60.0) / 3600);
}

TEST_F(CampaignEstimate, AResumedCampaignComputesOnlyWhatItHasNotStoredAndAFinishedOneNothing) {
  library::Library lib(path_);
  const calibrator::Target t = target();
  const std::int64_t id = calibrator::open_campaign_of(t, lib).id;
  for (int k = 0; k < 4; ++k) store(lib, id, "density", false, 10 + k, 400, 10.0, 1);
  for (int k = 0; k < 2; ++k) store(lib, id, "strength", true, 10 + k, 400, 20.0, 1);
  store(lib, id, "verify", false, 3, 400, 10.0, 1);
  store(lib, id, "verify", true, 3, 400, 20.0, 1);
  calibrator::CampaignEstimate e = calibrator::estimate_campaign(t, &lib);
  ASSERT_TRUE(e.campaign_id);
  EXPECT_EQ(*e.campaign_id, id);
  EXPECT_EQ(e.stored, 8u);
  EXPECT_EQ(e.packings, (20u - 4) + (3 - 1));
  EXPECT_EQ(e.triaxials, (24u - 2) + (3 - 1));
  // The calibration seeds', the two verification seeds left, and the first
  // verification seed's, whose programme is rerun for its curves.
  EXPECT_EQ(e.specimens, 2u + 2 + 1);
  EXPECT_DOUBLE_EQ(*e.core_hours, ((18 + 5) * 10.0 + (24 + 1) * 20.0) / 3600);

  library::SoilUnitRecord unit;
  unit.campaign_id = id, unit.source = "soilunit", unit.row = {{"density_state", "medium-dense"}, {"psd", "mono"},
                                                                {"relative_density_pct", 40.0}, {"void_ratio", 0.7},
                                                                {"phi_peak_deg", 33.0}, {"phi_cv_deg", 24.0}};
  lib.store_campaign_soil_unit(unit, {});
  e = calibrator::estimate_campaign(t, &lib);
  ASSERT_TRUE(e.soil_unit_id);
  EXPECT_EQ(e.evaluations(), 0u);
  EXPECT_DOUBLE_EQ(*e.core_hours, 0.0);
}

// The command: several targets in one call, all read before anything runs.
TEST_F(CampaignEstimate, DryRunOfSeveralTargetsPrintsEachAndTheTotalAndWritesNothing) {
  const fs::path dir = fs::path(path_).replace_extension("");
  fs::create_directories(dir);
  auto write = [&](const std::string& file, const json& j) {
    std::ofstream(dir / file) << j.dump();
    return (dir / file).string();
  };
  const std::string a = write("a.json", target_json(400, "a")), b = write("b.json", target_json(400, "b"));
  const fs::path log = dir / "log.txt";
  auto [rc, out] = test::soilunit_cli("calibrate " + a + " " + b + " --db " + path_ + " --dry-run", log);
  EXPECT_EQ(rc, 0) << out;
  EXPECT_NE(out.find("a.json \"a\": a new campaign; at most 50 evaluations"), std::string::npos) << out;
  EXPECT_NE(out.find("b.json \"b\": a new campaign; at most 50 evaluations"), std::string::npos) << out;
  EXPECT_NE(out.find("total: at most 100 evaluations"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(path_)) << "a dry run creates no library";

  // The same target twice (another file, the same content): one campaign, refused.
  const std::string again = write("again.json", target_json(400, "a"));
  std::tie(rc, out) = test::soilunit_cli("calibrate " + a + " " + again + " --db " + path_ + " --dry-run", log);
  EXPECT_EQ(rc, 2) << out;
  EXPECT_NE(out.find("again.json"), std::string::npos) << out;
  EXPECT_NE(out.find("is the same target as " + a), std::string::npos) << out;

  // A bad file after a good one: refused before the first campaign starts.
  json bad = target_json(400, "c");
  bad["budget"]["density_evaluations"] = -1;
  const std::string c = write("c.json", bad);
  std::tie(rc, out) = test::soilunit_cli("calibrate " + a + " " + c + " --db " + path_, log);
  EXPECT_EQ(rc, 2) << out;
  EXPECT_NE(out.find("c.json"), std::string::npos) << out;
  EXPECT_NE(out.find("/budget/density_evaluations"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(path_)) << "nothing ran: no library was opened";
  fs::remove_all(dir);
}

}  // namespace
}  // namespace soilunit
