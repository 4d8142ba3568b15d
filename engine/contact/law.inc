// The contact law's sub-models, written once for a lane type V of one or
// more doubles (docs/physics.md §2). Included once per lane type, inside a
// namespace that first defines V, its mask M, and the primitives below, plus
// SOILUNIT_LANES_INLINE (the functions' attributes). No include guard: that
// is the point. The instances:
//   - engine/contact/kernels.hpp: one double (V = double, M = bool), used by
//     the scalar pair kernel, the wall kernel, the measurements and the tests;
//   - engine/forces/pair_batch_simd.hpp: four (AVX2) and eight (AVX-512)
//     doubles, used by the batched pair kernel.
// Every instance performs the same IEEE operations in the same order (no FMA
// contraction anywhere in the project), so all give the same bits; branches
// are selects, and a lane's result never depends on another lane's.
//
// Primitives each instance provides: splat(double), vsqrt, vabs,
// select(M, a, b) (a where the mask is set), both(M, M), greater, less, equal
// (ordered: false for NaN), not_equal (unordered: true for NaN), none(M) (no
// lane set), and skip_if_none(M): true where the caller may skip work that
// only the masked lanes need because none is set (one double: a branch; a
// vector: never, the work costs less than a mispredicted branch).
//
// Conventions: n is the unit normal from i to j; "relative" means j relative
// to i; a force is the force on j, a torque the torque on i. delta > 0 is
// overlap.

/// Linear normal stiffness of Eqn 2.4.1.1 from the per-particle factors
/// K_i R_i and K_j R_j [N/m]: NormK * KR_i KR_j / (KR_i + KR_j) where NormK
/// > 0, else |NormK| (absolute_kn_N_m).
SOILUNIT_LANES_INLINE V linear_normal_stiffness(V norm_k_factor, V absolute_kn_N_m, V bulk_radius_i,
                                                V bulk_radius_j) {
  return select(greater(norm_k_factor, splat(0.0)),
                norm_k_factor * bulk_radius_i * bulk_radius_j / (bulk_radius_i + bulk_radius_j), absolute_kn_N_m);
}

/// Damping coefficient c = 2 DAMP sqrt(m_eff k) (Eqn 2.4.1.14); two_damp = 2 DAMP.
/// Without damping in any lane, no square root (0 times a finite root is the same +0).
SOILUNIT_LANES_INLINE V dashpot(V two_damp, V effective_mass_kg, V stiffness_N_m) {
  if (none(not_equal(two_damp, splat(0.0)))) return splat(0.0);
  return two_damp * vsqrt(effective_mass_kg * stiffness_N_m);
}

/// Spring–dashpot normal force magnitude (positive = repulsive) for overlap
/// delta [m] and overlap rate delta_dot [m/s]; clamped so it never attracts.
SOILUNIT_LANES_INLINE V normal_force(V k_N, V c_N, V delta, V delta_dot, bool clamp) {
  const V f = k_N * delta + c_N * delta_dot;
  return clamp ? select(less(f, splat(0.0)), splat(0.0), f) : f;
}

/// Hertz contact (Sec. 2.4.2): a = sqrt(R* delta); F = 4/3 E* a delta;
/// tangent stiffness dF/ddelta = 2 E* a; Mindlin no-slip tangential stiffness 8 G* a.
struct HertzStiffness {
  V force_N;
  V normal_tangent_N_m;
  V tangential_N_m;
};
SOILUNIT_LANES_INLINE HertzStiffness hertz_mindlin(V e_star_Pa, V g_star_Pa, V r_star_m, V delta) {
  const V a = vsqrt(r_star_m * delta);
  return {splat(4.0 / 3.0) * e_star_Pa * a * delta, splat(2.0) * e_star_Pa * a, splat(8.0) * g_star_Pa * a};
}

