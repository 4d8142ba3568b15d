// Friction must oppose sliding even when the unclamped dashpot makes the
// normal force attractive at the end of an impact (Coulomb limit mu |F_N|).
// A sphere grazes a fixed sphere at 70 degrees incidence, NDAMP 0.9, clamp
// off: the contact-point sliding speed may only fall while they touch.
#include <gtest/gtest.h>

#include <cmath>

#include "step/simulation.hpp"

namespace soilunit {
namespace {

TEST(FrictionDirection, OpposesSlidingWhenTheDashpotAttracts) {
  SimModel model;
  model.species = {Species{"s", 2650.0, 1.724e8, 0.17}};
  PairCoefficients c;
  c.ndamp = 0.9;
  c.mu_sliding = 0.5;
  model.pair_coefficients = {c};
  model.law.clamp_normal_force = false;
  model.time_step_factor = 0.05;
  SimState s;
  s.domain.origin_m = Vec3(-0.5, -0.5, -0.5);
  s.domain.cell_m = Eigen::DiagonalMatrix<double, 3>(1, 1, 1);
  const double r = 0.0025, k = model.species[0].bulk_modulus_Pa();
  s.particles.add(0, 0, Vec3(0, 0, 0), r, 2650, k, true);
  s.particles.add(1, 0, Vec3(0, 0, 2 * r), r, 2650, k, false);
  const double angle = 70.0 * kPi / 180.0, speed = 1.0;
  s.particles.set_velocity(1, Vec3(speed * std::sin(angle), 0, -speed * std::cos(angle)));
  Simulation sim(model, s);
  // Tangential speed of the contact point of sphere 1 (its spin adds -R w_y along x).
  auto sliding_speed = [&] {
    const ParticleArrays& p = sim.state().particles;
    const Index q = p.index_of(1);
    return p.vx[q] - r * p.wy[q];
  };
  double previous = sliding_speed();
  bool touched = false;
  int increases = 0;
  for (int step = 0; step < 20000; ++step) {
    sim.step();
    const bool touching = sim.state().pairs.size() && sim.state().pairs.touching[0] == 1;
    touched = touched || touching;
    const double now = sliding_speed();
    // Round-off of ~1e-16 m/s per step is allowed; the defect this guards
    // against reversed friction and raised the speed by ~1e-3 m/s per step.
    if (touching && now > previous + 1e-12) ++increases;
    previous = now;
    if (touched && !touching) break;
  }
  EXPECT_TRUE(touched);
  EXPECT_EQ(increases, 0);
  EXPECT_LT(previous, speed * std::sin(angle));  // friction did slow the sliding
}

}  // namespace
}  // namespace soilunit
