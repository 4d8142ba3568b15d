// Calibration to measured curves: the misfit's norm against closed forms,
// the CSV reader's checks, and a campaign that recovers the friction that
// produced a curve.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "campaign.hpp"
#include "core/error.hpp"
#include "lab/lab_program.hpp"
#include "library.hpp"
#include "measured_curves.hpp"
#include "target.hpp"

namespace soilunit {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

calibrator::MeasuredCurve lab_curve() {
  calibrator::MeasuredCurve c;
  c.confining_Pa = 70e3;
  for (int k = 1; k <= 10; ++k) {
    const double e = 0.002 * k;
    c.axial_strain.push_back(e);
    c.q_Pa.push_back(150e3 * e / (0.004 + e));
    c.volumetric_strain.push_back(0.3 * e - 10 * e * e);
  }
  return c;
}

/// The lab curve as a simulation's, from a consolidated first point at zero strain.
std::vector<lab::TriaxialPoint> simulated(const calibrator::MeasuredCurve& c, double q_factor, double dv) {
  std::vector<lab::TriaxialPoint> out(1);
  for (std::size_t k = 0; k < c.axial_strain.size(); ++k) {
    lab::TriaxialPoint p;
    p.axial_strain = c.axial_strain[k];
    p.q_Pa = q_factor * c.q_Pa[k];
    p.volumetric_strain = c.volumetric_strain[k] + dv;
    out.push_back(p);
  }
  out.front().volumetric_strain = 0;
  return out;
}

TEST(CurveMisfit, IsZeroOnTheCurveAndTheNormalisedRmsOffIt) {
  calibrator::MeasuredCurve c = lab_curve();
  EXPECT_NEAR(calibrator::curve_misfit(c, simulated(c, 1.0, 0.0)).rms(), 0.0, 1e-15);
  // q 10% high everywhere, eps_v exact: r_q = 0.1 q / q_max, RMS over the q and eps_v residuals.
  double sum = 0, q_max = 0;
  for (double q : c.q_Pa) q_max = std::max(q_max, q);
  for (double q : c.q_Pa) sum += (0.1 * q / q_max) * (0.1 * q / q_max);
  const double n = double(c.q_Pa.size());
  EXPECT_NEAR(calibrator::curve_misfit(c, simulated(c, 1.1, 0.0)).rms(), std::sqrt(sum / (2 * n)), 1e-12);
  // eps_v off by 0.002 (from the start of shearing) over a range r: r_v = 0.002 / r on every point.
  const auto [lo, hi] = std::minmax_element(c.volumetric_strain.begin(), c.volumetric_strain.end());
  EXPECT_NEAR(calibrator::curve_misfit(c, simulated(c, 1.0, 0.002)).rms(), 0.002 / (*hi - *lo) / std::sqrt(2.0), 1e-12);
  // Without eps_v only q counts.
  c.volumetric_strain.clear();
  EXPECT_NEAR(calibrator::curve_misfit(c, simulated(lab_curve(), 1.1, 0.0)).rms(), std::sqrt(sum / n), 1e-12);
}

class CurveFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("soilunit_curves_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path write(const std::string& text) {
    const fs::path p = dir_ / "curves.csv";
    std::ofstream(p) << text;
    return p;
  }
  /// The message of the InputError reading `text` raises ("" if none).
  std::string error_of(const std::string& text, std::vector<double> confining = {70e3, 140e3}) {
    try {
      calibrator::read_measured_curves(write(text), confining, 0.2);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }
  fs::path dir_;
};

TEST_F(CurveFile, ReadsUnitsGivenInTheHeader) {
  const auto curves = calibrator::read_measured_curves(
      write("# site A, drained\nconfining_kPa,axial_strain_pct,q_kPa,volumetric_strain_pct\n"
            "70,0.5,50,0.1\n70,1,80,0.15\n70,2,100,0.1\n140,0.5,90,0.1\n140,1,150,0.2\n140,2,190,0.2\n"),
      {70e3, 140e3}, 0.2);
  ASSERT_EQ(curves.size(), 2u);
  EXPECT_DOUBLE_EQ(curves[0].confining_Pa, 70e3);
  EXPECT_DOUBLE_EQ(curves[0].axial_strain[1], 0.01);
  EXPECT_DOUBLE_EQ(curves[1].q_Pa[2], 190e3);
  EXPECT_DOUBLE_EQ(curves[1].volumetric_strain[0], 0.001);
}

TEST_F(CurveFile, RefusesWhatCannotBeFittedNamingTheLineAndValue) {
  const std::string header = "confining_Pa,axial_strain,q_Pa\n";
  const std::string c70 = "70000,0.005,5e4\n70000,0.01,8e4\n70000,0.02,1e5\n";
  EXPECT_NE(error_of(header + c70).find("no curve at 140000 Pa"), std::string::npos) << error_of(header + c70);
  EXPECT_EQ(error_of(header + c70, {70e3}), "");
  const std::string back = header + "70000,0.005,5e4\n70000,0.01,8e4\n70000,0.008,1e5\n";
  EXPECT_NE(error_of(back, {70e3}).find("axial strain 0.008 after 0.01 is not increasing"), std::string::npos)
      << error_of(back, {70e3});
  const std::string psi = "confining_Pa,axial_strain,q_psi\n" + c70;
  EXPECT_NE(error_of(psi, {70e3}).find("column \"q_psi\" is not allowed"), std::string::npos) << error_of(psi, {70e3});
  EXPECT_NE(error_of(psi, {70e3}).find("q_kPa"), std::string::npos) << "lists the allowed columns";
  const std::string word = header + "70000,0.005,5e4\n70000,one,8e4\n70000,0.02,1e5\n";
  EXPECT_NE(error_of(word, {70e3}).find("curves.csv: line 3: \"one\" is not a finite number"), std::string::npos)
      << error_of(word, {70e3});
  const std::string far = header + "70000,0.005,5e4\n70000,0.01,8e4\n70000,0.3,1e5\n";
  EXPECT_NE(error_of(far, {70e3}).find("past the test's lab.triaxial.max_axial_strain 0.2"), std::string::npos)
      << error_of(far, {70e3});
  EXPECT_NE(error_of(header + c70 + "140000,0.01,1e5\n", {70e3}).find("does not test this confinement"),
            std::string::npos);
  EXPECT_NE(error_of("axial_strain,q_Pa\n0.01,1\n", {70e3}).find("no confining column"), std::string::npos);
  EXPECT_NE(error_of(header + "70000,0.005\n", {70e3}).find("2 values for 3 columns"), std::string::npos);
}

/// A fast mono target: 150 spheres, one confinement, 2% strain.
json small_target() {
  return json::parse(R"({
    "name": "curve-fit", "psd": "mono",
    "lab": {
      "specimen": {"particles": 150, "grains": [{"name": "a", "radius_m": 0.0025}]},
      "packing": {"pressure_Pa": 20000, "pair_defaults": {"mu_sliding": 0.3}},
      "triaxial": {"confining_Pa": [60000], "max_axial_strain": 0.02, "record_every_strain": 0.001,
                   "pair_defaults": {"mu_sliding": 0.5}}
    },
    "free": [{"name": "test.mu_sliding", "bounds": [0.1, 1.0], "start": 0.25}],
    "goals": {"curve_misfit": {"value": 0, "tolerance": 0.02}},
    "budget": {"strength_evaluations": 14},
    "seeds": {"calibration": [1], "verification": [2]}
  })");
}

