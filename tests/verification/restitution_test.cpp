// Restitution and contact duration of the linear spring-dashpot (report
// Sec. 2.4.1, 2.4.4, 2.4.5; docs/physics.md §7 "Ball drop").
//
// Scene of the report (Fig. 2.4.5.1): two identical 50 mm spheres, the lower
// one fully restrained, the upper one released 1.1 m centre-to-centre above
// it under g = 9.81 m/s^2; NormK = 1, everything else zero, NDAMP = 0.0..0.9.
// Material: the library default (rho 2650, E 1.724e8, nu 0.17); every closed
// form below depends only on k_N and m_eff, which the test derives itself.
//
// Definitions used throughout:
//  * velocity restitution e = -v_after / v_before of the normal relative
//    velocity, measured at the last step before the overlap opens and the
//    first step after it closes again;
//  * the report's Eqn 2.4.5.1 defines e_N = h1/h0 (rebound height over drop
//    height). Heights go with the square of the velocity, so h1/h0 = e^2: the
//    report's "e_N" is the square of the velocity restitution that
//    Eqn 2.4.5.2 describes. BallDropFromRestMatchesReport checks h1/h0 = e^2
//    explicitly and compares e (not h1/h0) with the closed forms.
//  * the restrained sphere has infinite mass: m_eff = m (the engine takes
//    m_eff = 1 / (1/m_i + 1/m_j) with 1/m = 0 for a fixed sphere).
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>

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

constexpr double kRadius = 0.025;       // 50 mm diameter
constexpr double kGravity = 9.81;
constexpr double kReleaseHeight = 1.1;  // centre to centre
// Fall height from release to first touch: 1.1 m - 2 R.
constexpr double kFallHeight = kReleaseHeight - 2 * kRadius;

double impact_speed() { return std::sqrt(2.0 * kGravity * kFallHeight); }

struct Impact {
  double restitution = 0;  ///< -v_after / v_before (normal)
  double duration_s = 0;   ///< time with overlap > 0, crossings interpolated linearly
  double v_before = 0, v_after = 0;
  double dt_s = 0;
  double omega_dt = 0;     ///< sqrt(k_N / m_eff) dt
};

double pair_stiffness() { return test::like_pair_stiffness(Species{}, kRadius); }
double sphere_mass() { return test::sphere_mass(Species{}.density_kg_m3, kRadius); }

/// Steps `sim` until the overlap of sphere 2 on sphere 1 (fixed, at the
/// origin, contact along z) has opened and closed again.
Impact measure_impact(Simulation& sim) {
  Impact out;
  out.dt_s = sim.dt_s();
  out.omega_dt = std::sqrt(pair_stiffness() / sphere_mass()) * out.dt_s;
  auto overlap = [&] { return 2 * kRadius - (position_of(sim.state(), 2) - position_of(sim.state(), 1)).norm(); };
  double prev_overlap = overlap(), prev_v = velocity_of(sim.state(), 2).z();
  double t_in = -1.0;
  for (long n = 0; n < 100'000; ++n) {  // 30x the longest contact here
    sim.step();
    const double d = overlap(), v = velocity_of(sim.state(), 2).z();
    const double t_end = sim.state().time_s, t_start = t_end - out.dt_s;
    if (t_in < 0 && d > 0) {
      t_in = t_start + out.dt_s * (-prev_overlap) / (d - prev_overlap);
      out.v_before = prev_v;
    } else if (t_in >= 0 && d <= 0) {
      out.duration_s = t_start + out.dt_s * prev_overlap / (prev_overlap - d) - t_in;
      out.v_after = v;
      out.restitution = -out.v_after / out.v_before;
      return out;
    }
    prev_overlap = d, prev_v = v;
  }
  ADD_FAILURE() << "the spheres did not separate within 1e5 steps";
  return out;
}

