// LAMMPS pair granular `damping mass_velocity`: the normal dashpot is eta_n0 times
// m_eff (eta_n0 in 1/s) (docs/physics.md §8).
#pragma once

#include "contact/submodels/submodel.hpp"

namespace soilunit::contact {

struct MassVelocityDamping {
  static constexpr const char* name = "mass_velocity";
  static constexpr SubModelKind kind = SubModelKind::kDamping;
  static constexpr std::array<SubModelParameter, 0> parameters{};
  /// Its dashpots do not depend on the overlap (the time step's dashpot limit can be known).
  static constexpr bool constant_dashpots = true;
  /// The normal dashpot eta_n from the normal model's eta_n0 (p[1]).
  static Dashpots dashpots(const double* p, [[maybe_unused]] const DialectContact& c,
                           [[maybe_unused]] const ElasticNormal& n) {
    return {p[1] * c.m_eff_kg};
  }
};

}  // namespace soilunit::contact
