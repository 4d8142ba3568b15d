// No rolling resistance (LAMMPS pair granular without a `rolling` keyword,
// LIGGGHTS `rolling_friction off`).
#pragma once

#include "contact/submodels/submodel.hpp"

namespace soilunit::contact {

struct NoRolling {
  static constexpr const char* name = "none";
  static constexpr SubModelKind kind = SubModelKind::kRolling;
  static constexpr bool has_history = false;
  static constexpr bool resists = false;  ///< the kernel skips rolling altogether
  static constexpr std::array<SubModelParameter, 0> parameters{};
  static void step(const double*, const FrictionLimit&, double, double&, double&, double&, double, double, double,
                   double, double, double, double, double& mx, double& my, double& mz) {
    mx = my = mz = 0.0;
  }
  static double energy_J(const double*, double, double) { return 0.0; }
};

}  // namespace soilunit::contact
