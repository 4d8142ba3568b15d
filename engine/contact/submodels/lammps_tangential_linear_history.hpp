// LAMMPS pair granular `tangential linear_history k_t x_gamma_t mu_s`: a
// tangential spring on the accumulated sliding displacement with a dashpot
// x_gamma_t eta_n, capped at mu_s |F_N| (docs/physics.md §8). The sliding
// velocity uses the full radii as lever arms, as LAMMPS does.
#pragma once

#include "contact/submodels/lammps_history_spring.hpp"
#include "contact/submodels/submodel.hpp"

namespace soilunit::contact {

struct LinearHistoryTangential {
  static constexpr const char* name = "linear_history";
  static constexpr SubModelKind kind = SubModelKind::kTangential;
  static constexpr bool has_history = true;
  static constexpr std::array<SubModelParameter, 3> parameters{{
      {"kt_N_m", "N/m", "the tangential stiffness k_t", kPositiveValue},
      {"xgammat", "-", "the tangential damping x_gamma_t, a multiple of eta_n", kNonNegativeValue},
      {"mu_s", "-", "the sliding friction coefficient mu_s", kNonNegativeValue},
  }};
  /// s: the sliding displacement (in place); v: the sliding velocity; returns
  /// the tangential force on j.
  static void step(const double* p, const FrictionLimit& n, double& sx, double& sy, double& sz, double nx, double ny,
                   double nz, double vx, double vy, double vz, double dt, double& fx, double& fy, double& fz) {
    const HistorySpring spring{p[0], p[1] * n.damping_prefactor_N_s_m, p[2] * n.normal_force_N};
    history_spring_step(spring, sx, sy, sz, nx, ny, nz, vx, vy, vz, dt, fx, fy, fz);
  }
  static double stiffness_N_m(const double* p) { return p[0]; }
  /// Its dashpot as a multiple of the normal one.
  static double dashpot_ratio(const double* p) { return p[1]; }
  /// s2: the squared displacement |s|^2.
  static double energy_J(const double* p, double s2, double) { return 0.5 * p[0] * s2; }
};

}  // namespace soilunit::contact
