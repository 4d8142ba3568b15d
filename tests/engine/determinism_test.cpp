// Results must be bit-identical whatever the thread count (the calibrator
// needs a deterministic objective). Each case runs the same scene on 1, 2
// and 3 threads and compares every coordinate, bit for bit, by particle id.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <functional>
#include <map>

#include "forces/forces.hpp"
#include "measure/measure.hpp"
#include "scenes/bed_scene.hpp"

namespace soilunit {
namespace {

/// Every kinematic column, ordered by particle id.
std::vector<double> snapshot(const SimState& s) {
  const ParticleArrays& p = s.particles;
  std::map<ParticleId, Index> by_id;
  for (std::size_t i = 0; i < p.size(); ++i) by_id[p.id[i]] = Index(i);
  std::vector<double> out;
  for (auto [id, i] : by_id)
    for (const auto* c : {&p.x, &p.y, &p.z, &p.vx, &p.vy, &p.vz, &p.wx, &p.wy, &p.wz}) out.push_back((*c)[i]);
  return out;
}

std::vector<double> run_with_threads(const BedScene& scene, int threads, std::uint64_t steps,
                                     const Mat3& velocity_gradient = Mat3::Zero(), int kernel_lanes = 8,
                                     std::function<void(Simulation&)> step_hook = {}) {
  const int saved = omp_get_max_threads();
  omp_set_num_threads(threads);
  SimState state = scene.state;
  state.domain.velocity_gradient_1_s = velocity_gradient;
  KernelOptions kernel;
  kernel.max_lanes = kernel_lanes;
  Simulation sim(scene.model, state, kernel);
  if (step_hook) sim.set_step_hook(std::move(step_hook));
  sim.run(steps);
  omp_set_num_threads(saved);
  std::vector<double> snap = snapshot(sim.state());
  for (const WallState& w : sim.state().walls)
    for (int k = 0; k < 3; ++k) snap.push_back(w.force_N[k]);
  return snap;
}

void expect_bit_identical(const std::vector<double>& a, const std::vector<double>& b, const char* what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  EXPECT_EQ(0, std::memcmp(a.data(), b.data(), a.size() * sizeof(double))) << what;
}

BedScene small_bed(double mu_rolling) {
  BedSceneOptions o;
  o.particles = 2500;  // above kMinParallelItems, so the threaded paths run
  o.mu_rolling = mu_rolling;
  return make_bed_scene(o);
}

TEST(Determinism, SettlingBedSameBitsOn1To3Threads) {
  const BedScene scene = small_bed(0.0);
  // 6,000 steps: the bed collapses, thousands of contacts form, tens of rebuilds.
  const auto one = run_with_threads(scene, 1, 6000);
  expect_bit_identical(one, run_with_threads(scene, 2, 6000), "2 threads");
  expect_bit_identical(one, run_with_threads(scene, 3, 6000), "3 threads");
}

TEST(Determinism, RollingCapillaryHertzSameBitsOn1To3Threads) {
  BedScene scene = small_bed(0.1);
  scene.model.pair_coefficients[0].capillary_gamma_N_m = 0.072;
  scene.model.pair_coefficients[0].capillary_vol = 0.1;
  scene.model.pair_coefficients[0].capillary_angle_deg = 10;
  scene.model.law.normal_law = NormalLaw::kHertzMindlin;
  scene.model.time_step_s = 5e-6;
  const auto one = run_with_threads(scene, 1, 4000);
  expect_bit_identical(one, run_with_threads(scene, 2, 4000), "2 threads");
  expect_bit_identical(one, run_with_threads(scene, 3, 4000), "3 threads");
}

TEST(Determinism, DeformingPeriodicCellSameBitsOn1To3Threads) {
  BedScene scene = small_bed(0.05);
  Mat3 shear = Mat3::Zero();
  shear(0, 2) = 0.5;  // simple shear of the periodic cell, 1/s
  const auto one = run_with_threads(scene, 1, 4000, shear);
  expect_bit_identical(one, run_with_threads(scene, 2, 4000, shear), "2 threads");
  expect_bit_identical(one, run_with_threads(scene, 3, 4000, shear), "3 threads");
}

/// small_bed with every third sphere shrunk to 0.45 R: two levels of cell
/// lists, so the small spheres' pairs with big ones point down (j < i) and
/// the big spheres' j sides complete only after the owner loop (kJSideLate).
BedScene two_level_bed() {
  BedScene scene = small_bed(0.05);
  const ParticleArrays p = scene.state.particles;
  const Species& sp = scene.model.species[0];
  ParticleArrays mixed;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double radius_m = i % 3 == 2 ? 0.45 * p.radius_m[i] : p.radius_m[i];
    mixed.add(p.id[i], p.species[i], Vec3(p.x[i], p.y[i], p.z[i]), radius_m, sp.density_kg_m3, sp.bulk_modulus_Pa(),
              false);
    mixed.set_velocity(Index(i), Vec3(p.vx[i], p.vy[i], p.vz[i]));
  }
  scene.state.particles = mixed;
  scene.model.time_step_s = 7e-6;  // below the small spheres' critical step (8.0e-6 s)
  return scene;
}

/// Particles whose j side the force stage adds after the owner loop.
std::size_t late_j_sides(const SimState& s) {
  return std::size_t(std::count(s.pairs.plan.j_side.begin(), s.pairs.plan.j_side.end(), std::uint8_t(kJSideLate)));
}

TEST(Determinism, TwoSizeLevelsSameBitsOn1To3Threads) {
  const BedScene scene = two_level_bed();
  const auto one = run_with_threads(scene, 1, 3000);
  expect_bit_identical(one, run_with_threads(scene, 2, 3000), "2 threads");
  expect_bit_identical(one, run_with_threads(scene, 3, 3000), "3 threads");
  for (int lanes : {1, 4, 8})
    if (lanes <= simd_pair_kernel_lanes())
      expect_bit_identical(one, run_with_threads(scene, 1, 3000, Mat3::Zero(), lanes), "narrower kernel");
}

// The j sides that arrive after the owner loop (late) or from another
// thread (gathered) must reach their particles: pair forces cancel in pairs
// (Newton's third law), so the particles' forces sum to the walls' forces on
// them, -sum of the walls' readouts. A j side lost or counted twice leaves a
// contact force (~1e-3 N here) in the balance; rounding leaves ~1e-16 of the
// summed magnitudes, so 1e-12 of them separates the two by orders of magnitude.
TEST(Determinism, LateAndGatheredJSidesKeepTheForceBalance) {
  const BedScene scene = two_level_bed();
  for (int threads : {1, 2}) {
    SCOPED_TRACE(testing::Message() << threads << " threads");
    const int saved = omp_get_max_threads();
    omp_set_num_threads(threads);
    Simulation sim(scene.model, scene.state);
    sim.run(3000);  // the bed has collapsed: thousands of contacts
    omp_set_num_threads(saved);
    const SimState& s = sim.state();
    ASSERT_GT(late_j_sides(s), 0u) << "the scene must exercise the late path";
    if (threads > 1) {
      ASSERT_GT(std::count(s.pairs.plan.j_side.begin(), s.pairs.plan.j_side.end(), std::uint8_t(kJSideGathered)), 0);
    }
    const ParticleArrays& p = s.particles;
    Vec3 total = Vec3::Zero();
    double magnitude = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const Vec3 f(p.fx[i], p.fy[i], p.fz[i]);
      total += f, magnitude += f.norm();
    }
    for (const WallState& w : s.walls) total += w.force_N;
    ASSERT_GT(magnitude, 0.0);
    EXPECT_LT(total.norm(), 1e-12 * magnitude) << "sum of forces " << total.transpose() << " N";
  }
}

