// Hard cases of the laboratory programme and of long runs (label
// "validation", issue 5): friction 5 with jamming 4 (the report's dense row),
// zero friction, a rate 10x the default, a cell compressed to 50% strain, and
// a million steps of a settled bed. Each test states what must hold.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "../test_helpers.hpp"
#include "lab/lab_program.hpp"
#include "measure/measure.hpp"

namespace soilunit {
namespace {

/// Mono R = 2.5 mm, E = 172.4 MPa. `packing`: members added to the packing
/// stage's NormK 1, ShearK 0.9, NDAMP 0.7 (TDAMP and friction are the
/// caller's); `test`: to the test stage's NormK 1, ShearK 0.9, NDAMP 0.7, TDAMP 0.4.
lab::LabConfig config(int particles, const std::string& packing, const std::string& test, double max_strain,
                      double inertial_number = 5e-4) {
  const std::string text = R"({
    "specimen": {"particles": )" + std::to_string(particles) + R"(, "seed": 4, "grains": [
       {"name": "primary", "radius_m": 0.0025, "density_kg_m3": 2650, "youngs_modulus_Pa": 1.724e8, "poisson_ratio": 0.17}]},
    "packing": {"pressure_Pa": 10000,
      "pair_defaults": {"NormK": 1.0, "ShearK": 0.9, "NDAMP": 0.7, )" + packing + R"(}},
    "triaxial": {"confining_Pa": [100000], "max_axial_strain": )" + std::to_string(max_strain) +
                           R"(, "inertial_number": )" + std::to_string(inertial_number) + R"(,
      "pair_defaults": {"NormK": 1.0, "ShearK": 0.9, "NDAMP": 0.7, "TDAMP": 0.4, )" + test + R"(}}
  })";
  return lab::parse_lab_config(text, "hard case");
}

double max_kinetic_ratio(const lab::TriaxialRun& run) {
  double m = 0;
  for (const lab::TriaxialPoint& p : run.curve) m = std::max(m, p.kinetic_energy_ratio);
  return m;
}

// Quasi-static means: the inertial number stays at the one asked for (the
// strain rate is set from it at the confinement; 20% above allows for p
// dropping below sigma_3 during shear), and the kinetic energy stays a small
// fraction of the elastic energy in the contacts. That fraction is ~3e-5 at
// the default rate in steady shear, but a dense, very frictional specimen
// releases stored energy in bursts at its peak (4.6e-3 measured for mu 5 +
// jamming 4, 5e-5 for mu 0.5): the limits below catch a run going dynamic or
// blowing up (ratios of order 1 and above), not those bursts.
void expect_quasi_static(const lab::TriaxialTest& t, double inertial_number, double kinetic_ratio_limit,
                         const std::string& what) {
  EXPECT_TRUE(t.consolidation.converged) << what;
  EXPECT_LE(t.properties.max_inertial_number, 1.2 * inertial_number) << what;
  EXPECT_LE(max_kinetic_ratio(t.run), kinetic_ratio_limit) << what;
  for (const lab::TriaxialPoint& p : t.run.curve) ASSERT_TRUE(std::isfinite(p.q_Pa) && p.q_Pa > -1e3) << what;
}

