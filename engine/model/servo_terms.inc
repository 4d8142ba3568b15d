// One touching pair's servo terms (model/servo_terms.hpp), written once for
// a lane type V of one or more doubles and included once per lane type, as
// contact/law.inc is: model/servo_terms.hpp for one double (the measurements
// and the scalar kernels), forces/pair_batch_simd.hpp for four and eight
// (each copy compiled for its instruction set). The includer defines V,
// splat(double) and SOILUNIT_LANES_INLINE. No include guard: that is the point.

/// l = x_j - x_i (+ image shift) with r2 = |l|^2 as lx lx + ly ly + lz lz,
/// f the force on j [N], k_N [N/m], c_N [N s/m] (both 0 under Hertz).
SOILUNIT_LANES_INLINE void servo_terms(V lx, V ly, V lz, V r2, V fx, V fy, V fz, V k_n, V c_n,
                                       V (&term)[kServoColumns]) {
  term[0] = fx * lx, term[1] = fy * ly, term[2] = fz * lz;
  const V inv_l2 = splat(1.0) / r2;
  const V k_over_l2 = k_n * inv_l2, c_over_l2 = c_n * inv_l2;
  const V lx4 = lx * lx * lx * lx, ly4 = ly * ly * ly * ly, lz4 = lz * lz * lz * lz;
  term[3] = k_over_l2 * lx4, term[4] = k_over_l2 * ly4, term[5] = k_over_l2 * lz4;
  term[6] = c_over_l2 * lx4, term[7] = c_over_l2 * ly4, term[8] = c_over_l2 * lz4;
}
