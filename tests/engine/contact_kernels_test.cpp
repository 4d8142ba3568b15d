// Unit tests of the stateless contact arithmetic (engine/contact/kernels.hpp)
// and of the closed-form parameter relations (engine/contact/relations.hpp).
//
// References are either the report's check numbers (docs/physics.md: R = 2.5 mm,
// E = 1.724e8 Pa, nu = 0.17, rho = 2650 kg/m^3 -> k_N = 1.09e5 N/m,
// dt_c = 1.77e-5 s), hand-worked values, or an independent RK4 integration of
// the equations of motion written out below (not calling the engine).
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <stdexcept>

#include "../test_helpers.hpp"
#include "contact/kernels.hpp"
#include "contact/relations.hpp"
#include "core/materials.hpp"

namespace soilunit {
namespace {

using test::expect_abs;
using test::expect_rel;

constexpr double kR = 2.5e-3;       // report check sphere radius [m]
constexpr double kE = 1.724e8;      // [Pa]
constexpr double kNu = 0.17;
constexpr double kRho = 2650.0;     // [kg/m^3]

double bulk_modulus() { return kE / (3.0 * (1.0 - 2.0 * kNu)); }

// ---------------------------------------------------------------------------
// Report check numbers (Eqns 2.4.1.1, 2.4.1.3, 2.4.1.4)

TEST(ContactKernels, ReportCheckNumbersNormalStiffnessAndCriticalStep) {
  const double k_bulk = bulk_modulus();
  const double kr = k_bulk * kR;
  const double k_n = contact::linear_normal_stiffness(1.0, 0.0, kr, kr);
  // The report quotes three significant figures: 1.09e5 +- 0.005e5, i.e. 0.46%.
  expect_rel(1.09e5, k_n, 0.005, "k_N of two R = 2.5 mm spheres");
  // Exactly K R / 2 for like spheres (to rounding).
  expect_rel(0.5 * k_bulk * kR, k_n, 1e-14, "k_N = K R / 2");
  const double dt_c = contact::cundall_critical_step_s(kRho, kR, k_bulk, 1.0);
  // 1.77e-5 +- 0.005e-5: 0.28%.
  expect_rel(1.77e-5, dt_c, 0.003, "Cundall critical step");
  // Hand-evaluated Eqn 2.4.1.4.
  expect_rel(0.2 * kPi * std::sqrt(4.0 / 3.0 * kRho * kPi * kR * kR / k_bulk), dt_c, 1e-14, "Eqn 2.4.1.4");
}

TEST(ContactKernels, NormKScalesStiffnessAndNegativeNormKIsAbsolute) {
  const double kr_i = 2.0e5, kr_j = 5.0e5;
  expect_rel(0.3 * kr_i * kr_j / (kr_i + kr_j), contact::linear_normal_stiffness(0.3, 0.0, kr_i, kr_j), 1e-14,
             "NormK = 0.3, unlike spheres");
  // NormK < 0: the pair table stores factor 0 and |NormK| as the absolute k_N.
  EXPECT_DOUBLE_EQ(4.2e4, contact::linear_normal_stiffness(0.0, 4.2e4, kr_i, kr_j));
  // Critical step for NormK < 0 uses the equivalent K NormK = |NormK| 2 / R, i.e.
  // the same step as a species whose K R / 2 equals |NormK|.
  const double k_abs = 4.2e4;
  expect_rel(contact::cundall_critical_step_s(kRho, kR, 2.0 * k_abs / kR, 1.0),
             contact::cundall_critical_step_s(kRho, kR, 123.0, -k_abs), 1e-14, "dt_c with NormK < 0");
}

TEST(ContactKernels, CriticalStepIsOneFifthOfLikeSphereContactDuration) {
  // For like free spheres m_eff = m/2 = 2/3 rho pi R^3 and k_N = K R / 2, so
  // pi sqrt(m_eff/k_N) = pi sqrt(4/3 rho pi R^2 / K) = dt_c / 0.2 (Eqns 2.4.1.4, 2.4.1.11).
  const double k_bulk = bulk_modulus();
  const double m_eff = 0.5 * test::sphere_mass(kRho, kR);
  const double k_n = 0.5 * k_bulk * kR;
  expect_rel(5.0 * contact::cundall_critical_step_s(kRho, kR, k_bulk, 1.0), contact::contact_duration_s(k_n, m_eff, 0.0),
             1e-13, "T_contact = 5 dt_c");
}

// ---------------------------------------------------------------------------
// Normal force and dashpot

TEST(ContactKernels, DashpotIsFractionOfCritical) {
  const double m = 0.0173, k = 1.09e5;
  // c = NDAMP * 2 sqrt(m k) (Eqn 2.4.1.14); the kernel takes 2 NDAMP.
  expect_rel(0.7 * 2.0 * std::sqrt(m * k), contact::dashpot(2.0 * 0.7, m, k), 1e-14, "c_N at NDAMP 0.7");
  EXPECT_EQ(0.0, contact::dashpot(0.0, m, k));
}

TEST(ContactKernels, NormalForceClampsOnlyWhenAsked) {
  const double k = 1e5, c = 30.0;
  // Loading: spring + dashpot.
  expect_rel(k * 1e-5 + c * 0.2, contact::normal_force(k, c, 1e-5, 0.2, true), 1e-14, "loading");
  // Unloading fast: k delta + c delta_dot = 1 - 6 < 0.
  EXPECT_EQ(0.0, contact::normal_force(k, c, 1e-5, -0.2, true)) << "clamped force must never attract";
  expect_rel(k * 1e-5 - c * 0.2, contact::normal_force(k, c, 1e-5, -0.2, false), 1e-14, "unclamped");
}

// ---------------------------------------------------------------------------
// Restitution and contact duration against an independent integration.

/// One head-on impact of the linear spring-dashpot in units omega_N = 1:
/// x'' = -F(x, x'), F = x + 2 zeta x' (clamped at 0 if asked), x(0) = 0,
/// x'(0) = 1, integrated by RK4 with step h until x returns to 0 (linear
/// interpolation of the crossing). Returns {restitution -x'(end), duration}.
std::pair<double, double> integrate_impact(double zeta, bool clamp, double h = 2e-5) {
  auto force = [&](double x, double v) {
    const double f = x + 2.0 * zeta * v;
    return (clamp && f < 0.0) ? 0.0 : f;
  };
  double x = 0.0, v = 1.0, t = 0.0;
  for (;;) {
    const double k1x = v, k1v = -force(x, v);
    const double k2x = v + 0.5 * h * k1v, k2v = -force(x + 0.5 * h * k1x, v + 0.5 * h * k1v);
    const double k3x = v + 0.5 * h * k2v, k3v = -force(x + 0.5 * h * k2x, v + 0.5 * h * k2v);
    const double k4x = v + h * k3v, k4v = -force(x + h * k3x, v + h * k3v);
    const double xn = x + h / 6.0 * (k1x + 2 * k2x + 2 * k3x + k4x);
    const double vn = v + h / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v);
    if (xn <= 0.0 && t > 0.0) {
      const double frac = x / (x - xn);
      return {-(v + frac * (vn - v)), t + frac * h};
    }
    x = xn, v = vn, t += h;
  }
}

TEST(ContactRelations, RestitutionNdampRoundTrip) {
  for (double e : {0.01, 0.05, 0.1, 0.2, 0.35, 0.5, 0.7, 0.9, 0.99, 1.0}) {
    const double ndamp = contact::ndamp_from_restitution(e);
    EXPECT_GE(ndamp, 0.0);
    EXPECT_LT(ndamp, 1.0);
    expect_rel(e, contact::restitution_from_ndamp(ndamp), 1e-12, "e -> NDAMP -> e at e = " + std::to_string(e));
  }
  // Hand value of Eqn 2.4.5.2 at e = 0.5: ln 2 / sqrt(ln^2 2 + pi^2).
  expect_rel(std::log(2.0) / std::sqrt(std::log(2.0) * std::log(2.0) + kPi * kPi),
             contact::ndamp_from_restitution(0.5), 1e-14, "Eqn 2.4.5.2 at e = 0.5");
  EXPECT_EQ(0.0, contact::ndamp_from_restitution(1.0));
  EXPECT_EQ(1.0, contact::restitution_from_ndamp(0.0));
  EXPECT_THROW(contact::ndamp_from_restitution(0.0), std::invalid_argument);
  EXPECT_THROW(contact::ndamp_from_restitution(1.5), std::invalid_argument);
  EXPECT_THROW(contact::restitution_from_ndamp(1.0), std::invalid_argument);
}

TEST(ContactRelations, UnclampedRestitutionAndDurationMatchIntegratedOscillator) {
  // RK4 at h = 2e-5 (in 1/omega) has a global error ~1e-17 and the linear
  // crossing interpolation ~h^2 ~ 4e-10: a 1e-7 band is loose by 100x.
  for (double zeta : {0.0, 0.1, 0.3, 0.5, 0.7, 0.9}) {
    const auto [e, duration] = integrate_impact(zeta, false);
    const std::string at = " at NDAMP " + std::to_string(zeta);
    expect_rel(e, contact::restitution_from_ndamp(zeta), 1e-6, "Eqn 2.4.5.2 (inverse)" + at);
    // With omega_N = 1: k = m = 1.
    expect_rel(duration, contact::contact_duration_s(1.0, 1.0, zeta), 1e-7, "Eqn 2.4.4.4" + at);
  }
  // Scaling: k = 4, m = 1 halves the duration.
  expect_rel(0.5 * contact::contact_duration_s(1.0, 1.0, 0.3), contact::contact_duration_s(4.0, 1.0, 0.3), 1e-14,
             "T ~ sqrt(m/k)");
}

TEST(ContactRelations, ClampedRestitutionMatchesIntegratedClampedOscillator) {
  // Same integrator with F = max(0, x + 2 zeta x'): the spheres part when the
  // force reaches zero, after which the velocity is constant. Reference error
  // as above (the kink at F = 0 costs O(h^2) ~ 1e-9).
  for (double zeta : {0.0, 0.1, 0.2, 0.3, 0.5, 0.6, 0.7, 0.8, 0.9, 0.95}) {
    const double e = integrate_impact(zeta, true).first;
    expect_rel(e, contact::clamped_restitution_from_ndamp(zeta), 1e-6,
               "clamped restitution at NDAMP " + std::to_string(zeta));
    // The clamp removes the attractive end of the unclamped contact, so it dissipates less.
    EXPECT_GE(contact::clamped_restitution_from_ndamp(zeta), contact::restitution_from_ndamp(zeta));
  }
  // 1 - 2 zeta^2 = 0 is the branch point of the closed form.
  const double zeta_branch = std::sqrt(0.5);
  expect_rel(integrate_impact(zeta_branch, true).first, contact::clamped_restitution_from_ndamp(zeta_branch), 1e-6,
             "clamped restitution at NDAMP 1/sqrt(2)");
}

TEST(ContactRelations, TangentialRestitutionMatchesRigidBodyIntegration) {
  // Two equal free spheres in sticking contact, normal along x, tangent y,
  // spins about z. Contact-point velocity of j relative to i:
  //   u = (v_jy - v_iy) - R (w_i + w_j),
  // tangential spring force on j F = -k_T s with s' = u; on i -F; the torque on
  // both spheres is -R F (z). The tangential motion is integrated over the
  // normal contact time pi sqrt(m_eff / k_N), m_eff = m/2 (Eqn 2.4.1.11).
  // The closed form e_T = -cos(pi sqrt(7/2) sqrt(k_T/k_N)) (Eqn 2.4.1.13)
  // does not enter the reference; RK4 at 20,000 steps per contact: error < 1e-9.
  const double m = 1.3, radius = 0.7, inertia = 0.4 * m * radius * radius, k_n = 2.0e3;
  const double t_contact = kPi * std::sqrt(0.5 * m / k_n);
  for (double shear_k : {0.1, 2.0 / 7.0, 0.5, 0.9}) {
    const double k_t = shear_k * k_n;
    // state: s, v_iy, v_jy, w_i, w_j
    using State = std::array<double, 5>;
    auto rate = [&](const State& y) {
      const double u = (y[2] - y[1]) - radius * (y[3] + y[4]);
      const double f = -k_t * y[0];
      return State{u, -f / m, f / m, -radius * f / inertia, -radius * f / inertia};
    };
    State y{0.0, -0.2, 0.3, 0.0, 0.0};  // u0 = 0.5
    const double u0 = (y[2] - y[1]) - radius * (y[3] + y[4]);
    const int steps = 20000;
    const double h = t_contact / steps;
    for (int n = 0; n < steps; ++n) {
      const State k1 = rate(y);
      State tmp;
      for (int c = 0; c < 5; ++c) tmp[c] = y[c] + 0.5 * h * k1[c];
      const State k2 = rate(tmp);
      for (int c = 0; c < 5; ++c) tmp[c] = y[c] + 0.5 * h * k2[c];
      const State k3 = rate(tmp);
      for (int c = 0; c < 5; ++c) tmp[c] = y[c] + h * k3[c];
      const State k4 = rate(tmp);
      for (int c = 0; c < 5; ++c) y[c] += h / 6.0 * (k1[c] + 2 * k2[c] + 2 * k3[c] + k4[c]);
    }
    const double e_t = -((y[2] - y[1]) - radius * (y[3] + y[4])) / u0;
    expect_abs(e_t, contact::tangential_restitution(shear_k), 1e-8,
               "Eqn 2.4.1.13 at ShearK " + std::to_string(shear_k));
  }
  // ShearK = 2/7 equalises the periods (Eqn 2.4.1.8): the contact point reverses fully.
  expect_rel(1.0, contact::tangential_restitution(2.0 / 7.0), 1e-14, "e_T at ShearK 2/7");
  // sqrt(7/2 ShearK) = 1/2 at ShearK = 1/14: the contact point stops.
  expect_abs(0.0, contact::tangential_restitution(1.0 / 14.0), 1e-15, "e_T at ShearK 1/14");
}

TEST(ContactRelations, TdampOverNdampUsesMindlinHertzRatio) {
  // kappa for like spheres from the report's general expression (Eqn 2.4.4.6)
  // with G_1 = G_2: ((1 - nu)/G) / ((1 - nu/2)/G).
  const double kappa = (1.0 - kNu) / (1.0 - 0.5 * kNu);
  expect_rel(1.0 / std::sqrt(3.5 * kappa), contact::tdamp_over_ndamp(kNu), 1e-14, "Eqn 2.4.4.8");
}

TEST(ContactRelations, LinearModulusMatchesHertzSecantAtReferenceOverlap) {
  const double delta_ref = 1e-5;
  const double e_lin = contact::linear_modulus_matching_hertz_secant(kE, kNu, kR, delta_ref);
  // k_N(linear, like spheres) = K R / 2 with K = E_lin / (3 (1 - 2 nu)).
  const double k_linear = 0.5 * e_lin / (3.0 * (1.0 - 2.0 * kNu)) * kR;
  // Hertz secant 4/3 E* sqrt(R*) delta^(1/2), E* = E / (2 (1 - nu^2)), R* = R/2 (Eqn 2.4.6.3).
  const double e_star = kE / (2.0 * (1.0 - kNu * kNu));
  const double k_secant = 4.0 / 3.0 * e_star * std::sqrt(0.5 * kR) * std::sqrt(delta_ref);
  expect_rel(k_secant, k_linear, 1e-12, "linear k_N equals Hertz secant at delta_ref");
}

TEST(ContactKernels, HertzMindlinStiffnesses) {
  const double e_star = 1e8, g_star = 4e7, r_star = 1e-3, delta = 4e-6;
  const contact::HertzStiffness h = contact::hertz_mindlin(e_star, g_star, r_star, delta);
  const double a = std::sqrt(r_star * delta);
  expect_rel(4.0 / 3.0 * e_star * a * delta, h.force_N, 1e-14, "Hertz force");
  // dF/ddelta by central difference of 4/3 E* sqrt(R*) delta^(3/2).
  auto f = [&](double d) { return 4.0 / 3.0 * e_star * std::sqrt(r_star) * std::pow(d, 1.5); };
  const double dd = 1e-10;
  expect_rel((f(delta + dd) - f(delta - dd)) / (2 * dd), h.normal_tangent_N_m, 1e-6, "Hertz tangent stiffness");
  expect_rel(8.0 * g_star * a, h.tangential_N_m, 1e-14, "Mindlin no-slip stiffness");
}

// ---------------------------------------------------------------------------
// Tangential spring: history rotation and Coulomb truncation

TEST(ContactKernels, RotateIntoPlaneKeepsLengthAndRemovesNormalPart) {
  const Vec3 n = Vec3(0.3, -0.2, 0.9).normalized();
  double hx = 1.0, hy = 2.0, hz = 3.0;
  const double length = std::sqrt(hx * hx + hy * hy + hz * hz);
  contact::rotate_into_plane(hx, hy, hz, n.x(), n.y(), n.z());
  const Vec3 h(hx, hy, hz);
  expect_rel(length, h.norm(), 1e-14, "length kept");
  expect_abs(0.0, h.dot(n), 1e-14, "normal part removed");
  // Direction: the projection of the old vector onto the plane.
  const Vec3 old(1.0, 2.0, 3.0);
  const Vec3 projected = (old - old.dot(n) * n).normalized();
  expect_abs(1.0, h.normalized().dot(projected), 1e-14, "direction of the projection");
  // Already in plane: unchanged.
  const Vec3 t = n.unitOrthogonal() * 0.37;
  double ax = t.x(), ay = t.y(), az = t.z();
  contact::rotate_into_plane(ax, ay, az, n.x(), n.y(), n.z());
  expect_abs(0.0, (Vec3(ax, ay, az) - t).norm(), 1e-15, "in-plane vector unchanged");
  // Zero history stays zero.
  double zx = 0, zy = 0, zz = 0;
  contact::rotate_into_plane(zx, zy, zz, n.x(), n.y(), n.z());
  EXPECT_EQ(0.0, zx);
  EXPECT_EQ(0.0, zy);
  EXPECT_EQ(0.0, zz);
}

TEST(ContactKernels, TangentialForceBelowLimitIsSpringPlusDashpot) {
  const double k_t = 1000.0, c_t = 2.0, limit = 10.0;
  double sx = 1e-3, sy = -2e-3, sz = 0.5e-3;
  double fx, fy, fz;
  contact::tangential_force(k_t, c_t, limit, sx, sy, sz, 0.1, 0.0, -0.05, fx, fy, fz);
  expect_rel(-k_t * 1e-3 - c_t * 0.1, fx, 1e-14, "f_x");
  expect_rel(-k_t * -2e-3, fy, 1e-14, "f_y");
  expect_rel(-k_t * 0.5e-3 - c_t * -0.05, fz, 1e-14, "f_z");
  EXPECT_EQ(1e-3, sx) << "spring must not be touched while sticking";
  EXPECT_EQ(-2e-3, sy);
  EXPECT_EQ(0.5e-3, sz);
}

TEST(ContactKernels, CoulombTruncationCapsForceAndResetsSpring) {
  const double k_t = 1000.0, c_t = 2.0, limit = 0.5;
  double sx = 1e-3, sy = 2e-3, sz = 0.0;
  const double vx = 0.1, vy = 0.0, vz = 0.0;
  const Vec3 trial(-k_t * sx - c_t * vx, -k_t * sy - c_t * vy, -k_t * sz - c_t * vz);
  double fx, fy, fz;
  contact::tangential_force(k_t, c_t, limit, sx, sy, sz, vx, vy, vz, fx, fy, fz);
  const Vec3 f(fx, fy, fz);
  expect_rel(limit, f.norm(), 1e-14, "|F_T| = mu F_N when sliding");
  expect_abs(1.0, f.normalized().dot(trial.normalized()), 1e-14, "truncated force keeps the trial direction");
  // Cundall-Strack: the spring is reset so spring + dashpot reproduce the truncated force.
  const Vec3 again(-k_t * sx - c_t * vx, -k_t * sy - c_t * vy, -k_t * sz - c_t * vz);
  expect_abs(0.0, (again - f).norm(), 1e-14, "reset spring reproduces the limit");
  // Zero limit (frictionless): no tangential force at all.
  double s2x = 1e-3, s2y = 0, s2z = 0;
  contact::tangential_force(k_t, 0.0, 0.0, s2x, s2y, s2z, 0, 0, 0, fx, fy, fz);
  EXPECT_EQ(0.0, Vec3(fx, fy, fz).norm());
}

// ---------------------------------------------------------------------------
// Rolling resistance (Eqns 2.1.7.3-2.1.7.5)

TEST(ContactKernels, RollingTorqueElasticThenCapped) {
  const double k_t = 2e4, r_eff = 1.25e-3, mu_r = 0.1, f_n = 3.0;
  const double limit = mu_r * f_n * r_eff;  // M_R = mu_r F_N R_eff
  const double k_roll = k_t * r_eff * r_eff;
  // Elastic: angle well inside the limit mu_r F_N / (k_T R_eff).
  const double theta_limit = mu_r * f_n / (k_t * r_eff);
  double ax = 0.3 * theta_limit, ay = -0.2 * theta_limit, az = 0.0;
  double mx, my, mz;
  contact::rolling_torque(k_t, r_eff, limit, ax, ay, az, mx, my, mz);
  expect_rel(-k_roll * 0.3 * theta_limit, mx, 1e-14, "elastic rolling torque x");
  expect_rel(-k_roll * -0.2 * theta_limit, my, 1e-14, "elastic rolling torque y");
  EXPECT_EQ(0.3 * theta_limit, ax);
  // Plastic: angle 5x the limit.
  double bx = 3.0 * theta_limit, by = 4.0 * theta_limit, bz = 0.0;
  contact::rolling_torque(k_t, r_eff, limit, bx, by, bz, mx, my, mz);
  const Vec3 m(mx, my, mz);
  expect_rel(limit, m.norm(), 1e-14, "|M| = mu_r F_N R_eff when rolling");
  expect_abs(-1.0, m.normalized().dot(Vec3(3, 4, 0).normalized()), 1e-14, "torque opposes the rolling angle");
  // Eqn 2.1.7.5: the rolling displacement R_eff |theta| is elastic up to mu_r F_N / k_T.
  expect_rel(mu_r * f_n / k_t, r_eff * Vec3(bx, by, bz).norm(), 1e-14, "elastic limit of the rolling displacement");
}

// ---------------------------------------------------------------------------
// Capillary bridge (Sec. 2.4.7)

TEST(ContactKernels, CapillaryAtContactIsDerjaguinLimit) {
  const double gamma = 0.264, theta = 10.0 * kPi / 180.0, r1 = 2.5e-3, r2 = 4e-3;
  const double r_harm = 2 * r1 * r2 / (r1 + r2);
  const double volume = 4.0 / 3.0 * kPi * (r1 * r1 * r1 + r2 * r2 * r2) * 0.66 / 10.0;
  const double scale = 2 * kPi * gamma * std::cos(theta);
  // Eqn 2.4.7.3: F(0) = 2 pi gamma R cos(theta).
  expect_rel(2 * kPi * gamma * r_harm * std::cos(theta), contact::capillary_attraction(scale, volume, r_harm, 0.0),
             1e-14, "F(s = 0)");
  expect_rel(scale * r_harm, contact::capillary_attraction(scale, volume, r_harm, -1e-6), 1e-14, "F(s < 0)");
  // Continuity at s -> 0+ (d -> sqrt(V / (2 pi R)), s/(2d) -> 0).
  expect_rel(scale * r_harm, contact::capillary_attraction(scale, volume, r_harm, 1e-12), 1e-6, "F(0+)");
  // A value at finite s, worked out from Eqns 2.4.7.10-11 here.
  const double s = 3e-4;
  const double d = 0.5 * s * (-1 + std::sqrt(1 + 2 * volume / (kPi * r_harm * s * s)));
  expect_rel(scale * r_harm / (1 + s / (2 * d)), contact::capillary_attraction(scale, volume, r_harm, s), 1e-13,
             "F(s = 0.3 mm)");
  // Decreasing with separation.
  double last = contact::capillary_attraction(scale, volume, r_harm, 0.0);
  for (double x = 1e-5; x < 3e-3; x *= 1.5) {
    const double f = contact::capillary_attraction(scale, volume, r_harm, x);
    EXPECT_LT(f, last) << "at s = " << x;
    last = f;
  }
  // Rupture distance (1 + theta/2) V^(1/3) (Lian et al. 1993), theta in radians.
  expect_rel((1 + 0.5 * theta) * std::cbrt(volume), contact::capillary_rupture_distance(1 + 0.5 * theta, volume),
             1e-14, "rupture distance");
}

TEST(ContactKernels, PairTableCarriesCapillaryFactors) {
  std::vector<Species> species(1);
  PairCoefficients c;
  c.capillary_gamma_N_m = 0.264;
  c.capillary_vol = 0.66;
  c.capillary_angle_deg = 10.0;
  const auto table = build_pair_table(species, {c}, ContactLawOptions{});
  const double theta = 10.0 * kPi / 180.0;
  expect_rel(2 * kPi * 0.264 * std::cos(theta), table[0].capillary_force_N_m, 1e-14, "2 pi GAMMA cos(theta)");
  expect_rel(4.0 / 3.0 * kPi * 0.066, table[0].capillary_volume_factor, 1e-14, "4/3 pi VOL/10 (Eqn 2.4.7.10)");
  expect_rel(1 + 0.5 * theta, table[0].capillary_rupture_factor, 1e-14, "1 + theta/2");
}

}  // namespace
}  // namespace soilunit
