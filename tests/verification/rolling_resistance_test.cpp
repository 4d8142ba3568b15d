// Rolling resistance of a sphere on a plane wall (report Sec. 2.1.7,
// Eqns 2.1.7.3-2.1.7.5; docs/physics.md §2 "Rolling resistance").
//
// Model under test: the rolling torque opposes the relative spin, is elastic
// with stiffness k_T R_eff^2 and capped at M_R = mu_r F_N R_eff. A wall is flat
// (engine/core/walls.hpp): R_eff = R R_wall/(R + R_wall) -> R, so the cap is
// M_R = mu_r F_N R.
//
// Closed forms for a solid sphere (m, R, I = 2/5 m R^2) rolling without slip
// on a horizontal plane under a constant resisting torque M (friction f at the
// contact, a = R alpha):
//   m a = f,  I alpha = -R f - M  ->  a = -M / (m R (1 + 2/5)) = -5 M / (7 m R).
// With M = mu_r m g R: a = -(5/7) mu_r g, and from v0 the sphere stops after
//   d = v0^2 / (2|a|) = 7 v0^2 / (10 mu_r g)
// (energy check: 7/10 m v0^2 = M d / R). On an incline alpha (gravity tilted,
// the plane's normal is +z), static equilibrium needs f = m g sin(alpha) and
// R f <= M_R = mu_r m g cos(alpha) R, so the sphere stays put iff
//   tan(alpha) < mu_r R_eff / R = mu_r
// (and tan(alpha) < mu for no sliding); above, it rolls with
//   a = (5/7) g cos(alpha) (tan(alpha) - mu_r).
//
// Elastic phase: the rolling spring reaches its cap after a rotation
// mu_r F_N / (k_T R_eff) = 1.8e-5 rad here, i.e. 4e-8 m of rolling, and the
// tangential spring carries f with a stretch f / k_T ~ 1e-8 m; both are far
// below the tolerances used (they bound how far the stopping point and the
// "stays put" position can be off). Start-up transient: the springs start
// unloaded, so for the first few 1/omega_T (omega_T = sqrt(7/2 k_T/m) =
// 1.25e4 rad/s) the contact point slips and, on an incline, the centre
// accelerates at up to g sin(alpha) instead of a; this leaves a velocity
// offset of ~1e-4 m/s (measured 9.6e-5 at 2x the threshold) that the incline
// test removes by measuring the acceleration after the transient has decayed.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "../test_helpers.hpp"

