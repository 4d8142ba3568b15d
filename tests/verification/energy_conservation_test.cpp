// Energy conservation of an undamped, frictionless granular gas (docs/physics.md §3:
// explicit second-order integration; report Sec. 2.4.1: Cundall's 0.2 factor
// "to limit relative errors in energy conservation").
//
// Scene: 1,000 spheres, radii uniform in [0.8, 1.2] mm (rho 2650, E 1.724e8,
// nu 0.17), random non-overlapping positions (random sequential addition) at
// packing fraction 0.3 in a fully periodic cube, Maxwellian velocities with
// 0.5 m/s per component and zero total momentum; mu = 0, NDAMP = TDAMP = 0, no
// gravity, no walls. Total energy = kinetic (translational + rotational, the
// latter stays 0 without friction) + elastic (1/2 k_N delta^2 of the
// contacts), soilunit::kinetic_energy + soilunit::elastic_energy_J.
//
// Choice of stiffness and speed: the overlaps stay ~1-2% of R (gas, not
// packing) while a sphere collides every ~10 contact durations; at f = 0.2
// (dt = T_contact/25 for the smallest like pair) 1e5 steps are 0.14 s of
// simulated time, ~350 collisions per sphere, ~1.7e5 collisions in all.
//
// What the error looks like, and why the dt^2 check uses windows. Velocity
// Verlet conserves a shadow energy within a contact, but each contact begins
// and ends at a kink of the force law, and every collision leaves a residual
// energy error of zero mean and r.m.s. ~0.11 (omega dt)^2 of the pair's normal
// energy, of either sign depending on where the contact starts within a step
// (an independent 1-D integration over entry phases gave mean 1e-6 (omega dt)^2,
// r.m.s. 0.111 (omega dt)^2 with a +-20% spread of contact frequencies). The
// total energy error is therefore a random walk. Its maximum over one run is
// one draw of a random variable: over 4 seeds the ratio max|dE|(dt) /
// max|dE|(dt/2) came out 1.85, 4.9, 5.1, 7.6, useless as a convergence test.
// The statistic used instead is the maximum energy change within a window of
// fixed simulated time, averaged over 100 windows: its ratio for dt and dt/2
// came out 3.88-4.07 over the same 4 seeds. (The radii are polydisperse on
// purpose: with one contact duration the per-collision residual depends on
// the commensurability of T_contact and dt, and its r.m.s. swings from 0.0004
// to 0.14 (omega dt)^2 as dt varies by a few per cent.)
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "../test_helpers.hpp"

