// The scalar pair kernel of the report's law: one candidate pair per call,
// specialised at compile time for the features a scene uses; and the owner
// loop that every scalar kernel (this one, a dialect's) runs in.
// The law's arithmetic is contact/law.inc, the same source the batched
// kernel (pair_batch_simd.hpp) runs four or eight pairs at a time. Internal
// to forces.cpp.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>

#include "contact/kernels.hpp"
#include "core/materials.hpp"
#include "core/packed_particles.hpp"
#include "core/types.hpp"
#include "model/contact_lists.hpp"
#include "model/servo_terms.hpp"

namespace soilunit::forces_detail {

/// Raw views of everything the pair kernel reads, so the hot loop does no
/// container indirection.
struct PairView {
  const double* __restrict pos;
  const double* __restrict vel;
  const std::uint16_t* species;
  std::size_t species_count;
  const PairConstants* table;
  const DialectPairParameters* dialect_table;  ///< under another engine's dialect, else null
  std::array<Vec3, 27> shift;
  Mat3 velocity_gradient;
  bool clamp;  ///< the report's clamp_normal_force, or the dialect's limit_damping
  double dt;
};

/// Raw, non-aliasing views of the pair columns: without them the compiler
/// reloads every column pointer after each history store.
struct PairColumns {
  const Index* __restrict i;
  const Index* __restrict j;
  const std::uint8_t* __restrict image;
  std::uint8_t* __restrict touching;
  double* __restrict shear_x;
  double* __restrict shear_y;
  double* __restrict shear_z;
  double* __restrict roll_x;
  double* __restrict roll_y;
  double* __restrict roll_z;
  std::uint8_t* __restrict bridge;
};

PairColumns columns_of(PairContacts& pc) {
  return {pc.i.data(),       pc.j.data(),       pc.image.data(),  pc.touching.data(),
          pc.shear_x.data(), pc.shear_y.data(), pc.shear_z.data(), pc.roll_x.data(),
          pc.roll_y.data(),  pc.roll_z.data(),  pc.bridge.data()};
}

/// Result of one contact: force on j, torques on i and j, and the linear
/// law's k_N [N/m] and c_N [N s/m] for a recorded load (0 under Hertz).
struct PairResult {
  double fx, fy, fz, tix, tiy, tiz, tjx, tjy, tjz, k_n, c_n;
};

/// Contact state of a contact after the kernel: 0 no force, 1 mechanical
/// contact, 2 capillary bridge only.
enum : std::uint8_t { kApart = 0, kTouching = 1, kBridgeOnly = 2 };

/// A candidate pair without mechanical contact (apart, or both particles
/// fixed): clears the history it kept from the last step, and pulls through a
/// live capillary bridge.
template <bool Rolling, bool Capillary>
inline std::uint8_t apart_kernel(const PairView& v, const PairColumns& pc, std::size_t k, Index i, Index j, double dx,
                                 double dy, double dz, double r2, PairResult& out) {
  // History is already zero unless the pair touched at the last step.
  if (pc.touching[k] == kTouching) {
    pc.shear_x[k] = pc.shear_y[k] = pc.shear_z[k] = 0.0;
    if constexpr (Rolling) pc.roll_x[k] = pc.roll_y[k] = pc.roll_z[k] = 0.0;
  }
  if constexpr (Capillary) {
    // A bridge formed at contact pulls until it ruptures (Lian et al. 1993).
    if (pc.bridge[k] && v.vel[kVelStride * i + 6] + v.vel[kVelStride * j + 6] > 0.0) {
      const PairConstants& c = v.table[v.species[i] * v.species_count + v.species[j]];
      const double ri = v.pos[kPosStride * i + 3], rj = v.pos[kPosStride * j + 3];
      const double sum = ri + rj;
      const double r = std::sqrt(r2);
      const double separation = r - sum;
      const double volume = c.capillary_volume_factor * (ri * ri * ri + rj * rj * rj);
      if (separation < contact::capillary_rupture_distance(c.capillary_rupture_factor, volume)) {
        const double r_harm = 2.0 * ri * rj / sum;
        const double f = -contact::capillary_attraction(c.capillary_force_N_m, volume, r_harm, separation) / r;
        out = {f * dx, f * dy, f * dz, 0, 0, 0, 0, 0, 0, 0, 0};
        return kBridgeOnly;
      }
      pc.bridge[k] = 0;
    }
  }
  return kApart;
}

/// Branch vector from i to j's image and its squared length, from the
/// position records alone.
struct Separation {
  Index i, j;
  double dx, dy, dz, r2;
};
inline Separation separation_of(const PairView& v, const PairColumns& pc, std::size_t k) {
  const Index i = pc.i[k], j = pc.j[k];
  const Vec3& sh = v.shift[pc.image[k]];
  const double dx = v.pos[kPosStride * j + 0] - v.pos[kPosStride * i + 0] + sh.x();
  const double dy = v.pos[kPosStride * j + 1] - v.pos[kPosStride * i + 1] + sh.y();
  const double dz = v.pos[kPosStride * j + 2] - v.pos[kPosStride * i + 2] + sh.z();
  return {i, j, dx, dy, dz, dx * dx + dy * dy + dz * dz};
}

template <bool Rolling, bool Capillary, bool Hertz, bool Affine>
inline std::uint8_t pair_kernel(const PairView& v, const PairColumns& pc, std::size_t k, PairResult& out) {
  const auto [i, j, dx, dy, dz, r2] = separation_of(v, pc, k);
  const double ri = v.pos[kPosStride * i + 3], rj = v.pos[kPosStride * j + 3];
  const double sum = ri + rj;
  // Most candidates are apart: decide that from the position records alone,
  // before the velocity records and the pair table are loaded.
  if (r2 >= sum * sum) return apart_kernel<Rolling, Capillary>(v, pc, k, i, j, dx, dy, dz, r2, out);
  const double inv_mass_sum = v.vel[kVelStride * i + 6] + v.vel[kVelStride * j + 6];
  if (inv_mass_sum == 0.0) return apart_kernel<Rolling, Capillary>(v, pc, k, i, j, dx, dy, dz, r2, out);
  const PairConstants& c = v.table[v.species[i] * v.species_count + v.species[j]];
  const double* vi = v.vel + kVelStride * i;
  const double* vj = v.vel + kVelStride * j;
  const contact::PairKinematics kin = contact::pair_kinematics<Affine>(
      dx, dy, dz, r2, ri, rj, vi[0], vi[1], vi[2], vi[3], vi[4], vi[5], vj[0], vj[1], vj[2], vj[3], vj[4], vj[5],
      v.velocity_gradient);
  const double nx = kin.nx, ny = kin.ny, nz = kin.nz;

  // inv_mass_sum > 0 here; the linear law's k_N from the bulk radii K R of
  // the velocity records.
  const double m_eff = 1.0 / inv_mass_sum;
  const contact::NormalResult normal =
      Hertz ? contact::hertz_normal(c.hertz_E_star_Pa, c.hertz_G_star_Pa, c.two_ndamp, c.two_tdamp, ri * rj / sum,
                                    m_eff, kin.delta, kin.vn, v.clamp)
            : contact::linear_normal(c.norm_k_factor, c.absolute_kn_N_m, c.shear_k, c.two_ndamp, c.two_tdamp, vi[7],
                                     vj[7], m_eff, kin.delta, kin.vn, v.clamp);

  double shx = pc.shear_x[k], shy = pc.shear_y[k], shz = pc.shear_z[k];
  double ftx, fty, ftz;
  contact::tangential_step(normal, c.mu, shx, shy, shz, nx, ny, nz, kin.vtx, kin.vty, kin.vtz, v.dt, ftx, fty, ftz);
  pc.shear_x[k] = shx, pc.shear_y[k] = shy, pc.shear_z[k] = shz;

  double f_total_n = normal.f_n;
  if constexpr (Capillary) {
    if (c.capillary_volume_factor > 0.0) {
      pc.bridge[k] = 1;
      f_total_n -= c.capillary_force_N_m * 2.0 * ri * rj / sum;
    }
  }
  out.fx = f_total_n * nx + ftx;
  out.fy = f_total_n * ny + fty;
  out.fz = f_total_n * nz + ftz;
  // n x f_t; torque on i is -a_i (n x f_t), on j -a_j (n x f_t).
  const double cx = ny * ftz - nz * fty, cy = nz * ftx - nx * ftz, cz = nx * fty - ny * ftx;
  out.tix = -kin.arm_i * cx, out.tiy = -kin.arm_i * cy, out.tiz = -kin.arm_i * cz;
  out.tjx = -kin.arm_j * cx, out.tjy = -kin.arm_j * cy, out.tjz = -kin.arm_j * cz;
  out.k_n = normal.k_n, out.c_n = normal.c_n;

  if constexpr (Rolling) {
    if (c.mu_rolling > 0.0) {
      double wx, wy, wz;
      contact::pair_rolling_velocity(vi[3], vi[4], vi[5], vj[3], vj[4], vj[5], nx, ny, nz, wx, wy, wz);
      double ax = pc.roll_x[k], ay = pc.roll_y[k], az = pc.roll_z[k];
      double mx, my, mz;
      contact::rolling_step(normal, c.mu_rolling, ri * rj / sum, ax, ay, az, nx, ny, nz, wx, wy, wz, v.dt, mx, my, mz);
      pc.roll_x[k] = ax, pc.roll_y[k] = ay, pc.roll_z[k] = az;
      out.tix += mx, out.tiy += my, out.tiz += mz;
      out.tjx -= mx, out.tjy -= my, out.tjz -= mz;
    }
  }
  return kTouching;
}

/// The report's law as a kernel type, for the owner loop below.
template <bool Rolling, bool Capillary, bool Hertz, bool Affine>
struct ReportPairKernel {
  static std::uint8_t evaluate(const PairView& v, const PairColumns& pc, std::size_t k, PairResult& out) {
    return pair_kernel<Rolling, Capillary, Hertz, Affine>(v, pc, k, out);
  }
};

/// How many pairs ahead the force loop prefetches the partner's records.
inline constexpr std::uint32_t kPrefetchAhead = 8;

/// Where the pair stage puts its results: each touching pair's j-side result
/// is added, in ascending pair order, into j_sums, or, for the pairs of a
/// gathered particle that its lowest sender does not sum (ForcePlan), stored
/// per pair in loads; store_all stores every pair's. Each particle of the
/// range is finished in ascending order (finish_particle).
struct ForceSink {
  double* __restrict fx;
  double* __restrict fy;
  double* __restrict fz;
  double* __restrict tx;
  double* __restrict ty;
  double* __restrict tz;
  double* __restrict j_sums;  ///< per particle: fx, fy, fz, tx, ty, tz, 2 unused (one cache line)
  PairLoad* __restrict loads;
  const std::uint8_t* __restrict j_side;  ///< per particle: JSide (ForcePlan)
  const std::uint32_t* __restrict j_summed_below;  ///< per particle (ForcePlan::j_summed_below)
  const std::uint32_t* __restrict owner_offsets;
  std::uint32_t total_pairs;
  bool store_all;  ///< SimState::record_pair_forces
  /// Per particle kServoColumns sums (SimState::servo_sums), or null: not recorded.
  double* __restrict servo_sums;
};

/// Adds one pair's servo terms to an owner's running sums, in pair order.
/// A capillary bridge that does not overlap carries force but no spring.
inline void add_servo_terms(double (&sums)[kServoColumns], std::uint8_t state, double dx, double dy, double dz,
                            double r2, const PairResult& r) {
  double term[kServoColumns];
  servo_terms(dx, dy, dz, r2, r.fx, r.fy, r.fz, r.k_n, r.c_n, term);
  const int columns = state == kTouching ? kServoColumns : kServoStiffnessColumn;
  for (int c = 0; c < columns; ++c) sums[c] += term[c];
}

/// Stores particle q's servo sums, where they are recorded.
inline void finish_servo_sums(const ForceSink& out, std::ptrdiff_t q, const double (&sums)[kServoColumns]) {
  if (!out.servo_sums) return;
  double* o = out.servo_sums + kServoColumns * std::size_t(q);
  for (int c = 0; c < kServoColumns; ++c) o[c] = sums[c];
}

/// The j side of touching pair k: force and torque on j (and, where the
/// load is stored, the contact's k_N and c_N).
inline void put_j_side(const ForceSink& out, std::uint32_t k, Index j, double fx, double fy, double fz, double tjx,
                       double tjy, double tjz, double k_n, double c_n) {
  const bool stored = k >= out.j_summed_below[j];
  if (out.store_all || stored) {
    PairLoad& load = out.loads[k];
    load.force_N[0] = fx, load.force_N[1] = fy, load.force_N[2] = fz;
    load.torque_j_Nm[0] = tjx, load.torque_j_Nm[1] = tjy, load.torque_j_Nm[2] = tjz;
    load.stiffness_N_m = k_n, load.normal_damping_Ns_m = c_n;
  }
  if (!stored) {
    double* sj = out.j_sums + 8 * std::size_t(j);
    sj[0] += fx, sj[1] += fy, sj[2] += fz;
    sj[3] += tjx, sj[4] += tjy, sj[5] += tjz;
  }
}

/// Particle q's force and torque once the owner loop is past it: its i-side
/// sums plus, where its j side is complete by now (kJSideInline), its j-side
/// sums, which are reset for the next stage. Otherwise the i side alone; the
/// j side is added after the owner loop (forces.cpp). The sum is the one the
/// two-pass order gave (i side, then + j side), so the same bits.
inline void finish_particle(const ForceSink& out, std::ptrdiff_t q, double fx, double fy, double fz, double tx,
                            double ty, double tz) {
  if (out.j_side[q] == kJSideInline) {
    double* sq = out.j_sums + 8 * std::size_t(q);
    fx += sq[0], fy += sq[1], fz += sq[2], tx += sq[3], ty += sq[4], tz += sq[5];
    sq[0] = sq[1] = sq[2] = sq[3] = sq[4] = sq[5] = 0.0;
  }
  out.fx[q] = fx, out.fy[q] = fy, out.fz[q] = fz;
  out.tx[q] = tx, out.ty[q] = ty, out.tz[q] = tz;
}

/// The pairs of owners [i_begin, i_end), one at a time, each by
/// Kernel::evaluate (ReportPairKernel, or a dialect's DialectPairKernel).
template <class Kernel>
void owner_range_scalar(const PairView& v, const PairColumns& cols, const ForceSink& out, std::ptrdiff_t i_begin,
                        std::ptrdiff_t i_end) {
  for (std::ptrdiff_t i = i_begin; i < i_end; ++i) {
    double sfx = 0, sfy = 0, sfz = 0, stx = 0, sty = 0, stz = 0;  // i side, ascending pairs
    double servo[kServoColumns] = {};
    for (std::uint32_t k = out.owner_offsets[i]; k < out.owner_offsets[i + 1]; ++k) {
      // The partner's records are the loads that miss: ask for those of a
      // pair a few ahead (the list is in memory order; no effect on results).
      if (k + kPrefetchAhead < out.total_pairs) {
        const Index ahead = cols.j[k + kPrefetchAhead];
        __builtin_prefetch(v.pos + kPosStride * ahead);
        __builtin_prefetch(v.vel + kVelStride * ahead);
      }
      PairResult r;
      const std::uint8_t state = Kernel::evaluate(v, cols, k, r);
      cols.touching[k] = state;
      if (state == kApart) continue;
      sfx -= r.fx, sfy -= r.fy, sfz -= r.fz;
      stx += r.tix, sty += r.tiy, stz += r.tiz;
      put_j_side(out, k, cols.j[k], r.fx, r.fy, r.fz, r.tjx, r.tjy, r.tjz, r.k_n, r.c_n);
      if (out.servo_sums) {
        const Separation l = separation_of(v, cols, k);
        add_servo_terms(servo, state, l.dx, l.dy, l.dz, l.r2, r);
      }
    }
    finish_particle(out, i, sfx, sfy, sfz, stx, sty, stz);
    finish_servo_sums(out, i, servo);
  }
}

}  // namespace soilunit::forces_detail
