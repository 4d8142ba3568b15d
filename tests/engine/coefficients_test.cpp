// The coefficient table (core/coefficients.hpp): it covers every member of
// PairCoefficients once, its allowed values are the ones the model refuses
// outside of, and its mixing rules are the report's.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

#include "core/coefficients.hpp"
#include "core/error.hpp"
#include "model/compile.hpp"

namespace soilunit {
namespace {

TEST(CoefficientTable, CoversEveryMemberOnce) {
  const auto& table = pair_coefficient_table();
  // A member without a row would be read by no file and checked by nobody.
  EXPECT_EQ(sizeof(PairCoefficients), table.size() * sizeof(double));
  std::set<std::string> keys;
  PairCoefficients c;
  for (const PairCoefficientInfo& info : table) {
    EXPECT_TRUE(keys.insert(info.key).second) << info.key << " twice";
    c.*info.member = 0;
  }
  // Every member written through the table: distinct pointers, all of them.
  for (const PairCoefficientInfo& info : table) c.*info.member += 1;
  for (const PairCoefficientInfo& info : table) EXPECT_EQ(c.*info.member, 1.0) << info.key << " shares a member";
  EXPECT_EQ(find_pair_coefficient("mu_sliding")->member, &PairCoefficients::mu_sliding);
  EXPECT_EQ(find_pair_coefficient("friction"), nullptr);
}

TEST(CoefficientTable, LibraryColumnsAreUniqueAndTheReportLinesComplete) {
  std::set<std::string> columns;
  std::set<int> lines;
  for (const PairCoefficientInfo& info : pair_coefficient_table()) {
    EXPECT_TRUE(columns.insert(info.row_key).second) << info.row_key << " is two coefficients' column";
    if (info.report_line > 0) {
      EXPECT_TRUE(lines.insert(info.report_line).second) << info.key;
      EXPECT_STRNE(info.report_label, "") << info.key;
    }
  }
  // Table 3.4.4.1 lists seven contact coefficients: NDAMP, TDAMP, the three
  // friction coefficients, NormK and ShearK, in that order.
  ASSERT_EQ(lines.size(), 7u);
  EXPECT_EQ(*lines.begin(), 1);
  EXPECT_EQ(*lines.rbegin(), 7);
  const auto order = pair_coefficients_in_row_order();
  EXPECT_STREQ(order[0]->row_key, "ndamp");
  EXPECT_STREQ(order[6]->row_key, "sheark");
  EXPECT_EQ(order[7]->report_line, 0);
}

TEST(CoefficientTable, DefaultsAreAllowed) {
  const PairCoefficients c;
  for (const PairCoefficientInfo& info : pair_coefficient_table())
    EXPECT_TRUE(info.allowed.contains(c.*info.member)) << info.key << " = " << c.*info.member;
}

TEST(CoefficientTable, MixingIsTheReportsRule) {
  // Self pairs 0.25 and 1: arithmetic mean 0.625, geometric mean 0.5
  // (exact in binary, so equality is the right test).
  PairCoefficients a, b;
  for (const PairCoefficientInfo& info : pair_coefficient_table()) a.*info.member = 0.25, b.*info.member = 1.0;
  const PairCoefficients m = mix_pair_coefficients(a, b);
  for (const char* key : {"NormK", "ShearK", "NDAMP", "TDAMP", "VOL", "ANG_deg"})
    EXPECT_EQ(m.*find_pair_coefficient(key)->member, 0.625) << key;
  for (const char* key : {"mu_sliding", "mu_jamming", "mu_rolling", "GAMMA_N_m"})
    EXPECT_EQ(m.*find_pair_coefficient(key)->member, 0.5) << key;
}

/// A one-sphere model whose self pair has `key` = value.
SimModel model_with(const char* key, double value, SimState& state) {
  SimModel m;
  m.source = "t.json";
  m.species.push_back(Species{"sand"});
  PairCoefficients c;
  c.*find_pair_coefficient(key)->member = value;
  m.pair_coefficients = {c};
  const Species& sand = m.species[0];
  state.particles.add(0, 0, Vec3::Zero(), 0.001, sand.density_kg_m3, sand.bulk_modulus_Pa(), false);
  return m;
}

TEST(CoefficientTable, TheModelRefusesWhatTheTableForbids) {
  struct Case {
    const char* key;
    double allowed, forbidden;
    const char* rule;
  };
  const Case cases[] = {
      {"NormK", -1e5, 0.0, "non-zero"},        {"ShearK", 0.9, 0.0, "> 0"},
      {"NDAMP", 1.0, 1.01, "in [0, 1]"},       {"TDAMP", 0.0, -0.1, "in [0, 1]"},
      {"mu_sliding", 2.0, -0.5, ">= 0"},       {"mu_jamming", 0.1, -1e-9, ">= 0"},
      {"mu_rolling", 0.1, -0.1, ">= 0"},       {"GAMMA_N_m", 0.0, -0.072, ">= 0"},
      {"VOL", 0.01, -0.01, ">= 0"},            {"ANG_deg", 89.0, 90.0, "in [0, 90)"},
  };
  EXPECT_EQ(std::size(cases), pair_coefficient_table().size());
  for (const Case& c : cases) {
    SCOPED_TRACE(c.key);
    const PairCoefficientInfo& info = *find_pair_coefficient(c.key);
    EXPECT_TRUE(info.allowed.contains(c.allowed));
    EXPECT_FALSE(info.allowed.contains(c.forbidden));
    {
      SimState state;
      EXPECT_NO_THROW(compile_model(model_with(c.key, c.allowed, state), state));
    }
    SimState state;
    try {
      compile_model(model_with(c.key, c.forbidden, state), state);
      ADD_FAILURE() << "accepted " << c.forbidden;
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(std::string("/pairs/sand-sand/") + c.key), std::string::npos) << what;
      EXPECT_NE(what.find(c.rule), std::string::npos) << what;
    }
  }
}

}  // namespace
}  // namespace soilunit
