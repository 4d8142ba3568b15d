#include "core/walls.hpp"

#include <algorithm>
#include <cmath>

namespace soilunit {

namespace {

/// Nearest point of a ring's shell and flange to a sphere centre (walls.hpp).
WallGap ring_gap(const WallSpec& spec, const WallState& state, const Vec3& centre_m, double radius_m) {
  const RingGeometry& g = spec.ring;
  const Vec3 rel = centre_m - state.point_m;
  const double axial = rel.dot(spec.direction);
  const Vec3 radial = rel - spec.direction * axial;
  const double r = radial.norm();
  const Vec3 outward = r > 0 ? Vec3(radial / r) : spec.direction.unitOrthogonal();
  // Shell: the nearest point has the sphere's azimuth, its axial offset
  // clamped to the ring's extent, and the ring's radius.
  const double shell_axial = std::clamp(axial, g.axial_min_m, g.axial_max_m);
  Vec3 best = rel - (shell_axial * spec.direction + state.radius_m * outward);
  if (g.flange_outer_radius_m > 0) {
    const double flange_axial = g.flange_at_max ? g.axial_max_m : g.axial_min_m;
    const double flange_r = std::clamp(r, state.radius_m, g.flange_outer_radius_m);
    const Vec3 to_flange = rel - (flange_axial * spec.direction + flange_r * outward);
    if (to_flange.squaredNorm() < best.squaredNorm()) best = to_flange;
  }
  const double distance = best.norm();
  // A centre exactly on the surface has no side; push it inwards (radially).
  const Vec3 normal = distance > 0 ? Vec3(best / distance) : Vec3(-outward);
  return {distance - radius_m, normal};
}

}  // namespace

WallGap wall_gap(const WallSpec& spec, const WallState& state, const Vec3& centre_m, double radius_m) {
  if (spec.shape == WallShape::kRing) return ring_gap(spec, state, centre_m, radius_m);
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
  if (spec.shape != WallShape::kCylinder) return state.velocity_m_s;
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
    if (spec.servo.stiffness_fraction > 0) {
      // On the springs' force alone: it depends on where the wall is, not on
      // how fast it moves, so the loop has no instantaneous viscous path
      // (with the dashpots in, steel spheres at NDAMP 0.7 made the plate
      // stress ring at the step frequency, 30 / 67 kPa, and a damped-down
      // gain let a dilating specimen push the stress to twice its target).
      const double force_error_N = spec.servo.target_pressure_Pa * area - state.elastic_compressive_force_N;
      speed = state.contact_stiffness_N_m > 0
                  ? spec.servo.stiffness_fraction * force_error_N / (state.contact_stiffness_N_m * dt_s)
                  : (force_error_N > 0 ? spec.servo.max_speed_m_s : -spec.servo.max_speed_m_s);
    }
    speed = std::clamp(speed, -spec.servo.max_speed_m_s, spec.servo.max_speed_m_s);
    if (spec.shape == WallShape::kPlane) {
      const Vec3 tangential = spec.velocity_m_s - spec.velocity_m_s.dot(spec.direction) * spec.direction;
      state.velocity_m_s = tangential + speed * spec.direction;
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
