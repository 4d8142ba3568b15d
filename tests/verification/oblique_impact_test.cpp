// Oblique impact of a sphere on a fixed sphere (report Sec. 2.4.5,
// Fig. 2.4.5.4-2.4.5.7; docs/physics.md §7): the report's 13 incidence angles, with
// rolling to sliding friction ratios mu_r/mu = 0.1, 0.5, 1.0, against the
// two-branch impact model of Walton (1993) (also Maw, Barber & Fawcett 1976).
//
// Closed forms (sphere of mass m, radius R, I = 2/5 m R^2, on a fixed sphere,
// so m_eff = m; n the contact normal, t the tangent of the incidence plane):
//   v_n  approach speed along -n, v_t tangential velocity of the centre,
//   u = v_t + (w x (-R n)).t  tangential velocity of the contact point
//   (u = v_t here: no initial spin). Impulses on the sphere J_n, J_t:
//   dv_n = J_n/m,  du = -J_t (1/m + R^2/I) = -(7/2) J_t/m.
//   Gross sliding, |J_t| = mu J_n = mu m (1 + e_N) v_n:
//      u' = u - (7/2) mu (1 + e_N) v_n          (centre: v_t' = v_t - mu (1 + e_N) v_n)
//   Sticking, tangential restitution e_T: u' = -e_T u.
//   In tangents psi1 = u/v_n (incidence) and psi2 = u'/v_n' (recoil, v_n' = e_N v_n):
//      stick: psi2 = -(e_T/e_N) psi1,   slide: psi2 = (psi1 - (7/2) mu (1 + e_N)) / e_N,
//   and the branches meet at tan(incidence) = psi1* = (7/2) mu (1 + e_N) / (1 + e_T).
//
// Why the reference case is undamped with ShearK = 2/7: then omega_T =
// sqrt(7/2 k_T/m) equals omega_N = sqrt(k_N/m), e_N = 1 and e_T = 1
// (Eqn 2.4.1.13), and both branches are exact for the incremental spring with
// Coulomb truncation, not just limits: while sticking F_T/F_N = psi1/3.5 is
// constant through the impact, so it sticks throughout iff psi1 < 3.5 mu;
// above that it slides from the first instant, and the slip condition
// k_T u(t) > mu dF_N/dt reduces to the same inequality for all t. With mu = 0.3
// the transition is at psi1* = 1.05 (46.4 deg): 2..45 deg stick, 50..80 slide.
//
// Geometry: the sphere starts touching (gap 0) at 1 mm/s. The contact lasts
// 1.25 ms, during which the sphere slides by at most 1.3e-6 m over the
// 0.05 m centre distance: the normal turns by 2.5e-5 rad, so measuring all
// components along the initial normal costs < 1e-4 of J_t/J_n.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "../test_helpers.hpp"
#include "contact/relations.hpp"

