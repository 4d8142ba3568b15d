// The speed-against-error study's bookkeeping: reading --sweep, the designs
// (finest setting first), and the errors and noise floor computed from runs.
// The physics of each run is the lab programme's, tested elsewhere.
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"
#include "lab/study.hpp"

namespace soilunit::lab {
namespace {

TEST(StudySweep, NamesStartKnobsAndBareValuesAddToTheLastOne) {
  const StudySweep s = parse_sweep({"particles=500,1000,rate=5e-4,2e-3", "dt_factor=0.3,damping=0,0.1"});
  EXPECT_EQ(s.particles, (std::vector<std::uint64_t>{500, 1000}));
  EXPECT_EQ(s.inertial_number, (std::vector<double>{5e-4, 2e-3}));
  EXPECT_EQ(s.time_step_factor, (std::vector<double>{0.3}));
  EXPECT_EQ(s.local_damping, (std::vector<double>{0, 0.1}));
}

TEST(StudySweep, BadKnobsAndValuesNameTheOptionAndWhatIsAllowed) {
  auto message = [](const std::string& text) {
    try {
      parse_sweep({text});
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("speed=2").find("allowed: particles, rate, dt_factor, damping"), std::string::npos);
  EXPECT_NE(message("rate=fast").find("\"fast\" is not a number"), std::string::npos);
  EXPECT_NE(message("dt_factor=1.5").find("1.5 is out of range; allowed: time-step factors in (0, 1]"),
            std::string::npos);
  EXPECT_NE(message("particles=100.5").find("not a whole number"), std::string::npos);
  EXPECT_NE(message("500,1000").find("must start with a knob name"), std::string::npos);
  EXPECT_NE(message("rate=0").find("--sweep"), std::string::npos);
}

StudySweep two_by_two() {
  StudySweep s;
  s.particles = {500, 2000};
  s.inertial_number = {2e-3, 5e-4};
  s.time_step_factor = {0.2};
  s.local_damping = {0};
  return s;
}

TEST(StudyDesign, OneAtATimeStartsAtTheFinestAndVariesEachKnobAlone) {
  const std::vector<StudySetting> s = study_settings(two_by_two(), StudyDesign::kOneAtATime);
  ASSERT_EQ(s.size(), 3u);
  EXPECT_EQ(s[0], (StudySetting{2000, 5e-4, 0.2, 0}));  // most particles, slowest rate
  EXPECT_EQ(s[1], (StudySetting{500, 5e-4, 0.2, 0}));
  EXPECT_EQ(s[2], (StudySetting{2000, 2e-3, 0.2, 0}));
}

TEST(StudyDesign, FullHasEveryCombinationOnceFinestFirst) {
  const std::vector<StudySetting> s = study_settings(two_by_two(), StudyDesign::kFull);
  ASSERT_EQ(s.size(), 4u);
  EXPECT_EQ(s[0], (StudySetting{2000, 5e-4, 0.2, 0}));
  for (std::size_t i = 0; i < s.size(); ++i)
    for (std::size_t j = i + 1; j < s.size(); ++j) EXPECT_FALSE(s[i] == s[j]);
}

StudyRun run_of(const StudySetting& s, std::uint64_t seed, double phi, double e0, std::vector<double> q, double wall) {
  StudyRun r;
  r.setting = s, r.seed = seed, r.phi_peak_deg = phi, r.phi_cv_deg = phi - 5, r.e0 = e0, r.q_peak_Pa = q;
  r.pack_wall_s = 1, r.test_wall_s = wall - 1;
  return r;
}

TEST(StudySummary, ErrorsAreAgainstTheFinestMeanAndNoiseIsItsSpread) {
  const StudySetting fine{2000, 5e-4, 0.2, 0}, coarse{500, 5e-4, 0.2, 0};
  const std::vector<StudyRun> runs = {
      run_of(fine, 1, 36.0, 0.60, {200e3, 400e3}, 80), run_of(fine, 2, 38.0, 0.62, {220e3, 440e3}, 90),
      run_of(coarse, 1, 39.0, 0.64, {231e3, 462e3}, 10), run_of(coarse, 2, 40.0, 0.66, {231e3, 462e3}, 20)};
  StudyRun broken;
  broken.setting = coarse, broken.seed = 3, broken.stable = false;
  std::vector<StudyRun> all = runs;
  all.push_back(broken);
  const StudySummary s = summarise_study({fine, coarse}, all);
  ASSERT_EQ(s.rows.size(), 2u);
  EXPECT_DOUBLE_EQ(s.rows[0].error_phi_peak_deg, 0);
  EXPECT_DOUBLE_EQ(s.rows[0].wall_s, 85);
  EXPECT_EQ(s.rows[1].seeds, 2);
  EXPECT_EQ(s.rows[1].unstable, 1);
  EXPECT_DOUBLE_EQ(s.rows[1].phi_peak_deg, 39.5);
  EXPECT_DOUBLE_EQ(s.rows[1].error_phi_peak_deg, 2.5);   // 39.5 - 37
  EXPECT_NEAR(s.rows[1].error_e0, 0.04, 1e-12);          // 0.65 - 0.61
  EXPECT_NEAR(s.rows[1].error_q_peak_pct, 10.0, 1e-9);   // 231/210 and 462/420: +10% each
  EXPECT_DOUBLE_EQ(s.rows[1].wall_s, 15);
  EXPECT_EQ(s.noise.seeds, 2);
  EXPECT_NEAR(s.noise.phi_peak_deg, std::sqrt(2.0), 1e-12);  // sample std of {36, 38}
  EXPECT_NEAR(s.noise.e0, std::sqrt(2.0) * 0.01, 1e-12);
}

TEST(StudyConfig, SettingReplacesOnlyTheNumericalKnobs) {
  LabConfig base;
  base.specimen.particles = 3000;
  base.triaxial.axial_strain_rate_1_s = 5.0;
  base.test.local_damping = 0.0;
  base.packing.local_damping = 0.3;
  base.packing_compression.pressure_Pa = 2000;
  const LabConfig c = config_at(base, {800, 2e-3, 0.35, 0.1}, 7);
  EXPECT_EQ(c.specimen.particles, 800u);
  EXPECT_EQ(c.specimen.seed, 7u);
  EXPECT_DOUBLE_EQ(c.triaxial.inertial_number, 2e-3);
  EXPECT_DOUBLE_EQ(c.triaxial.axial_strain_rate_1_s, 0);  // the rate now comes from the inertial number
  EXPECT_DOUBLE_EQ(c.time_step_factor, 0.35);
  EXPECT_DOUBLE_EQ(c.test.local_damping, 0.1);
  EXPECT_DOUBLE_EQ(c.packing.local_damping, 0.3);  // damping is a test-stage knob
  EXPECT_DOUBLE_EQ(c.packing_compression.pressure_Pa, 2000);
}

}  // namespace
}  // namespace soilunit::lab
