// LAMMPS pair granular `tangential linear_nohistory x_gamma_t mu_s`: a
// tangential dashpot x_gamma_t eta_n alone, capped at mu_s |F_N|; no spring,
// no history (docs/physics.md §8).
#pragma once

#include <algorithm>

#include "contact/submodels/submodel.hpp"

namespace soilunit::contact {

struct LinearNoHistoryTangential {
  static constexpr const char* name = "linear_nohistory";
  static constexpr SubModelKind kind = SubModelKind::kTangential;
  static constexpr bool has_history = false;
  static constexpr std::array<SubModelParameter, 2> parameters{{
      {"xgammat", "-", "the tangential damping x_gamma_t, a multiple of eta_n", kNonNegativeValue},
      {"mu_s", "-", "the sliding friction coefficient mu_s", kNonNegativeValue},
  }};
  /// Its dashpot as a multiple of the normal one.
  static double dashpot_ratio(const double* p) { return p[0]; }
  static void step(const double* p, const FrictionLimit& n, double&, double&, double&, double, double, double,
                   double vx, double vy, double vz, double, double& fx, double& fy, double& fz) {
    const double speed = std::sqrt(vx * vx + vy * vy + vz * vz);
    const double dashpot = p[0] * n.damping_prefactor_N_s_m * speed;
    const double per_speed = speed != 0.0 ? std::min(p[1] * n.normal_force_N, dashpot) / speed : 0.0;
    fx = -per_speed * vx, fy = -per_speed * vy, fz = -per_speed * vz;
  }
  static double energy_J(const double*, double, double) { return 0.0; }
};

}  // namespace soilunit::contact
