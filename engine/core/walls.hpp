// Rigid boundaries: infinite planes, infinite cylinders (particles inside or
// outside) and rings (a finite open cylinder, optionally with a flat flange at
// one end: the two halves of a direct-shear box), each with prescribed motion,
// an optional servo (planes and cylinders), and a readout of the force and
// torque the particles exert on it.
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

enum class WallShape { kPlane, kCylinder, kRing };

/// A ring's extent and flange. The ring is a thin rigid shell of radius
/// WallSpec::radius_m between the axial offsets [axial_min_m, axial_max_m]
/// from WallSpec::point_m along WallSpec::direction. The optional flange is
/// the flat annulus radius_m..flange_outer_radius_m in the plane of one end
/// (the extender plates of a direct-shear box, which close the crescent the
/// two rings open when they slide apart). A sphere touches the nearest point
/// of shell and flange together (one contact, so the rim where they meet is
/// not counted twice); contact is two-sided, as for a thin shell.
struct RingGeometry {
  double axial_min_m = 0.0;
  double axial_max_m = 0.0;
  double flange_outer_radius_m = 0.0;  ///< 0: no flange; else > radius_m
  bool flange_at_max = false;          ///< flange in the plane of axial_max_m (else axial_min_m)
};

/// Servo: drives the wall's normal (plane) or radial (cylinder) velocity so the
/// compressive force the particles exert approaches a target, capped at
/// max_speed_m_s. Two laws:
///  - fixed gain: v = gain * (target - measured) pressure error;
///  - stiffness-scaled (stiffness_fraction > 0): each step the wall moves
///    that fraction of the way to cancelling the error of the contacts'
///    spring force, v = f (F_target - sum k_N delta) / (sum k_N dt)
///    (Itasca's servo). The contacts are the stiffest path, so the loop is
///    stable for f < 1 however stiff the grains, and the springs' force does
///    not answer the wall's speed at once as the dashpots' does. A fixed gain
///    that is stable for steel is too slow to follow a dilating soil. With no
///    contact the wall approaches at the cap.
struct WallServo {
  bool enabled = false;
  double target_pressure_Pa = 0.0;  ///< compressive, > 0
  double area_m2 = 0.0;             ///< plane: loaded area; cylinder: 0 -> 2 pi r height_m
  double height_m = 0.0;            ///< cylinder only: loaded height
  double gain_m_per_s_Pa = 0.0;     ///< fixed gain: velocity per pressure error [m/(s Pa)], > 0
  double stiffness_fraction = 0.0;  ///< > 0: the stiffness-scaled law with this f, in (0, 1)
  double max_speed_m_s = 0.0;       ///< cap on the servo speed, > 0
};

struct WallSpec {
  std::string name;
  WallShape shape = WallShape::kPlane;
  Vec3 point_m = Vec3::Zero();     ///< plane: a point on it; cylinder: a point on the axis
  Vec3 direction = Vec3::UnitZ();  ///< plane: unit normal pointing to the particles' side; cylinder: unit axis
  double radius_m = 0.0;           ///< cylinder or ring radius
  RingGeometry ring;               ///< kRing only
  bool inside = true;              ///< cylinder: particles live inside (a container) or outside (a pile)
  std::uint16_t species = 0;       ///< material of the wall, for the pair coefficients
  /// Prescribed translation velocity; a servoed plane keeps its tangential
  /// part (a direct-shear top plate slides with the upper ring).
  Vec3 velocity_m_s = Vec3::Zero();
  double radial_velocity_m_s = 0.0;    ///< cylinder: prescribed dR/dt
  WallServo servo;
  /// Bit s set: particles of species s pass through this wall (a triaxial
  /// platen touches the grains with its face and the membrane with its side).
  std::uint64_t transparent_to_species = 0;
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
  double contact_stiffness_N_m = 0; ///< sum of the linear k_N of the touching contacts, last step (0 under Hertz)
  double elastic_compressive_force_N = 0; ///< sum of the normal springs' k_N delta (0 under Hertz)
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
