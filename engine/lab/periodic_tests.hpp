// Laboratory tests in a periodic cell: isotropic compression (specimen
// packing and consolidation) and strain-controlled triaxial compression at
// constant confining stress. No walls, no membrane: the cheapest faithful
// representative volume (docs/physics.md §5).
//
// Both run on a Simulation whose domain is periodic along x, y, z with an
// axis-aligned cell; the axial direction is z. Stress is the Love–Weber
// average over the cell (measure.hpp), compression positive.
#pragma once

#include <cstdint>
#include <vector>

#include "lab/cell_servo.hpp"
#include "step/simulation.hpp"

namespace soilunit::lab {

/// Characteristic grain of the assembly, for inertial numbers.
struct GrainScale {
  double mean_diameter_m = 0;
  double mean_density_kg_m3 = 0;
};
GrainScale grain_scale(const SimModel& model, const SimState& state);

/// Strain rate at which a grain of `scale` at mean stress p has inertial
/// number I = rate d sqrt(rho / p) (GDR MiDi 2004).
double strain_rate_for_inertial_number(double inertial_number, const GrainScale& scale, double pressure_Pa);

// ---------------------------------------------------------------------------
// Isotropic compression

struct CompressionSettings {
  double pressure_Pa = 100e3;          ///< target mean = each axial stress [Pa]
  double stress_tolerance = 0.01;      ///< |sigma_aa / p - 1| allowed on every axis
  /// Mechanical stability: unbalanced-force ratio (mean |net force| over mean
  /// |contact force|) allowed at the end.
  double unbalanced_force_tolerance = 0.005;
  /// Strain-rate cap near the target, as an inertial number at the target pressure.
  double inertial_number = 1e-3;
  /// Cap multiplier while the mean stress is below 5% of the target (the
  /// loose "gas" stage, where nothing quasi-static is measured).
  double gas_rate_factor = 20.0;
  double gain = 0.05;                  ///< servo gain, see cell_servo.hpp
  std::uint64_t check_every_steps = 100;
  std::uint64_t max_steps = 2'000'000;
};

struct CompressionResult {
  bool converged = false;  ///< both criteria met before max_steps
  std::uint64_t steps = 0;
  Mat3 stress_Pa = Mat3::Zero();
  double unbalanced_force_ratio = 0;
  double kinetic_energy_J = 0;
  double wall_s = 0;
};

/// Compresses (or relaxes) the cell until every axial stress is within
/// tolerance of the target and the assembly is mechanically stable, checked
/// every check_every_steps. Leaves the cell at rest (L = 0).
CompressionResult compress_isotropically(Simulation& sim, const CompressionSettings& settings);

// ---------------------------------------------------------------------------
// Triaxial compression (periodic cell)

struct TriaxialSettings {
  double confining_Pa = 100e3;
  /// Engineering axial strain rate [1/s] (constant platen speed, as in the
  /// laboratory); 0: derived from inertial_number at the confinement.
  double axial_strain_rate_1_s = 0;
  double inertial_number = 5e-4;
  double max_axial_strain = 0.20;
  double record_every_strain = 0.001;  ///< a curve point every this much axial strain
  double gain = 0.05;                  ///< lateral servo gain
  double integral_gain = 0.02;         ///< lateral servo integral gain (cell_servo.hpp), 0: off
};

/// One point of the stress–strain curve.
struct TriaxialPoint {
  double axial_strain = 0;        ///< engineering, 1 - H/H0, compression positive
  double volumetric_strain = 0;   ///< 1 - V/V0, compression positive
  double sigma_axial_Pa = 0;      ///< sigma_zz
  double sigma_lateral_Pa = 0;    ///< (sigma_xx + sigma_yy) / 2
  double q_Pa = 0;                ///< sigma_axial - sigma_lateral
  double p_Pa = 0;                ///< (sigma_xx + sigma_yy + sigma_zz) / 3
  double void_ratio = 0;
  double coordination = 0;
  double mechanical_coordination = 0;
  double kinetic_energy_ratio = 0;  ///< kinetic / elastic contact energy
  double inertial_number = 0;
  double unbalanced_force_ratio = 0;
};

struct TriaxialRun {
  std::vector<TriaxialPoint> curve;  ///< first point: the consolidated state
  double axial_strain_rate_1_s = 0;
  std::uint64_t steps = 0;
  double wall_s = 0;
};

/// Shears a specimen already consolidated at settings.confining_Pa: z
/// strain-controlled, x and y servo-held at the confinement.
TriaxialRun shear_triaxial(Simulation& sim, const TriaxialSettings& settings);

/// Measures one curve point now (needs state.record_pair_forces).
TriaxialPoint measure_point(const Simulation& sim, const Mat3& cell0, double rate_1_s);

}  // namespace soilunit::lab