TEST_F(CurveFile, ATargetCarriesItsCurvesAndNeedsTheirGoal) {
  std::ofstream(dir_ / "lab.csv") << "confining_Pa,axial_strain,q_Pa\n60000,0.005,5e4\n60000,0.01,8e4\n60000,0.02,1e5\n";
  json t = small_target();
  t["measured_curves"] = "lab.csv";
  const std::string source = (dir_ / "target.json").string();
  const calibrator::Target target = calibrator::parse_target(t.dump(), source);
  ASSERT_EQ(target.measured_curves.size(), 1u);
  // The stored target holds the data: it reads back without the file.
  fs::remove(dir_ / "lab.csv");
  const calibrator::Target back = calibrator::parse_target(target.canonical_text, "stored target");
  EXPECT_EQ(back.measured_curves[0].q_Pa, target.measured_curves[0].q_Pa);
  EXPECT_EQ(back.canonical_text, target.canonical_text);
  // Other data, another campaign.
  std::ofstream(dir_ / "lab.csv") << "confining_Pa,axial_strain,q_Pa\n60000,0.005,5e4\n60000,0.01,8e4\n60000,0.02,1.1e5\n";
  EXPECT_NE(calibrator::parse_target(t.dump(), source).canonical_text, target.canonical_text);
  json no_goal = t;
  no_goal["goals"] = {{"phi_peak_deg", {{"value", 30}, {"tolerance", 1}}}};
  EXPECT_THROW(calibrator::parse_target(no_goal.dump(), source), InputError) << "curves without their goal";
  json no_curves = t;
  no_curves.erase("measured_curves");
  try {
    calibrator::parse_target(no_curves.dump(), source);
    FAIL() << "a curve_misfit goal without curves";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown key \"curve_misfit\""), std::string::npos) << e.what();
  }
}