/// The report's pair, upper sphere started exactly touching with the speed it
/// would have after the 1.05 m fall, sqrt(2 g h). Gravity is off: the closed
/// forms (Eqns 2.4.4.4, 2.4.5.2 and the clamped form) describe the free
/// damped oscillator, and gravity adds m g to the contact force for the
/// ~1.3 ms of contact, a perturbation of relative size g / (omega e v) that
/// reaches 57% of e at NDAMP 0.9 without the clamp (e = 0.0015 there). The
/// gravity case is BallDropFromRestMatchesReport.
Impact head_on(double ndamp, bool clamp, double time_step_factor) {
  Scene scene;
  scene.pair().ndamp = ndamp;
  scene.model.law.clamp_normal_force = clamp;
  scene.model.time_step_factor = time_step_factor;
  scene.box(Vec3(-0.1, -0.1, -0.1), Vec3(0.1, 0.1, 1.3));
  scene.add_sphere(1, Vec3::Zero(), kRadius, true);
  scene.add_sphere(2, Vec3(0, 0, 2 * kRadius), kRadius, false, Vec3(0, 0, -impact_speed()));
  Simulation sim(scene.model, scene.state);
  return measure_impact(sim);
}

// Time-step factor of the head-on runs: omega dt = 0.0044 (1,400 steps per
// undamped contact). The scheme is explicit and the dashpot force jumps to
// c_N v at entry (and, unclamped, from -c_N e v to 0 at exit), which the step
// resolves to O(omega dt); at the default f = 0.5 the errors are percent-size
// and the unclamped NDAMP 0.9 contact is even discretely overdamped (the
// leapfrog map's eigenvalues turn real for omega dt = 0.22), so its sphere
// never leaves. The tests below therefore use a small step and state every
// tolerance in units of omega dt.
constexpr double kFineFactor = 0.01;

TEST(Restitution, UnclampedMatchesEqn2452) {
  test::use_one_thread();
  for (int k = 0; k <= 9; ++k) {
    const double ndamp = 0.1 * k;
    const Impact im = head_on(ndamp, /*clamp=*/false, kFineFactor);
    const std::string at = " at NDAMP " + std::to_string(ndamp);
    if (k == 0) {
      // Undamped: e = 1 up to the per-collision energy error of velocity
      // Verlet at the contact kink, O((omega dt)^2) (measured ~1e-6).
      expect_abs(1.0, im.restitution, im.omega_dt * im.omega_dt, "e" + at);
      continue;
    }
    // e = exp(-pi NDAMP / sqrt(1 - NDAMP^2)) is exponentially sensitive to the
    // damping ratio (d ln e / d NDAMP = -pi / (1 - NDAMP^2)^(3/2) = -38 at 0.9),
    // so the band is stated on NDAMP: the O(omega dt) resolution of the dashpot
    // jumps moves the effective damping ratio by at most ~NDAMP^2 omega dt.
    // Measured: |delta NDAMP| <= 0.0018 (at 0.9), band omega dt = 0.0044.
    const double e_ref = contact::restitution_from_ndamp(ndamp);
    test::note("unclamped" + at + ": e " + test::num(im.restitution) + " vs " + test::num(e_ref));
    EXPECT_GT(im.restitution, 0.0) << at;
    if (im.restitution <= 0.0 || im.restitution >= 1.0) continue;
    expect_abs(ndamp, contact::ndamp_from_restitution(im.restitution), im.omega_dt,
               "NDAMP recovered from the measured e = " + std::to_string(im.restitution) + " (Eqn 2.4.5.2 gives e = " +
                   std::to_string(e_ref) + ")" + at);
    // Same statement as a band on e itself, for the record.
    const double e_hi = contact::restitution_from_ndamp(std::max(0.0, ndamp - im.omega_dt));
    const double e_lo = contact::restitution_from_ndamp(ndamp + im.omega_dt);
    EXPECT_GE(im.restitution, e_lo) << at;
    EXPECT_LE(im.restitution, e_hi) << at;
  }
}

TEST(Restitution, ClampedMatchesClosedForm) {
  test::use_one_thread();
  for (int k = 0; k <= 9; ++k) {
    const double ndamp = 0.1 * k;
    const Impact im = head_on(ndamp, /*clamp=*/true, kFineFactor);
    const std::string at = " at NDAMP " + std::to_string(ndamp);
    const double e_ref = contact::clamped_restitution_from_ndamp(ndamp);
    test::note("clamped" + at + ": e " + test::num(im.restitution) + " vs " + test::num(e_ref));
    // With the clamp the force vanishes continuously at separation; the only
    // O(omega dt) error left is the entry jump of the dashpot. Measured
    // relative error: 0.15 f = 0.33 omega dt for all NDAMP; band: omega dt.
    expect_rel(e_ref, im.restitution, im.omega_dt, "clamped e" + at);
    if (k >= 2) {
      // The band is narrow enough to tell the clamped law from the unclamped
      // one (Eqn 2.4.5.2): a missing clamp would fail here.
      const double e_unclamped = contact::restitution_from_ndamp(ndamp);
      EXPECT_GT(std::abs(e_ref - e_unclamped), 3 * im.omega_dt * e_ref) << at;
    }
  }
}

