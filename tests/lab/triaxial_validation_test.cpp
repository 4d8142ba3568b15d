// Validation of the periodic triaxial test on random assemblies (label
// "validation"): loose against dense behaviour, quasi-static conditions and
// scale invariance (report Sec. 3.3.5, docs/physics.md §5, issue 3).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "../test_helpers.hpp"
#include "lab/lab_program.hpp"

namespace soilunit {
namespace {

/// Report Table 3.4.1.2 material (R = 2.5 mm, E = 172.4 MPa), test stage
/// mu = 0.5, mu_r = 0.1; the packing friction sets the density.
std::string config_text(int particles, const std::string& packing_friction, double max_strain) {
  return R"({
    "specimen": {"particles": )" + std::to_string(particles) + R"(, "seed": 2, "grains": [
       {"name": "primary", "radius_m": 0.0025, "density_kg_m3": 2650, "youngs_modulus_Pa": 1.724e8, "poisson_ratio": 0.17}]},
    "packing": {"pressure_Pa": 10000,
      "pair_defaults": {"NormK": 1.0, "ShearK": 0.9, "NDAMP": 0.7, "TDAMP": 0.4, )" + packing_friction + R"(}},
    "triaxial": {"confining_Pa": [100000], "max_axial_strain": )" + std::to_string(max_strain) + R"(,
      "pair_defaults": {"NormK": 1.0, "ShearK": 0.9, "NDAMP": 0.7, "TDAMP": 0.4, "mu_sliding": 0.5, "mu_rolling": 0.1}}
  })";
}

struct Volumetric {
  double max_contraction = 0;  ///< largest eps_v reached (compression positive)
  double final_value = 0;
};

Volumetric volumetric(const lab::TriaxialRun& run) {
  Volumetric v;
  for (const lab::TriaxialPoint& p : run.curve) v.max_contraction = std::max(v.max_contraction, p.volumetric_strain);
  v.final_value = run.curve.back().volumetric_strain;
  return v;
}

double q_at(const lab::TriaxialRun& run, double strain) {
  for (const lab::TriaxialPoint& p : run.curve)
    if (p.axial_strain >= strain) return p.q_Pa;
  return run.curve.back().q_Pa;
}

TEST(TriaxialValidation, DenseDilatesAndSoftensLooseContractsAndHardensSameUltimate) {
  test::use_one_thread();
  // Frictionless packing gives the densest random packing; mu 1 with rolling
  // resistance 0.3 the loosest (e ~ 0.55 and ~ 0.9 after packing).
  const lab::LabConfig dense_cfg =
      lab::parse_lab_config(config_text(1000, R"("mu_sliding": 0.0, "mu_rolling": 0.0)", 0.3), "dense");
  const lab::LabConfig loose_cfg =
      lab::parse_lab_config(config_text(1000, R"("mu_sliding": 1.0, "mu_rolling": 0.3)", 0.3), "loose");
  const lab::TriaxialTest dense = lab::run_triaxial(dense_cfg, lab::pack_specimen(dense_cfg).specimen, 100e3);
  const lab::TriaxialTest loose = lab::run_triaxial(loose_cfg, lab::pack_specimen(loose_cfg).specimen, 100e3);
  const Volumetric vd = volumetric(dense.run), vl = volumetric(loose.run);
  test::note("dense e0 " + test::num(dense.void_ratio0) + " q_peak " + test::num(dense.properties.q_peak_Pa) +
             " at " + test::num(dense.properties.strain_at_peak) + " q_ult " + test::num(dense.properties.q_ultimate_Pa) +
             " eps_v max " + test::num(vd.max_contraction) + " final " + test::num(vd.final_value));
  test::note("loose e0 " + test::num(loose.void_ratio0) + " q_peak " + test::num(loose.properties.q_peak_Pa) +
             " at " + test::num(loose.properties.strain_at_peak) + " q_ult " + test::num(loose.properties.q_ultimate_Pa) +
             " eps_v max " + test::num(vl.max_contraction) + " final " + test::num(vl.final_value));
  ASSERT_LT(dense.void_ratio0 + 0.15, loose.void_ratio0) << "the packing friction must separate the densities";

  // Dense: a little contraction, then dilation well past the initial volume,
  // and a peak well above the ultimate strength.
  EXPECT_GT(vd.max_contraction, 0.0);
  EXPECT_LT(vd.final_value, -0.02) << "dense specimen must end dilated";
  EXPECT_GT(dense.properties.q_peak_Pa, 1.3 * dense.properties.q_ultimate_Pa) << "dense specimen must soften";
  EXPECT_LT(dense.properties.strain_at_peak, 0.10);
  // Loose: net contraction that is not given back, and q rising to large strain.
  EXPECT_GT(vl.final_value, 0.02) << "loose specimen must end contracted";
  EXPECT_GT(vl.final_value, 0.8 * vl.max_contraction) << "loose specimen must not dilate back";
  EXPECT_LT(q_at(loose.run, 0.05), loose.properties.q_ultimate_Pa) << "loose specimen must harden";
  EXPECT_GT(loose.properties.strain_at_peak, 0.10);
  // The same critical state from both sides (issue 3: within 10%).
  test::expect_rel(dense.properties.q_ultimate_Pa, loose.properties.q_ultimate_Pa, 0.10, "q_ultimate loose vs dense");
}

