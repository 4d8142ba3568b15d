// What a periodic cell's stress servo reads of each touching pair: the pair's
// share of the normal stresses (f_a l_a, Love–Weber) and of the affine
// stiffness and dashpot viscosity of the network (k_N l_a^4 / l^2 and
// c_N l_a^4 / l^2; measure/measure.hpp, lab/cell_servo.hpp).
//
// Why here: the force stage sums these per owner as it computes the forces
// (SimState::servo_sums), so a servo that reads the stress every step does
// not sweep the pair list a second time; average_stress() sweeps with the
// same terms. One source for both (servo_terms.inc), so the kernel's lanes and the sweep
// perform the same IEEE operations in the same order and give the same bits
// (FMA contraction is off for the whole project).
#pragma once

namespace soilunit {

/// Columns per owner: sum f_a l_a (a = x, y, z), then sum k_N l_a^4 / l^2,
/// then sum c_N l_a^4 / l^2.
inline constexpr int kServoColumns = 9;
inline constexpr int kServoStiffnessColumn = 3, kServoViscosityColumn = 6;

/// One pair's terms for one double; the batched kernel includes the same
/// source for its vectors (servo_terms.inc).
namespace servo_detail {
using V = double;
inline double splat(double a) { return a; }
#define SOILUNIT_LANES_INLINE inline
#include "model/servo_terms.inc"
#undef SOILUNIT_LANES_INLINE
}  // namespace servo_detail
using servo_detail::servo_terms;

}  // namespace soilunit