/// Contact duration of the *clamped* law, derived here independently: the
/// overlap follows the free damped oscillation
///   delta(t) = v/omega_d e^{-z w t} sin(omega_d t)
/// until the force k delta + c delta' reaches zero at t* (found by bisection),
/// after which the spheres coast apart at -delta'(t*): T = t* + delta(t*)/(-delta'(t*)).
double clamped_duration(double k_n, double m_eff, double ndamp) {
  const double w = std::sqrt(k_n / m_eff), wd = w * std::sqrt(1 - ndamp * ndamp), v = 1.0;
  auto delta = [&](double t) { return v / wd * std::exp(-ndamp * w * t) * std::sin(wd * t); };
  auto rate = [&](double t) {
    return v * std::exp(-ndamp * w * t) * (std::cos(wd * t) - ndamp * w / wd * std::sin(wd * t));
  };
  auto force = [&](double t) { return delta(t) + 2 * ndamp / w * rate(t); };
  if (ndamp == 0) return kPi / w;
  double lo = 1e-12 / w, hi = kPi / wd;  // force(lo) > 0 > force(hi)
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (force(mid) > 0 ? lo : hi) = mid;
  }
  return lo + delta(lo) / (-rate(lo));
}

TEST(Restitution, ContactDurationMatchesEqn2444) {
  test::use_one_thread();
  const double k_n = pair_stiffness(), m_eff = sphere_mass();
  for (double ndamp : {0.0, 0.2, 0.4, 0.6, 0.8, 0.9}) {
    const std::string at = " at NDAMP " + std::to_string(ndamp);
    // Unclamped: the overlap returns to zero at pi / omega_d exactly (Eqn 2.4.4.4).
    const Impact im = head_on(ndamp, false, kFineFactor);
    // Two O(omega dt) effects of the explicit step: the dashpot force jumps to
    // c_N v at entry and is resolved within a step (a timing error ~ z omega dt
    // relative), and the effective damping ratio shifts by |dz| <~ z^2 omega dt
    // (see above), which moves T = pi/(omega sqrt(1-z^2)) by z^3/(1-z^2) omega dt.
    // The interpolated crossings add ~(omega dt)^2. Band: the sum; measured
    // errors are 0.1-0.4 of it (e.g. 8e-4 at NDAMP 0.4 against 2.1e-3, 6.7e-3
    // at 0.9 against 2.1e-2, 8e-7 at 0 against 2e-5).
    const double tol = im.omega_dt * (im.omega_dt + ndamp + std::pow(ndamp, 3) / (1 - ndamp * ndamp));
    expect_rel(contact::contact_duration_s(k_n, m_eff, ndamp), im.duration_s, tol, "unclamped duration" + at);
    test::note("duration" + at + ": unclamped " + test::num(im.duration_s) + " vs " +
               test::num(contact::contact_duration_s(k_n, m_eff, ndamp)));
    // Clamped (the default law): shorter, as the spheres part when the force
    // reaches zero instead of being pulled back by the dashpot.
    const Impact ic = head_on(ndamp, true, kFineFactor);
    expect_rel(clamped_duration(k_n, m_eff, ndamp), ic.duration_s, tol, "clamped duration" + at);
  }
  // The report's check: ten steps per undamped contact of like free spheres at
  // f = 0.5 means T = 5 dt_c; with a fixed partner m_eff = m and T = 5 sqrt(2) dt_c.
  const double dt_c = contact::cundall_critical_step_s(Species{}.density_kg_m3, kRadius, Species{}.bulk_modulus_Pa(), 1);
  expect_rel(5 * std::sqrt(2.0) * dt_c, contact::contact_duration_s(k_n, m_eff, 0), 1e-12, "T = 5 sqrt2 dt_c");
}

