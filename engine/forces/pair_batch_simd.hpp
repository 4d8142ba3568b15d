// The pair kernel several contacts at a time, for the linear law without
// capillary bridges (the scenes of calibration and of the benchmarks): four
// per vector with AVX2, eight with AVX-512.
//
// Why: the scalar kernel's cost is latency, not arithmetic. Each contact is
// one long dependent chain (sqrt, divide, projection, sqrt, divide, compare,
// sqrt, divide), and the unpredictable "touching?" and "sliding?" branches
// flush the pipeline between chains, so little of one contact overlaps the
// next. Here a block of candidates is first sorted into apart and touching
// without a branch on the outcome, then the touching ones are evaluated a
// vector at a time with the branches turned into selects, then the results
// are summed in pair order. Eight lanes carry twice the contacts through the
// same chain of instructions as four; on this project's machine that is only
// 4-9% faster than four (the loads of the partners' records bound both
// widths; BENCHMARKS.md), against 1.5-1.7x for four lanes over one.
//
// Same bits as the scalar kernel (pair_kernel.hpp) at either width: every
// lane performs the scalar kernel's operations in its order (IEEE add,
// multiply, divide and sqrt are correctly rounded, and FMA contraction is off
// for the whole project), and the sums are accumulated in the same ascending
// pair order. A unit test compares each path bit for bit
// (Determinism.*SimdKernel*).
//
// The kernel is written once (the law in contact/law.inc, the same source
// the scalar kernels use; the batching in pair_batch_lanes.inc) and included
// here once per instruction set, each copy in its own namespace with its own
// vector type and target attribute, so the rest of the engine stays baseline
// x86-64 and the caller picks a copy after checking the processor at run time
// (forces.cpp).
#pragma once

#if defined(__x86_64__) && defined(__GNUC__)
#define SOILUNIT_HAVE_SIMD_KERNEL 1

#include <immintrin.h>

#include <algorithm>
#include <cstdint>
#include <cstring>

#include "forces/pair_kernel.hpp"