namespace soilunit {
namespace {

using test::expect_rel;
using test::position_of;
using test::Scene;
using test::spin_of;
using test::velocity_of;

constexpr double kRadius = 5e-3;
constexpr double kGravity = 9.81;
constexpr double kMu = 0.5;
constexpr double kMuRolling = 0.1;

double mass() { return test::sphere_mass(Species{}.density_kg_m3, kRadius); }

/// Sphere on the plane z = 0 (normal +z) under gravity g (a vector), placed at
/// the static normal overlap m g_n / k_N so that it starts without bouncing.
Scene sphere_on_plane(const Vec3& gravity, const Vec3& velocity, const Vec3& spin) {
  Scene scene;
  PairCoefficients& c = scene.pair();
  c.mu_sliding = kMu;
  c.mu_rolling = kMuRolling;
  c.ndamp = 0.5;  // damps the normal oscillation
  c.tdamp = 0.3;  // damps the tangential spring; no dissipation while rolling without slip
  scene.model.gravity_m_s2 = gravity;
  WallSpec floor;
  floor.name = "floor";
  floor.point_m = Vec3::Zero();
  floor.direction = Vec3::UnitZ();
  scene.model.walls.push_back(floor);
  scene.box(Vec3(-0.05, -0.05, -0.01), Vec3(0.25, 0.05, 0.05));
  // k_N of the wall contact = k_N of two like spheres (image sphere): K R / 2.
  const double k_n = test::like_pair_stiffness(Species{}, kRadius);
  const double overlap = mass() * -gravity.z() / k_n;
  scene.add_sphere(1, Vec3(0, 0, kRadius - overlap), kRadius, false, velocity, spin);
  return scene;
}

TEST(RollingResistance, RollingSphereStopsWithinAnalyticalDistance) {
  test::use_one_thread();
  for (double v0 : {0.05, 0.1, 0.2}) {
    const std::string at = " at v0 = " + test::num(v0) + " m/s";
    // Pure rolling: contact-point velocity v + w x (-R z) = (v0 - R w_y) x = 0.
    Scene scene = sphere_on_plane(Vec3(0, 0, -kGravity), Vec3(v0, 0, 0), Vec3(0, v0 / kRadius, 0));
    Simulation sim(scene.model, scene.state);
    const double x0 = position_of(sim.state(), 1).x();
    const double distance = 7 * v0 * v0 / (10 * kMuRolling * kGravity);
    const double t_stop = 2 * distance / v0;
    double x_stop = 0;
    bool stopped = false;
    double max_slip = 0;
    while (sim.state().time_s < 2 * t_stop) {
      sim.step();
      const Vec3 v = velocity_of(sim.state(), 1), w = spin_of(sim.state(), 1);
      if (!stopped) max_slip = std::max(max_slip, std::abs(v.x() - kRadius * w.y()) / v0);
      if (!stopped && v.x() <= 0) {
        stopped = true;
        x_stop = position_of(sim.state(), 1).x();
        // Stopping time of a constant deceleration (5/7) mu_r g.
        expect_rel(t_stop, sim.state().time_s, 1e-3, "stopping time" + at);
      }
    }
    ASSERT_TRUE(stopped) << at;
    test::note("stopping distance" + at + ": " + test::num(x_stop - x0) + " m, closed form " + test::num(distance));
    // Tolerance 1e-3: the elastic phases above shift the stop by ~1e-7 m of
    // 4e-3..6e-2 m, the stop is resolved to v dt ~ 0 (v -> 0 there), and the
    // lever arm R - delta differs from R by 2e-5. A wall with R_eff = R/2
    // (an image sphere) would double the distance.
    expect_rel(distance, x_stop - x0, 1e-3, "stopping distance 7 v0^2/(10 mu_r g)" + at);
    // It rolled (no gross slip) all the way: friction needed 2/7 mu_r m g << mu m g.
    // The only slip is the start-up response of the tangential spring to the
    // rolling torque switched on at t = 0: the contact point accelerates at
    // R M_R / I = (5/2) mu_r g for ~1/omega_T; band twice that (3.9e-4 m/s).
    const double omega_t = std::sqrt(test::like_pair_stiffness(Species{}, kRadius) / mass());  // = sqrt(7/2 k_T/m)
    EXPECT_LT(max_slip * v0, 2 * 2.5 * kMuRolling * kGravity / omega_t) << at;
    // And it stays stopped: one more t_stop later it has moved < 1e-6 m.
    EXPECT_NEAR(x_stop, position_of(sim.state(), 1).x(), 1e-6) << at;
  }
}

struct InclineRun {
  double displacement_m;      ///< along the slope, from release to the end
  double v1, v2;              ///< speed at t1 and t2
  double x1, x2;              ///< position at t1 and t2
  double t1, t2;
};

/// Releases a sphere at rest on an incline of tan(alpha) = tan_alpha and
/// records it at t1 (after the start-up transient) and t2.
InclineRun incline(double tan_alpha, double t1, double t2) {
  const double alpha = std::atan(tan_alpha);
  Scene scene = sphere_on_plane(kGravity * Vec3(std::sin(alpha), 0, -std::cos(alpha)), Vec3::Zero(), Vec3::Zero());
  Simulation sim(scene.model, scene.state);
  const double x0 = position_of(sim.state(), 1).x();
  InclineRun out{};
  while (sim.state().time_s < t1) sim.step();
  out.t1 = sim.state().time_s, out.x1 = position_of(sim.state(), 1).x(), out.v1 = velocity_of(sim.state(), 1).x();
  while (sim.state().time_s < t2) sim.step();
  out.t2 = sim.state().time_s, out.x2 = position_of(sim.state(), 1).x(), out.v2 = velocity_of(sim.state(), 1).x();
  out.displacement_m = out.x2 - x0;
  const Vec3 w = spin_of(sim.state(), 1);
  EXPECT_LT(std::abs(out.v2 - kRadius * w.y()), 1e-3 * std::max(std::abs(out.v2), 1e-6)) << "must roll, not slide";
  return out;
}

TEST(RollingResistance, InclineHoldsBelowThresholdAndRollsAbove) {
  test::use_one_thread();
  const double tan_threshold = kMuRolling;  // mu_r R_eff / R with R_eff = R (5.71 deg)
  // Below: 0.8 of the threshold. The springs load from zero at release, so the
  // rolling torque overshoots its static value 0.8 M_R dynamically and creeps
  // plastically once, by ~ the elastic rotation: 1e-7 m (measured 1.2e-7 m).
  // Band: 1e-6 m, over 1,000 times less than the 1.2x case below travels.
  {
    const InclineRun r = incline(0.8 * tan_threshold, 0.05, 0.3);
    test::note("displacement below threshold: " + test::num(r.displacement_m) + " m");
    EXPECT_LT(std::abs(r.displacement_m), 1e-6) << "sphere on a sub-threshold incline must stay put";
    EXPECT_LT(std::abs(r.x2 - r.x1), 1e-7) << "and must not creep";
    EXPECT_LT(std::abs(r.v2), 1e-5);
  }
  // Above: 1.2x and 2x. Uniform acceleration a = (5/7) g cos(alpha)(tan(alpha) - mu_r),
  // measured between t1 = 0.05 s (the start-up transient has decayed by a
  // factor e^-180 under TDAMP 0.3) and t2 = 0.3 s, so that the transient's
  // velocity offset cancels. What is left: the lever arm R - delta/2 (1e-5
  // relative) and rounding; band 1e-3 (at 1.2x the net driving torque is 1/6
  // of the gravity torque, so errors in the torques count six-fold).
  for (double factor : {1.2, 2.0}) {
    const double tan_alpha = factor * tan_threshold;
    const double a = 5.0 / 7.0 * kGravity * std::cos(std::atan(tan_alpha)) * (tan_alpha - tan_threshold);
    const InclineRun r = incline(tan_alpha, 0.05, 0.3);
    const std::string at = " at " + test::num(factor) + "x the threshold";
    const double dt = r.t2 - r.t1;
    test::note("acceleration" + at + ": " + test::num((r.v2 - r.v1) / dt) + " m/s^2, closed form " + test::num(a) +
               "; displacement from release " + test::num(r.displacement_m) + " m vs a t^2/2 = " +
               test::num(0.5 * a * r.t2 * r.t2));
    expect_rel(a, (r.v2 - r.v1) / dt, 1e-3, "rolling acceleration on the incline" + at);
    expect_rel(r.v1 * dt + 0.5 * a * dt * dt, r.x2 - r.x1, 1e-3, "rolling displacement on the incline" + at);
    // From release: the same within the start-up offset (~1e-4 m/s * t2, i.e.
    // 1% at 1.2x, 0.2% at 2x); band 3%.
    expect_rel(0.5 * a * r.t2 * r.t2, r.displacement_m, 0.03, "displacement from release" + at);
  }
}

}  // namespace
}  // namespace soilunit
