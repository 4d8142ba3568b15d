// The capped history spring that LAMMPS's linear_history tangential model
// and its sds rolling model share (docs/physics.md §8): the stored
// displacement is turned into the tangent plane (keeping its length) only
// where its normal part matters against the cap, advanced by the sliding
// velocity, and the spring-plus-dashpot force is capped at `limit`. A capped
// force resets the displacement to what the cap leaves; a capped force from
// no displacement at all is dropped, as the engine does.
#pragma once

#include <cmath>

namespace soilunit::contact {

/// LAMMPS's threshold for turning the history into the new tangent plane:
/// only where |h . n| k exceeds this fraction of the cap.
inline constexpr double kFrameUpdateEpsilon = 1e-10;

struct HistorySpring {
  double k;      ///< spring stiffness [N/m]
  double gamma;  ///< dashpot [N s/m]
  double limit;  ///< cap on the force's length [N], >= 0
};

/// One step: h is the displacement (in place), u its rate, n the normal;
/// returns the force -k h - gamma u, capped.
inline void history_spring_step(const HistorySpring& s, double& hx, double& hy, double& hz, double nx, double ny,
                                double nz, double ux, double uy, double uz, double dt, double& fx, double& fy,
                                double& fz) {
  const double along = hx * nx + hy * ny + hz * nz;
  if (std::abs(along) * s.k > kFrameUpdateEpsilon * s.limit) {
    const double before = std::sqrt(hx * hx + hy * hy + hz * hz);
    hx -= along * nx, hy -= along * ny, hz -= along * nz;
    const double after = std::sqrt(hx * hx + hy * hy + hz * hz);
    const double scale = after > 0 ? before / after : 0.0;
    hx *= scale, hy *= scale, hz *= scale;
  }
  hx += ux * dt, hy += uy * dt, hz += uz * dt;
  fx = -s.k * hx - s.gamma * ux;
  fy = -s.k * hy - s.gamma * uy;
  fz = -s.k * hz - s.gamma * uz;
  const double f = std::sqrt(fx * fx + fy * fy + fz * fz);
  if (f > s.limit) {
    if (hx * hx + hy * hy + hz * hz != 0.0) {
      const double scale = s.limit / f;
      hx = -(s.limit * fx / f + s.gamma * ux) / s.k;
      hy = -(s.limit * fy / f + s.gamma * uy) / s.k;
      hz = -(s.limit * fz / f + s.gamma * uz) / s.k;
      fx *= scale, fy *= scale, fz *= scale;
    } else {
      fx = fy = fz = 0.0;
    }
  }
}

}  // namespace soilunit::contact