namespace soilunit {
namespace {

using test::Scene;

constexpr int kCount = 1000;
constexpr double kMeanRadius = 1e-3;
constexpr double kRadiusSpread = 0.2;   // radii in [0.8, 1.2] mm
constexpr double kPacking = 0.3;
constexpr double kSigma = 0.5;          // m/s per velocity component
constexpr std::uint64_t kSeed = 42;

/// Uniform in [0, 1) from the raw 64-bit stream (portable, unlike std::*_distribution).
double uniform(std::mt19937_64& rng) { return double(rng() >> 11) * 0x1.0p-53; }

Scene make_gas(double time_step_factor) {
  Scene scene;  // NormK 1, mu = 0, all damping 0
  scene.model.time_step_factor = time_step_factor;
  std::mt19937_64 rng(kSeed);
  std::vector<double> radius(kCount);
  double volume = 0;
  for (double& r : radius) {
    r = kMeanRadius * (1 - kRadiusSpread + 2 * kRadiusSpread * uniform(rng));
    volume += 4.0 / 3.0 * kPi * r * r * r;
  }
  const double side = std::cbrt(volume / kPacking);
  scene.box(Vec3::Zero(), Vec3(side, side, side), {true, true, true});
  std::vector<Vec3> position;
  while (int(position.size()) < kCount) {
    const Vec3 p(uniform(rng) * side, uniform(rng) * side, uniform(rng) * side);
    const std::size_t i = position.size();
    bool free = true;
    for (std::size_t j = 0; j < i && free; ++j) {
      Vec3 d = p - position[j];
      for (int k = 0; k < 3; ++k) d[k] -= side * std::nearbyint(d[k] / side);
      const double touch = radius[i] + radius[j];
      free = d.squaredNorm() > touch * touch * 1.0001;
    }
    if (free) position.push_back(p);
  }
  std::vector<Vec3> velocity(kCount);
  Vec3 momentum = Vec3::Zero();
  double mass = 0;
  for (int i = 0; i < kCount; ++i) {
    for (int k = 0; k < 3; ++k) {  // Box-Muller
      const double a = uniform(rng), b = uniform(rng);
      velocity[i][k] = kSigma * std::sqrt(-2 * std::log(1 - a)) * std::cos(2 * kPi * b);
    }
    const double m = radius[i] * radius[i] * radius[i];  // one density: mass ~ r^3
    momentum += m * velocity[i];
    mass += m;
  }
  for (int i = 0; i < kCount; ++i)
    scene.add_sphere(ParticleId(i + 1), position[i], radius[i], false, velocity[i] - momentum / mass);
  return scene;
}

double total_energy(const Simulation& sim) {
  return kinetic_energy(sim.state()).total_kinetic_J() + elastic_energy_J(sim.model(), sim.state());
}

struct EnergyRun {
  double max_error = 0;          ///< max |E - E0| / E0 over the run
  double window_mean_max = 0;    ///< mean over windows of max |E - E(window start)| / E0
  double max_momentum = 0;       ///< max |P| / sum m |v|
  double mean_contacts = 0;      ///< touching pairs, time average
  double dt_s = 0;
};

/// Runs `steps` steps; the window statistic is taken over the first
/// `windowed_steps` steps in windows of `window` steps.
EnergyRun run_gas(double factor, long steps, long windowed_steps, long window) {
  Scene scene = make_gas(factor);
  Simulation sim(scene.model, scene.state);
  EnergyRun out;
  out.dt_s = sim.dt_s();
  const double e0 = total_energy(sim);
  double momentum_scale = 0;
  for (std::size_t i = 0; i < sim.state().particles.size(); ++i)
    momentum_scale += sim.state().particles.mass_kg[i] * sim.state().particles.velocity(Index(i)).norm();
  double e_window = e0, window_max = 0, window_sum = 0, contacts = 0;
  long windows = 0;
  for (long k = 1; k <= steps; ++k) {
    sim.step();
    const double e = total_energy(sim);
    out.max_error = std::max(out.max_error, std::abs(e - e0) / e0);
    if (k <= windowed_steps) {
      window_max = std::max(window_max, std::abs(e - e_window) / e0);
      if (k % window == 0) window_sum += window_max, ++windows, window_max = 0, e_window = e;
    }
    if (k % 100 == 0) {
      contacts += double(touching_pairs(sim.state()));
      out.max_momentum = std::max(out.max_momentum, total_momentum_kg_m_s(sim.state()).norm() / momentum_scale);
    }
  }
  out.window_mean_max = window_sum / double(windows);
  out.mean_contacts = contacts / double(steps / 100);
  return out;
}

TEST(EnergyConservation, UndampedFrictionlessGasConservesEnergyAndErrorFallsAsDtSquared) {
  test::use_one_thread();
  constexpr double kFactor = 0.2;
  constexpr long kSteps = 100'000;
  constexpr long kWindowed = 20'000, kWindow = 200;
  const EnergyRun coarse = run_gas(kFactor, kSteps, kWindowed, kWindow);
  test::note("dt " + test::num(coarse.dt_s) + " s, max |dE|/E0 over 1e5 steps " + test::num(coarse.max_error) +
             ", mean touching pairs " + test::num(coarse.mean_contacts));

  // It is a gas with frequent collisions (else the test proves little):
  // ~40 pairs touch at any time, i.e. a sphere spends ~8% of its time in contact.
  EXPECT_GT(coarse.mean_contacts, 20.0);
  EXPECT_LT(coarse.mean_contacts, 100.0);

  // Bound over 1e5 steps. Expected size of the random walk: per collision
  // 0.11 (omega dt)^2 with omega dt = pi/25 -> 1.7e-3 of the pair's normal
  // energy, itself ~1/1000 of E (two spheres of 1,000, about a third of
  // their energy in the normal motion); 1.7e5 collisions -> sqrt(1.7e5) *
  // 1.7e-3 / 1000 ~ 7e-4 r.m.s. at the end, the running maximum ~1.3x that.
  // Measured: 3.3e-4. Bound: 2e-3, 3x the estimate (Cundall's 0.2 factor is
  // meant to keep it below 5%, report Sec. 2.4.1).
  EXPECT_LT(coarse.max_error, 2e-3) << "energy drift of the undamped gas";

  // Newton's third law in the force loop: total momentum stays at rounding level.
  EXPECT_LT(coarse.max_momentum, 1e-10);

  // dt^2: the same simulated time (the first 2e4 steps of the run above, in
  // windows of 200 steps) at dt/2 (4e4 steps, windows of 400 steps).
  const EnergyRun fine = run_gas(0.5 * kFactor, 2 * kWindowed, 2 * kWindowed, 2 * kWindow);
  const double ratio = coarse.window_mean_max / fine.window_mean_max;
  test::note("window-mean max |dE|/E0: dt " + test::num(coarse.window_mean_max) + ", dt/2 " +
             test::num(fine.window_mean_max) + ", ratio " + test::num(ratio) + "; whole-run max at dt/2 " +
             test::num(fine.max_error));
  // Second order: 4. Band [3.3, 4.8]: the four seeds tried gave 3.88-4.07
  // (mean over 100 windows; the scatter of such a mean is ~5%), and a
  // first-order error (2) or a third-order one (8) is far outside.
  EXPECT_GT(ratio, 3.3) << "energy error does not fall as dt^2";
  EXPECT_LT(ratio, 4.8) << "energy error does not fall as dt^2";
}

}  // namespace
}  // namespace soilunit
