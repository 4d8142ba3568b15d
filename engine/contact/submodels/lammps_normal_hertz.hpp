// LAMMPS pair granular `hertz k_n eta_n0`: F = k_n a delta with the contact
// radius a = sqrt(delta R_eff), k_n [N/m^2] constant per type pair
// (docs/physics.md §8).
#pragma once

#include "contact/submodels/submodel.hpp"

namespace soilunit::contact {

struct HertzNormal {
  static constexpr const char* name = "hertz";
  static constexpr SubModelKind kind = SubModelKind::kNormal;
  static constexpr std::array<SubModelParameter, 2> parameters{{
      {"kn_Pa", "N/m^2", "the Hertz normal stiffness k_n", kPositiveValue},
      {"eta_n0", "by damping model", "the normal damping coefficient eta_n0", kNonNegativeValue},
  }};
  static ElasticNormal elastic(const double* p, const DialectContact& c) {
    const double a = std::sqrt(c.delta_m * c.r_eff_m);
    return {p[0] * c.delta_m * a, p[0] * a, a};
  }
  /// The integral of k_n sqrt(R_eff) delta^(3/2): 2/5 k_n a delta^2.
  static double energy_J(const double* p, double delta_m, double r_eff_m) {
    return 0.4 * p[0] * std::sqrt(delta_m * r_eff_m) * delta_m * delta_m;
  }
};

}  // namespace soilunit::contact
