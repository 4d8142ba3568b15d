// LIGGGHTS hooke/stiffness damping, `absolute_damping`: gamma_n and gamma_t in N s/m as given (LIGGGHTS's `absolute_damping on`)
// (docs/physics.md §8.2). LIGGGHTS's `tangential_damping` stays on, its default.
#pragma once

#include "contact/submodels/submodel.hpp"

namespace soilunit::contact {

struct LiggghtsAbsoluteDamping {
  static constexpr const char* name = "absolute_damping";
  static constexpr SubModelKind kind = SubModelKind::kDamping;
  static constexpr std::array<SubModelParameter, 0> parameters{};
  /// Its dashpots do not depend on the overlap (the time step's dashpot limit can be known).
  static constexpr bool constant_dashpots = true;
  /// From the normal model's gamma_n (p[2]) and gamma_t (p[3]).
  static Dashpots dashpots(const double* p, [[maybe_unused]] const DialectContact& c, const ElasticNormal&) {
    return {p[2], p[3]};
  }
};

}  // namespace soilunit::contact