TEST_F(CurveFile, ACampaignRecoversTheFrictionThatProducedTheCurve) {
  // The "laboratory" curve: soilunit's own test at mu 0.5 on the calibration seed's specimen.
  json t = small_target();
  json without_curves = t;
  without_curves["goals"] = {{"phi_peak_deg", {{"value", 30}, {"tolerance", 1}}}};
  const calibrator::Target plain = calibrator::parse_target(without_curves.dump(), "plain.json");
  lab::LabConfig truth = calibrator::apply_parameters(plain, {{"test.mu_sliding", 0.5}});
  truth.specimen.seed = 1;
  const lab::TriaxialTest test = lab::run_triaxial(truth, lab::pack_specimen(truth).specimen, 60e3);
  {
    std::ofstream csv(dir_ / "lab.csv");
    csv << "confining_kPa,axial_strain_pct,q_kPa,volumetric_strain_pct\n";
    char line[160];
    for (std::size_t k = 1; k < test.run.curve.size(); ++k) {
      const lab::TriaxialPoint& p = test.run.curve[k];
      std::snprintf(line, sizeof line, "60,%.17g,%.17g,%.17g\n", 100 * p.axial_strain, p.q_Pa / 1e3,
                    100 * (p.volumetric_strain - test.run.curve[0].volumetric_strain));
      csv << line;
    }
  }
  t["measured_curves"] = "lab.csv";
  const calibrator::Target target = calibrator::parse_target(t.dump(), (dir_ / "target.json").string());
  const fs::path db = dir_ / "fit.db";
  library::Library lib(db.string());
  std::ostringstream log;
  const calibrator::CampaignResult r = calibrator::run_campaign(target, lib, log);
  double best_mu = 0, best = 1e9;
  for (const library::EvaluationRecord& e : lib.evaluations(r.campaign_id))
    if (e.stage == "strength" && e.results["curve_misfit"].get<double>() < best)
      best = e.results["curve_misfit"].get<double>(), best_mu = e.params["test"]["test.mu_sliding"].get<double>();
  // The curve is reproduced exactly at 0.5 (same specimen, deterministic
  // engine); a simplex from 0.25 gets within its tolerance of 0.02 RMS, and
  // the curve is sensitive enough to friction that the fit lies within 0.05 of 0.5.
  std::cout << "best curve misfit " << best << " at mu_sliding " << best_mu << "\n";
  EXPECT_LT(best, 0.02) << log.str();
  EXPECT_NEAR(best_mu, 0.5, 0.05) << log.str();
  EXPECT_TRUE(r.row["goals"]["curve_misfit"].contains("measured")) << r.row.dump();
}

}  // namespace
}  // namespace soilunit
