// LIGGGHTS `model hooke/stiffness`: a linear normal spring k_n with a
// dashpot gamma_n, and the tangential spring k_t and dashpot gamma_t that
// its tangential and rolling models read (docs/physics.md §8.2). All four
// are per type pair; the damping model says how gamma_n and gamma_t scale.
#pragma once

#include "contact/submodels/submodel.hpp"

namespace soilunit::contact {

struct LiggghtsHookeStiffnessNormal {
  static constexpr const char* name = "hooke/stiffness";
  static constexpr SubModelKind kind = SubModelKind::kNormal;
  static constexpr std::array<SubModelParameter, 4> parameters{{
      {"kn_N_m", "N/m", "the normal stiffness k_n", kPositiveValue},
      {"kt_N_m", "N/m", "the tangential stiffness k_t", kPositiveValue},
      {"gamman", "by damping model", "the normal damping gamma_n", kNonNegativeValue},
      {"gammat", "by damping model", "the tangential damping gamma_t", kNonNegativeValue},
  }};
  static ElasticNormal elastic(const double* p, const DialectContact& c) {
    return {p[0] * c.delta_m, p[0], std::sqrt(c.delta_m * c.r_eff_m), p[1]};
  }
  static double stiffness_N_m(const double* p) { return p[0]; }
  static double tangential_stiffness_N_m(const double* p) { return p[1]; }
  static double energy_J(const double* p, double delta_m, double) { return 0.5 * p[0] * delta_m * delta_m; }
};

}  // namespace soilunit::contact
