// Numerical stability on hard cases (issue 5), the quick ones: what must
// hold is stated before each test, and checked. The slower lab cases
// (friction 5 with jamming 4, 10x rate, 50% strain, 10^6 steps of a bed) are
// in tests/lab/hard_cases_validation_test.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "../test_helpers.hpp"
#include "contact/relations.hpp"
#include "core/error.hpp"
#include "lab/periodic_tests.hpp"
#include "lab/specimen.hpp"
#include "measure/measure.hpp"

namespace soilunit {
namespace {

using test::Scene;

std::string error_of(const std::function<void()>& run) {
  try {
    run();
  } catch (const SimulationError& e) {
    return e.what();
  }
  return "";
}

// A NaN that appears mid-run must stop the run in the step that made it,
// naming the particle, the step and a likely cause (not surface thousands of
// steps later as a "particle left the domain").
TEST(HardCases, NanMidRunIsReportedAtOnceWithParticleStepAndCause) {
  test::use_one_thread();
  Scene scene;
  scene.box(Vec3::Zero(), Vec3(1, 1, 1), {true, true, true});
  for (ParticleId id = 0; id < 10; ++id)  // a dilute gas: no contact spreads the NaN to a smaller id
    scene.add_sphere(id, Vec3(0.05 + 0.09 * id, 0.5, 0.5), 0.01, false, Vec3(0.1, 0, 0));
  Simulation sim(scene.model, scene.state);
  sim.set_step_hook([](Simulation& s) {
    if (s.state().step == 50) {
      ParticleArrays& p = s.mutable_state().particles;
      p.vy[p.index_of(7)] = std::numeric_limits<double>::quiet_NaN();
    }
  });
  const std::string message = error_of([&] { sim.run(1000); });
  // Corrupted at the start of step 50 (counted from 0), found at its end: the
  // report carries the step count after it, 51.
  EXPECT_NE(message.find("particle 7 at step 51"), std::string::npos) << message;
  EXPECT_NE(message.find("likely cause"), std::string::npos) << message;
  EXPECT_EQ(sim.state().step, 51u);
}

// A sphere leaving a box that is not periodic stops the run with an error
// that names it, the axis and the step (particles are never silently removed).
TEST(HardCases, ParticleLeavingAClosedBoxIsNamed) {
  test::use_one_thread();
  Scene scene;
  scene.box(Vec3::Zero(), Vec3(0.2, 0.2, 0.2));
  scene.add_sphere(1, Vec3(0.05, 0.1, 0.1), 0.01);
  scene.add_sphere(3, Vec3(0.15, 0.1, 0.1), 0.01, false, Vec3(100, 0, 0));
  Simulation sim(scene.model, scene.state);
  const std::string message = error_of([&] { sim.run(100000); });
  EXPECT_NE(message.find("particle 3 left the domain along axis x"), std::string::npos) << message;
  // It crosses x = 0.2 m after (0.2 - 0.15) / 100 m/s; the skin test notices
  // within half a skin (5 mm at 100 m/s = 50 us) more. The check runs after
  // the drift of a step, before its time is counted: one dt early.
  const double crossing_s = 0.05 / 100;
  EXPECT_GE(sim.state().time_s, crossing_s - 1.001 * sim.dt_s());
  EXPECT_LE(sim.state().time_s, crossing_s + 0.005 / 100 + 2 * sim.dt_s());
}

// Spheres started with 20% of their radius overlapped (a lattice squeezed to
// 1.8 R spacing) fly apart without blowing up: no energy is created (with
// dashpots the kinetic energy can never exceed the elastic energy stored at
// the start), nobody escapes the walls, and the assembly calms down.
TEST(HardCases, InitialOverlapsOfTwentyPercentRelaxWithoutBlowUp) {
  test::use_one_thread();
  const double r = 0.0025, spacing = 1.8 * r;
  PairCoefficients pair = Scene::zero_pair();
  pair.ndamp = 0.3, pair.shear_k = 0.9, pair.mu_sliding = 0.5;
  Scene scene(1, pair);
  scene.model.law.clamp_normal_force = true;
  const double side = 0.05;
  scene.box(Vec3::Zero(), Vec3(side, side, side));
  for (int axis = 0; axis < 3; ++axis) {
    const Vec3 n = Vec3::Unit(axis);
    WallSpec lo, hi;
    lo.point_m = Vec3::Zero(), lo.direction = n;
    hi.point_m = Vec3(side, side, side), hi.direction = -n;
    scene.model.walls.push_back(lo);
    scene.model.walls.push_back(hi);
  }
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> jitter(-0.01 * r, 0.01 * r);  // breaks the lattice's symmetry
  ParticleId id = 0;
  const Vec3 corner(0.5 * side - 2.5 * spacing, 0.5 * side - 2.5 * spacing, 0.5 * side - 2.5 * spacing);
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j)
      for (int k = 0; k < 6; ++k)
        scene.add_sphere(id++, corner + spacing * Vec3(i, j, k) + Vec3(jitter(rng), jitter(rng), jitter(rng)), r);
  Simulation sim(scene.model, scene.state);
  const double stored_J = elastic_energy_J(sim.model(), sim.state());
  // Every lattice neighbour overlaps by 0.2 R: 3 * 6 * 6 * 5 = 540 bonds of
  // k delta^2 / 2 (jitter moves each overlap by ~1%, hence 5%).
  const double k_n = test::like_pair_stiffness(Species{}, r);
  test::expect_rel(540 * 0.5 * k_n * (0.2 * r) * (0.2 * r), stored_J, 0.05, "stored elastic energy");
  double peak_kinetic_J = 0;
  for (int chunk = 0; chunk < 200; ++chunk) {  // 200 x 100 steps = 0.07 s, ~1,500 contact durations
    sim.run(100);
    peak_kinetic_J = std::max(peak_kinetic_J, kinetic_energy(sim.state()).total_kinetic_J());
  }
  const double final_J = kinetic_energy(sim.state()).total_kinetic_J() + elastic_energy_J(sim.model(), sim.state());
  test::note("stored " + test::num(stored_J) + " J, peak kinetic " + test::num(peak_kinetic_J) + " J, final " +
             test::num(final_J) + " J");
  // Velocity Verlet's energy error at the start is O((omega dt)^2) ~ 1e-3
  // relative at f = 0.2; 2% is a bound the blown-up run would exceed by far.
  EXPECT_LE(peak_kinetic_J, 1.02 * stored_J);
  EXPECT_GT(peak_kinetic_J, 0.3 * stored_J);  // the overlaps did push the spheres apart
  // Dashpots (e_N ~ 0.4 per impact at NDAMP 0.3) and friction take out most
  // of it over ~1,500 contact times in a 5 cm box.
  EXPECT_LT(final_J, 0.1 * stored_J);
}

// NDAMP = 1 (critical damping). Clamped, the force k d + c d' reaches zero
// at omega t = 2 while the spheres still overlap; they leave with
// d'(2/omega) = -v e^-2, so e = e^-2 = 0.1353 (the limit of
// clamped_restitution_from_ndamp, derived independently here). Unclamped,
// d(t) = v t e^{-omega t} > 0 forever: the spheres never separate and come to rest.
TEST(HardCases, CriticalDampingNdamp1) {
  test::use_one_thread();
  const double r = 0.025, v = 4.5;
  for (bool clamp : {true, false}) {
    PairCoefficients pair = Scene::zero_pair();
    pair.ndamp = 1.0;
    Scene scene(1, pair);
    scene.model.law.clamp_normal_force = clamp;
    scene.model.time_step_factor = 0.01;  // omega dt = 0.0044, as the restitution tests
    scene.box(Vec3(-0.1, -0.1, -0.1), Vec3(0.1, 0.1, 0.5));
    scene.add_sphere(1, Vec3::Zero(), r, true);
    scene.add_sphere(2, Vec3(0, 0, 2 * r), r, false, Vec3(0, 0, -v));
    Simulation sim(scene.model, scene.state);
    const double omega = std::sqrt(test::like_pair_stiffness(Species{}, r) / test::sphere_mass(2650, r));
    const double omega_dt = omega * sim.dt_s();
    sim.run(std::uint64_t(20 / omega_dt));  // 20 / omega: ten times the clamped contact
    const double v_after = test::velocity_of(sim.state(), 2).z();
    const double gap = test::position_of(sim.state(), 2).z() - 2 * r;
    if (clamp) {
      // The entry jump of the dashpot is the scheme's O(omega dt) error (see
      // restitution_test.cpp): band omega dt relative.
      test::expect_rel(std::exp(-2.0), v_after / v, omega_dt, "clamped restitution at NDAMP 1");
      EXPECT_GT(gap, 0.0) << "clamped spheres must have separated";
    } else {
      // After 20/omega the overlap is v t e^{-omega t} = 4e-8 of v/omega: at rest, still touching.
      EXPECT_LE(std::abs(v_after), 1e-3 * v) << "unclamped critically damped sphere still moving";
      EXPECT_LE(gap, 0.0) << "unclamped critically damped spheres must not separate";
    }
  }
}

// E = 70 GPa (aluminium-stiff grains): the automatic step follows the
// Cundall limit, dt proportional to sqrt(m / k) ~ 1/sqrt(E) at fixed size,
// and the impact stays as accurate as at the soil modulus.
TEST(HardCases, StiffGrainsGetTheAutomaticStep) {
  test::use_one_thread();
  auto impact = [](double youngs_Pa, double& dt_s) {
    PairCoefficients pair = Scene::zero_pair();
    pair.ndamp = 0.3;
    Scene scene(1, pair);
    scene.model.species[0].youngs_modulus_Pa = youngs_Pa;
    scene.model.law.clamp_normal_force = true;
    scene.box(Vec3(-0.1, -0.1, -0.1), Vec3(0.1, 0.1, 0.5));
    const double r = 0.025;
    scene.add_sphere(1, Vec3::Zero(), r, true);
    scene.add_sphere(2, Vec3(0, 0, 2 * r), r, false, Vec3(0, 0, -4.5));
    Simulation sim(scene.model, scene.state);
    dt_s = sim.dt_s();
    for (int n = 0; n < 100000; ++n) {
      sim.step();
      if (test::position_of(sim.state(), 2).z() > 2 * r + 1e-9 && test::velocity_of(sim.state(), 2).z() > 0)
        return test::velocity_of(sim.state(), 2).z() / 4.5;
    }
    return -1.0;
  };
  double dt_soft = 0, dt_stiff = 0;
  const double e_soft = impact(1.724e8, dt_soft), e_stiff = impact(7e10, dt_stiff);
  test::expect_rel(std::sqrt(1.724e8 / 7e10), dt_stiff / dt_soft, 1e-9, "dt(70 GPa) / dt(172 MPa)");
  // Same omega dt at both moduli, so the same discrete restitution up to round-off.
  test::expect_rel(e_soft, e_stiff, 1e-6, "restitution at 70 GPa vs 172 MPa");
  // And both near the closed form: at the default f = 0.2 the scheme's
  // O(omega dt) entry error is +1.9% at NDAMP 0.3 (BENCHMARKS.md, bench impact); 3% allowed.
  test::expect_rel(contact::clamped_restitution_from_ndamp(0.3), e_stiff, 0.03, "clamped e at 70 GPa");
}

/// Overlapping pairs by brute force, minimum image in an axis-aligned periodic box.
std::size_t brute_force_touching(const SimState& s) {
  const ParticleArrays& p = s.particles;
  const Vec3 side = s.domain.cell_m.diagonal();
  std::size_t count = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      Vec3 d(p.x[i] - p.x[j], p.y[i] - p.y[j], p.z[i] - p.z[j]);
      for (int k = 0; k < 3; ++k) d[k] -= side[k] * std::round(d[k] / side[k]);
      if (d.norm() < p.radius_m[i] + p.radius_m[j]) ++count;
    }
  return count;
}

