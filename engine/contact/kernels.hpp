// Stateless arithmetic of the contact law (docs/physics.md §2). Each function takes
// values and returns values: no globals, no scratchpad. The force loop, the
// unit tests and the analytic helpers all call these same expressions.
//
// Conventions: n is the unit normal from sphere i to sphere j; "relative" means
// j relative to i; a force returned is the force on j (the force on i is its
// negative). Overlap delta > 0 means contact.
#pragma once

#include <cmath>

namespace soilunit::contact {

/// Linear normal stiffness of Eqn 2.4.1.1 from the per-particle factors
/// K_i R_i and K_j R_j [N/m]: NormK * KR_i KR_j / (KR_i + KR_j), or |NormK|.
inline double linear_normal_stiffness(double norm_k_factor, double absolute_kn_N_m, double bulk_radius_i,
                                      double bulk_radius_j) {
  if (norm_k_factor > 0) return norm_k_factor * bulk_radius_i * bulk_radius_j / (bulk_radius_i + bulk_radius_j);
  return absolute_kn_N_m;
}

/// Damping coefficient c = 2 DAMP sqrt(m_eff k) (Eqn 2.4.1.14); two_damp = 2 DAMP.
inline double dashpot(double two_damp, double effective_mass_kg, double stiffness_N_m) {
  return two_damp * std::sqrt(effective_mass_kg * stiffness_N_m);
}

/// Spring–dashpot normal force magnitude (positive = repulsive) for overlap
/// delta [m] and overlap rate delta_dot [m/s]; clamped so it never attracts.
inline double normal_force(double k_N, double c_N, double delta, double delta_dot, bool clamp) {
  const double f = k_N * delta + c_N * delta_dot;
  return (clamp && f < 0.0) ? 0.0 : f;
}

/// Hertz contact: a = sqrt(R* delta); F = 4/3 E* a delta; tangent stiffness
/// dF/ddelta = 2 E* a; Mindlin no-slip tangential stiffness 8 G* a.
struct HertzStiffness {
  double force_N;
  double normal_tangent_N_m;
  double tangential_N_m;
};
inline HertzStiffness hertz_mindlin(double e_star_Pa, double g_star_Pa, double r_star_m, double delta) {
  const double a = std::sqrt(r_star_m * delta);
  return {4.0 / 3.0 * e_star_Pa * a * delta, 2.0 * e_star_Pa * a, 8.0 * g_star_Pa * a};
}

/// Rotates a history vector h into the tangent plane of the current normal n
/// while keeping its length (the contact frame turns with the pair). In place.
inline void rotate_into_plane(double& hx, double& hy, double& hz, double nx, double ny, double nz) {
  const double before2 = hx * hx + hy * hy + hz * hz;
  if (before2 == 0.0) return;
  const double dot = hx * nx + hy * ny + hz * nz;
  hx -= dot * nx;
  hy -= dot * ny;
  hz -= dot * nz;
  const double after2 = hx * hx + hy * hy + hz * hz;
  if (after2 == 0.0) return;
  const double scale = std::sqrt(before2 / after2);
  hx *= scale;
  hy *= scale;
  hz *= scale;
}

/// Incremental tangential spring with dashpot and Coulomb truncation
/// (Eqns 2.3.3.6–2.3.3.7, Cundall & Strack). limit_N >= 0 is mu |F_N|: with
/// the clamp off, the dashpot can make F_N attractive, and the limit then
/// follows its magnitude (as LAMMPS does). The spring displacement s has
/// already been rotated and incremented by v_t dt. Returns the tangential
/// force on j in (fx, fy, fz); when sliding, s is reset so that the spring
/// alone would give the truncated force minus the dashpot part.
inline void tangential_force(double k_T, double c_T, double limit_N, double& sx, double& sy, double& sz,
                             double vtx, double vty, double vtz, double& fx, double& fy, double& fz) {
  fx = -k_T * sx - c_T * vtx;
  fy = -k_T * sy - c_T * vty;
  fz = -k_T * sz - c_T * vtz;
  const double f2 = fx * fx + fy * fy + fz * fz;
  if (f2 > limit_N * limit_N) {
    const double scale = f2 > 0 ? limit_N / std::sqrt(f2) : 0.0;
    fx *= scale;
    fy *= scale;
    fz *= scale;
    if (k_T > 0) {
      sx = -(fx + c_T * vtx) / k_T;
      sy = -(fy + c_T * vty) / k_T;
      sz = -(fz + c_T * vtz) / k_T;
    }
  }
}

/// Elastic–plastic rolling resistance (Eqns 2.1.7.3–2.1.7.5): the rolling
/// angle theta (rad, tangent plane) has been rotated and incremented by the
/// rolling part of (w_i - w_j) dt. Torque on i is -k_T R_eff^2 theta, capped
/// at mu_r F_N R_eff, i.e. the rolling displacement R_eff |theta| is elastic up
/// to mu_r F_N / k_T. Returns the torque on i; theta is truncated when slipping.
inline void rolling_torque(double k_T, double r_eff_m, double limit_Nm, double& ax, double& ay, double& az,
                           double& mx, double& my, double& mz) {
  const double k_roll = k_T * r_eff_m * r_eff_m;  // [N m / rad]
  mx = -k_roll * ax;
  my = -k_roll * ay;
  mz = -k_roll * az;
  const double m2 = mx * mx + my * my + mz * mz;
  if (m2 > limit_Nm * limit_Nm) {
    const double scale = m2 > 0 ? limit_Nm / std::sqrt(m2) : 0.0;
    mx *= scale;
    my *= scale;
    mz *= scale;
    if (k_roll > 0) {
      ax = -mx / k_roll;
      ay = -my / k_roll;
      az = -mz / k_roll;
    }
  }
}

/// Capillary bridge (report Sec. 2.4.7, the LS-DYNA form of Rabinovich 2005).
/// volume_m3 = 4/3 pi (r_i^3 + r_j^3) VOL/10, r_harm = 2 r_i r_j / (r_i + r_j),
/// separation s >= 0; force_scale = 2 pi GAMMA cos(theta). Returns the force
/// magnitude (attractive, >= 0): F = force_scale r_harm / (1 + s / (2 d)),
/// d = s/2 (-1 + sqrt(1 + 2 V / (pi r_harm s^2))). At s = 0, F = force_scale r_harm.
inline double capillary_attraction(double force_scale_N_m, double volume_m3, double r_harm_m, double separation_m) {
  if (separation_m <= 0.0) return force_scale_N_m * r_harm_m;
  const double s = separation_m;
  const double d = 0.5 * s * (-1.0 + std::sqrt(1.0 + 2.0 * volume_m3 / (3.14159265358979323846 * r_harm_m * s * s)));
  return force_scale_N_m * r_harm_m / (1.0 + s / (2.0 * d));
}

/// Rupture separation of the bridge, (1 + theta/2) V^(1/3) (Lian et al. 1993).
inline double capillary_rupture_distance(double rupture_factor, double volume_m3) {
  return rupture_factor * std::cbrt(volume_m3);
}

}  // namespace soilunit::contact