TEST(Restitution, BallDropFromRestMatchesReport) {
  // The report's scene as it stands: released at rest 1.1 m centre-to-centre
  // above the fixed sphere, g = 9.81, default (clamped) law. To keep the step
  // fine in the contact without paying for it during the 0.46 s fall, the run
  // is split in three simulations that hand the state on: free fall at the
  // default f = 0.5 (velocity Verlet integrates constant gravity exactly, so
  // the hand-over state is the exact fall state), the contact at f = 0.01, the
  // rebound flight at f = 0.5 again up to the apex.
  test::use_one_thread();
  for (int k = 0; k <= 9; ++k) {
    const double ndamp = 0.1 * k;
    const std::string at = " at NDAMP " + std::to_string(ndamp);
    Scene scene;
    scene.pair().ndamp = ndamp;
    scene.model.gravity_m_s2 = Vec3(0, 0, -kGravity);
    scene.box(Vec3(-0.1, -0.1, -0.1), Vec3(0.1, 0.1, 1.3));
    scene.add_sphere(1, Vec3::Zero(), kRadius, true);
    scene.add_sphere(2, Vec3(0, 0, kReleaseHeight), kRadius);

    // 1. Fall until the next coarse step could touch.
    Simulation fall(scene.model, scene.state);
    auto gap = [](const Simulation& s) { return position_of(s.state(), 2).z() - 2 * kRadius; };
    while (gap(fall) > 2 * std::abs(velocity_of(fall.state(), 2).z()) * fall.dt_s() + kGravity * fall.dt_s() * fall.dt_s())
      fall.step();
    ASSERT_GT(gap(fall), 0.0) << at;
    // 2. The contact at the fine step.
    SimModel fine_model = scene.model;
    fine_model.time_step_factor = kFineFactor;
    Simulation contact_sim(fine_model, fall.state());
    const Impact im = measure_impact(contact_sim);
    if (im.restitution <= 0) continue;  // no separation: already reported
    // 3. The rebound flight: apex of the upper sphere (a 1.1 m flight takes 0.5 s).
    Simulation flight(scene.model, contact_sim.state());
    double apex = position_of(flight.state(), 2).z();
    while (velocity_of(flight.state(), 2).z() > 0 && flight.state().time_s < 5.0) {
      flight.step();
      apex = std::max(apex, position_of(flight.state(), 2).z());
    }

    // Approach speed: the exact free fall sqrt(2 g h0) (the last pre-contact
    // step is less than v dt = 8e-6 m above touch: relative 4e-6).
    expect_rel(impact_speed(), -im.v_before, 1e-5, "approach speed" + at);
    // Velocity restitution against the clamped closed form. Tolerance: the
    // scheme's omega dt (as in ClampedMatchesClosedForm) plus gravity during
    // the contact, whose impulse m g T relative to the rebound momentum m e v
    // is at most g T / (e v), with T <= pi/omega_d (Eqn 2.4.4.4; 0.3% at
    // NDAMP 0, 4% at 0.9).
    const double e_ref = contact::clamped_restitution_from_ndamp(ndamp);
    const double t_max = contact::contact_duration_s(pair_stiffness(), sphere_mass(), ndamp);
    const double tol = im.omega_dt + kGravity * t_max / (e_ref * impact_speed());
    test::note("ball drop" + at + ": e " + test::num(im.restitution) + " vs " + test::num(e_ref) + ", h1/h0 " +
               test::num((apex - 2 * kRadius) / kFallHeight));
    expect_rel(e_ref, im.restitution, tol, "ball-drop velocity restitution" + at);
    // The report's e_N = h1/h0 (Eqn 2.4.5.1) is the square of the velocity
    // restitution: flight under constant gravity is integrated exactly, the apex
    // is sampled to g dt^2/8 ~ 1e-8 m of h1 >= 0.025 m.
    const double h1 = apex - 2 * kRadius;
    expect_rel(im.restitution * im.restitution, h1 / kFallHeight, 1e-4, "h1/h0 = e^2" + at);
    if (k >= 3) {
      // ...which is a different number from e: plotting h1/h0 against
      // Eqn 2.4.5.2 compares e^2 with e.
      EXPECT_LT(h1 / kFallHeight, 0.5 * im.restitution) << at;
    }
  }
}

