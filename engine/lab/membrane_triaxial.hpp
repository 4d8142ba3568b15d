// Triaxial compression of a cylindrical specimen between rigid plates in a
// flexible membrane of bonded spheres (report Sec. 3.3.2–3.3.3, ASTM D2850):
// the apparatus the report used, next to the wall-free periodic cell
// (periodic_tests.hpp) that the calibrator uses.
//
// Stages, with the test-stage contact parameters and no gravity (as the
// periodic cell, so the two tests differ only in their boundaries):
//   1. the specimen is mapped into the chamber: a periodic specimen has a
//      cylinder of the chosen height-to-diameter ratio carved out of its
//      middle (the spheres whose centres lie in it; the core keeps the
//      packing's density and fabric), a cylinder-deposited one is taken whole;
//      then it is squeezed to its own mean stress in a rigid mould (plates
//      and a cylinder, all servo-held), so its outer layer settles smooth;
//   2. the mould goes and the membrane takes its place (membrane.hpp); the
//      cell pressure rises from the mould's to the confinement over the time
//      the consolidation rate takes to strain the specimen 1%, while the top
//      plate is servo-held at the same stress; done when the plate stress is
//      within tolerance and the assembly is at rest (unbalanced-force ratio);
//   3. shearing: the top plate moves down at a constant speed (strain
//      control), the cell pressure stays, the bottom plate is fixed.
// Stresses: sigma_3 is the grains' lateral stress, the cell pressure times
// the measured ratio of the membrane's push on the grains to the pressure's
// load on it, relative to that ratio on the slack sleeve after consolidation
// (a barrel's hoop tension adds to it: the membrane correction a laboratory
// estimates); sigma_1 is the grains' force on the top plate over the mean
// cross-section
// V/H (ASTM D2850's area correction), V the volume inside the surface through
// the membrane spheres' centres, on which the pressure acts. The membrane
// runs past the plates' faces over their sides (platens) without touching
// the faces: the plate force is the grains' alone, as a load cell's is.
// Void ratio: V less the grains and the membrane spheres' inner halves.
#pragma once

#include <cstdint>
#include <vector>

#include "lab/membrane.hpp"
#include "lab/periodic_tests.hpp"
#include "lab/specimen.hpp"
#include "step/simulation.hpp"

namespace soilunit::lab {

struct MembraneTriaxialSettings {
  MembraneSpec membrane;
  double height_to_diameter = 2.0;  ///< of a cylinder carved from a periodic specimen (ASTM D2850: 2 to 2.5)
  double stress_tolerance = 0.01;            ///< |sigma_plate / sigma_3 - 1| allowed at the end of consolidation
  double unbalanced_force_tolerance = 0.005;
  double consolidation_inertial_number = 1e-3;  ///< sets the pressure ramp and caps the plate's speed
  std::uint64_t check_every_steps = 200;
  std::uint64_t max_consolidation_steps = 2'000'000;
};

/// The part of a periodic specimen (axis-aligned cell) in the largest
/// cylinder of the given height-to-diameter ratio centred in the cell, axis z:
/// the spheres whose centres lie within it, moved so that the axis is
/// x = y = 0 and the lowest sphere touches z = 0, renumbered 0.. in id order,
/// at rest, with no contacts, in a non-periodic domain. radius_m returns the
/// radius of the cylinder that touches the outermost sphere.
SimState carve_cylinder(const SimState& periodic, double height_to_diameter, double& radius_m);

struct MembraneTriaxialTest {
  double confining_Pa = 0;
  double mould_pressure_Pa = 0;     ///< the mapping's squeeze in the rigid mould (the specimen's own mean stress)
  CompressionResult mould;          ///< that squeeze: steps, stresses (radial, radial, axial), UFR
  CompressionResult consolidation;  ///< steps, stress (sigma_zz of the plate; lateral = cell pressure), UFR, wall
  double void_ratio0 = 0;           ///< from the membrane volume, after consolidation
  double relative_density0 = 0;
  TriaxialRun run;                  ///< curve as the periodic test's; sigma_lateral as measured at the membrane
  double time_step_s = 0;
  std::size_t specimen_spheres = 0;
  std::size_t membrane_spheres = 0;
  double specimen_radius_m = 0;     ///< inner radius of the membrane as built
  double specimen_height_m = 0;     ///< after consolidation
  double sheet_stiffness_N_m = 0;   ///< membrane.hpp
  /// Largest |F_bottom / F_top - 1| of the grains' plate forces over the
  /// curve after 1% strain: the specimen's axial balance (quasi-static check).
  double max_plate_force_mismatch = 0;
  /// The lateral-stress ratio (membrane push over pressure load) measured on
  /// the slack sleeve after consolidation, which calibrates it (sigma_3 = p there).
  double slack_lateral_ratio = 1;
  std::vector<RingProfile> profile_consolidated, profile_final;  ///< the barrel
  SimState consolidated_state, final_state;  ///< for VTK snapshots (membrane included)
};

/// `model` holds the test-stage species, pairs and law (no walls, no gravity,
/// no membrane: they are added here). The specimen is periodic (carved) or
/// deposited in a cylinder of radius container_radius_m (taken whole).
MembraneTriaxialTest run_membrane_triaxial(const SimModel& model, const SimState& specimen,
                                           double container_radius_m, double confining_Pa,
                                           const MembraneTriaxialSettings& settings, const TriaxialSettings& shear,
                                           const VoidRatioBounds& bounds);

}  // namespace soilunit::lab
