// LAMMPS pair granular `hooke k_n eta_n0`: a linear normal spring, k_n
// constant per type pair (docs/physics.md §8). The damping model scales eta_n0.
#pragma once

#include "contact/submodels/submodel.hpp"

namespace soilunit::contact {

struct HookeNormal {
  static constexpr const char* name = "hooke";
  static constexpr SubModelKind kind = SubModelKind::kNormal;
  static constexpr std::array<SubModelParameter, 2> parameters{{
      {"kn_N_m", "N/m", "the normal stiffness k_n", kPositiveValue},
      {"eta_n0", "by damping model", "the normal damping coefficient eta_n0", kNonNegativeValue},
  }};
  static ElasticNormal elastic(const double* p, const DialectContact& c) {
    return {p[0] * c.delta_m, p[0], std::sqrt(c.delta_m * c.r_eff_m)};
  }
  static double stiffness_N_m(const double* p) { return p[0]; }
  static double energy_J(const double* p, double delta_m, double) { return 0.5 * p[0] * delta_m * delta_m; }
};

}  // namespace soilunit::contact