/// Particles touching a wall whose j side the current plan gathers.
std::size_t gathered_at_walls(const SimState& s) {
  const WallContacts& wc = s.wall_contacts;
  const std::vector<std::uint8_t>& side = s.pairs.plan.j_side;
  std::size_t count = 0;
  for (std::size_t k = 0; k < wc.size(); ++k)
    count += wc.touching[k] && wc.particle[k] < side.size() && side[wc.particle[k]] == kJSideGathered;
  return count;
}

// The owners' split between threads follows the measured times of the
// owner loops (forces/thread_shares.hpp), so it differs from run to run and
// moves during one; the results must not. Splits forced far from equal and
// changed at every step (with rolling, so the rolling history crosses the
// split too) must give the bits of one thread. A split of 3% runs through
// the floor layer, so some floor particles are gathered: their wall forces
// must still come after their j sides.
TEST(Determinism, AnySplitOfTheOwnersGivesTheSameBits) {
  const BedScene scene = small_bed(0.1);
  const std::uint64_t steps = 3000;
  const auto one = run_with_threads(scene, 1, steps);
  const std::vector<std::vector<std::vector<double>>> forced = {
      {{0.15, 0.85}, {0.8, 0.2}}, {{0.03, 0.97}, {0.5, 0.5}}, {{0.6, 0.1, 0.3}, {0.2, 0.3, 0.5}}};
  std::size_t floor_gathered = 0;  // over every forced run
  for (const auto& splits : forced) {
    const std::size_t threads = splits[0].size();
    SCOPED_TRACE(testing::Message() << threads << " threads");
    std::size_t first_split = 0, particles = 0;  // of the last plan
    const auto forced_run = run_with_threads(scene, int(threads), steps, Mat3::Zero(), 8, [&](Simulation& sim) {
      ForcePlan& plan = sim.mutable_state().pairs.plan;
      floor_gathered += gathered_at_walls(sim.state());
      if (plan.first_owner.size() > 1) first_split = plan.first_owner[1], particles = plan.first_owner.back();
      plan.shares.assign(threads + 1, {});
      plan.shares[threads] = splits[sim.state().step % 2];
      plan.timing.clear();  // nothing to learn from: the forced shares stand
      plan.threads = 0;     // plan again, with them
    });
    expect_bit_identical(one, forced_run, "forced splits");
    // The plan that the last hook saw (made at step 2998, with splits[0])
    // split the owners far from equally.
    ASSERT_GT(particles, 0u);
    EXPECT_GT(std::abs(double(first_split) - double(particles) / double(threads)), 0.05 * double(particles));
  }
  EXPECT_GT(floor_gathered, 0u) << "no split gathered a particle on the floor";
}