// Size ratio 1:10 (the multi-level cell lists' design limit): a binary
// assembly compresses to its target pressure and is in equilibrium there,
// and every overlapping pair found by brute force is a contact the engine
// carries (a missed big-small pair would let spheres interpenetrate).
TEST(HardCases, BinaryOneToTenCompressesToTargetAndMissesNoContact) {
  test::use_one_thread();
  lab::SpecimenSpec spec;
  Species s;
  s.name = "big";
  spec.grains.push_back({s, 0.005, 0.9});
  s.name = "small";
  spec.grains.push_back({s, 0.0005, 0.1});
  spec.particles = 2000;  // 18 big ones: the cell stays wider than two big diameters
  spec.seed = 3;
  const std::vector<std::size_t> counts = lab::particles_per_class(spec);
  ASSERT_GE(counts[0], 2u);  // a few big spheres among ~1,200 small ones
  SimModel model;
  model.species = {spec.grains[0].material, spec.grains[1].material};
  PairCoefficients pair = Scene::zero_pair();
  pair.ndamp = 0.7, pair.tdamp = 0.4, pair.shear_k = 0.9, pair.mu_sliding = 0.3;
  model.pair_coefficients.assign(4, pair);
  model.law.clamp_normal_force = true;
  SimState state = lab::make_random_gas(spec);
  state.record_pair_forces = true;
  Simulation sim(model, std::move(state));
  lab::CompressionSettings settings;
  settings.pressure_Pa = 50e3;
  const lab::CompressionResult r = lab::compress_isotropically(sim, settings);
  test::note("1:10 binary (" + std::to_string(counts[0]) + " big, " + std::to_string(counts[1]) + " small): " +
             std::to_string(r.steps) + " steps, UBF " + test::num(r.unbalanced_force_ratio));
  EXPECT_TRUE(r.converged) << "after " << r.steps << " steps, unbalanced-force ratio " << r.unbalanced_force_ratio;
  for (int k = 0; k < 3; ++k)
    test::expect_rel(settings.pressure_Pa, r.stress_Pa(k, k), settings.stress_tolerance, "axial stress");
  // Most small spheres rattle in the voids of the big ones' skeleton (10% of
  // the solid volume does not fill them), so the count is far below N: the
  // point is that the engine's and the brute-force counts agree.
  EXPECT_EQ(touching_pairs(sim.state()), brute_force_touching(sim.state()));
  EXPECT_GT(touching_pairs(sim.state()), 18u);  // the big spheres' skeleton carries the pressure
}