namespace soilunit::forces_detail {

/// Candidates per block: the block's lists and results stay in the L1 cache.
inline constexpr std::uint32_t kBatchPairs = 128;

/// One block's touching candidates (in ascending pair order) and their results.
template <int Lanes>
struct alignas(64) BatchOf {
  static constexpr std::uint32_t kCapacity = kBatchPairs + Lanes;  // room to pad (and overrun) the last vector
  std::uint32_t k[kCapacity];
  Index i[kCapacity], j[kCapacity];
  double dx[kCapacity], dy[kCapacity], dz[kCapacity], r2[kCapacity];
  double fx[kCapacity], fy[kCapacity], fz[kCapacity];
  double tix[kCapacity], tiy[kCapacity], tiz[kCapacity], tjx[kCapacity], tjy[kCapacity], tjz[kCapacity];
  double k_n[kCapacity], c_n[kCapacity];  ///< for a recorded load (ForceSink)
  double servo[kServoColumns][kCapacity];  ///< servo terms, where ForceSink::servo_sums records them
  std::uint8_t live[kCapacity];  ///< 0: both particles fixed, no contact force
};

/// Step 1 of a block, candidate by candidate: appends the touching ones of
/// [k_begin, k_end) to b from position `count`, clears the history of the
/// contacts that just opened, and returns the new count. Apart or touching
/// moves a counter, not the control flow.
template <bool Rolling, int Lanes>
[[gnu::always_inline]] inline std::uint32_t split_one_by_one(const PairView& v, const PairColumns& pc,
                                                             const ForceSink& out, BatchOf<Lanes>& b,
                                                             std::uint32_t k_begin, std::uint32_t k_end,
                                                             std::uint32_t count) {
  for (std::uint32_t k = k_begin; k < k_end; ++k) {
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
  return count;
}

/// Four 4-double records (rows) to four columns.
[[gnu::target("avx2"), gnu::always_inline]] inline void transpose4(__m256d r0, __m256d r1, __m256d r2, __m256d r3,
                                                                   __m256d& c0, __m256d& c1, __m256d& c2,
                                                                   __m256d& c3) {
  const __m256d t0 = _mm256_unpacklo_pd(r0, r1), t1 = _mm256_unpackhi_pd(r0, r1);
  const __m256d t2 = _mm256_unpacklo_pd(r2, r3), t3 = _mm256_unpackhi_pd(r2, r3);
  c0 = _mm256_permute2f128_pd(t0, t2, 0x20), c1 = _mm256_permute2f128_pd(t1, t3, 0x20);
  c2 = _mm256_permute2f128_pd(t0, t2, 0x31), c3 = _mm256_permute2f128_pd(t1, t3, 0x31);
}

/// The velocity records (packed_particles.hpp) of four particles as columns:
/// vx, vy, vz, wx, wy, wz, 1/m, K R.
[[gnu::target("avx2"), gnu::always_inline]] inline void velocity_columns4(const double* vel, const Index* p,
                                                                          __m256d (&out)[8]) {
  transpose4(_mm256_loadu_pd(vel + kVelStride * p[0]), _mm256_loadu_pd(vel + kVelStride * p[1]),
             _mm256_loadu_pd(vel + kVelStride * p[2]), _mm256_loadu_pd(vel + kVelStride * p[3]), out[0], out[1],
             out[2], out[3]);
  transpose4(_mm256_loadu_pd(vel + kVelStride * p[0] + 4), _mm256_loadu_pd(vel + kVelStride * p[1] + 4),
             _mm256_loadu_pd(vel + kVelStride * p[2] + 4), _mm256_loadu_pd(vel + kVelStride * p[3] + 4), out[4],
             out[5], out[6], out[7]);
}

namespace avx2 {

#define SOILUNIT_LANES_INLINE [[gnu::target("avx2"), gnu::always_inline]] inline
#define SOILUNIT_LANES_TARGET [[gnu::target("avx2")]] inline

using V = __m256d;
using M = __m256d;  // lanes all ones or all zeros
inline constexpr int kLanes = 4;

SOILUNIT_LANES_INLINE V splat(double a) { return _mm256_set1_pd(a); }
SOILUNIT_LANES_INLINE V load(const double* a) { return _mm256_loadu_pd(a); }
SOILUNIT_LANES_INLINE void store(double* a, V x) { _mm256_storeu_pd(a, x); }
SOILUNIT_LANES_INLINE V vsqrt(V a) { return _mm256_sqrt_pd(a); }
SOILUNIT_LANES_INLINE V vabs(V a) { return _mm256_andnot_pd(_mm256_set1_pd(-0.0), a); }
SOILUNIT_LANES_INLINE V select(M mask, V a, V b) { return _mm256_blendv_pd(b, a, mask); }
SOILUNIT_LANES_INLINE M both(M a, M b) { return _mm256_and_pd(a, b); }
SOILUNIT_LANES_INLINE M greater(V a, V b) { return _mm256_cmp_pd(a, b, _CMP_GT_OQ); }
SOILUNIT_LANES_INLINE M less(V a, V b) { return _mm256_cmp_pd(a, b, _CMP_LT_OQ); }
SOILUNIT_LANES_INLINE M equal(V a, V b) { return _mm256_cmp_pd(a, b, _CMP_EQ_OQ); }
SOILUNIT_LANES_INLINE M not_equal(V a, V b) { return _mm256_cmp_pd(a, b, _CMP_NEQ_UQ); }
SOILUNIT_LANES_INLINE int lane_bits(M m) { return _mm256_movemask_pd(m); }
SOILUNIT_LANES_INLINE bool none(M m) { return lane_bits(m) == 0; }
SOILUNIT_LANES_INLINE bool skip_if_none(M) { return false; }  // selects beat a mispredicted branch
SOILUNIT_LANES_INLINE V lanes_of(const double* column, const std::uint32_t* index) {
  return V{column[index[0]], column[index[1]], column[index[2]], column[index[3]]};
}
SOILUNIT_LANES_INLINE V strided_lanes(const double* base, std::size_t stride, std::size_t offset, const Index* p) {
  return V{base[stride * p[0] + offset], base[stride * p[1] + offset], base[stride * p[2] + offset],
           base[stride * p[3] + offset]};
}
SOILUNIT_LANES_INLINE V field_lanes(const PairConstants* const* c, double PairConstants::*field) {
  return V{c[0]->*field, c[1]->*field, c[2]->*field, c[3]->*field};
}
struct VelocityLanes {
  V vx, vy, vz, wx, wy, wz, inv_mass, bulk_radius;
};
SOILUNIT_LANES_INLINE VelocityLanes velocity_lanes(const double* vel, const Index* p) {
  V col[8];
  velocity_columns4(vel, p, col);
  return {col[0], col[1], col[2], col[3], col[4], col[5], col[6], col[7]};
}

using Batch = BatchOf<kLanes>;

template <bool Rolling>
SOILUNIT_LANES_INLINE std::uint32_t split_block(const PairView& v, const PairColumns& pc, const ForceSink& out,
                                                Batch& b, std::uint32_t k_begin, std::uint32_t k_end) {
  return split_one_by_one<Rolling>(v, pc, out, b, k_begin, k_end, 0);
}

#include "contact/law.inc"
#include "model/servo_terms.inc"
#include "forces/pair_batch_lanes.inc"

#undef SOILUNIT_LANES_INLINE
#undef SOILUNIT_LANES_TARGET

}  // namespace avx2

namespace avx512 {

#define SOILUNIT_LANES_INLINE [[gnu::target("avx512f"), gnu::always_inline]] inline
#define SOILUNIT_LANES_TARGET [[gnu::target("avx512f")]] inline

using V = __m512d;
using M = __mmask8;  // bit l: lane l
inline constexpr int kLanes = 8;

SOILUNIT_LANES_INLINE V splat(double a) { return _mm512_set1_pd(a); }
SOILUNIT_LANES_INLINE V load(const double* a) { return _mm512_loadu_pd(a); }
SOILUNIT_LANES_INLINE void store(double* a, V x) { _mm512_storeu_pd(a, x); }
SOILUNIT_LANES_INLINE V vsqrt(V a) { return _mm512_sqrt_pd(a); }
SOILUNIT_LANES_INLINE V vabs(V a) { return _mm512_abs_pd(a); }
SOILUNIT_LANES_INLINE V select(M mask, V a, V b) { return _mm512_mask_blend_pd(mask, b, a); }
SOILUNIT_LANES_INLINE M both(M a, M b) { return M(a & b); }
SOILUNIT_LANES_INLINE M greater(V a, V b) { return _mm512_cmp_pd_mask(a, b, _CMP_GT_OQ); }
SOILUNIT_LANES_INLINE M less(V a, V b) { return _mm512_cmp_pd_mask(a, b, _CMP_LT_OQ); }
SOILUNIT_LANES_INLINE M equal(V a, V b) { return _mm512_cmp_pd_mask(a, b, _CMP_EQ_OQ); }
SOILUNIT_LANES_INLINE M not_equal(V a, V b) { return _mm512_cmp_pd_mask(a, b, _CMP_NEQ_UQ); }
SOILUNIT_LANES_INLINE int lane_bits(M m) { return int(m); }
SOILUNIT_LANES_INLINE bool none(M m) { return m == 0; }
SOILUNIT_LANES_INLINE bool skip_if_none(M) { return false; }  // selects beat a mispredicted branch
/// base[index[l]] for eight 32-bit indices.
SOILUNIT_LANES_INLINE V gather(const double* base, __m256i index) {
  return _mm512_i32gather_pd(index, base, 8);
}
SOILUNIT_LANES_INLINE V lanes_of(const double* column, const std::uint32_t* index) {
  return V{column[index[0]], column[index[1]], column[index[2]], column[index[3]],
           column[index[4]], column[index[5]], column[index[6]], column[index[7]]};
}
SOILUNIT_LANES_INLINE V strided_lanes(const double* base, std::size_t stride, std::size_t offset, const Index* p) {
  return V{base[stride * p[0] + offset], base[stride * p[1] + offset], base[stride * p[2] + offset],
           base[stride * p[3] + offset], base[stride * p[4] + offset], base[stride * p[5] + offset],
           base[stride * p[6] + offset], base[stride * p[7] + offset]};
}
SOILUNIT_LANES_INLINE V field_lanes(const PairConstants* const* c, double PairConstants::*field) {
  return V{c[0]->*field, c[1]->*field, c[2]->*field, c[3]->*field,
           c[4]->*field, c[5]->*field, c[6]->*field, c[7]->*field};
}
struct VelocityLanes {
  V vx, vy, vz, wx, wy, wz, inv_mass, bulk_radius;
};
/// Two four-particle transposes, joined into eight-lane columns.
SOILUNIT_LANES_INLINE VelocityLanes velocity_lanes(const double* vel, const Index* p) {
  __m256d low[8], high[8];
  velocity_columns4(vel, p, low);
  velocity_columns4(vel, p + 4, high);
  V col[8];
  for (int f = 0; f < 8; ++f) col[f] = _mm512_insertf64x4(_mm512_castpd256_pd512(low[f]), high[f], 1);
  return {col[0], col[1], col[2], col[3], col[4], col[5], col[6], col[7]};
}

using Batch = BatchOf<kLanes>;

static_assert(sizeof(Vec3) == 3 * sizeof(double), "the periodic shifts are gathered as packed triples");

/// How many pairs ahead the eight-lane split prefetches the partners'
/// records: it walks the candidates faster than the one-by-one loop, so
/// the loads need asking for earlier to arrive in time.
#ifndef SOILUNIT_VECTOR_PREFETCH
#define SOILUNIT_VECTOR_PREFETCH 32
#endif
inline constexpr std::uint32_t kVectorPrefetchAhead = SOILUNIT_VECTOR_PREFETCH;

/// Step 1 of a block eight candidates at a time (split_one_by_one, the same
/// operations lane by lane): the partners' position records and the image
/// shifts gathered, the touching candidates compressed into b, the rare
/// contacts that just opened cleared one by one.
template <bool Rolling>
SOILUNIT_LANES_INLINE std::uint32_t split_block(const PairView& v, const PairColumns& pc, const ForceSink& out,
                                                Batch& b, std::uint32_t k_begin, std::uint32_t k_end) {
  const double* shift = v.shift[0].data();
  std::uint32_t count = 0, k = k_begin;
  for (; k + kLanes <= k_end; k += kLanes) {
    for (std::uint32_t a = k + kVectorPrefetchAhead; a < std::min(k + kVectorPrefetchAhead + kLanes, out.total_pairs);
         ++a) {
      const Index ahead = pc.j[a];
      __builtin_prefetch(v.pos + kPosStride * ahead);
      __builtin_prefetch(v.vel + kVelStride * ahead);
      __builtin_prefetch(out.j_sums + 8 * std::size_t(ahead), 1);
    }
    const __m256i i = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(pc.i + k));
    const __m256i j = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(pc.j + k));
    const __m256i i_rec = _mm256_slli_epi32(i, 2), j_rec = _mm256_slli_epi32(j, 2);  // kPosStride = 4
    const __m256i image = _mm256_cvtepu8_epi32(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(pc.image + k)));
    const __m256i shift_rec = _mm256_mullo_epi32(image, _mm256_set1_epi32(3));
    const V dx = (gather(v.pos + 0, j_rec) - gather(v.pos + 0, i_rec)) +
                 gather(shift + 0, shift_rec);
    const V dy = (gather(v.pos + 1, j_rec) - gather(v.pos + 1, i_rec)) +
                 gather(shift + 1, shift_rec);
    const V dz = (gather(v.pos + 2, j_rec) - gather(v.pos + 2, i_rec)) +
                 gather(shift + 2, shift_rec);
    const V r2 = dx * dx + dy * dy + dz * dz;
    const V sum = gather(v.pos + 3, i_rec) + gather(v.pos + 3, j_rec);
    // !(r2 >= sum^2), true for NaN as the scalar test is.
    const M touching = _mm512_cmp_pd_mask(r2, sum * sum, _CMP_NGE_UQ);
    const __m512i pair = _mm512_add_epi32(_mm512_set1_epi32(int(k)), _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 0, 0,
                                                                                         0, 0, 0, 0, 0, 0));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(b.k + count),
                        _mm512_castsi512_si256(_mm512_maskz_compress_epi32(touching, pair)));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(b.i + count),
                        _mm512_castsi512_si256(_mm512_maskz_compress_epi32(touching, _mm512_castsi256_si512(i))));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(b.j + count),
                        _mm512_castsi512_si256(_mm512_maskz_compress_epi32(touching, _mm512_castsi256_si512(j))));
    store(b.dx + count, _mm512_maskz_compress_pd(touching, dx));
    store(b.dy + count, _mm512_maskz_compress_pd(touching, dy));
    store(b.dz + count, _mm512_maskz_compress_pd(touching, dz));
    store(b.r2 + count, _mm512_maskz_compress_pd(touching, r2));
    count += std::uint32_t(__builtin_popcount(touching));
    // Contact state: kept where touching, kApart elsewhere; history cleared
    // where the contact just opened.
    std::uint64_t before;
    std::memcpy(&before, pc.touching + k, sizeof before);
    const __m512i keep = _mm512_maskz_mov_epi64(touching, _mm512_set1_epi64(-1));
    std::uint64_t kept;
    _mm_storel_epi64(reinterpret_cast<__m128i*>(&kept), _mm512_cvtepi64_epi8(keep));
    std::memcpy(pc.touching + k, &(kept &= before), sizeof kept);
    for (std::uint32_t l = 0; l < kLanes; ++l) {
      if ((before >> (8 * l) & 0xff) == kTouching && !(touching >> l & 1)) {
        const std::uint32_t q = k + l;
        pc.shear_x[q] = pc.shear_y[q] = pc.shear_z[q] = 0.0;
        if constexpr (Rolling) pc.roll_x[q] = pc.roll_y[q] = pc.roll_z[q] = 0.0;
      }
    }
  }
  return split_one_by_one<Rolling>(v, pc, out, b, k, k_end, count);
}

#include "contact/law.inc"
#include "model/servo_terms.inc"
#include "forces/pair_batch_lanes.inc"

#undef SOILUNIT_LANES_INLINE
#undef SOILUNIT_LANES_TARGET

}  // namespace avx512

}  // namespace soilunit::forces_detail

#endif
