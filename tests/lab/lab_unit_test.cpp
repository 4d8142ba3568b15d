// Unit tests of the laboratory layer: specimen generation and files, the
// stress measurement, the servo, macro properties and lab config checking.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "../test_helpers.hpp"
#include "core/error.hpp"
#include "lab/lab_config.hpp"
#include "lab/macro_properties.hpp"
#include "lab/periodic_tests.hpp"
#include "lab/specimen.hpp"
#include "measure/measure.hpp"

namespace soilunit {
namespace {

namespace fs = std::filesystem;

lab::SpecimenSpec binary_spec(std::size_t n, std::uint64_t seed) {
  lab::SpecimenSpec spec;
  Species s;
  s.name = "primary";
  spec.grains.push_back({s, 0.0025, 0.8});
  s.name = "secondary";
  spec.grains.push_back({s, 0.0025 / 1.6, 0.2});
  spec.particles = n;
  spec.seed = seed;
  return spec;
}

TEST(Specimen, BinaryCountsFollowVolumeFractions) {
  const lab::SpecimenSpec spec = binary_spec(10000, 1);
  const std::vector<std::size_t> n = lab::particles_per_class(spec);
  ASSERT_EQ(n.size(), 2u);
  EXPECT_EQ(n[0] + n[1], 10000u);
  // N1/N2 = (phi1/R1^3)/(phi2/R2^3) = 4 * 1.6^-3 = 0.9766 (the report's
  // "about equal numbers" for 80:20 by volume, ratio 1.6); rounding to whole
  // spheres moves it by at most 1/N.
  test::expect_rel(4.0 / std::pow(1.6, 3), double(n[0]) / double(n[1]), 2e-4, "N1/N2");
}

TEST(Specimen, RandomGasHasNoOverlapAndIsReproducible) {
  const lab::SpecimenSpec spec = binary_spec(500, 7);
  const SimState a = lab::make_random_gas(spec);
  const SimState b = lab::make_random_gas(spec);
  lab::SpecimenSpec other = spec;
  other.seed = 8;
  const SimState c = lab::make_random_gas(other);
  ASSERT_EQ(a.particles.size(), 500u);
  EXPECT_EQ(a.particles.x, b.particles.x);
  EXPECT_NE(a.particles.x, c.particles.x);
  const double side = a.domain.cell_m(0, 0);
  for (std::size_t i = 0; i < a.particles.size(); ++i)
    for (std::size_t j = i + 1; j < a.particles.size(); ++j) {
      Vec3 d = a.particles.position(Index(j)) - a.particles.position(Index(i));
      for (int k = 0; k < 3; ++k) d[k] -= side * std::round(d[k] / side);
      ASSERT_GE(d.norm(), a.particles.radius_m[i] + a.particles.radius_m[j]) << "spheres " << i << ", " << j;
    }
  // The cell is sized for the requested solid fraction exactly.
  test::expect_rel(spec.initial_solid_fraction, lab::solid_volume_m3(a) / a.domain.volume_m3(), 1e-12, "solid fraction");
}

TEST(Specimen, FileRoundTripIsExact) {
  lab::Specimen sp;
  const lab::SpecimenSpec spec = binary_spec(200, 3);
  sp.state = lab::make_random_gas(spec);
  for (const lab::GrainClass& g : spec.grains) sp.species.push_back(g.material);
  sp.provenance = {{"note", "test"}};
  const fs::path path = fs::temp_directory_path() / "soilunit_specimen_roundtrip.json";
  lab::save_specimen(path, sp);
  const lab::Specimen back = lab::load_specimen(path);
  fs::remove(path);
  ASSERT_EQ(back.state.particles.size(), sp.state.particles.size());
  EXPECT_EQ(back.state.particles.x, sp.state.particles.x);
  EXPECT_EQ(back.state.particles.z, sp.state.particles.z);
  EXPECT_EQ(back.state.particles.radius_m, sp.state.particles.radius_m);
  EXPECT_EQ(back.state.particles.species, sp.state.particles.species);
  EXPECT_EQ(back.state.domain.cell_m, sp.state.domain.cell_m);
  EXPECT_EQ(back.provenance, sp.provenance);
}

TEST(Specimen, MalformedFileNamesTheFile) {
  const fs::path path = fs::temp_directory_path() / "soilunit_not_a_specimen.json";
  std::ofstream(path) << R"({"format": "something-else"})";
  try {
    lab::load_specimen(path);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("/format"), std::string::npos) << e.what();
  }
  fs::remove(path);
}

/// A simple cubic lattice squeezed by delta along every axis: each sphere has
/// one contact per axis carrying k_N delta, so the Love–Weber stress is
/// k_N delta (2R - delta) / (2R - delta)^3 on each axis and 0 off it.
TEST(AverageStress, SimpleCubicLatticeMatchesClosedForm) {
  test::use_one_thread();
  Species s;
  s.name = "s";
  const double r = 0.001, delta = 2e-6, spacing = 2 * r - delta;
  SimState state;
  state.domain.cell_m = Mat3::Identity() * (3 * spacing);
  state.domain.periodic = {true, true, true};
  ParticleId id = 0;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      for (int c = 0; c < 3; ++c)
        state.particles.add(id++, 0, Vec3(a, b, c) * spacing + Vec3::Constant(0.5 * spacing), r, s.density_kg_m3,
                            s.bulk_modulus_Pa(), false);
  state.record_pair_forces = true;
  SimModel model;
  model.species = {s};
  model.pair_coefficients = {PairCoefficients{}};
  Simulation sim(std::move(model), std::move(state));
  // Eqn 2.4.1.1 for two equal spheres, NormK = 1: k_N = K R K R / (2 K R) = K R / 2.
  const double k_n = s.bulk_modulus_Pa() * r / 2;
  const StressReport rep = average_stress(sim.state(), sim.state().domain.volume_m3());
  const double expected = k_n * delta / (spacing * spacing);
  // Exact up to rounding: 27 spheres, 81 contacts, all at rest.
  for (int a = 0; a < 3; ++a) test::expect_rel(expected, rep.stress_Pa(a, a), 1e-10, "sigma_aa");
  EXPECT_LE(std::abs(rep.stress_Pa(0, 1)) + std::abs(rep.stress_Pa(0, 2)) + std::abs(rep.stress_Pa(1, 2)),
            1e-10 * expected);
  // The stiffness estimate of a contact along a: k_N l^2 per contact per axis / V.
  test::expect_rel(27 * k_n * spacing * spacing / sim.state().domain.volume_m3(), rep.axial_stiffness_Pa.x(), 1e-10,
                   "affine stiffness");
  test::expect_rel(k_n * delta, rep.mean_contact_force_N, 1e-10, "mean contact force");
}

TEST(IsotropicCompression, ReachesTargetPressureAndStability) {
  test::use_one_thread();
  lab::SpecimenSpec spec = binary_spec(400, 11);
  SimModel model;
  for (const lab::GrainClass& g : spec.grains) model.species.push_back(g.material);
  PairCoefficients c;
  c.norm_k = 1, c.shear_k = 0.9, c.ndamp = 0.7, c.tdamp = 0.4, c.mu_sliding = 0.3;
  model.pair_coefficients.assign(4, c);
  Simulation sim(std::move(model), lab::make_random_gas(spec));
  lab::CompressionSettings settings;
  settings.pressure_Pa = 50e3;
  const lab::CompressionResult r = lab::compress_isotropically(sim, settings);
  ASSERT_TRUE(r.converged) << r.steps << " steps";
  // The stop criterion itself, re-measured independently of the loop.
  const StressReport rep = average_stress(sim.state(), sim.state().domain.volume_m3());
  for (int a = 0; a < 3; ++a)
    test::expect_rel(50e3, rep.stress_Pa(a, a), settings.stress_tolerance, "sigma_aa after compression");
  EXPECT_LE(unbalanced_force_ratio(sim.model(), sim.state(), rep.mean_contact_force_N),
            settings.unbalanced_force_tolerance);
  EXPECT_GT(coordination_number(sim.state()), 3.5) << "a jammed frictional packing has CN > 3.5";
  EXPECT_TRUE(sim.state().domain.velocity_gradient_1_s.isZero()) << "the cell is left at rest";
}

/// A random gas of n spheres of R = 2.5 mm (library default material), one pair law.
Simulation mono_sand_gas(std::size_t n, const PairCoefficients& pair) {
  lab::SpecimenSpec spec;
  Species s;
  s.name = "sand";
  spec.grains.push_back({s, 0.0025, 1.0});
  spec.particles = n;
  SimModel model;
  model.species = {s};
  model.pair_coefficients = {pair};
  return Simulation(std::move(model), lab::make_random_gas(spec));
}

TEST(IsotropicCompression, StrongTangentialDampingSettlesUnderTheDashpotStepCap) {
  test::use_one_thread();
  // Report Table 3.4.1.1 row 1 (NDAMP = TDAMP = 1, mu 1, mu_r 0.1) at the
  // default f = 0.2: without the cap of tangential_dashpot_stable_step_s the
  // tangential dashpots overshoot every step and this packing never settles
  // (measured with 500 spheres: unbalanced-force ratio stuck near 0.7 after
  // 200,000 steps); with it (dt ~ 0.1 dt_c here) it settles in ~1e5 steps.
  PairCoefficients c;
  c.norm_k = 1, c.shear_k = 0.9, c.ndamp = 1.0, c.tdamp = 1.0, c.mu_sliding = 1.0, c.mu_rolling = 0.1;
  Simulation sim = mono_sand_gas(500, c);
  EXPECT_TRUE(sim.model().time_step_limited_by_damping);
  EXPECT_LT(sim.dt_s(), 0.2 * sim.model().critical_time_step_s);
  lab::CompressionSettings settings;
  settings.pressure_Pa = 2000;
  settings.max_steps = 150000;
  const lab::CompressionResult r = lab::compress_isotropically(sim, settings);
  EXPECT_TRUE(r.converged) << "unbalanced-force ratio " << r.unbalanced_force_ratio << " after " << r.steps
                           << " steps";
}

// The lateral servo must hold sigma_3 while the specimen is sheared fast:
// with the proportional law alone it sat 20% above the confinement at
// I = 4e-3 (cell_servo.hpp); the integral term brings the mean back to the
// target. 1% on the mean over 1-5% strain: well outside the measured
// +-0.3% scatter, well inside the lag it replaces.
TEST(TriaxialServo, LateralStressHeldAtFastShearing) {
  test::use_one_thread();
  PairCoefficients c;
  c.norm_k = 1, c.shear_k = 0.9, c.ndamp = 0.7, c.tdamp = 0.4, c.mu_sliding = 0.5, c.mu_rolling = 0.1;
  Simulation sim = mono_sand_gas(300, c);
  lab::CompressionSettings consolidation;
  consolidation.pressure_Pa = 70e3;
  ASSERT_TRUE(lab::compress_isotropically(sim, consolidation).converged);
  for (double integral_gain : {0.0, 0.02}) {
    Simulation run(sim.model().spec, sim.state());
    lab::TriaxialSettings shear;
    shear.confining_Pa = 70e3;
    shear.inertial_number = 4e-3;
    shear.max_axial_strain = 0.05;
    shear.integral_gain = integral_gain;
    const lab::TriaxialRun r = lab::shear_triaxial(run, shear);
    double sum = 0;
    int n = 0;
    for (const lab::TriaxialPoint& p : r.curve)
      if (p.axial_strain >= 0.01) sum += p.sigma_lateral_Pa, ++n;
    ASSERT_GT(n, 10);
    const double mean_Pa = sum / n;
    test::note("integral gain " + test::num(integral_gain) + ": mean sigma_3 " + test::num(mean_Pa) + " Pa");
    if (integral_gain > 0)
      test::expect_rel(70e3, mean_Pa, 0.01, "mean lateral stress with the integral term");
    else
      EXPECT_GT(mean_Pa, 1.05 * 70e3) << "the proportional servo alone should lag (else this test proves nothing)";
  }
}

TEST(MechanicalCoordination, RattlersAreLeftOut) {
  test::use_one_thread();
  // A chain of three touching spheres plus a fourth touching only the end:
  // every sphere with fewer than two contacts is a rattler, and removing
  // them leaves none: mechanical coordination 0.
  Species s;
  s.name = "s";
  SimState state;
  state.domain.cell_m = Mat3::Identity();
  for (int k = 0; k < 4; ++k) state.particles.add(ParticleId(k), 0, Vec3(0.1 + 0.0019 * k, 0.5, 0.5), 0.001, 2650, s.bulk_modulus_Pa(), false);
  SimModel model;
  model.species = {s};
  model.pair_coefficients = {PairCoefficients{}};
  Simulation sim(std::move(model), std::move(state));
  EXPECT_EQ(touching_pairs(sim.state()), 3u);
  EXPECT_DOUBLE_EQ(coordination_number(sim.state()), 1.5);
  EXPECT_DOUBLE_EQ(mechanical_coordination_number(sim.state()), 0.0);
}

lab::TestProperties synthetic_test(double sigma3, double phi_deg) {
  const double s = std::sin(phi_deg * kPi / 180);
  lab::TestProperties t;
  t.confining_Pa = sigma3;
  t.sigma3_peak_Pa = t.sigma3_ultimate_Pa = sigma3;
  t.sigma1_peak_Pa = sigma3 * (1 + s) / (1 - s);
  t.sigma1_ultimate_Pa = sigma3 * 2;
  t.q_peak_Pa = t.sigma1_peak_Pa - sigma3;
  t.phi_secant_deg = phi_deg;
  return t;
}

TEST(MacroProperties, KfLineRecoversTheFrictionAngle) {
  const lab::CombinedProperties c = lab::combine({synthetic_test(70e3, 33), synthetic_test(140e3, 33)});
  test::expect_abs(33.0, c.phi_peak_deg, 1e-9, "phi from the K_f line");
  test::expect_abs(0.0, c.cohesion_Pa, 1e-6, "cohesion of a purely frictional envelope");
  // sigma1 = 2 sigma3 at the ultimate state: sin(phi_cv) = 1/3.
  test::expect_abs(std::asin(1.0 / 3) * 180 / kPi, c.phi_cv_deg, 1e-9, "phi_cv");
}

TEST(MacroProperties, DilationAngleFromVolumetricSlope) {
  // eps_v = 0.01 - 0.5 eps_a after 2% strain: d = -0.5, sin(psi) = 0.5 / 2.5.
  lab::TriaxialRun run;
  for (int k = 0; k <= 100; ++k) {
    lab::TriaxialPoint p;
    p.axial_strain = 0.001 * k;
    p.volumetric_strain = p.axial_strain < 0.02 ? 0.5 * p.axial_strain : 0.01 - 0.5 * (p.axial_strain - 0.02);
    p.sigma_axial_Pa = 200e3, p.sigma_lateral_Pa = 100e3, p.q_Pa = 100e3;
    run.curve.push_back(p);
  }
  const lab::TestProperties t = lab::test_properties(run, 100e3);
  test::expect_abs(std::asin(0.2) * 180 / kPi, t.psi_max_deg, 1e-9, "psi_max");
  test::expect_abs(std::asin(1.0 / 3) * 180 / kPi, t.phi_cv_deg, 1e-9, "phi at sigma1 = 2 sigma3");
}

/// A drained curve from a Duncan–Chang hyperbola, q - q0 = e / (a + b e)
/// (e the axial strain from the consolidated state), with the volumetric
/// strain of a linear elastic solid, eps_v = (1 - 2 nu) eps_a, to 3% and
/// dilating after.
lab::TriaxialRun hyperbolic_run(double a, double b, double nu, double q0_Pa, double eps0, double spacing) {
  lab::TriaxialRun run;
  for (int k = 0; k * spacing <= 0.2 + 1e-12; ++k) {
    const double e = spacing * k;
    lab::TriaxialPoint p;
    p.axial_strain = eps0 + e;
    p.volumetric_strain = e < 0.03 ? (1 - 2 * nu) * e : (1 - 2 * nu) * 0.03 - 0.3 * (e - 0.03);
    p.q_Pa = q0_Pa + e / (a + b * e);
    p.sigma_lateral_Pa = 100e3, p.sigma_axial_Pa = 100e3 + p.q_Pa;
    run.curve.push_back(p);
  }
  return run;
}

TEST(MacroProperties, SecantModulusAtHalfPeakOfAHyperbola) {
  // Initial modulus 1/a = 50 MPa, asymptote 1/b = 400 kPa; over 20% strain
  // q_peak - q0 = 0.2 / (a + 0.2 b); at half of it, e50 = a h / (1 - b h).
  const double a = 1.0 / 50e6, b = 1.0 / 400e3, q0 = 2e3;
  const double h = 0.5 * 0.2 / (a + 0.2 * b);
  const double e50 = a * h / (1 - b * h);  // 0.74%
  // The crossing is interpolated linearly between recorded points. At 1e-4
  // apart the chord's error on this concave curve is 6e-6 of e50; at the
  // lab's default spacing, 1e-3 (record_every_strain), it is 0.21% (the
  // chord lies below the curve, so the crossing comes late and E50 low).
  const lab::TestProperties fine = lab::test_properties(hyperbolic_run(a, b, 0.25, q0, 0.001, 1e-4), 100e3);
  test::expect_rel(e50, fine.strain_at_half_peak, 1e-5, "strain at half the peak");
  test::expect_rel(h / e50, fine.e50_Pa, 1e-5, "E50");
  const lab::TestProperties coarse = lab::test_properties(hyperbolic_run(a, b, 0.25, q0, 0.001, 1e-3), 100e3);
  test::expect_rel(h / e50, coarse.e50_Pa, 3e-3, "E50 at the default spacing");
  EXPECT_LT(coarse.e50_Pa, h / e50) << "the chord errs low";
  // Volumetric strain linear in the axial strain up to 3% (beyond e50): the fit is exact.
  test::expect_abs(0.25, fine.poisson_ratio, 1e-9, "small-strain Poisson ratio");
  test::expect_abs(0.25, coarse.poisson_ratio, 1e-9, "small-strain Poisson ratio at the default spacing");
}

TEST(MacroProperties, StiffnessIsNotANumberWithoutALoadingBranch) {
  // A flat curve has no half-peak crossing: E50 and nu are unmeasured, not 0.
  lab::TriaxialRun run;
  for (int k = 0; k <= 10; ++k) {
    lab::TriaxialPoint p;
    p.axial_strain = 0.001 * k;
    p.q_Pa = 1e3;
    run.curve.push_back(p);
  }
  const lab::TestProperties t = lab::test_properties(run, 100e3);
  EXPECT_TRUE(std::isnan(t.e50_Pa));
  EXPECT_TRUE(std::isnan(t.poisson_ratio));
  EXPECT_TRUE(std::isnan(t.strain_at_half_peak));
  EXPECT_TRUE(std::isnan(lab::test_properties(lab::TriaxialRun{}, 100e3).e50_Pa)) << "no curve at all";
}

constexpr const char* kMinimalConfig = R"({
  "specimen": {"particles": 100, "grains": [{"name": "a", "radius_m": 0.001}]},
  "packing": {"pair_defaults": {"mu_sliding": 0.3}},
  "triaxial": {"pair_defaults": {"mu_sliding": 0.5}}
})";

