// Stress control of a periodic cell: the walls-free boundary of the periodic
// triaxial test and of isotropic compression.
//
// Each axis of the (orthogonal) cell is either strain-rate controlled (the
// axial loading) or stress controlled (confinement). A stress-controlled axis
// strains at the rate that would close a fraction `gain` of the stress error
// in one step if the contact network deformed affinely:
//   L_aa = gain * (sigma_aa - target_a) / (C_a dt + eta_a),  |L_aa| <= max rate,
// with C_a the affine stiffness and eta_a the affine dashpot viscosity of
// average_stress() (servo_reading(): the same numbers without a second sweep
// over the pairs). eta matters: a change of strain rate changes the dashpot
// forces at once, and at NDAMP 0.7 eta/dt is ~20 C, so a servo that ignored it
// would overshoot twentyfold and chatter between +-max rate. Both are upper
// bounds (networks relax non-affinely), so the loop stays stable. Compression
// is positive for stress: a stress above target makes the cell expand.
//
// Alone, that proportional law lags under a steady load: to keep up with a
// disturbance that raises the stress by D per step it needs an error
// D (1 + eta / (C dt)) / gain, and eta / (C dt) ~ 20. In the triaxial test
// the lateral stress sat 5% above the confinement at I = 1e-3 and 20% at
// I = 4e-3 (q_peak 19% high). An integral term,
//   L_i += integral_gain * error / (C dt + eta)  (not while the rate is capped),
// carries the steady rate and removes that error; 0 turns it off (isotropic
// compression, which ends at rest, needs none).
#pragma once

#include <array>

#include "core/domain.hpp"
#include "measure/measure.hpp"

namespace soilunit::lab {

struct CellControl {
  std::array<bool, 3> stress_controlled = {true, true, true};
  Vec3 target_stress_Pa = Vec3::Zero();  ///< compression positive
  Vec3 strain_rate_1_s = Vec3::Zero();   ///< L_aa of the strain-controlled axes (< 0 shortens)
  double gain = 0.05;                    ///< fraction of the error closed per step, (0, 1]
  double integral_gain = 0.0;            ///< per step, same normalisation as gain; 0: proportional only
  double max_strain_rate_1_s = 1.0;      ///< cap on |L_aa| of a stress-controlled axis
  Vec3 integral_rate_1_s = Vec3::Zero(); ///< state of the integral term, carried between steps
};

/// Sets domain.velocity_gradient_1_s (diagonal) for the next step and
/// advances the integral term.
void steer_cell(Domain& domain, CellControl& control, const ServoReading& stress, double dt_s);

}  // namespace soilunit::lab