// The batched kernels (forces/pair_batch_simd.hpp: four pairs per vector
// with AVX2, eight with AVX-512) must give the scalar kernel's bits: the same
// operations per lane, the same summation order. The scenes cover their
// branches turned into selects: sliding and sticking, rolling slip, contacts
// opening and closing, the affine term of a deforming cell, the clamp, and
// pairs of two fixed particles. Each width this processor runs is checked;
// without AVX2 there is nothing to compare (skipped).
TEST(Determinism, SimdKernelSameBitsAsScalar) {
  if (simd_pair_kernel_lanes() < 4) GTEST_SKIP() << "this processor has no AVX2";
  BedScene scene = small_bed(0.1);
  // Fix one particle in 40 (1/m = 0), so some pairs have both ends fixed.
  ParticleArrays& p = scene.state.particles;
  for (std::size_t i = 0; i < p.size(); i += 40) p.inv_mass_1_kg[i] = p.inv_inertia_1_kgm2[i] = 0.0;
  Mat3 shear = Mat3::Zero();
  shear(0, 2) = 0.5, shear(1, 1) = -0.2;  // simple shear plus a lateral squeeze, 1/s
  BedScene clamped = scene;
  clamped.model.law.clamp_normal_force = true;
  const auto scalar_1 = run_with_threads(scene, 1, 4000, Mat3::Zero(), 1);
  const auto scalar_2 = run_with_threads(scene, 2, 4000, Mat3::Zero(), 1);
  const auto scalar_sheared = run_with_threads(clamped, 1, 4000, shear, 1);
  // A velocity gradient whose rows have three non-zero entries: the affine
  // flow L d is then a sum of three terms in each lane, and its order must be
  // the same on every path (with one term per row any order agrees).
  Mat3 full;
  full << 0.1, 0.2, 0.5, -0.15, -0.2, 0.05, 0.0, 0.0, 0.0;
  const auto scalar_full = run_with_threads(scene, 1, 2000, full, 1);
  for (int lanes : {4, 8}) {
    if (lanes > simd_pair_kernel_lanes()) continue;
    SCOPED_TRACE(testing::Message() << lanes << " pairs per vector");
    expect_bit_identical(run_with_threads(scene, 1, 4000, Mat3::Zero(), lanes), scalar_1, "settling bed, 1 thread");
    expect_bit_identical(run_with_threads(scene, 2, 4000, Mat3::Zero(), lanes), scalar_2, "settling bed, 2 threads");
    expect_bit_identical(run_with_threads(clamped, 1, 4000, shear, lanes), scalar_sheared, "deforming cell, clamped");
    expect_bit_identical(run_with_threads(scene, 1, 2000, full, lanes), scalar_full, "full velocity gradient");
  }
}