/// Rotates a history vector h into the tangent plane of the current normal n
/// while keeping its length (the contact frame turns with the pair). In place.
SOILUNIT_LANES_INLINE void rotate_into_plane(V& hx, V& hy, V& hz, V nx, V ny, V nz) {
  const V zero = splat(0.0);
  const V before2 = hx * hx + hy * hy + hz * hz;
  const V dot = hx * nx + hy * ny + hz * nz;
  const V px = hx - dot * nx, py = hy - dot * ny, pz = hz - dot * nz;
  const V after2 = px * px + py * py + pz * pz;
  const V scale = vsqrt(before2 / after2);
  const M unchanged = equal(before2, zero), unscaled = equal(after2, zero);
  hx = select(unchanged, hx, select(unscaled, px, px * scale));
  hy = select(unchanged, hy, select(unscaled, py, py * scale));
  hz = select(unchanged, hz, select(unscaled, pz, pz * scale));
}

/// Scales (x, y, z) down to length `limit` where it is longer (the Coulomb
/// caps below); returns the lanes that were capped.
SOILUNIT_LANES_INLINE M cap_length(V limit, V& x, V& y, V& z) {
  const V zero = splat(0.0);
  const V length2 = x * x + y * y + z * z;
  const M capped = greater(length2, limit * limit);
  if (skip_if_none(capped)) return capped;
  const V scale = select(greater(length2, zero), limit / vsqrt(length2), zero);
  x = select(capped, x * scale, x);
  y = select(capped, y * scale, y);
  z = select(capped, z * scale, z);
  return capped;
}

/// Incremental tangential spring with dashpot and Coulomb truncation
/// (Eqns 2.3.3.6–2.3.3.7, Cundall & Strack). limit_N >= 0 is mu |F_N|: with
/// the clamp off, the dashpot can make F_N attractive, and the limit then
/// follows its magnitude (as LAMMPS does). The spring displacement s has
/// already been rotated and incremented by v_t dt. Returns the tangential
/// force on j in (fx, fy, fz); when sliding, s is reset so that the spring
/// alone would give the truncated force minus the dashpot part.
SOILUNIT_LANES_INLINE void tangential_force(V k_T, V c_T, V limit_N, V& sx, V& sy, V& sz, V vtx, V vty, V vtz,
                                            V& fx, V& fy, V& fz) {
  fx = -k_T * sx - c_T * vtx;
  fy = -k_T * sy - c_T * vty;
  fz = -k_T * sz - c_T * vtz;
  const M sliding = cap_length(limit_N, fx, fy, fz);
  if (skip_if_none(sliding)) return;
  const M reset = both(sliding, greater(k_T, splat(0.0)));
  sx = select(reset, -(fx + c_T * vtx) / k_T, sx);
  sy = select(reset, -(fy + c_T * vty) / k_T, sy);
  sz = select(reset, -(fz + c_T * vtz) / k_T, sz);
}

/// Elastic–plastic rolling resistance (Eqns 2.1.7.3–2.1.7.5): the rolling
/// angle theta (rad, tangent plane) has been rotated and incremented by the
/// rolling part of (w_i - w_j) dt. Torque on i is -k_T R_eff^2 theta, capped
/// at mu_r F_N R_eff, i.e. the rolling displacement R_eff |theta| is elastic up
/// to mu_r F_N / k_T. Returns the torque on i; theta is truncated when slipping.
SOILUNIT_LANES_INLINE void rolling_torque(V k_T, V r_eff_m, V limit_Nm, V& ax, V& ay, V& az, V& mx, V& my, V& mz) {
  const V k_roll = k_T * r_eff_m * r_eff_m;  // [N m / rad]
  mx = -k_roll * ax;
  my = -k_roll * ay;
  mz = -k_roll * az;
  const M slipping = cap_length(limit_Nm, mx, my, mz);
  if (skip_if_none(slipping)) return;
  const M reset = both(slipping, greater(k_roll, splat(0.0)));
  ax = select(reset, -mx / k_roll, ax);
  ay = select(reset, -my / k_roll, ay);
  az = select(reset, -mz / k_roll, az);
}