// A tangential spring much stiffer than the normal one (ShearK 400, no
// damping, mu 5 so it seldom slides) must not outrun the time step: the
// Cundall step knows only k_N, and the contact point's mode is
// sqrt(3.5 ShearK) = 37 times faster. The automatic dt must fall to
// omega_T dt = kTangentialSpringStability (closed form), and the packing must
// then be quiet. Before that limit existed, this packing rang: unbalanced-force
// ratio 1.03 and kinetic energy 5.6e-5 J after 200,000 steps (200 spheres);
// with it 0.08 and 4.3e-8 J. The bound 0.3 separates the two by a factor 3
// either way (the packing has no damping, so it need not reach the 0.005
// convergence target: that is physics, not instability).
TEST(HardCases, StiffTangentialSpringsGetTheirOwnStepLimit) {
  test::use_one_thread();
  lab::SpecimenSpec spec;
  Species s;
  s.name = "sand";
  spec.grains.push_back({s, 0.0025, 1.0});
  spec.particles = 200;
  spec.seed = 1;
  SimModel model;
  model.species = {s};
  PairCoefficients pair = Scene::zero_pair();
  pair.norm_k = 1, pair.shear_k = 400, pair.ndamp = 0, pair.tdamp = 0, pair.mu_sliding = 5;
  model.pair_coefficients = {pair};
  SimState state = lab::make_random_gas(spec);
  Simulation sim(model, std::move(state));
  ASSERT_TRUE(sim.model().time_step_limited_by_tangential_spring);
  const double mass = s.density_kg_m3 * 4.0 / 3.0 * kPi * std::pow(0.0025, 3);
  const double k_n = s.bulk_modulus_Pa() * 0.0025 / 2;  // NormK K R_i R_j / (R_i + R_j)
  const double omega_t = std::sqrt(400 * k_n * 3.5 * 2 / mass);
  EXPECT_NEAR(omega_t * sim.dt_s(), contact::kTangentialSpringStability, 1e-12);
  lab::CompressionSettings settings;
  settings.pressure_Pa = 10e3;
  settings.max_steps = 200000;
  const lab::CompressionResult r = lab::compress_isotropically(sim, settings);
  test::note("ShearK 400: dt " + test::num(sim.dt_s()) + " s (f dt_c would be " +
             test::num(0.2 * sim.model().critical_time_step_s) + " s), UBF " + test::num(r.unbalanced_force_ratio) +
             ", KE " + test::num(r.kinetic_energy_J) + " J");
  EXPECT_LT(r.unbalanced_force_ratio, 0.3) << "the tangential springs still ring";
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(r.stress_Pa(k, k), settings.pressure_Pa, 0.2 * settings.pressure_Pa);
}

// At the defaults the tangential limit must not bind (ShearK 0.9: omega_T dt
// = 0.22 at f = 0.2), so every earlier result keeps its time step.
TEST(HardCases, TangentialSpringLimitLeavesTheDefaultStepAlone) {
  Scene scene;
  scene.pair().shear_k = 0.9;
  scene.box(Vec3::Zero(), Vec3(1, 1, 1), {true, true, true});
  scene.add_sphere(0, Vec3(0.5, 0.5, 0.5), 0.0025);
  Simulation sim(scene.model, scene.state);
  EXPECT_FALSE(sim.model().time_step_limited_by_tangential_spring);
  EXPECT_DOUBLE_EQ(sim.dt_s(), 0.2 * sim.model().critical_time_step_s);
  EXPECT_GT(sim.model().tangential_spring_time_step_s, 4 * sim.dt_s());  // 1 / 0.22
}

}  // namespace
}  // namespace soilunit
