// LIGGGHTS `rolling_friction cdt` (constant directional torque): a torque
// of coeffRollFrict k_n delta R_eff against w_i - w_j, less its part along
// the normal; no history (docs/physics.md §8.2).
#pragma once

#include "contact/submodels/submodel.hpp"

namespace soilunit::contact {

struct LiggghtsCdtRolling {
  static constexpr const char* name = "cdt";
  static constexpr SubModelKind kind = SubModelKind::kRolling;
  static constexpr bool has_history = false;
  static constexpr bool resists = true;
  static constexpr std::array<SubModelParameter, 1> parameters{{
      {"coeffRollFrict", "-", "the rolling friction coefficient coeffRollFrict", kNonNegativeValue},
  }};
  static void step(const double* p, const FrictionLimit& n, double r_eff_m, double&, double&, double&, double nx,
                   double ny, double nz, double wx, double wy, double wz, double, double& mx, double& my,
                   double& mz) {
    mx = my = mz = 0.0;
    const double speed = std::sqrt(wx * wx + wy * wy + wz * wz);
    if (!(speed > 0.0)) return;
    const double scale = p[0] * n.elastic_normal_force_N * r_eff_m / speed;
    double rx = wx * scale, ry = wy * scale, rz = wz * scale;
    const double along = rx * nx + ry * ny + rz * nz;
    rx -= nx * along, ry -= ny * along, rz -= nz * along;
    mx = -rx, my = -ry, mz = -rz;
  }
};

}  // namespace soilunit::contact