namespace soilunit {
namespace {

using test::expect_abs;
using test::expect_rel;
using test::position_of;
using test::Scene;
using test::spin_of;
using test::velocity_of;

constexpr double kRadius = 0.025;
constexpr double kSpeed = 1e-3;  // impact speed [m/s]
constexpr double kMu = 0.3;
constexpr std::array<double, 13> kAnglesDeg = {2, 4, 6, 8, 10, 20, 30, 40, 45, 50, 60, 70, 80};
// Small step as in restitution_test.cpp: omega dt = 0.0044 (the dashpot-free
// reference case is insensitive to it; the damped case is not).
constexpr double kFactor = 0.01;

struct Oblique {
  double angle_deg;
  double psi1, psi2;   ///< incidence and recoil tangents of the contact point
  double v_n, v_t;     ///< before (v_n > 0 approaching)
  double vn_after;     ///< after, > 0 separating
  double vt_after;     ///< centre tangential velocity after
  double j_n, j_t;     ///< impulse on the sphere along n and t [N s]
  double spin_after;   ///< about n x t... (the y axis), [rad/s]
  double e_n;          ///< vn_after / v_n
  double omega_dt;
};

Oblique impact(double angle_deg, double mu_rolling, double ndamp, double shear_k = 2.0 / 7.0) {
  Scene scene;
  PairCoefficients& c = scene.pair();
  c.ndamp = ndamp;
  c.mu_sliding = kMu;
  c.mu_rolling = mu_rolling;
  c.shear_k = shear_k;
  scene.model.time_step_factor = kFactor;
  scene.box(Vec3(-0.1, -0.1, -0.1), Vec3(0.1, 0.1, 0.2));
  const Vec3 n = Vec3::UnitZ(), t = Vec3::UnitX();
  const double a = angle_deg * kPi / 180.0;
  scene.add_sphere(1, Vec3::Zero(), kRadius, true);
  scene.add_sphere(2, 2 * kRadius * n, kRadius, false, kSpeed * (-std::cos(a) * n + std::sin(a) * t));
  Simulation sim(scene.model, scene.state);
  const double m = test::sphere_mass(Species{}.density_kg_m3, kRadius);
  const Vec3 v0 = velocity_of(sim.state(), 2);
  bool touched = false;
  for (long k = 0; k < 100'000; ++k) {  // 140x the contact
    sim.step();
    const double d = 2 * kRadius - (position_of(sim.state(), 2) - position_of(sim.state(), 1)).norm();
    if (d > 0) touched = true;
    if (touched && d <= 0) break;
  }
  EXPECT_TRUE(touched);
  const Vec3 v1 = velocity_of(sim.state(), 2), w1 = spin_of(sim.state(), 2);
  const Vec3 u1 = v1 + w1.cross(-kRadius * n);  // contact-point velocity of the sphere
  Oblique o;
  o.angle_deg = angle_deg;
  o.v_n = -v0.dot(n);
  o.v_t = v0.dot(t);
  o.psi1 = o.v_t / o.v_n;  // no initial spin: u = v_t
  o.vn_after = v1.dot(n);
  o.vt_after = v1.dot(t);
  o.psi2 = u1.dot(t) / o.vn_after;
  o.j_n = m * (v1 - v0).dot(n);
  o.j_t = m * (v1 - v0).dot(t);
  o.spin_after = w1.y();
  o.e_n = o.vn_after / o.v_n;
  o.omega_dt = std::sqrt(test::like_pair_stiffness(Species{}, kRadius) / m) * sim.dt_s();
  return o;
}

std::vector<Oblique> sweep(double mu_rolling, double ndamp) {
  std::vector<Oblique> out;
  for (double a : kAnglesDeg) out.push_back(impact(a, mu_rolling, ndamp));
  return out;
}

/// Least-squares line y = a + b x.
std::pair<double, double> fit_line(const std::vector<std::pair<double, double>>& p) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (auto [x, y] : p) sx += x, sy += y, sxx += x * x, sxy += x * y;
  const double n = double(p.size());
  const double b = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  return {(sy - b * sx) / n, b};
}

TEST(ObliqueImpact, WaltonBranchesWithoutRollingResistance) {
  test::use_one_thread();
  const double e_t = contact::tangential_restitution(2.0 / 7.0);  // = 1
  const double psi_star = 3.5 * kMu * (1 + 1.0) / (1 + e_t);       // 1.05 with e_N = 1
  std::vector<std::pair<double, double>> stick, slide;
  for (const Oblique& o : sweep(0.0, 0.0)) {
    const std::string at = " at " + std::to_string(int(o.angle_deg)) + " deg";
    // Normal motion is untouched by friction: e_N = 1 up to the geometric
    // 1e-4 and Verlet's O((omega dt)^2) kink error.
    expect_abs(1.0, o.e_n, 1e-3, "e_N" + at);
    // Integration and geometry errors of psi2: measured <= 3e-4 (1 + psi1).
    const double tol = 1e-3 * (1 + o.psi1);
    if (o.psi1 < psi_star) {
      expect_abs(-e_t / o.e_n * o.psi1, o.psi2, tol, "sticking branch psi2 = -(e_T/e_N) psi1" + at);
      EXPECT_LT(std::abs(o.j_t), kMu * o.j_n) << "a sticking impact must stay inside the cone" << at;
      // Sticking force ratio F_T/F_N = psi1/3.5 throughout, hence J_t/J_n too.
      expect_rel(o.psi1 / 3.5, std::abs(o.j_t) / o.j_n, 2e-3, "J_t/J_n while sticking" + at);
      stick.push_back({o.psi1, o.psi2});
    } else {
      expect_abs((o.psi1 - 3.5 * kMu * (1 + o.e_n)) / o.e_n, o.psi2, tol,
                 "sliding branch psi2 = (psi1 - 7/2 mu (1+e_N))/e_N" + at);
      // Coulomb throughout: |J_t| = mu |J_n| (measured 0.9996: the 4e-4 is the
      // projection on the initial normal, see the header).
      expect_rel(kMu * o.j_n, std::abs(o.j_t), 1e-3, "|J_t| = mu J_n" + at);
      // Centre velocity: v_t' = v_t - mu (1 + e_N) v_n.
      expect_abs(o.v_t - kMu * (1 + o.e_n) * o.v_n, o.vt_after, 1e-3 * o.v_t, "centre v_t'" + at);
      slide.push_back({o.psi1, o.psi2});
    }
  }
  // The report's angles straddle the transition: 9 sticking, 4 sliding.
  ASSERT_EQ(9u, stick.size());
  ASSERT_EQ(4u, slide.size());
  // Solution lines (Walton's term; the report's regression lines) and where
  // they meet: psi1* = (7/2) mu (1 + e_N) / (1 + e_T).
  const auto [a1, b1] = fit_line(stick);
  const auto [a2, b2] = fit_line(slide);
  expect_abs(-1.0, b1, 2e-3, "slope of the sticking line, -e_T/e_N");
  expect_abs(1.0, b2, 2e-3, "slope of the sliding line, 1/e_N");
  expect_rel(psi_star, (a2 - a1) / (b1 - b2), 0.01, "transition tan(incidence) where the lines meet");
  test::note("stick slope " + test::num(b1) + ", slide slope " + test::num(b2) + ", lines meet at psi1 = " +
             test::num((a2 - a1) / (b1 - b2)) + " (closed form " + test::num(psi_star) + ")");
}

TEST(ObliqueImpact, RollingResistanceKeepsSlidingBranchExact) {
  // With rolling resistance (torque on the sphere opposing its spin, elastic
  // up to mu_r F_N R_eff, R_eff = R/2 for equal spheres) the *forces* of a
  // gross-sliding impact are unchanged: the tangential force is mu F_N
  // whatever the spin, and rolling resistance only slows the spin, which keeps
  // the contact point faster and so the contact sliding (the net torque
  // R mu F_N - M stays positive as M <= mu_r F_N R/2 <= mu F_N R/2).
  // What must hold robustly, and is checked:
  //  * sliding angles: |J_t| = mu J_n and v_t' = v_t - mu (1+e_N) v_n exactly;
  //  * the spin history is the same for every sliding angle (it depends on
  //    F_N(t) alone), so w'/v_n is one constant and the sliding branch stays a
  //    straight line of slope 1/e_N, shifted up by
  //      0 < d psi2 = (5/2) int M dt / (m R v_n') <= (5/4) mu_r (1+e_N)/e_N
  //    (bound: |int M| <= mu_r R_eff J_n);
  //  * more rolling resistance, more shift (monotone in mu_r);
  //  * sticking angles stay inside the Coulomb cone and the contact point
  //    still reverses, but less: -1 < psi2/psi1 < 0, increasing with mu_r.
  // What does not hold: the sticking branch is no longer the line
  // psi2 = -psi1 nor any straight line (the rolling spring reaches its cap
  // late in the contact, when F_N falls, at a time that depends on psi1/mu_r).
  // This is the report's observation that the slope of the "orange" branch is
  // governed by mu_rolling (Figs 2.4.5.5-2.4.5.7).
  test::use_one_thread();
  const std::vector<Oblique> base = sweep(0.0, 0.0);
  std::vector<double> previous_shift(kAnglesDeg.size(), 0.0);
  std::vector<double> previous_ratio(kAnglesDeg.size(), -1.0);
  for (double ratio : {0.1, 0.5, 1.0}) {
    const double mu_r = ratio * kMu;
    const std::vector<Oblique> run = sweep(mu_r, 0.0);
    double spin_per_vn = 0;
    for (std::size_t k = 0; k < run.size(); ++k) {
      const Oblique& o = run[k];
      const std::string at = " at " + std::to_string(int(o.angle_deg)) + " deg, mu_r/mu " + std::to_string(ratio);
      expect_abs(1.0, o.e_n, 1e-3, "e_N" + at);
      if (o.angle_deg >= 50) {
        expect_rel(kMu * o.j_n, std::abs(o.j_t), 1e-3, "|J_t| = mu J_n" + at);
        expect_abs(o.v_t - kMu * (1 + o.e_n) * o.v_n, o.vt_after, 1e-3 * o.v_t, "centre v_t'" + at);
        const double w = o.spin_after / o.v_n;
        if (spin_per_vn == 0) spin_per_vn = w;
        expect_rel(spin_per_vn, w, 1e-3, "spin per approach speed, same on the whole sliding branch" + at);
        const double walton = (o.psi1 - 3.5 * kMu * (1 + o.e_n)) / o.e_n;
        const double shift = o.psi2 - walton;
        if (o.angle_deg == 80)
          test::note("mu_r/mu " + test::num(ratio) + ": sliding-branch shift " + test::num(shift) + " (bound " +
                     test::num(1.25 * mu_r * (1 + o.e_n) / o.e_n) + "), psi2/psi1 at 2 deg " +
                     test::num(run[0].psi2 / run[0].psi1));
        EXPECT_GT(shift, previous_shift[k] + 1e-3) << "more rolling resistance must shift the recoil more" << at;
        EXPECT_LE(shift, 1.25 * mu_r * (1 + o.e_n) / o.e_n + 1e-3) << "shift above the rolling-torque bound" << at;
        previous_shift[k] = shift;
      } else if (o.angle_deg <= 40) {
        EXPECT_LT(std::abs(o.j_t), kMu * o.j_n) << "sticking impact left the Coulomb cone" << at;
        const double r = o.psi2 / o.psi1;
        EXPECT_LT(r, 0.0) << "contact point must still reverse" << at;
        EXPECT_GT(r, -1.0) << "rolling resistance must reduce the reversal below e_T = 1" << at;
        EXPECT_GT(r, previous_ratio[k]) << "reversal must shrink as mu_r grows" << at;
        EXPECT_GT(r, base[k].psi2 / base[k].psi1);
        previous_ratio[k] = r;
      }
    }
  }
}

TEST(ObliqueImpact, DampedImpactNormalRestitutionAndCoulombBound) {
  // NDAMP = 0.3, mu = 0.3, no rolling resistance. Friction must not alter the
  // normal motion: e_N at every angle is the head-on clamped value. The
  // tangential impulse can never exceed the cone, |J_t| <= mu J_n. And gross
  // sliding is approached only asymptotically: the dashpot makes
  // F_N(0+) = c_N v_n while the tangential spring starts from zero, so every
  // impact sticks for a time t* = (2 mu NDAMP/omega) / (ShearK psi1 - mu) at
  // first (spring k_T u t against mu (c_N + k_N t) v_n), which leaves
  // J_t short of mu J_n by about
  //   1 - |J_t|/(mu J_n) = 2 mu NDAMP^2 / ((1 + e_N)(ShearK psi1 - mu))
  // (half the initial gap mu c_N v_n times t*, over mu m (1 + e_N) v_n): 2.8%
  // at 80 deg. This leading-order estimate neglects the change of u and of
  // the normal rate during t*; it is checked within [0.6, 1.25] of itself.
  test::use_one_thread();
  const double ndamp = 0.3, shear_k = 2.0 / 7.0;
  const double e_ref = contact::clamped_restitution_from_ndamp(ndamp);
  for (const Oblique& o : sweep(0.0, ndamp)) {
    const std::string at = " at " + std::to_string(int(o.angle_deg)) + " deg";
    expect_rel(e_ref, o.e_n, o.omega_dt, "e_N of the damped oblique impact" + at);
    EXPECT_LE(std::abs(o.j_t), kMu * o.j_n * (1 + 1e-3)) << "Coulomb cone" << at;
    if (o.angle_deg == 80) {
      const double deficit = 1 - std::abs(o.j_t) / (kMu * o.j_n);
      const double estimate = 2 * kMu * ndamp * ndamp / ((1 + o.e_n) * (shear_k * o.psi1 - kMu));
      test::note("damped 80 deg: e_N " + test::num(o.e_n) + " (closed form " + test::num(e_ref) + "), deficit " +
                 test::num(deficit) + " vs estimate " + test::num(estimate));
      EXPECT_GT(deficit, 0.6 * estimate) << at;
      EXPECT_LT(deficit, 1.25 * estimate) << at;
    }
  }
}

}  // namespace
}  // namespace soilunit
