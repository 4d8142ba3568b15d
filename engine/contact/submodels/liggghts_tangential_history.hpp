// LIGGGHTS `tangential history`: the sliding displacement advanced by the
// sliding velocity, then projected into the tangent plane (its length not
// kept); the spring force k_t s alone decides sliding against
// coeffFrict |F_N|; when sliding the force is capped and the displacement
// reset to it, when sticking the dashpot gamma_t adds (docs/physics.md §8.2).
// k_t and gamma_t come from the normal and damping models.
#pragma once

#include "contact/submodels/submodel.hpp"

namespace soilunit::contact {

struct LiggghtsHistoryTangential {
  static constexpr const char* name = "history";
  static constexpr SubModelKind kind = SubModelKind::kTangential;
  static constexpr bool has_history = true;
  /// LIGGGHTS 3.8 clears the displacement only for pairs closer than
  /// contactDistanceMultiplier (R_i + R_j), which is R_i + R_j without
  /// cohesion, so never once they part: it stays until the pair leaves the
  /// neighbor list, and a pair that touches again starts from it.
  static constexpr bool kept_apart = true;
  static constexpr std::array<SubModelParameter, 1> parameters{{
      {"coeffFrict", "-", "the sliding friction coefficient coeffFrict", kNonNegativeValue},
  }};
  static void step(const double* p, const FrictionLimit& n, double& sx, double& sy, double& sz, double nx, double ny,
                   double nz, double vx, double vy, double vz, double dt, double& fx, double& fy, double& fz) {
    sx += vx * dt, sy += vy * dt, sz += vz * dt;
    const double along = sx * nx + sy * ny + sz * nz;
    sx -= along * nx, sy -= along * ny, sz -= along * nz;
    const double length = std::sqrt(sx * sx + sy * sy + sz * sz);
    const double k = n.tangential_stiffness_N_m;
    fx = -(k * sx), fy = -(k * sy), fz = -(k * sz);
    const double spring = k * length, cap = p[0] * n.normal_force_N;
    if (spring > cap) {
      if (length != 0.0) {
        const double ratio = cap / spring;
        fx *= ratio, fy *= ratio, fz *= ratio;
        sx = -fx / k, sy = -fy / k, sz = -fz / k;
      } else {
        fx = fy = fz = 0.0;
      }
    } else {
      const double gamma = n.tangential_damping_N_s_m;
      fx -= gamma * vx, fy -= gamma * vy, fz -= gamma * vz;
    }
  }
};

}  // namespace soilunit::contact