TEST(LabConfig, MinimalConfigGetsDocumentedDefaults) {
  const lab::LabConfig c = lab::parse_lab_config(kMinimalConfig, "mini.json");
  EXPECT_EQ(c.specimen.particles, 100u);
  EXPECT_EQ(c.confining_Pa, (std::vector<double>{70e3, 140e3}));
  EXPECT_DOUBLE_EQ(c.packing_compression.pressure_Pa, 10e3);
  EXPECT_DOUBLE_EQ(c.packing.pair_coefficients[0].mu_sliding, 0.3);
  EXPECT_DOUBLE_EQ(c.test.pair_coefficients[0].mu_sliding, 0.5);
  EXPECT_DOUBLE_EQ(c.triaxial.max_axial_strain, 0.2);
}

void expect_input_error(const std::string& text, const std::string& path, const std::string& fragment) {
  try {
    lab::parse_lab_config(text, "bad.json");
    FAIL() << "expected an InputError for " << path;
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("bad.json"), std::string::npos) << what;
    EXPECT_NE(what.find(path), std::string::npos) << what;
    EXPECT_NE(what.find(fragment), std::string::npos) << what;
  }
}

TEST(LabConfig, BadValuesNameTheKey) {
  std::string text = kMinimalConfig;
  expect_input_error(std::string(text).replace(text.find("\"particles\""), 11, "\"particlez\""), "/specimen/particlez",
                     "unknown key");
  expect_input_error(std::string(text).replace(text.find("0.3"), 3, "-0.3"), "/packing/pair_defaults/mu_sliding",
                     "-0.3");
  const std::string two = R"({
    "specimen": {"particles": 100, "grains": [{"name": "a", "radius_m": 0.001, "volume_fraction": 0.7},
                                                 {"name": "b", "radius_m": 0.0006, "volume_fraction": 0.2}]},
    "packing": {}, "triaxial": {}})";
  expect_input_error(two, "/specimen/grains", "they must sum to 1");
  expect_input_error(std::string(text).replace(text.find("\"triaxial\": {"), 13, "\"triaxial\": {\"confining_Pa\": [-5], "),
                     "/triaxial/confining_Pa/0", "-5");
}

}  // namespace
}  // namespace soilunit