// ---- The sub-models as a contact uses them ---------------------------------
// One definition each, for pairs and walls and every lane width: the pair
// kernels (forces/pair_kernel.hpp, forces/pair_batch_lanes.inc) and the wall
// kernel (forces/forces.cpp) differ only in how they form the contact's
// kinematics and where they put the results.

/// The normal force and the tangential spring and dashpot of one contact.
struct NormalResult {
  V f_n;  ///< normal force magnitude [N], repulsive positive
  V k_t;  ///< tangential stiffness [N/m]
  V c_t;  ///< tangential dashpot [N s/m]
  V k_n;  ///< the linear law's k_N [N/m] (0 under Hertz), for recorded loads
  V c_n;  ///< the linear law's c_N [N s/m] (0 under Hertz)
};

/// The report's linear law (Eqns 2.4.1.1, 2.4.1.2, 2.4.1.14): k_N from the
/// bulk radii K R, k_T = ShearK k_N, both dashpots at 2 DAMP sqrt(m_eff k).
/// vn is the normal relative velocity (> 0 separating).
SOILUNIT_LANES_INLINE NormalResult linear_normal(V norm_k_factor, V absolute_kn_N_m, V shear_k, V two_ndamp,
                                                 V two_tdamp, V bulk_radius_i, V bulk_radius_j, V m_eff_kg, V delta,
                                                 V vn, bool clamp) {
  const V k_n = linear_normal_stiffness(norm_k_factor, absolute_kn_N_m, bulk_radius_i, bulk_radius_j);
  const V c_n = dashpot(two_ndamp, m_eff_kg, k_n);
  const V k_t = shear_k * k_n;
  return {normal_force(k_n, c_n, delta, -vn, clamp), k_t, dashpot(two_tdamp, m_eff_kg, k_t), k_n, c_n};
}

/// The Hertz–Mindlin law (Sec. 2.4.2–2.4.3), dashpots on the tangent stiffnesses.
SOILUNIT_LANES_INLINE NormalResult hertz_normal(V e_star_Pa, V g_star_Pa, V two_ndamp, V two_tdamp, V r_star_m,
                                                V m_eff_kg, V delta, V vn, bool clamp) {
  const HertzStiffness hm = hertz_mindlin(e_star_Pa, g_star_Pa, r_star_m, delta);
  V f_n = hm.force_N - dashpot(two_ndamp, m_eff_kg, hm.normal_tangent_N_m) * vn;
  if (clamp) f_n = select(less(f_n, splat(0.0)), splat(0.0), f_n);
  const V k_t = hm.tangential_N_m;
  return {f_n, k_t, dashpot(two_tdamp, m_eff_kg, k_t), splat(0.0), splat(0.0)};
}

/// One step of the tangential history: the spring s turned into the tangent
/// plane of n, stretched by v_t dt, then the Coulomb-capped force at mu |F_N|
/// (tangential_force). Updates s; returns the tangential force on j.
SOILUNIT_LANES_INLINE void tangential_step(const NormalResult& normal, V mu, V& sx, V& sy, V& sz, V nx, V ny, V nz,
                                           V vtx, V vty, V vtz, V dt, V& fx, V& fy, V& fz) {
  rotate_into_plane(sx, sy, sz, nx, ny, nz);
  sx += vtx * dt, sy += vty * dt, sz += vtz * dt;
  tangential_force(normal.k_t, normal.c_t, mu * vabs(normal.f_n), sx, sy, sz, vtx, vty, vtz, fx, fy, fz);
}

