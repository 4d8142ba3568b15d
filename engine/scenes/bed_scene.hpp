// The reference benchmark scene of bench/README.md: a granular bed
// settling under gravity on a frictional floor, periodic in x and y.
#pragma once

#include <cstdint>

#include "step/simulation.hpp"

namespace soilunit {

struct BedSceneOptions {
  std::size_t particles = 20000;
  double mu_rolling = 0.0;   ///< 0: no rolling resistance (the peers' gran/hooke/history)
  double time_step_s = 1.5e-5;
  /// The peers' laws (LAMMPS gran/hooke/history, LIGGGHTS hooke/stiffness)
  /// do not clamp the normal force, so neither does the bench by default:
  /// same physics, same settled bed (coordination 3.61 in both), fair timing.
  /// Clamped (soilunit's default elsewhere), the bed settles with ~25% more
  /// contacts (coordination 4.5) at the same porosity.
  bool clamp_normal_force = false;
  std::uint64_t seed = 12345;
};

/// Builds model and state: R = 2.5 mm, rho = 2650 kg/m^3, E = 1.724e8 Pa,
/// nu = 0.17, NormK 1, ShearK 0.9, NDAMP 0.69, TDAMP 0, mu 0.5; a jittered
/// simple-cubic lattice (18 sites per 0.1 m) filled layer by layer from
/// z = 3 mm, velocities uniform in +-0.05 m/s; box side 0.1 sqrt(N/20000) m.
struct BedScene {
  SimModel model;
  SimState state;
  double box_side_m;
};
BedScene make_bed_scene(const BedSceneOptions& options);

struct BedMeasurement {
  double surface_height_m;  ///< mean over 1 cm x 1 cm columns of the top sphere's z + R
  double porosity_bulk;     ///< from centres in 0.03 m < z < h_s - 0.03 m
  double porosity_bed;      ///< 1 - N V_p / (A h_s)
  double coordination;      ///< particle-particle contacts per particle
};
BedMeasurement measure_bed(const SimState& state, double box_side_m);

/// The bed repeated tiles x tiles times side by side in the periodic plane
/// (what `replicate tiles tiles 1` does in LAMMPS): positions wrapped into
/// each tile, velocities and spins copied, ids renumbered tile by tile, and
/// no contact history (it restarts at zero, as in the peers after
/// replicate). A settled bed of any size without settling it: the settle
/// time grows with N, the bed's depth and physics per particle do not.
SimState tile_bed(const SimState& bed, const SimModel& model, double box_side_m, int tiles);

}  // namespace soilunit
