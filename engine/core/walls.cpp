#include "core/walls.hpp"

#include <algorithm>
#include <cmath>

namespace soilunit {

WallGap wall_gap(const WallSpec& spec, const WallState& state, const Vec3& centre_m, double radius_m) {
  if (spec.shape == WallShape::kPlane) {
    const double distance = (centre_m - state.point_m).dot(spec.direction);
    return {distance - radius_m, spec.direction};
  }
  const Vec3 rel = centre_m - state.point_m;
  const Vec3 radial = rel - spec.direction * rel.dot(spec.direction);
  const double r = radial.norm();
  // On the axis the outward direction is undefined; any perpendicular will do.
  const Vec3 outward = r > 0 ? Vec3(radial / r) : spec.direction.unitOrthogonal();
  if (spec.inside) return {state.radius_m - r - radius_m, -outward};
  return {r - state.radius_m - radius_m, outward};
}

Vec3 wall_surface_velocity(const WallSpec& spec, const WallState& state, const Vec3& normal) {
  if (spec.shape == WallShape::kPlane) return state.velocity_m_s;
  // A growing inside cylinder moves its surface outward, i.e. against the normal.
  const double sign = spec.inside ? -1.0 : 1.0;
  return state.velocity_m_s + sign * state.radial_velocity_m_s * normal;
}

void advance_wall(const WallSpec& spec, WallState& state, double dt_s) {
  if (spec.servo.enabled) {
    double area = spec.servo.area_m2;
    if (spec.shape == WallShape::kCylinder && area <= 0) area = 2 * kPi * state.radius_m * spec.servo.height_m;
    const double measured_Pa = area > 0 ? state.compressive_force_N / area : 0.0;
    // Too little pressure: move towards the particles.
    double speed = spec.servo.gain_m_per_s_Pa * (spec.servo.target_pressure_Pa - measured_Pa);
    speed = std::clamp(speed, -spec.servo.max_speed_m_s, spec.servo.max_speed_m_s);
    if (spec.shape == WallShape::kPlane) {
      state.velocity_m_s = speed * spec.direction;
    } else {
      state.radial_velocity_m_s = spec.inside ? -speed : speed;
    }
  }
  const Vec3 step_m = state.velocity_m_s * dt_s;
  state.point_m += step_m;
  state.radius_m += state.radial_velocity_m_s * dt_s;
  state.moved_since_build_m += step_m.norm() + std::abs(state.radial_velocity_m_s) * dt_s;
}

}  // namespace soilunit