// The report's dense row: mu = 5 with jamming 4 is far outside the usual
// range, but must shear as stably as mu = 0.5, and be stronger.
TEST(HardCasesLab, FrictionFiveWithJammingFourShearsStablyAndStronger) {
  test::use_one_thread();
  const lab::LabConfig strong = config(600, R"("TDAMP": 0.4, "mu_sliding": 0.0)",
                                       R"("mu_sliding": 5.0, "mu_jamming": 4.0, "mu_rolling": 0.2)", 0.1);
  const lab::LabConfig usual =
      config(600, R"("TDAMP": 0.4, "mu_sliding": 0.0)", R"("mu_sliding": 0.5, "mu_rolling": 0.1)", 0.1);
  const lab::Specimen specimen = lab::pack_specimen(strong).specimen;  // same packing stage in both configs
  const lab::TriaxialTest s = lab::run_triaxial(strong, specimen, 100e3);
  const lab::TriaxialTest u = lab::run_triaxial(usual, specimen, 100e3);
  test::note("mu 5 + jamming 4: phi_secant " + test::num(s.properties.phi_secant_deg) + " deg, I_max " +
             test::num(s.properties.max_inertial_number) + ", KE ratio " + test::num(max_kinetic_ratio(s.run)) +
             "; mu 0.5: phi_secant " + test::num(u.properties.phi_secant_deg) + " deg, KE ratio " +
             test::num(max_kinetic_ratio(u.run)));
  expect_quasi_static(s, 5e-4, 1e-2, "mu 5, jamming 4");
  expect_quasi_static(u, 5e-4, 1e-2, "mu 0.5");
  EXPECT_GT(s.properties.phi_secant_deg, u.properties.phi_secant_deg + 2.0)
      << "ten times the friction plus jamming must give a clearly stronger specimen";
}

// Frictionless spheres jam isostatically: at a pressure where overlaps are
// ~1e-4 R the mechanical coordination number is 2d = 6 (Z - 6 grows as the
// square root of the overlap), and they reach random close packing, solid
// fraction 0.64 (e = 0.5625); O'Hern et al. 2003. A few percent of e for a
// 1,000-sphere cell and the stop tolerance.
TEST(HardCasesLab, FrictionlessPackingIsIsostaticAtRandomClosePacking) {
  test::use_one_thread();
  const lab::LabConfig c = config(1000, R"("TDAMP": 0.0, "mu_sliding": 0.0)", R"("mu_sliding": 0.5)", 0.1);
  const lab::PackResult r = lab::pack_specimen(c);
  test::note("frictionless: e " + test::num(r.void_ratio) + ", mechanical CN " + test::num(r.mechanical_coordination) +
             ", steps " + std::to_string(r.compression.steps));
  EXPECT_TRUE(r.compression.converged);
  EXPECT_GE(r.mechanical_coordination, 5.9);
  EXPECT_LE(r.mechanical_coordination, 6.4);
  test::expect_rel(0.5625, r.void_ratio, 0.04, "void ratio of frictionless random close packing");
}

// Ten times the default rate: no longer quasi-static by design, but the
// servo still holds the rate it was asked for and the run stays bounded.
TEST(HardCasesLab, TenTimesTheDefaultRateStaysBounded) {
  test::use_one_thread();
  const lab::LabConfig fast =
      config(600, R"("TDAMP": 0.4, "mu_sliding": 0.3)", R"("mu_sliding": 0.5, "mu_rolling": 0.1)", 0.1, 5e-3);
  const lab::TriaxialTest t = lab::run_triaxial(fast, lab::pack_specimen(fast).specimen, 100e3);
  test::note("I 5e-3: phi_secant " + test::num(t.properties.phi_secant_deg) + " deg, I_max " +
             test::num(t.properties.max_inertial_number) + ", KE ratio " + test::num(max_kinetic_ratio(t.run)));
  // Kinetic energy grows as I^2: 100 x the default-rate 3e-5 is 3e-3
  // (measured 5.9e-3); 1e-2 allowed, far below a run gone dynamic (~1).
  expect_quasi_static(t, 5e-3, 1e-2, "10x rate");
}

