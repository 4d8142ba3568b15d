// The pair kernel four contacts at a time (AVX2), for the linear law
// without capillary bridges: the scenes of calibration and of the benchmarks.
//
// Why: the scalar kernel's cost is latency, not arithmetic. Each contact is
// one long dependent chain (sqrt, divide, projection, sqrt, divide, compare,
// sqrt, divide), and the unpredictable "touching?" and "sliding?" branches
// flush the pipeline between chains, so little of one contact overlaps the
// next. Here a block of candidates is first sorted into apart and touching
// without a branch on the outcome, then the touching ones are evaluated four
// per vector with the branches turned into selects, then the results are
// summed in pair order.
//
// Same bits as the scalar kernel (pair_kernel.hpp): every lane performs the
// scalar kernel's operations in its order (IEEE add, multiply, divide and
// sqrt are correctly rounded, and no fused multiply-add is enabled here), and
// the sums are accumulated in the same ascending pair order. A unit test
// compares the two paths bit for bit (Determinism.*SimdKernel*).
//
// Only compiled for, and only called on, processors with AVX2: every
// function here carries the target attribute and the caller checks the CPU
// at run time (forces.cpp), so the rest of the engine stays baseline x86-64.
#pragma once

#if defined(__x86_64__) && defined(__GNUC__)
#define SOILUNIT_HAVE_AVX2_KERNEL 1

#include <immintrin.h>

#include <algorithm>
#include <cstdint>

#include "forces/pair_kernel.hpp"