// ---------------------------------------------------------------------------
// Tangential restitution, Eqn 2.4.1.13.

TEST(Restitution, TangentialRestitutionOfStickingImpactMatchesEqn24113) {
  // Two equal *free* spheres (the m_eff = m/2, I_eff convention behind
  // Eqn 2.4.1.13; a sphere on a fixed one gives the same ratio
  // omega_T/omega_N = sqrt(7/2 ShearK), see oblique_impact_test.cpp), mu = 1000
  // so the contact sticks, NDAMP = TDAMP = 0. The spheres approach along z at
  // 0.02 m/s and spin equally about y so that the contact-point tangential
  // velocity is u0 = 0.01 m/s with no tangential velocity of the centres: the
  // normal then turns by less than 1e-3 rad during the contact, and the overlap
  // (6e-6 m) changes the lever arms R - delta/2 by 1e-4 relative.
  //   u = (v_2 - v_1) - R (w_1 + w_2) x n,   e_T = -u_after . u0 / |u0|^2.
  // Coulomb can only act in the last instants, when F_N < |F_T| / 1000.
  test::use_one_thread();
  const double vn = 0.02, u0 = 0.01;
  for (double shear_k : {0.1, 2.0 / 7.0, 0.5, 0.9}) {
    Scene scene;
    scene.pair().shear_k = shear_k;
    scene.pair().mu_sliding = 1000.0;
    scene.model.time_step_factor = 0.002;
    scene.box(Vec3(-0.1, -0.1, -0.1), Vec3(0.1, 0.1, 0.2));
    // u_x = -R (w_1 + w_2)_y (n = +z) -> w_y = -u0 / (2R) on both.
    const Vec3 spin(0, -u0 / (2 * kRadius), 0);
    scene.add_sphere(1, Vec3::Zero(), kRadius, false, Vec3(0, 0, 0.5 * vn), spin);
    scene.add_sphere(2, Vec3(0, 0, 2 * kRadius), kRadius, false, Vec3(0, 0, -0.5 * vn), spin);
    Simulation sim(scene.model, scene.state);
    auto contact_point_velocity = [&] {
      const SimState& s = sim.state();
      const Vec3 n = (position_of(s, 2) - position_of(s, 1)).normalized();
      const Vec3 u = (velocity_of(s, 2) - velocity_of(s, 1)) - kRadius * (spin_of(s, 1) + spin_of(s, 2)).cross(n);
      return Vec3(u - u.dot(n) * n);
    };
    const Vec3 before = contact_point_velocity();
    ASSERT_NEAR(u0, before.norm(), 1e-12);
    bool touched = false;
    for (long n = 0; n < 100'000; ++n) {
      sim.step();
      const double d = 2 * kRadius - (position_of(sim.state(), 2) - position_of(sim.state(), 1)).norm();
      if (d > 0) touched = true;
      if (touched && d <= 0) break;
    }
    ASSERT_TRUE(touched);
    const Vec3 after = contact_point_velocity();
    const double e_t = -after.dot(before) / before.squaredNorm();
    // The contact ends within one step of pi/omega_N, i.e. the tangential
    // oscillation phase is known to omega_T dt = sqrt(7/2 ShearK) omega_N dt
    // (<= 2.2e-3 here); band: twice that.
    const double omega_n = std::sqrt(pair_stiffness() / (0.5 * sphere_mass()));
    const double tol = 2 * std::sqrt(3.5 * shear_k) * omega_n * sim.dt_s();
    test::note("e_T at ShearK " + test::num(shear_k) + ": " + test::num(e_t) + " vs " +
               test::num(contact::tangential_restitution(shear_k)) + " (band " + test::num(tol) + ")");
    expect_abs(contact::tangential_restitution(shear_k), e_t, tol,
               "e_T at ShearK " + std::to_string(shear_k));
    // And the contact point stays on its line (no sideways slip).
    EXPECT_LT(std::abs(after.normalized().cross(before.normalized()).norm()), 1e-3);
  }
}

}  // namespace
}  // namespace soilunit
