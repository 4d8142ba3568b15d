// The three packing parameter sets of report Table 3.4.1.1 must give void
// ratios in the report's order, 0.88 > 0.82 > 0.64 (label "validation").
#include <gtest/gtest.h>

#include <fstream>

#include <nlohmann/json.hpp>

#include "../test_helpers.hpp"
#include "lab/lab_program.hpp"

namespace soilunit {
namespace {

TEST(PackingValidation, Table3411VoidRatiosInTheReportsOrder) {
  test::use_one_thread();
  const nlohmann::json table =
      nlohmann::json::parse(std::ifstream(std::string(SOILUNIT_SOURCE_DIR) + "/tests/data/reference/packing_table_3_4_1_1.json"));
  const nlohmann::json& common = table["common"];
  std::vector<double> ours, report;
  for (const nlohmann::json& row : table["rows"]) {
    const nlohmann::json config = {
        {"specimen",
         {{"particles", 1000},
          {"seed", 1},
          {"grains",
           {{{"name", "sand"},
             {"radius_m", common["radius_m"]},
             {"density_kg_m3", common["density_kg_m3"]},
             {"youngs_modulus_Pa", common["young_Pa"]},
             {"poisson_ratio", common["poisson"]}}}}}},
        // Isotropic compression to 2 kPa, about the mean stress in the
        // report's 200 mm column deposited under gravity.
        {"packing",
         {{"pressure_Pa", 2000},
          {"pair_defaults",
           {{"NormK", common["normk"]},
            {"ShearK", common["sheark"]},
            {"NDAMP", row["ndamp"]},
            {"TDAMP", row["tdamp"]},
            {"mu_sliding", row["sliding_friction"]},
            {"mu_rolling", row["rolling_friction"]}}}}},
        {"triaxial", nlohmann::json::object()}};
    const lab::PackResult r = lab::pack_specimen(lab::parse_lab_config(config.dump(), "table 3.4.1.1"));
    EXPECT_TRUE(r.compression.converged);
    ours.push_back(r.void_ratio);
    report.push_back(row["void_ratio"].get<double>());
    test::note("mu " + test::num(row["sliding_friction"].get<double>()) + ": e = " + test::num(r.void_ratio) +
               " (report " + test::num(report.back()) + "), D_rel " + test::num(r.relative_density) + ", " +
               std::to_string(r.compression.steps) + " steps");
  }
  ASSERT_EQ(ours.size(), 3u);
  // Order, with margins well above the seed-to-seed scatter of e at 1,000
  // spheres (~0.005): the report's gaps are 0.06 and 0.18.
  EXPECT_GT(ours[0], ours[1] + 0.02);
  EXPECT_GT(ours[1], ours[2] + 0.1);
}

}  // namespace
}  // namespace soilunit