/// Runs `scene` with pair forces recorded and, every 25 steps, compares the
/// servo's reading of the force stage's sums with the same reading from a
/// sweep over the pairs (average_stress), bit for bit. Counts the readings
/// compared while contacts carried stress and viscosity (so the check cannot
/// pass on an empty bed).
struct ReadingsCompared {
  int with_viscosity = 0;  ///< readings with contacts carrying viscosity
  std::size_t bridges_only = 0;  ///< capillary bridges without overlap, summed over the readings
};
ReadingsCompared compare_servo_readings(const BedScene& scene, int threads, int lanes, const Mat3& velocity_gradient) {
  const int saved = omp_get_max_threads();
  omp_set_num_threads(threads);
  SimState state = scene.state;
  state.domain.velocity_gradient_1_s = velocity_gradient;
  state.record_pair_forces = true;
  KernelOptions kernel;
  kernel.max_lanes = lanes;
  Simulation sim(scene.model, state, kernel);
  ReadingsCompared compared;
  sim.set_step_hook([&](Simulation& s) {
    if (s.state().step % 25 != 0) return;
    EXPECT_TRUE(s.state().servo_sums_current);
    const double volume_m3 = s.state().domain.volume_m3();
    const ServoReading fused = servo_reading(s.state(), volume_m3);
    const ServoReading swept = servo_reading_of(average_stress(s.state(), volume_m3));
    double a[9], b[9];
    for (int c = 0; c < 3; ++c) {
      a[c] = fused.normal_stress_Pa[c], a[3 + c] = fused.axial_stiffness_Pa[c], a[6 + c] = fused.axial_viscosity_Pa_s[c];
      b[c] = swept.normal_stress_Pa[c], b[3 + c] = swept.axial_stiffness_Pa[c], b[6 + c] = swept.axial_viscosity_Pa_s[c];
    }
    EXPECT_EQ(0, std::memcmp(a, b, sizeof a)) << "step " << s.state().step << ": sigma_xx " << a[0] << " against "
                                              << b[0] << ", eta_x " << a[6] << " against " << b[6];
    compared.with_viscosity += a[6] > 0;
    const std::vector<std::uint8_t>& touching = s.state().pairs.touching;
    compared.bridges_only += std::size_t(std::count(touching.begin(), touching.end(), std::uint8_t(2)));
  });
  sim.run(3000);
  omp_set_num_threads(saved);
  return compared;
}

// The servo of the periodic cell reads the stress every step from sums the
// force stage forms (model/servo_terms.hpp), not from a second sweep over
// the pairs; both must give the same bits on every kernel path: the scalar
// loop (with capillary bridges that carry force but no spring, and Hertz,
// where k_N is 0), the four- and eight-lane kernels (each this processor
// runs), one and two threads, fixed particles, a deforming cell.
TEST(Determinism, ServoReadingFromTheForceStageSameBitsAsTheSweep) {
  BedScene scene = small_bed(0.1);
  ParticleArrays& p = scene.state.particles;
  for (std::size_t i = 0; i < p.size(); i += 40) p.inv_mass_1_kg[i] = p.inv_inertia_1_kgm2[i] = 0.0;
  Mat3 shear = Mat3::Zero();
  shear(0, 2) = 0.5, shear(1, 1) = -0.2;
  for (int lanes : {1, 4, 8}) {
    if (lanes > 1 && lanes > simd_pair_kernel_lanes()) continue;
    for (int threads : {1, 2}) {
      SCOPED_TRACE(testing::Message() << lanes << " pairs per vector, " << threads << " threads");
      EXPECT_GT(compare_servo_readings(scene, threads, lanes, shear).with_viscosity, 100);
    }
  }
  BedScene wet = small_bed(0.1);
  wet.model.pair_coefficients[0].capillary_gamma_N_m = 0.072;
  wet.model.pair_coefficients[0].capillary_vol = 0.1;
  wet.model.law.normal_law = NormalLaw::kHertzMindlin;
  wet.model.time_step_s = 5e-6;
  SCOPED_TRACE("capillary bridges, Hertz");
  // Hertz records no k_N or c_N (0), so only the stresses carry numbers;
  // the bridges that do not overlap add force but no spring.
  EXPECT_GT(compare_servo_readings(wet, 2, 8, Mat3::Zero()).bridges_only, 0u);
}

