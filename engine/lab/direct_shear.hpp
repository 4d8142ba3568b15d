// Direct shear test, ASTM D3080 as modelled in report Sec. 3.2.2–3.2.3: a
// split cylindrical box (two rigid rings with extender flanges, a floor and a
// top plate), a specimen deposited in it under gravity (deposition.hpp), a
// normal stress applied by a servo on the top plate, then a prescribed
// horizontal translation of the upper ring and the top plate while the plate
// keeps the normal stress. Shear stress = horizontal force on the moving half
// over the box's cross-section; the peaks over several normal stresses give
// the Mohr–Coulomb envelope (friction angle and cohesion intercept).
//
// Stages, each with the test-stage contact parameters and gravity:
//   1. normal loading in the unsplit box (one cylinder): the plate servo
//      brings the top stress to sigma_n and the specimen to rest;
//   2. the box splits at the loaded specimen's mid-height (the ASTM rule that
//      the split plane is at mid-height, met without iterating on the sphere
//      count as the report had to) and the upper half slides along +x.
// The split is a new model: the wall contacts' tangential history restarts
// there (the particle pairs keep theirs).
#pragma once

#include <cstdint>
#include <vector>

#include "lab/deposition.hpp"
#include "step/simulation.hpp"

namespace soilunit::lab {

struct DirectShearSettings {
  double normal_stress_Pa = 100e3;
  /// Shear speed from an inertial number: I = (v / h) d sqrt(rho / sigma_n)
  /// with the shear band h = 10 d (its usual thickness in granular media),
  /// i.e. v = 10 I sqrt(sigma_n / rho).
  double inertial_number = 1e-3;
  double shear_speed_m_s = 0;          ///< > 0 overrides inertial_number
  double max_displacement_m = 0;       ///< 0: 10% of the box diameter (ASTM D3080 shears to ~10%)
  double record_every_m = 0;           ///< 0: max_displacement / 200
  double flange_width_m = 0;           ///< 0: max_displacement + 4 r_max (extender plates outlast the travel)
  /// Opening between the rings, centred on the split plane (ASTM D3080
  /// opens the halves slightly before shearing); below a sphere diameter
  /// no sphere can pass it.
  double gap_m = 0;
  // Normal loading (stage 1).
  double stress_tolerance = 0.01;              ///< |sigma_plate / sigma_n - 1| allowed at the end of loading
  double unbalanced_force_tolerance = 0.005;   ///< mechanical stability at the end of loading
  double loading_inertial_number = 1e-3;       ///< caps the plate speed, as a strain rate of the specimen height
  std::uint64_t check_every_steps = 200;
  std::uint64_t max_loading_steps = 2'000'000;
};

struct ShearPoint {
  double displacement_m = 0;           ///< horizontal travel of the upper half since the split
  double shear_stress_Pa = 0;          ///< -F_x on upper ring + top plate, over pi R^2
  double shear_stress_lower_Pa = 0;    ///< F_x on lower ring + floor, over pi R^2 (equal when quasi-static)
  double normal_stress_Pa = 0;         ///< on the top plate
  double vertical_displacement_m = 0;  ///< rise of the top plate since the split (dilation > 0)
  double void_ratio = 0;               ///< in the box up to the plate
  double coordination = 0;
  double kinetic_energy_ratio = 0;     ///< grain Froude number squared, deposition.hpp
  double unbalanced_force_ratio = 0;
  double capillary_suction_Pa = 0;     ///< of the live bridges in the box (measure.hpp); 0 when dry
};

struct DirectShearTest {
  double normal_stress_Pa = 0;
  bool loading_converged = false;
  std::uint64_t loading_steps = 0;
  double loading_wall_s = 0;
  double specimen_height_m = 0;   ///< at the end of normal loading (the plate's height)
  double split_height_m = 0;      ///< half of it
  double void_ratio0 = 0;
  double shear_speed_m_s = 0;
  double max_displacement_m = 0;
  std::vector<ShearPoint> curve;  ///< first point: the loaded state at the split
  std::uint64_t shear_steps = 0;
  double shear_wall_s = 0;
  double time_step_s = 0;
  // Strength read off the curve.
  double tau_max_Pa = 0;            ///< largest recorded shear stress
  double tau_p95_Pa = 0;            ///< 95th percentile of the recorded shear stress (the report's peak, Sec. 3.2.4)
  double displacement_at_max_m = 0;
  double tau_final_Pa = 0;          ///< mean over the last 10% of the travel
  double capillary_suction_Pa = 0;  ///< mean over the shearing (measure.hpp); 0 when dry
  /// Spheres whose centre ended outside the box (outside both rings'
  /// footprints, below the floor or above the plate): 0 unless the
  /// extender flanges or the gap let one through.
  std::size_t escaped_spheres = 0;
};

/// Runs stages 1 and 2 on a copy of a specimen deposited in a cylinder of
/// box.radius_m. `model` holds the test-stage species, pairs and law (no
/// walls, no gravity: they are added here).
DirectShearTest run_direct_shear(const SimModel& model, SimState specimen, const CylinderContainer& box,
                                 double gravity_m_s2, const DirectShearSettings& settings);

/// Mohr–Coulomb envelope tau = c + sigma tan(phi), least squares over the
/// tests (one test: the secant, c = 0).
struct MohrCoulombFit {
  double phi_deg = 0;
  double cohesion_Pa = 0;
  double r_squared = 1;
};
MohrCoulombFit fit_mohr_coulomb(const std::vector<double>& normal_stress_Pa, const std::vector<double>& shear_stress_Pa);

}  // namespace soilunit::lab