// Axial strain 50%: the cell ends at half its height, the lateral servo
// still holds the confinement, nothing blows up.
TEST(HardCasesLab, PeriodicCellCompressedToFiftyPercent) {
  test::use_one_thread();
  const lab::LabConfig c =
      config(600, R"("TDAMP": 0.4, "mu_sliding": 0.3)", R"("mu_sliding": 0.5, "mu_rolling": 0.1)", 0.5);
  const lab::TriaxialTest t = lab::run_triaxial(c, lab::pack_specimen(c).specimen, 100e3);
  const lab::TriaxialPoint& last = t.run.curve.back();
  // The servo holds the confinement on average over the last 5% of strain,
  // where the true axial rate has doubled (constant engineering rate): 1%.
  // Measured 100.001 kPa; the proportional servo alone gave +4.1% here
  // (cell_servo.hpp).
  double sum = 0;
  int count = 0;
  for (const lab::TriaxialPoint& p : t.run.curve)
    if (p.axial_strain >= 0.45) sum += p.sigma_lateral_Pa, ++count;
  test::note("50%: eps_a " + test::num(last.axial_strain) + ", sigma_lat " + test::num(last.sigma_lateral_Pa) +
             " Pa (mean over 45-50%: " + test::num(count ? sum / count : 0) + "), q " + test::num(last.q_Pa) +
             " Pa, eps_v " + test::num(last.volumetric_strain));
  expect_quasi_static(t, 5e-4, 1e-2, "50% strain");
  test::expect_abs(0.5, last.axial_strain, 2e-3, "final axial strain");  // within the recording interval
  ASSERT_GT(count, 10);
  test::expect_rel(100e3, sum / count, 0.01, "mean lateral stress over 45-50% strain");
  EXPECT_GT(last.q_Pa, 0.0);
}

// A million steps of a settled bed: no NaN, and the bed stays at rest. The
// floor and gravity make momentum not conserved in z, but a bed at rest has
// none: |P| must stay below what one sphere in 100 would carry at 1 mm/s.
TEST(HardCasesLab, SettledBedMillionStepsWithoutNanOrMomentumDrift) {
  test::use_one_thread();
  PairCoefficients pair = test::Scene::zero_pair();
  pair.ndamp = 0.7, pair.tdamp = 0.4, pair.shear_k = 0.9, pair.mu_sliding = 0.5;
  test::Scene scene(1, pair);
  scene.model.law.clamp_normal_force = true;
  scene.model.gravity_m_s2 = Vec3(0, 0, -9.81);
  const double r = 0.0025, spacing = 2.1 * r, side = 6 * spacing;
  scene.box(Vec3::Zero(), Vec3(side, side, 0.1), {true, true, false});
  WallSpec floor;
  floor.direction = Vec3::UnitZ();
  scene.model.walls.push_back(floor);
  ParticleId id = 0;
  for (int k = 0; k < 6; ++k)  // 216 spheres, a jittered lattice dropped from up to 3 cm
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 6; ++j) {
        const double jitter = 0.1 * r * std::sin(1.7 * id);
        scene.add_sphere(id, Vec3((i + 0.5) * spacing + jitter, (j + 0.5) * spacing - jitter, 2 * r + k * spacing), r,
                         false, Vec3(0.02 * std::cos(id), 0.02 * std::sin(id), 0));
        ++id;
      }
  Simulation sim(scene.model, scene.state);
  sim.run(100'000);  // 0.35 s: fallen and settled
  double mass_kg = 0;
  for (double m : sim.state().particles.mass_kg) mass_kg += m;
  const double bound = 0.01 * mass_kg * 1e-3;
  double worst = 0;
  for (int chunk = 0; chunk < 10; ++chunk) {
    sim.run(100'000);
    worst = std::max(worst, total_momentum_kg_m_s(sim.state()).norm());
  }
  double top = 0;
  for (double z : sim.state().particles.z) top = std::max(top, z);
  test::note("10^6 steps: max |P| " + test::num(worst) + " kg m/s (bound " + test::num(bound) + "), KE " +
             test::num(kinetic_energy(sim.state()).total_kinetic_J()) + " J, top sphere at " + test::num(top) + " m");
  EXPECT_EQ(sim.state().step, 1'100'000u);
  EXPECT_LE(worst, bound);
  EXPECT_LT(top, 6 * 2 * r);  // settled into ~6 layers, nobody bouncing on top
}

}  // namespace
}  // namespace soilunit
