// The contact law for one contact at a time (docs/physics.md §2): the
// sub-models of contact/law.inc instantiated for one double, and the
// capillary bridge (evaluated by the scalar kernel only). Each function takes
// values and returns values: no globals, no scratchpad. The force loop, the
// wall kernel, the unit tests and the analytic helpers all call these same
// expressions, and the batched kernel (forces/pair_batch_simd.hpp) the same
// source at four or eight lanes.
//
// Conventions: n is the unit normal from sphere i to sphere j; "relative" means
// j relative to i; a force returned is the force on j (the force on i is its
// negative). Overlap delta > 0 means contact.
#pragma once

#include <cmath>

#include "core/types.hpp"

namespace soilunit::contact {

namespace one_lane {

using V = double;
using M = bool;

#define SOILUNIT_LANES_INLINE inline

inline V splat(double a) { return a; }
inline V vsqrt(V a) { return std::sqrt(a); }
inline V vabs(V a) { return std::abs(a); }
inline V select(M mask, V a, V b) { return mask ? a : b; }
inline M both(M a, M b) { return a && b; }
inline M greater(V a, V b) { return a > b; }
inline M less(V a, V b) { return a < b; }
inline M equal(V a, V b) { return a == b; }
inline M not_equal(V a, V b) { return a != b; }
inline bool none(M m) { return !m; }
inline bool skip_if_none(M m) { return !m; }

#include "contact/law.inc"

#undef SOILUNIT_LANES_INLINE

}  // namespace one_lane

using one_lane::dashpot;
using one_lane::hertz_mindlin;
using one_lane::hertz_normal;
using one_lane::HertzStiffness;
using one_lane::linear_normal;
using one_lane::linear_normal_stiffness;
using one_lane::normal_force;
using one_lane::NormalResult;
using one_lane::pair_kinematics;
using one_lane::pair_rolling_velocity;
using one_lane::PairKinematics;
using one_lane::rolling_step;
using one_lane::rolling_torque;
using one_lane::rotate_into_plane;
using one_lane::tangential_force;
using one_lane::tangential_step;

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