TEST(TriaxialValidation, DefaultRateIsQuasiStatic) {
  test::use_one_thread();
  const lab::LabConfig cfg = lab::parse_lab_config(config_text(1000, R"("mu_sliding": 0.0)", 0.08), "dense");
  const lab::Specimen specimen = lab::pack_specimen(cfg).specimen;
  const lab::TriaxialTest base = lab::run_triaxial(cfg, specimen, 100e3);
  lab::LabConfig slow_cfg = cfg;
  slow_cfg.triaxial.inertial_number /= 2;
  const lab::TriaxialTest slow = lab::run_triaxial(slow_cfg, specimen, 100e3);
  test::note("I_max " + test::num(base.properties.max_inertial_number) + ", phi " +
             test::num(base.properties.phi_secant_deg) + " vs " + test::num(slow.properties.phi_secant_deg) +
             " at half the rate; KE ratio max " + test::num(base.properties.max_kinetic_energy_ratio));
  EXPECT_LT(base.properties.max_inertial_number, 1e-3);
  EXPECT_LT(std::abs(base.properties.phi_secant_deg - slow.properties.phi_secant_deg), 0.5)
      << "halving the strain rate must move phi_peak by less than 0.5 deg";
}

TEST(TriaxialValidation, ScaleInvariance5mmVs25mm) {
  test::use_one_thread();
  // Report Table 3.3.5.1 parameters; R = 5 mm and 25 mm, 140 kPa, to 5% strain.
  auto text = [](double radius) {
    return R"({
      "specimen": {"particles": 1000, "seed": 4, "grains": [
         {"name": "g", "radius_m": )" + std::to_string(radius) + R"(, "density_kg_m3": 2600, "youngs_modulus_Pa": 7e8, "poisson_ratio": 0.15}]},
      "packing": {"pressure_Pa": 20000,
        "pair_defaults": {"NormK": 1.0, "ShearK": 0.29, "NDAMP": 0.7, "TDAMP": 0.4, "mu_sliding": 0.3}},
      "triaxial": {"confining_Pa": [140000], "max_axial_strain": 0.05,
        "pair_defaults": {"NormK": 1.0, "ShearK": 0.29, "NDAMP": 0.7, "TDAMP": 0.4, "mu_sliding": 0.6}}
    })";
  };
  const lab::LabConfig small = lab::parse_lab_config(text(0.005), "5mm");
  const lab::LabConfig large = lab::parse_lab_config(text(0.025), "25mm");
  // One packed specimen, scaled x5: packing a frictional gas twice would add
  // a second source of difference, the path dependence of packing itself
  // (two packings differing only by round-off end 0.5% apart in e).
  const lab::Specimen specimen = lab::pack_specimen(small).specimen;
  lab::Specimen scaled = specimen;
  lab::scale_specimen(scaled, 5.0);
  const lab::TriaxialTest a = lab::run_triaxial(small, specimen, 140e3);
  const lab::TriaxialTest b = lab::run_triaxial(large, scaled, 140e3);
  test::note("q_peak 5 mm " + test::num(a.properties.q_peak_Pa) + ", 25 mm " + test::num(b.properties.q_peak_Pa) +
             "; e0 " + test::num(a.void_ratio0) + " vs " + test::num(b.void_ratio0));
  // k_N ~ K R and m ~ R^3 make every dimensionless group of the linear model
  // independent of R (delta/R ~ p/K, I fixed by the rate): the curves can
  // differ only by round-off amplified by the chaos of granular flow.
  // Issue 3 asks for 5%.
  test::expect_rel(a.properties.q_peak_Pa, b.properties.q_peak_Pa, 0.05, "q_peak 25 mm vs 5 mm");
  test::expect_rel(a.void_ratio0, b.void_ratio0, 0.01, "e0 25 mm vs 5 mm");
}

}  // namespace
}  // namespace soilunit
