// What a periodic cell's stress servo reads of each touching pair: the pair's
// share of the normal stresses (f_a l_a, Love–Weber) and of the affine
// stiffness and dashpot viscosity of the network (k_N l_a^4 / l^2 and
// c_N l_a^4 / l^2; measure/measure.hpp, lab/cell_servo.hpp).
//
// Why here: the force stage sums these per owner as it computes the forces
// (SimState::servo_sums), so a servo that reads the stress every step does
// not sweep the pair list a second time; average_stress() sweeps with the
// same terms. One template for both, so the kernel's lanes and the sweep
// perform the same IEEE operations in the same order and give the same bits
// (FMA contraction is off for the whole project).
#pragma once

namespace soilunit {

/// Columns per owner: sum f_a l_a (a = x, y, z), then sum k_N l_a^4 / l^2,
/// then sum c_N l_a^4 / l^2.
inline constexpr int kServoColumns = 9;
inline constexpr int kServoStiffnessColumn = 3, kServoViscosityColumn = 6;

/// One pair's terms: l = x_j - x_i (+ image shift) with r2 = |l|^2 as
/// lx lx + ly ly + lz lz, f the force on j [N], k_N [N/m], c_N [N s/m].
/// T is double or a vector of doubles (GCC vector extensions).
template <class T>
[[gnu::always_inline]] inline void servo_terms(T lx, T ly, T lz, T r2, T fx, T fy, T fz, T k_n, T c_n,
                                               T (&term)[kServoColumns]) {
  term[0] = fx * lx, term[1] = fy * ly, term[2] = fz * lz;
  const T inv_l2 = 1.0 / r2;
  const T k_over_l2 = k_n * inv_l2, c_over_l2 = c_n * inv_l2;  // k_N 0 under Hertz
  const T lx4 = lx * lx * lx * lx, ly4 = ly * ly * ly * ly, lz4 = lz * lz * lz * lz;
  term[3] = k_over_l2 * lx4, term[4] = k_over_l2 * ly4, term[5] = k_over_l2 * lz4;
  term[6] = c_over_l2 * lx4, term[7] = c_over_l2 * ly4, term[8] = c_over_l2 * lz4;
}

}  // namespace soilunit
