// Capillary bridge between two spheres (report Sec. 2.4.7, Table 2.4.7.1;
// docs/physics.md §2.7 "Capillary bridges"), with the demo parameters of
// reference/capillary_demo_table_2_4_7_1.json: GAMMA = 0.264 N/m, VOL = 0.66,
// ANG = 10 deg. Radii 2.5 mm and 4 mm, so the harmonic radius
// R = 2 r1 r2/(r1 + r2) and the bridge volume V = 4/3 pi (r1^3 + r2^3) VOL/10
// are both exercised.
//
// The force is written out here from the report, independently of the engine
// kernel (Eqns 2.4.7.10, 2.4.7.11 and the unnumbered d):
//   d = s/2 (-1 + sqrt(1 + 2 V / (pi R s^2))),  F = 2 pi GAMMA R cos(theta) / (1 + s/(2 d)),
// attractive, for separations 0 < s < s_rupture = (1 + theta/2) V^(1/3)
// (Lian et al. 1993, theta in radians).
//
// Hysteresis the engine implements (forces.cpp, pair_kernel): a bridge forms
// when the spheres touch (overlap > 0), pulls while the separation stays below
// the rupture distance, and breaks for good once the separation reaches it; it
// forms again only at the next contact. Two spheres that are near but have
// never touched feel nothing.
//
// Measurement: sphere 1 is fixed, sphere 2 free. The engine evaluates no
// force between two fixed spheres, so sphere 2 must be free; it is placed at
// each separation with zero velocity and zero stored force, then one step is
// taken: the first half kick then moves nothing, the drift moves nothing, and
// the forces are evaluated at exactly the placed separation. The force on the
// fixed sphere (equal and opposite) is read as well.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "../test_helpers.hpp"

