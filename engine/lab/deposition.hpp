// Gravity deposition into a rigid cylinder (report Sec. 3.4.1): a random gas
// of spheres at rest inside the vessel falls under gravity onto the floor and
// settles with the packing-stage contact parameters; the packing friction and
// damping are the knobs for the void ratio (Table 3.4.1.1).
//
// The vessel is a flat floor at z = 0 and an infinite rigid cylinder of the
// container's radius about the z axis (taller than any gas it holds: the
// nominal height is only compared with the settled one). The same deposited
// specimen fills a direct-shear box of that radius (direct_shear.hpp).
#pragma once

#include <cstdint>
#include <functional>

#include "step/simulation.hpp"

namespace soilunit::lab {

struct CylinderContainer {
  double radius_m = 0.05;   ///< the report's 100 mm diameter vessel
  double height_m = 0.20;   ///< nominal height, 200 mm; reported against the settled height
};

/// Stop rule of the deposition: mechanically stable and at rest, checked
/// every check_every_steps once the gas has had time to fall its own height.
struct DepositionSettings {
  double gravity_m_s2 = 9.81;  ///< along -z
  /// Unbalanced-force ratio (mean |net force, gravity included| over mean
  /// |contact force|) allowed at the end.
  double unbalanced_force_tolerance = 0.005;
  /// Translational kinetic energy allowed at the end, as the squared grain
  /// Froude number 2 KE / sum(m g d): the mean v^2 / (g d). 1e-6: grains
  /// move slower than a thousandth of sqrt(g d) (0.2 mm/s for 5 mm grains).
  /// Spin is left out: a sphere spinning about its contact normal meets no
  /// resistance in this contact model (no twisting torque) and keeps its spin
  /// in a packing at rest (measured: UFR 1e-11 with the total kinetic
  /// energy still at 3e-6 after 1M steps of a steel-sphere deposition).
  double kinetic_energy_tolerance = 1e-6;
  std::uint64_t check_every_steps = 500;
  std::uint64_t max_steps = 5'000'000;
  /// Start the checks once the grains have moved (the kinetic-energy ratio
  /// has exceeded ten times its tolerance) instead of after the fall time of
  /// the highest sphere: a body that starts packed (assembly/body.hpp) has
  /// nothing to fall, and at rest before gravity loads it would pass both.
  bool wait_for_motion = false;
  /// Check from the first chunk on (a body already at rest when it starts).
  bool check_at_once = false;
};

struct DepositionResult {
  bool converged = false;  ///< both criteria met before max_steps
  std::uint64_t steps = 0;
  double unbalanced_force_ratio = 0;
  double kinetic_energy_ratio = 0;  ///< 2 KE_translational / sum(m g d)
  double wall_s = 0;
};

/// Called after every check of the stop rule with the result so far (a
/// long settle's progress; it must not touch the simulation).
using DepositionObserver = std::function<void(const DepositionResult&)>;

/// The vessel's walls (floor, then cylinder) for a model; `species` is the
/// wall material (the pair coefficients of that species apply).
std::vector<WallSpec> cylinder_container_walls(const CylinderContainer& container, std::uint16_t species);

/// Runs the deposition until the stop rule holds. The model must have the
/// container's walls and gravity (-z, settings.gravity_m_s2).
DepositionResult deposit_under_gravity(Simulation& sim, const DepositionSettings& settings,
                                       const DepositionObserver& observe = {});

/// 2 KE_translational / sum(m |g| d): the mean squared grain Froude number (0 without gravity).
double grain_froude_squared(const SimModel& model, const SimState& state);

/// Height of a settled specimen above the floor: the top of its highest sphere [m].
double specimen_height_m(const SimState& state);
/// A vessel's cross-section for the surface height: the rectangle
/// [-half_x_m, half_x_m] x [-half_y_m, half_y_m], or the circle of radius
/// half_x_m inside it (round); `walled`: side walls bound it (else periodic).
struct Footprint {
  double half_x_m = 0;
  double half_y_m = 0;
  bool round = true;
  bool walled = true;
};
/// Mean height of the free surface [m]: the top of the highest sphere in each
/// cell of a grid (cells about two mean diameters wide) over the footprint,
/// averaged over the cells whose centre keeps a mean diameter d from the side
/// walls (R - d in a cylinder). A levelled surface; the highest sphere alone
/// overstates the height by about a diameter.
double surface_height_m(const SimState& state, const Footprint& footprint);
/// The same in a cylinder of radius_m about the z axis.
double surface_height_m(const SimState& state, double radius_m);

/// Volume of a sphere (centre height z_m, radius r_m) between the planes
/// z = a_m and z = b_m [m^3].
double sphere_volume_in_slab_m3(double z_m, double r_m, double a_m, double b_m);

/// Void ratios of a specimen in a cylinder of radius_m.
struct CylinderVoidRatio {
  double bulk = 0;  ///< pi R^2 H / V_solid - 1 with H the mean surface height
  /// In the slab from two mean diameters above the floor to two below the
  /// mean surface, the spheres' volume cut exactly by the slab's planes:
  /// the packing's own state, free of the floor and surface layers (the
  /// container wall stays in, as in any vessel).
  double core = 0;
  double surface_height_m = 0;
};
CylinderVoidRatio cylinder_void_ratio(const SimState& state, double radius_m);

}  // namespace soilunit::lab