namespace soilunit::forces_detail {

#define SOILUNIT_AVX2_INLINE [[gnu::target("avx2"), gnu::always_inline]] inline

using V4 = __m256d;

SOILUNIT_AVX2_INLINE V4 splat(double a) { return _mm256_set1_pd(a); }
SOILUNIT_AVX2_INLINE V4 lanes_of(const double* column, const std::uint32_t* index) {
  return V4{column[index[0]], column[index[1]], column[index[2]], column[index[3]]};
}
SOILUNIT_AVX2_INLINE V4 vsqrt(V4 a) { return _mm256_sqrt_pd(a); }
SOILUNIT_AVX2_INLINE V4 vabs(V4 a) { return _mm256_andnot_pd(_mm256_set1_pd(-0.0), a); }
/// mask ? a : b, lane by lane (mask lanes all ones or all zeros).
SOILUNIT_AVX2_INLINE V4 select(V4 mask, V4 a, V4 b) { return _mm256_blendv_pd(b, a, mask); }
SOILUNIT_AVX2_INLINE V4 both(V4 a, V4 b) { return _mm256_and_pd(a, b); }
// Ordered comparisons are false for NaN, as the scalar operators are.
SOILUNIT_AVX2_INLINE V4 greater(V4 a, V4 b) { return _mm256_cmp_pd(a, b, _CMP_GT_OQ); }
SOILUNIT_AVX2_INLINE V4 less(V4 a, V4 b) { return _mm256_cmp_pd(a, b, _CMP_LT_OQ); }
SOILUNIT_AVX2_INLINE V4 equal(V4 a, V4 b) { return _mm256_cmp_pd(a, b, _CMP_EQ_OQ); }

/// Four 4-double records (rows) to four columns.
SOILUNIT_AVX2_INLINE void transpose(V4 r0, V4 r1, V4 r2, V4 r3, V4& c0, V4& c1, V4& c2, V4& c3) {
  const V4 t0 = _mm256_unpacklo_pd(r0, r1), t1 = _mm256_unpackhi_pd(r0, r1);
  const V4 t2 = _mm256_unpacklo_pd(r2, r3), t3 = _mm256_unpackhi_pd(r2, r3);
  c0 = _mm256_permute2f128_pd(t0, t2, 0x20), c1 = _mm256_permute2f128_pd(t1, t3, 0x20);
  c2 = _mm256_permute2f128_pd(t0, t2, 0x31), c3 = _mm256_permute2f128_pd(t1, t3, 0x31);
}

/// The velocity records (packed_particles.hpp) of four particles, as columns.
struct VelocityLanes {
  V4 vx, vy, vz, wx, wy, wz, inv_mass;
};
SOILUNIT_AVX2_INLINE VelocityLanes velocity_lanes(const double* vel, const Index* p) {
  VelocityLanes out;
  V4 unused;
  transpose(_mm256_loadu_pd(vel + kVelStride * p[0]), _mm256_loadu_pd(vel + kVelStride * p[1]),
            _mm256_loadu_pd(vel + kVelStride * p[2]), _mm256_loadu_pd(vel + kVelStride * p[3]), out.vx, out.vy,
            out.vz, out.wx);
  transpose(_mm256_loadu_pd(vel + kVelStride * p[0] + 4), _mm256_loadu_pd(vel + kVelStride * p[1] + 4),
            _mm256_loadu_pd(vel + kVelStride * p[2] + 4), _mm256_loadu_pd(vel + kVelStride * p[3] + 4), out.wy,
            out.wz, out.inv_mass, unused);
  return out;
}

/// contact::rotate_into_plane, four lanes.
SOILUNIT_AVX2_INLINE void rotate_into_plane(V4& hx, V4& hy, V4& hz, V4 nx, V4 ny, V4 nz) {
  const V4 zero = splat(0.0);
  const V4 before2 = hx * hx + hy * hy + hz * hz;
  const V4 dot = hx * nx + hy * ny + hz * nz;
  const V4 px = hx - dot * nx, py = hy - dot * ny, pz = hz - dot * nz;
  const V4 after2 = px * px + py * py + pz * pz;
  const V4 scale = vsqrt(before2 / after2);
  const V4 unchanged = equal(before2, zero), unscaled = equal(after2, zero);
  hx = select(unchanged, hx, select(unscaled, px, px * scale));
  hy = select(unchanged, hy, select(unscaled, py, py * scale));
  hz = select(unchanged, hz, select(unscaled, pz, pz * scale));
}

/// Scales (x, y, z) down to length `limit` where it is longer (the Coulomb
/// cap of contact::tangential_force and contact::rolling_torque, same
/// operations); returns the lanes that were capped.
SOILUNIT_AVX2_INLINE V4 cap_length(V4 limit, V4& x, V4& y, V4& z) {
  const V4 zero = splat(0.0);
  const V4 length2 = x * x + y * y + z * z;
  const V4 capped = greater(length2, limit * limit);
  const V4 scale = select(greater(length2, zero), limit / vsqrt(length2), zero);
  x = select(capped, x * scale, x);
  y = select(capped, y * scale, y);
  z = select(capped, z * scale, z);
  return capped;
}

/// contact::tangential_force, four lanes.
SOILUNIT_AVX2_INLINE void tangential_force(V4 k_T, V4 c_T, V4 limit_N, V4& sx, V4& sy, V4& sz, V4 vtx, V4 vty,
                                           V4 vtz, V4& fx, V4& fy, V4& fz) {
  const V4 zero = splat(0.0);
  fx = -k_T * sx - c_T * vtx;
  fy = -k_T * sy - c_T * vty;
  fz = -k_T * sz - c_T * vtz;
  const V4 sliding = cap_length(limit_N, fx, fy, fz);
  const V4 reset = both(sliding, greater(k_T, zero));
  sx = select(reset, -(fx + c_T * vtx) / k_T, sx);
  sy = select(reset, -(fy + c_T * vty) / k_T, sy);
  sz = select(reset, -(fz + c_T * vtz) / k_T, sz);
}

/// contact::rolling_torque, four lanes.
SOILUNIT_AVX2_INLINE void rolling_torque(V4 k_T, V4 r_eff_m, V4 limit_Nm, V4& ax, V4& ay, V4& az, V4& mx, V4& my,
                                         V4& mz) {
  const V4 zero = splat(0.0);
  const V4 k_roll = k_T * r_eff_m * r_eff_m;
  mx = -k_roll * ax;
  my = -k_roll * ay;
  mz = -k_roll * az;
  const V4 slipping = cap_length(limit_Nm, mx, my, mz);
  const V4 reset = both(slipping, greater(k_roll, zero));
  ax = select(reset, -mx / k_roll, ax);
  ay = select(reset, -my / k_roll, ay);
  az = select(reset, -mz / k_roll, az);
}

/// Candidates per block: the block's lists and results stay in the L1 cache.
inline constexpr std::uint32_t kBatchPairs = 128;

/// One block's touching candidates (in ascending pair order) and their results.
struct alignas(32) Batch {
  static constexpr std::uint32_t kCapacity = kBatchPairs + 4;  // room to pad the last vector
  std::uint32_t k[kCapacity];
  Index i[kCapacity], j[kCapacity];
  double dx[kCapacity], dy[kCapacity], dz[kCapacity], r2[kCapacity];
  double fx[kCapacity], fy[kCapacity], fz[kCapacity];
  double tix[kCapacity], tiy[kCapacity], tiz[kCapacity], tjx[kCapacity], tjy[kCapacity], tjz[kCapacity];
  std::uint8_t live[kCapacity];  ///< 0: both particles fixed, no contact force
};

/// Pair constants of four lanes from the species table.
struct ConstantLanes {
  V4 shear_k, mu, mu_rolling;
};
SOILUNIT_AVX2_INLINE ConstantLanes constant_lanes(const PairView& v, const Index* i, const Index* j) {
  const PairConstants* c[4];
  for (int l = 0; l < 4; ++l) c[l] = &v.table[v.species[i[l]] * v.species_count + v.species[j[l]]];
  return {V4{c[0]->shear_k, c[1]->shear_k, c[2]->shear_k, c[3]->shear_k},
          V4{c[0]->mu, c[1]->mu, c[2]->mu, c[3]->mu},
          V4{c[0]->mu_rolling, c[1]->mu_rolling, c[2]->mu_rolling, c[3]->mu_rolling}};
}

/// Evaluates the touching candidates b[t .. t+4) (the scalar pair_kernel's
/// touching branch, Capillary = Hertz = false), stores their history and
/// contact state, and leaves their results in b.
template <bool Rolling, bool Affine>
[[gnu::target("avx2")]] inline void touching_lanes(const PairView& v, const PairColumns& pc, Batch& b,
                                                   std::uint32_t t, std::uint32_t lanes) {
  const std::uint32_t* k = b.k + t;
  const Index* i = b.i + t;
  const Index* j = b.j + t;
  const V4 zero = splat(0.0);
  const V4 dx = _mm256_loadu_pd(b.dx + t), dy = _mm256_loadu_pd(b.dy + t), dz = _mm256_loadu_pd(b.dz + t);
  const V4 r2 = _mm256_loadu_pd(b.r2 + t);
  const V4 ri = V4{v.pos[kPosStride * i[0] + 3], v.pos[kPosStride * i[1] + 3], v.pos[kPosStride * i[2] + 3],
                   v.pos[kPosStride * i[3] + 3]};
  const V4 rj = V4{v.pos[kPosStride * j[0] + 3], v.pos[kPosStride * j[1] + 3], v.pos[kPosStride * j[2] + 3],
                   v.pos[kPosStride * j[3] + 3]};
  const V4 sum = ri + rj;
  const VelocityLanes a = velocity_lanes(v.vel, i), c = velocity_lanes(v.vel, j);
  const V4 inv_mass_sum = a.inv_mass + c.inv_mass;
  const ConstantLanes pair = constant_lanes(v, i, j);

  const V4 r = vsqrt(r2);
  const V4 inv_r = splat(1.0) / r;
  const V4 nx = dx * inv_r, ny = dy * inv_r, nz = dz * inv_r;
  const V4 delta = sum - r;
  const V4 arm_i = ri - splat(0.5) * delta, arm_j = rj - splat(0.5) * delta;

  V4 vrx = c.vx - a.vx, vry = c.vy - a.vy, vrz = c.vz - a.vz;
  if constexpr (Affine) {
    // Eigen's 3x3 product, row by row in the same order: (g0 dx + g1 dy) + g2 dz.
    const Mat3& g = v.velocity_gradient;
    vrx += splat(g(0, 0)) * dx + splat(g(0, 1)) * dy + splat(g(0, 2)) * dz;
    vry += splat(g(1, 0)) * dx + splat(g(1, 1)) * dy + splat(g(1, 2)) * dz;
    vrz += splat(g(2, 0)) * dx + splat(g(2, 1)) * dy + splat(g(2, 2)) * dz;
  }
  const V4 sx = arm_i * a.wx + arm_j * c.wx;
  const V4 sy = arm_i * a.wy + arm_j * c.wy;
  const V4 sz = arm_i * a.wz + arm_j * c.wz;
  const V4 vcx = vrx - (sy * nz - sz * ny);
  const V4 vcy = vry - (sz * nx - sx * nz);
  const V4 vcz = vrz - (sx * ny - sy * nx);
  const V4 vn = vrx * nx + vry * ny + vrz * nz;
  const V4 vtx = vcx - vn * nx, vty = vcy - vn * ny, vtz = vcz - vn * nz;

  const V4 k_n = lanes_of(pc.stiffness, k);
  V4 f_n = k_n * delta + lanes_of(pc.normal_damping, k) * -vn;
  if (v.clamp) f_n = select(less(f_n, zero), zero, f_n);
  const V4 k_t = pair.shear_k * k_n;
  const V4 c_t = lanes_of(pc.tangential_damping, k);

  V4 shx = lanes_of(pc.shear_x, k), shy = lanes_of(pc.shear_y, k), shz = lanes_of(pc.shear_z, k);
  rotate_into_plane(shx, shy, shz, nx, ny, nz);
  const V4 dt = splat(v.dt);
  shx += vtx * dt, shy += vty * dt, shz += vtz * dt;
  V4 ftx, fty, ftz;
  tangential_force(k_t, c_t, pair.mu * vabs(f_n), shx, shy, shz, vtx, vty, vtz, ftx, fty, ftz);

  const V4 fx = f_n * nx + ftx, fy = f_n * ny + fty, fz = f_n * nz + ftz;
  const V4 cx = ny * ftz - nz * fty, cy = nz * ftx - nx * ftz, cz = nx * fty - ny * ftx;
  V4 tix = -arm_i * cx, tiy = -arm_i * cy, tiz = -arm_i * cz;
  V4 tjx = -arm_j * cx, tjy = -arm_j * cy, tjz = -arm_j * cz;

  V4 ax, ay, az, rolls = zero;
  if constexpr (Rolling) {
    rolls = greater(pair.mu_rolling, zero);
    V4 wrx = a.wx - c.wx, wry = a.wy - c.wy, wrz = a.wz - c.wz;
    const V4 wn = wrx * nx + wry * ny + wrz * nz;
    wrx -= wn * nx, wry -= wn * ny, wrz -= wn * nz;
    ax = lanes_of(pc.roll_x, k), ay = lanes_of(pc.roll_y, k), az = lanes_of(pc.roll_z, k);
    rotate_into_plane(ax, ay, az, nx, ny, nz);
    ax += wrx * dt, ay += wry * dt, az += wrz * dt;
    const V4 r_eff = ri * rj / sum;
    V4 mx, my, mz;
    rolling_torque(k_t, r_eff, pair.mu_rolling * vabs(f_n) * r_eff, ax, ay, az, mx, my, mz);
    tix = select(rolls, tix + mx, tix), tiy = select(rolls, tiy + my, tiy), tiz = select(rolls, tiz + mz, tiz);
    tjx = select(rolls, tjx - mx, tjx), tjy = select(rolls, tjy - my, tjy), tjz = select(rolls, tjz - mz, tjz);
  }

  _mm256_storeu_pd(b.fx + t, fx), _mm256_storeu_pd(b.fy + t, fy), _mm256_storeu_pd(b.fz + t, fz);
  _mm256_storeu_pd(b.tix + t, tix), _mm256_storeu_pd(b.tiy + t, tiy), _mm256_storeu_pd(b.tiz + t, tiz);
  _mm256_storeu_pd(b.tjx + t, tjx), _mm256_storeu_pd(b.tjy + t, tjy), _mm256_storeu_pd(b.tjz + t, tjz);

  // History and state, lane by lane; a pair of two fixed particles is apart
  // (the scalar kernel's apart_kernel: history cleared if it touched).
  const int live = _mm256_movemask_pd(_mm256_cmp_pd(inv_mass_sum, zero, _CMP_NEQ_UQ));
  const int rolling_lanes = _mm256_movemask_pd(rolls);
  for (std::uint32_t l = 0; l < lanes; ++l) {
    const std::uint32_t q = k[l];
    if (live >> l & 1) {
      pc.shear_x[q] = shx[l], pc.shear_y[q] = shy[l], pc.shear_z[q] = shz[l];
      if constexpr (Rolling)
        if (rolling_lanes >> l & 1) pc.roll_x[q] = ax[l], pc.roll_y[q] = ay[l], pc.roll_z[q] = az[l];
      pc.touching[q] = kTouching;
      b.live[t + l] = 1;
    } else {
      if (pc.touching[q] == kTouching) {
        pc.shear_x[q] = pc.shear_y[q] = pc.shear_z[q] = 0.0;
        if constexpr (Rolling) pc.roll_x[q] = pc.roll_y[q] = pc.roll_z[q] = 0.0;
      }
      pc.touching[q] = kApart;
      b.live[t + l] = 0;
    }
  }
}

/// The pairs of owners [i_begin, i_end): assigns their i-side sums and adds
/// or stores the j-side results (ForceSink), as the scalar owner loop does.
template <bool Rolling, bool Affine>
[[gnu::target("avx2")]] void owner_range_avx2(const PairView& v, const PairColumns& pc, const ForceSink& out,
                                              std::ptrdiff_t i_begin, std::ptrdiff_t i_end) {
  for (std::ptrdiff_t i = i_begin; i < i_end; ++i) out.fx[i] = out.fy[i] = out.fz[i] = out.tx[i] = out.ty[i] = out.tz[i] = 0.0;
  if (i_begin >= i_end) return;
  Batch b;
  Index owner = Index(i_begin);
  double sfx = 0, sfy = 0, sfz = 0, stx = 0, sty = 0, stz = 0;  // owner's i side, ascending pairs
  const std::uint32_t k_end = out.owner_offsets[i_end];
  for (std::uint32_t k_block = out.owner_offsets[i_begin]; k_block < k_end; k_block += kBatchPairs) {
    const std::uint32_t k_stop = std::min(k_end, k_block + kBatchPairs);
    // 1. Apart or touching, from the position records alone; the outcome
    //    moves a counter, not the control flow.
    std::uint32_t count = 0;
    for (std::uint32_t k = k_block; k < k_stop; ++k) {
      if (k + kPrefetchAhead < out.total_pairs) {
        const Index ahead = pc.j[k + kPrefetchAhead];
        __builtin_prefetch(v.pos + kPosStride * ahead);
        __builtin_prefetch(v.vel + kVelStride * ahead);
        __builtin_prefetch(out.j_sums + 8 * std::size_t(ahead), 1);  // its j-side sums, to write
      }
      const auto [i, j, dx, dy, dz, r2] = separation_of(v, pc, k);
      const double sum = v.pos[kPosStride * i + 3] + v.pos[kPosStride * j + 3];
      const bool touching = !(r2 >= sum * sum);
      b.k[count] = k, b.i[count] = i, b.j[count] = j;
      b.dx[count] = dx, b.dy[count] = dy, b.dz[count] = dz, b.r2[count] = r2;
      count += touching;
      const std::uint8_t before = pc.touching[k];
      if (!touching & (before == kTouching)) {  // a contact that just opened
        pc.shear_x[k] = pc.shear_y[k] = pc.shear_z[k] = 0.0;
        if constexpr (Rolling) pc.roll_x[k] = pc.roll_y[k] = pc.roll_z[k] = 0.0;
      }
      pc.touching[k] = touching ? before : std::uint8_t(kApart);
    }
    // 2. The touching ones, four at a time; the last vector is padded with
    //    copies of the last candidate (computed, never stored).
    for (std::uint32_t pad = count; pad % 4 != 0; ++pad) {
      b.k[pad] = b.k[count - 1], b.i[pad] = b.i[count - 1], b.j[pad] = b.j[count - 1];
      b.dx[pad] = b.dx[count - 1], b.dy[pad] = b.dy[count - 1], b.dz[pad] = b.dz[count - 1];
      b.r2[pad] = b.r2[count - 1];
    }
    for (std::uint32_t t = 0; t < count; t += 4)
      touching_lanes<Rolling, Affine>(v, pc, b, t, std::min<std::uint32_t>(4, count - t));
    // 3. Sums in ascending pair order, as the scalar loop adds them.
    for (std::uint32_t t = 0; t < count; ++t) {
      if (!b.live[t]) continue;
      if (b.i[t] != owner) {
        out.fx[owner] = sfx, out.fy[owner] = sfy, out.fz[owner] = sfz;
        out.tx[owner] = stx, out.ty[owner] = sty, out.tz[owner] = stz;
        owner = b.i[t];
        sfx = sfy = sfz = stx = sty = stz = 0;
      }
      sfx -= b.fx[t], sfy -= b.fy[t], sfz -= b.fz[t];
      stx += b.tix[t], sty += b.tiy[t], stz += b.tiz[t];
      put_j_side(out, b.k[t], b.j[t], b.fx[t], b.fy[t], b.fz[t], b.tjx[t], b.tjy[t], b.tjz[t]);
    }
  }
  out.fx[owner] = sfx, out.fy[owner] = sfy, out.fz[owner] = sfz;
  out.tx[owner] = stx, out.ty[owner] = sty, out.tz[owner] = stz;
}

#undef SOILUNIT_AVX2_INLINE

}  // namespace soilunit::forces_detail

#endif