namespace soilunit {
namespace {

using test::expect_rel;
using test::force_on;
using test::Scene;

constexpr double kGamma = 0.264;     // N/m, Table 2.4.7.1
constexpr double kVol = 0.66;        // -
constexpr double kAngleDeg = 10.0;   // deg
constexpr double kR1 = 2.5e-3, kR2 = 4.0e-3;

double theta() { return kAngleDeg * kPi / 180.0; }
double bridge_volume() { return 4.0 / 3.0 * kPi * (kR1 * kR1 * kR1 + kR2 * kR2 * kR2) * kVol / 10.0; }
double harmonic_radius() { return 2 * kR1 * kR2 / (kR1 + kR2); }
double rupture_distance() { return (1 + 0.5 * theta()) * std::cbrt(bridge_volume()); }

/// Rabinovich et al. (2005) as in LS-DYNA, Eqns 2.4.7.10-11 (magnitude).
double capillary_force(double s) {
  const double v = bridge_volume(), r = harmonic_radius();
  const double d = 0.5 * s * (-1 + std::sqrt(1 + 2 * v / (kPi * r * s * s)));
  return 2 * kPi * kGamma * r * std::cos(theta()) / (1 + s / (2 * d));
}

Scene capillary_pair(double initial_separation) {
  Scene scene;
  PairCoefficients& c = scene.pair();
  c.capillary_gamma_N_m = kGamma;
  c.capillary_vol = kVol;
  c.capillary_angle_deg = kAngleDeg;
  scene.box(Vec3(-0.02, -0.02, -0.02), Vec3(0.03, 0.02, 0.02));
  scene.add_sphere(1, Vec3::Zero(), kR1, true);
  scene.add_sphere(2, Vec3(kR1 + kR2 + initial_separation, 0, 0), kR2);
  return scene;
}

/// Puts sphere 2 at separation s (along +x) at rest, takes one step and
/// returns the x force on sphere 2 (negative = attraction towards sphere 1).
double force_at(Simulation& sim, double s) {
  ParticleArrays& p = sim.mutable_state().particles;
  const Index i = p.index_of(2);
  p.set_position(i, Vec3(kR1 + kR2 + s, 0, 0));
  p.set_velocity(i, Vec3::Zero());
  p.set_angular_velocity(i, Vec3::Zero());
  p.fx[i] = p.fy[i] = p.fz[i] = p.tx[i] = p.ty[i] = p.tz[i] = 0.0;
  sim.step();
  const Vec3 f2 = force_on(sim.state(), 2), f1 = force_on(sim.state(), 1);
  EXPECT_EQ(kR1 + kR2 + s, test::position_of(sim.state(), 2).x()) << "sphere 2 moved during the probe step";
  EXPECT_NEAR(0.0, (f1 + f2).norm(), 1e-15) << "forces on the two spheres must be equal and opposite";
  EXPECT_NEAR(0.0, f2.y(), 1e-15);
  EXPECT_NEAR(0.0, f2.z(), 1e-15);
  return f2.x();
}

TEST(Capillary, ForceFollowsRabinovichUntilRuptureAfterContact) {
  test::use_one_thread();
  // Start overlapping by 1 um: the constructor's force evaluation sees the
  // contact and forms the bridge.
  Scene scene = capillary_pair(-1e-6);
  Simulation sim(scene.model, scene.state);
  const double s_rup = rupture_distance();
  test::note("V = " + test::num(bridge_volume()) + " m^3, R = " + test::num(harmonic_radius()) +
             " m, rupture at s = " + test::num(s_rup) + " m, F(0) = " + test::num(capillary_force(1e-12)) + " N");
  // 20 separations inside the rupture distance, pulled apart in order.
  for (int k = 0; k < 20; ++k) {
    const double s = s_rup * (k + 0.5) / 20.0;
    const double fx = force_at(sim, s);
    // Same formula, different arithmetic: rounding only.
    expect_rel(-capillary_force(s), fx, 1e-12, "capillary force at s = " + test::num(s) + " m");
  }
  // Just inside rupture: still pulling; just past it: nothing, and the bridge
  // is gone for good.
  EXPECT_LT(force_at(sim, 0.999 * s_rup), 0.0);
  EXPECT_EQ(0.0, force_at(sim, 1.001 * s_rup)) << "bridge must rupture at (1 + theta/2) V^(1/3)";
  EXPECT_EQ(0.0, force_at(sim, 0.5 * s_rup)) << "a ruptured bridge must not re-form without contact";
  EXPECT_EQ(0.0, force_at(sim, 0.01 * s_rup));
  // Touch again: the bridge re-forms.
  force_at(sim, -1e-6);
  expect_rel(-capillary_force(0.5 * s_rup), force_at(sim, 0.5 * s_rup), 1e-12, "re-formed bridge");
}

TEST(Capillary, NoBridgeBeforeFirstContact) {
  test::use_one_thread();
  // Constructed apart, inside the rupture distance, never touched.
  Scene scene = capillary_pair(0.3 * rupture_distance());
  Simulation sim(scene.model, scene.state);
  EXPECT_EQ(0.0, force_on(sim.state(), 2).norm()) << "constructor: no bridge without a contact";
  EXPECT_EQ(0.0, force_at(sim, 0.3 * rupture_distance()));
  EXPECT_EQ(0.0, force_at(sim, 0.01 * rupture_distance()));
}

TEST(Capillary, AtContactForceIsElasticMinusDerjaguinLimit) {
  test::use_one_thread();
  // While overlapping, the normal force is the spring k_N delta minus the
  // full bridge force 2 pi GAMMA R cos(theta) (Eqn 2.4.7.3, the s -> 0 limit).
  const double overlap = 1e-6;
  Scene scene = capillary_pair(-overlap);
  Simulation sim(scene.model, scene.state);
  const Species sp;
  const double kr1 = sp.bulk_modulus_Pa() * kR1, kr2 = sp.bulk_modulus_Pa() * kR2;
  const double k_n = kr1 * kr2 / (kr1 + kr2);  // Eqn 2.4.1.1, NormK 1
  const double expected = k_n * overlap - 2 * kPi * kGamma * harmonic_radius() * std::cos(theta());
  expect_rel(expected, force_on(sim.state(), 2).x(), 1e-9, "spring minus capillary at overlap 1 um");
  // Continuity of the attraction across s = 0 (Rabinovich limit), checked on the formula.
  expect_rel(2 * kPi * kGamma * harmonic_radius() * std::cos(theta()), capillary_force(1e-12), 1e-6, "F(0+)");
}

}  // namespace
}  // namespace soilunit
