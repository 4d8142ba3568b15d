// Rigid boundaries: infinite planes and infinite cylinders (particles inside or
// outside), each with prescribed motion, an optional servo, and a readout of
// the force and torque the particles exert on it.
//
// A wall contact uses the same contact law as a sphere pair. Geometrically the
// wall is flat and infinitely heavy: m_eff = m, the contact point lies on the
// wall surface, and R_eff = R for rolling resistance and the Hertz law. The
// linear normal stiffness of Eqn 2.4.1.1, which has no flat-wall limit in the
// report, follows the "image sphere" convention: k_N is that of the particle
// and a sphere of its own radius made of the wall species (for one material,
// K R / 2, the same k_N as a pair, as in the peers' bench scene).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/types.hpp"

namespace soilunit {

enum class WallShape { kPlane, kCylinder };

/// Servo: drives the wall's normal (plane) or radial (cylinder) velocity so the
/// compressive force the particles exert approaches a target. Later tests set
/// target_pressure_Pa; v = gain * (measured - target) error, capped at max speed.
struct WallServo {
  bool enabled = false;
  double target_pressure_Pa = 0.0;  ///< compressive, > 0
  double area_m2 = 0.0;             ///< plane: loaded area; cylinder: 0 -> 2 pi r height_m
  double height_m = 0.0;            ///< cylinder only: loaded height
  double gain_m_per_s_Pa = 0.0;     ///< velocity per pressure error [m/(s Pa)], > 0
  double max_speed_m_s = 0.0;       ///< cap on the servo speed, > 0
};

struct WallSpec {
  std::string name;
  WallShape shape = WallShape::kPlane;
  Vec3 point_m = Vec3::Zero();     ///< plane: a point on it; cylinder: a point on the axis
  Vec3 direction = Vec3::UnitZ();  ///< plane: unit normal pointing to the particles' side; cylinder: unit axis
  double radius_m = 0.0;           ///< cylinder radius
  bool inside = true;              ///< cylinder: particles live inside (a container) or outside (a pile)
  std::uint16_t species = 0;       ///< material of the wall, for the pair coefficients
  Vec3 velocity_m_s = Vec3::Zero();    ///< prescribed translation velocity
  double radial_velocity_m_s = 0.0;    ///< cylinder: prescribed dR/dt
  WallServo servo;
};

/// What changes during a run.
struct WallState {
  Vec3 point_m = Vec3::Zero();
  double radius_m = 0.0;
  Vec3 velocity_m_s = Vec3::Zero();
  double radial_velocity_m_s = 0.0;
  Vec3 force_N = Vec3::Zero();    ///< total force of the particles on the wall, last step
  Vec3 torque_Nm = Vec3::Zero();  ///< about point_m
  double compressive_force_N = 0; ///< plane: -F.n; cylinder inside: outward radial sum
  double moved_since_build_m = 0; ///< for the neighbor rebuild test
};

/// Geometry of a wall–sphere contact: gap (< 0 when overlapping) and the unit
/// normal pointing from the wall to the sphere centre.
struct WallGap {
  double gap_m;
  Vec3 normal;
};

WallGap wall_gap(const WallSpec& spec, const WallState& state, const Vec3& centre_m, double radius_m);

/// Velocity of the wall's surface at the contact point [m/s].
Vec3 wall_surface_velocity(const WallSpec& spec, const WallState& state, const Vec3& normal);

/// Applies the servo (if any) and integrates the wall's motion over dt.
void advance_wall(const WallSpec& spec, WallState& state, double dt_s);

}  // namespace soilunit