/// The nine numbers of a reading, for bit comparisons.
std::array<double, 9> columns_of(const ServoReading& r) {
  return {r.normal_stress_Pa.x(),   r.normal_stress_Pa.y(),   r.normal_stress_Pa.z(),
          r.axial_stiffness_Pa.x(), r.axial_stiffness_Pa.y(), r.axial_stiffness_Pa.z(),
          r.axial_viscosity_Pa_s.x(), r.axial_viscosity_Pa_s.y(), r.axial_viscosity_Pa_s.z()};
}

// Sums of an older force stage are never read: after steps that did not
// record (the sums keep their size and their old values), the reading is
// the sweep's; the first recorded stage makes the sums current again.
/// The small bed with pair forces recorded from its first force stage.
BedScene recording_bed() {
  BedScene scene = small_bed(0.0);
  scene.state.record_pair_forces = true;
  return scene;
}

TEST(Determinism, ServoReadingOfAnOlderForceStageSweeps) {
  const BedScene scene = recording_bed();
  Simulation sim(scene.model, scene.state);
  sim.run(1500);
  ASSERT_TRUE(sim.state().servo_sums_current);
  const std::vector<double> recorded(sim.state().servo_sums.begin(), sim.state().servo_sums.end());
  sim.mutable_state().record_pair_forces = false;
  sim.run(500);  // the bed moves on; the sums stay those of step 1500
  EXPECT_FALSE(sim.state().servo_sums_current);
  ASSERT_EQ(sim.state().servo_sums.size(), recorded.size());
  sim.mutable_state().record_pair_forces = true;  // after the last force stage
  const double volume_m3 = sim.state().domain.volume_m3();
  const auto swept = [&] { return columns_of(servo_reading_of(average_stress(sim.state(), volume_m3))); };
  EXPECT_EQ(columns_of(servo_reading(sim.state(), volume_m3)), swept());
  sim.run(1);  // a recorded stage
  EXPECT_TRUE(sim.state().servo_sums_current);
  EXPECT_EQ(columns_of(servo_reading(sim.state(), volume_m3)), swept());
  EXPECT_GT(columns_of(servo_reading(sim.state(), volume_m3))[6], 0.0) << "no contact carried viscosity";
}

// A neighbor rebuild re-sorts the particles: the sums it leaves are not read.
TEST(Determinism, ServoSumsAreNotCurrentAfterARebuild) {
  const BedScene scene = recording_bed();
  Simulation sim(scene.model, scene.state);
  sim.run(200);
  ASSERT_TRUE(sim.state().servo_sums_current);
  sim.rebuild_neighbors();
  EXPECT_FALSE(sim.state().servo_sums_current);
}

// The check above must be able to fail: a different seed changes the bits.
TEST(Determinism, ComparisonDetectsADifferentRun) {
  BedSceneOptions o;
  o.particles = 2500;  // above kMinParallelItems, so the threaded paths run
  o.seed = 99;
  const auto other = run_with_threads(make_bed_scene(o), 1, 500);
  const auto base = run_with_threads(small_bed(0.0), 1, 500);
  ASSERT_EQ(other.size(), base.size());
  EXPECT_NE(0, std::memcmp(other.data(), base.data(), base.size() * sizeof(double)));
}

}  // namespace
}  // namespace soilunit