/// One step of the rolling history: the rolling angle turned into the tangent
/// plane of n, advanced by the rolling velocity w (w_i - w_j without its
/// normal, twisting part) times dt, then the capped torque at mu_r |F_N|
/// R_eff (rolling_torque). Updates the angle; returns the torque on i.
SOILUNIT_LANES_INLINE void rolling_step(const NormalResult& normal, V mu_rolling, V r_eff_m, V& ax, V& ay, V& az,
                                        V nx, V ny, V nz, V wx, V wy, V wz, V dt, V& mx, V& my, V& mz) {
  rotate_into_plane(ax, ay, az, nx, ny, nz);
  ax += wx * dt, ay += wy * dt, az += wz * dt;
  rolling_torque(normal.k_t, r_eff_m, mu_rolling * vabs(normal.f_n) * r_eff_m, ax, ay, az, mx, my, mz);
}

/// Kinematics of a sphere pair in contact, from the branch vector d = x_j -
/// x_i (with r2 = |d|^2), the radii, and both spheres' velocities; with
/// Affine, the relative velocity includes the cell's flow L d.
struct PairKinematics {
  V nx, ny, nz;       ///< unit normal i -> j
  V delta;            ///< overlap [m]
  V arm_i, arm_j;     ///< lever arms to the contact point [m]
  V vn;               ///< normal relative velocity [m/s], > 0 separating
  V vtx, vty, vtz;    ///< tangential relative velocity of the contact point [m/s]
};
template <bool Affine>
SOILUNIT_LANES_INLINE PairKinematics pair_kinematics(V dx, V dy, V dz, V r2, V ri, V rj, V vix, V viy, V viz, V wix,
                                                     V wiy, V wiz, V vjx, V vjy, V vjz, V wjx, V wjy, V wjz,
                                                     const Mat3& velocity_gradient) {
  PairKinematics k;
  const V r = vsqrt(r2);
  const V inv_r = splat(1.0) / r;
  k.nx = dx * inv_r, k.ny = dy * inv_r, k.nz = dz * inv_r;
  k.delta = (ri + rj) - r;
  k.arm_i = ri - splat(0.5) * k.delta, k.arm_j = rj - splat(0.5) * k.delta;
  V vrx = vjx - vix, vry = vjy - viy, vrz = vjz - viz;
  if constexpr (Affine) {
    // Row by row, left to right: (g0 dx + g1 dy) + g2 dz, the order of
    // Eigen's 3x3 product in this build (the scalar kernel used Eigen before
    // this file; Determinism.SimdKernelSameBitsAsScalar with a full L holds).
    const Mat3& g = velocity_gradient;
    vrx += splat(g(0, 0)) * dx + splat(g(0, 1)) * dy + splat(g(0, 2)) * dz;
    vry += splat(g(1, 0)) * dx + splat(g(1, 1)) * dy + splat(g(1, 2)) * dz;
    vrz += splat(g(2, 0)) * dx + splat(g(2, 1)) * dy + splat(g(2, 2)) * dz;
  }
  // Contact-point velocity of j relative to i: v_rel - (a_i w_i + a_j w_j) x n.
  const V sx = k.arm_i * wix + k.arm_j * wjx;
  const V sy = k.arm_i * wiy + k.arm_j * wjy;
  const V sz = k.arm_i * wiz + k.arm_j * wjz;
  const V vcx = vrx - (sy * k.nz - sz * k.ny);
  const V vcy = vry - (sz * k.nx - sx * k.nz);
  const V vcz = vrz - (sx * k.ny - sy * k.nx);
  k.vn = vrx * k.nx + vry * k.ny + vrz * k.nz;
  k.vtx = vcx - k.vn * k.nx, k.vty = vcy - k.vn * k.ny, k.vtz = vcz - k.vn * k.nz;
  return k;
}

/// The rolling velocity of a pair, w_i - w_j without its part along n
/// (twisting is not resisted).
SOILUNIT_LANES_INLINE void pair_rolling_velocity(V wix, V wiy, V wiz, V wjx, V wjy, V wjz, V nx, V ny, V nz, V& wx,
                                                 V& wy, V& wz) {
  wx = wix - wjx, wy = wiy - wjy, wz = wiz - wjz;
  const V wn = wx * nx + wy * ny + wz * nz;
  wx -= wn * nx, wy -= wn * ny, wz -= wn * nz;
}
