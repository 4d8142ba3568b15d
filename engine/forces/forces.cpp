#include "forces/forces.hpp"

#include <omp.h>

#include <array>
#include <cmath>

#include "contact/kernels.hpp"
#include "forces/bond_forces.hpp"

namespace soilunit {
namespace {

/// Raw views of everything the pair kernel reads, so the hot loop does no
/// container indirection.
struct PairView {
  const double* __restrict pos;
  const double* __restrict vel;
  const std::uint16_t* species;
  std::size_t species_count;
  const PairConstants* table;
  std::array<Vec3, 27> shift;
  Mat3 velocity_gradient;
  bool clamp;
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
  const double* __restrict stiffness;
  const double* __restrict normal_damping;
  const double* __restrict tangential_damping;
};

PairColumns columns_of(PairContacts& pc) {
  return {pc.i.data(),       pc.j.data(),       pc.image.data(),  pc.touching.data(),
          pc.shear_x.data(), pc.shear_y.data(), pc.shear_z.data(), pc.roll_x.data(),
          pc.roll_y.data(),  pc.roll_z.data(),  pc.bridge.data(),  pc.stiffness_N_m.data(),
          pc.normal_damping_Ns_m.data(), pc.tangential_damping_Ns_m.data()};
}

/// Result of one contact: force on j, torques on i and j.
struct PairResult {
  double fx, fy, fz, tix, tiy, tiz, tjx, tjy, tjz;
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
        out = {f * dx, f * dy, f * dz, 0, 0, 0, 0, 0, 0};
        return kBridgeOnly;
      }
      pc.bridge[k] = 0;
    }
  }
  return kApart;
}

template <bool Rolling, bool Capillary, bool Hertz, bool Affine>
inline std::uint8_t pair_kernel(const PairView& v, const PairColumns& pc, std::size_t k, PairResult& out) {
  const Index i = pc.i[k], j = pc.j[k];
  const Vec3& sh = v.shift[pc.image[k]];
  const double dx = v.pos[kPosStride * j + 0] - v.pos[kPosStride * i + 0] + sh.x();
  const double dy = v.pos[kPosStride * j + 1] - v.pos[kPosStride * i + 1] + sh.y();
  const double dz = v.pos[kPosStride * j + 2] - v.pos[kPosStride * i + 2] + sh.z();
  const double r2 = dx * dx + dy * dy + dz * dz;
  const double ri = v.pos[kPosStride * i + 3], rj = v.pos[kPosStride * j + 3];
  const double sum = ri + rj;
  // Most candidates are apart: decide that from the position records alone,
  // before the velocity records and the pair table are loaded.
  if (r2 >= sum * sum) return apart_kernel<Rolling, Capillary>(v, pc, k, i, j, dx, dy, dz, r2, out);
  const double inv_mass_sum = v.vel[kVelStride * i + 6] + v.vel[kVelStride * j + 6];
  if (inv_mass_sum == 0.0) return apart_kernel<Rolling, Capillary>(v, pc, k, i, j, dx, dy, dz, r2, out);
  const PairConstants& c = v.table[v.species[i] * v.species_count + v.species[j]];

  const double r = std::sqrt(r2);
  const double inv_r = 1.0 / r;
  const double nx = dx * inv_r, ny = dy * inv_r, nz = dz * inv_r;
  const double delta = sum - r;
  const double arm_i = ri - 0.5 * delta, arm_j = rj - 0.5 * delta;

  double vrx = v.vel[kVelStride * j + 0] - v.vel[kVelStride * i + 0], vry = v.vel[kVelStride * j + 1] - v.vel[kVelStride * i + 1], vrz = v.vel[kVelStride * j + 2] - v.vel[kVelStride * i + 2];
  if constexpr (Affine) {
    const Vec3 affine = v.velocity_gradient * Vec3(dx, dy, dz);
    vrx += affine.x(), vry += affine.y(), vrz += affine.z();
  }
  // Contact-point velocity of j relative to i: v_rel - (a_i w_i + a_j w_j) x n.
  const double sx = arm_i * v.vel[kVelStride * i + 3] + arm_j * v.vel[kVelStride * j + 3];
  const double sy = arm_i * v.vel[kVelStride * i + 4] + arm_j * v.vel[kVelStride * j + 4];
  const double sz = arm_i * v.vel[kVelStride * i + 5] + arm_j * v.vel[kVelStride * j + 5];
  const double vcx = vrx - (sy * nz - sz * ny);
  const double vcy = vry - (sz * nx - sx * nz);
  const double vcz = vrz - (sx * ny - sy * nx);
  const double vn = vrx * nx + vry * ny + vrz * nz;  // > 0: separating
  const double vtx = vcx - vn * nx, vty = vcy - vn * ny, vtz = vcz - vn * nz;

  double f_n, k_t, c_t;
  if constexpr (Hertz) {
    const double m_eff = 1.0 / inv_mass_sum;
    const double r_star = ri * rj / sum;
    const contact::HertzStiffness hm = contact::hertz_mindlin(c.hertz_E_star_Pa, c.hertz_G_star_Pa, r_star, delta);
    const double c_n = contact::dashpot(c.two_ndamp, m_eff, hm.normal_tangent_N_m);
    f_n = hm.force_N - c_n * vn;
    if (v.clamp && f_n < 0.0) f_n = 0.0;
    k_t = hm.tangential_N_m;
    c_t = c.two_tdamp > 0.0 ? contact::dashpot(c.two_tdamp, m_eff, k_t) : 0.0;
  } else {
    const double k_n = pc.stiffness[k];
    f_n = contact::normal_force(k_n, pc.normal_damping[k], delta, -vn, v.clamp);
    k_t = c.shear_k * k_n;
    c_t = pc.tangential_damping[k];
  }

  double shx = pc.shear_x[k], shy = pc.shear_y[k], shz = pc.shear_z[k];
  contact::rotate_into_plane(shx, shy, shz, nx, ny, nz);
  shx += vtx * v.dt, shy += vty * v.dt, shz += vtz * v.dt;
  double ftx, fty, ftz;
  contact::tangential_force(k_t, c_t, c.mu * std::abs(f_n), shx, shy, shz, vtx, vty, vtz, ftx, fty, ftz);
  pc.shear_x[k] = shx, pc.shear_y[k] = shy, pc.shear_z[k] = shz;

  double f_total_n = f_n;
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
  out.tix = -arm_i * cx, out.tiy = -arm_i * cy, out.tiz = -arm_i * cz;
  out.tjx = -arm_j * cx, out.tjy = -arm_j * cy, out.tjz = -arm_j * cz;

  if constexpr (Rolling) {
    if (c.mu_rolling > 0.0) {
      double wrx = v.vel[kVelStride * i + 3] - v.vel[kVelStride * j + 3], wry = v.vel[kVelStride * i + 4] - v.vel[kVelStride * j + 4], wrz = v.vel[kVelStride * i + 5] - v.vel[kVelStride * j + 5];
      const double wn = wrx * nx + wry * ny + wrz * nz;
      wrx -= wn * nx, wry -= wn * ny, wrz -= wn * nz;  // twisting is not resisted
      double ax = pc.roll_x[k], ay = pc.roll_y[k], az = pc.roll_z[k];
      contact::rotate_into_plane(ax, ay, az, nx, ny, nz);
      ax += wrx * v.dt, ay += wry * v.dt, az += wrz * v.dt;
      const double r_eff = ri * rj / sum;
      double mx, my, mz;
      contact::rolling_torque(k_t, r_eff, c.mu_rolling * std::abs(f_n) * r_eff, ax, ay, az, mx, my, mz);
      pc.roll_x[k] = ax, pc.roll_y[k] = ay, pc.roll_z[k] = az;
      out.tix += mx, out.tiy += my, out.tiz += mz;
      out.tjx -= mx, out.tjy -= my, out.tjz -= mz;
    }
  }
  return kTouching;
}

/// The kernel's view of the state, its per-particle records packed here
/// unless the step's kick-drift pass already did (packed_particles.hpp).
PairView make_view(const SimModel& model, SimState& s, double dt) {
  const ParticleArrays& p = s.particles;
  const std::ptrdiff_t n = std::ptrdiff_t(p.size());
  PackedParticles& packed = s.packed;
  if (!packed.current || packed.pos.size() != std::size_t(n) * kPosStride) {
    packed.pos.resize(std::size_t(n) * kPosStride);
    packed.vel.resize(std::size_t(n) * kVelStride);
    double* __restrict pp = packed.pos.data();
    double* __restrict vv = packed.vel.data();
#pragma omp parallel for schedule(static) if (n >= kMinParallelItems)
    for (std::ptrdiff_t i = 0; i < n; ++i) {
      pp[kPosStride * i + 0] = p.x[i], pp[kPosStride * i + 1] = p.y[i], pp[kPosStride * i + 2] = p.z[i];
      pp[kPosStride * i + 3] = p.radius_m[i];
      vv[kVelStride * i + 0] = p.vx[i], vv[kVelStride * i + 1] = p.vy[i], vv[kVelStride * i + 2] = p.vz[i];
      vv[kVelStride * i + 3] = p.wx[i], vv[kVelStride * i + 4] = p.wy[i], vv[kVelStride * i + 5] = p.wz[i];
      vv[kVelStride * i + 6] = p.inv_mass_1_kg[i], vv[kVelStride * i + 7] = 0.0;
    }
  }
  packed.current = false;  // the caller may change the particles before the next force stage
  PairView v{packed.pos.data(), packed.vel.data(), p.species.data(), model.species.size(), model.pair_table.data(), {},
             s.domain.velocity_gradient_1_s, model.law.clamp_normal_force, dt};
  for (int a = -1; a <= 1; ++a)
    for (int b = -1; b <= 1; ++b)
      for (int c = -1; c <= 1; ++c) v.shift[(a + 1) * 9 + (b + 1) * 3 + (c + 1)] = s.domain.cell_m * Vec3(a, b, c);
  return v;
}

/// How many pairs ahead the force loop prefetches the partner's records.
inline constexpr std::uint32_t kPrefetchAhead = 8;

template <bool Rolling, bool Capillary, bool Hertz, bool Affine>
void pair_forces(const SimModel& model, SimState& s, double dt) {
  const PairView v = make_view(model, s, dt);
  PairContacts& pc = s.pairs;
  const PairColumns cols = columns_of(pc);
  ParticleArrays& p = s.particles;
  const std::ptrdiff_t n = std::ptrdiff_t(p.size());
  // One thread adds the j-side contributions straight into these sums, in
  // ascending pair order; several threads store them per pair and each
  // particle gathers its own, in the same order. Small scenes that record
  // pair forces take the stored path on one thread (same sums, no barriers).
  const bool direct = !s.record_pair_forces && (omp_get_max_threads() == 1 || n < kMinParallelItems);
  thread_local std::vector<double> j_sums;  // per particle: fx, fy, fz, tx, ty, tz, 2 unused (one cache line)
  if (direct) j_sums.assign(std::size_t(n) * 8, 0.0);
  double* __restrict js = j_sums.data();
  const std::uint32_t* __restrict owner_offsets = pc.owner_offsets.data();
  PairLoad* __restrict loads = pc.load.data();
  const std::uint32_t total_pairs = static_cast<std::uint32_t>(pc.size());
  double *__restrict fx = p.fx.data(), *__restrict fy = p.fy.data(), *__restrict fz = p.fz.data();
  double *__restrict tx = p.tx.data(), *__restrict ty = p.ty.data(), *__restrict tz = p.tz.data();
#pragma omp parallel if (!direct && n >= kMinParallelItems)
  {
#pragma omp for schedule(static)
    for (std::ptrdiff_t i = 0; i < n; ++i) {
      double sfx = 0, sfy = 0, sfz = 0, stx = 0, sty = 0, stz = 0;  // i side, ascending pairs
      for (std::uint32_t k = owner_offsets[i]; k < owner_offsets[i + 1]; ++k) {
        // The partner's records are the loads that miss: ask for those of a
        // pair a few ahead (the list is in memory order; no effect on results).
        if (k + kPrefetchAhead < total_pairs) {
          const Index ahead = cols.j[k + kPrefetchAhead];
          __builtin_prefetch(v.pos + kPosStride * ahead);
          __builtin_prefetch(v.vel + kVelStride * ahead);
        }
        PairResult r;
        const std::uint8_t state = pair_kernel<Rolling, Capillary, Hertz, Affine>(v, cols, k, r);
        cols.touching[k] = state;
        if (state == kApart) continue;
        sfx -= r.fx, sfy -= r.fy, sfz -= r.fz;
        stx += r.tix, sty += r.tiy, stz += r.tiz;
        if (direct) {
          double* sj = js + 8 * std::size_t(cols.j[k]);
          sj[0] += r.fx, sj[1] += r.fy, sj[2] += r.fz;
          sj[3] += r.tjx, sj[4] += r.tjy, sj[5] += r.tjz;
        } else {
          PairLoad& load = loads[k];
          load.force_N[0] = r.fx, load.force_N[1] = r.fy, load.force_N[2] = r.fz;
          load.torque_j_Nm[0] = r.tjx, load.torque_j_Nm[1] = r.tjy, load.torque_j_Nm[2] = r.tjz;
        }
      }
      fx[i] = sfx, fy[i] = sfy, fz[i] = sfz;
      tx[i] = stx, ty[i] = sty, tz[i] = stz;
    }
    // (implicit barrier: every pair is evaluated before any gather)
#pragma omp for schedule(static)
    for (std::ptrdiff_t q = 0; q < n; ++q) {
      double gx = 0, gy = 0, gz = 0, gtx = 0, gty = 0, gtz = 0;  // j side, ascending pairs
      if (direct) {
        const double* sq = js + 8 * std::size_t(q);
        gx = sq[0], gy = sq[1], gz = sq[2], gtx = sq[3], gty = sq[4], gtz = sq[5];
      } else {
        for (std::uint32_t e = pc.j_offsets[q]; e < pc.j_offsets[q + 1]; ++e) {
          const std::uint32_t k = pc.j_pairs[e];
          if (cols.touching[k] == kApart) continue;
          const PairLoad& load = loads[k];
          gx += load.force_N[0], gy += load.force_N[1], gz += load.force_N[2];
          gtx += load.torque_j_Nm[0], gty += load.torque_j_Nm[1], gtz += load.torque_j_Nm[2];
        }
      }
      fx[q] += gx, fy[q] += gy, fz[q] += gz;
      tx[q] += gtx, ty[q] += gty, tz[q] += gtz;
    }
  }
}

using PairForceFn = void (*)(const SimModel&, SimState&, double);

template <bool R, bool C, bool H>
PairForceFn pick_affine(bool affine) {
  return affine ? &pair_forces<R, C, H, true> : &pair_forces<R, C, H, false>;
}
template <bool R, bool C>
PairForceFn pick_hertz(bool hertz, bool affine) {
  return hertz ? pick_affine<R, C, true>(affine) : pick_affine<R, C, false>(affine);
}
template <bool R>
PairForceFn pick_capillary(bool capillary, bool hertz, bool affine) {
  return capillary ? pick_hertz<R, true>(hertz, affine) : pick_hertz<R, false>(hertz, affine);
}
PairForceFn pick_pair_forces(const Features& f, bool affine) {
  return f.rolling ? pick_capillary<true>(f.capillary, f.hertz, affine)
                   : pick_capillary<false>(f.capillary, f.hertz, affine);
}

/// One wall contact; the wall plays sphere i, the particle plays j. The wall
/// is flat and infinitely heavy: contact point on its surface (arm R - delta),
/// R_eff = R for rolling and Hertz. Only the linear k_N follows the image-sphere
/// convention of walls.hpp.
bool wall_kernel(const SimModel& model, SimState& s, std::size_t k, double dt) {
  WallContacts& wc = s.wall_contacts;
  const ParticleArrays& p = s.particles;
  const Index q = wc.particle[k];
  const WallSpec& spec = model.walls[wc.wall[k]];
  const WallState& ws = s.walls[wc.wall[k]];
  const Vec3 centre(p.x[q], p.y[q], p.z[q]);
  const double radius = p.radius_m[q];
  const WallGap g = wall_gap(spec, ws, centre, radius);
  if (g.gap_m >= 0.0 || p.inv_mass_1_kg[q] == 0.0) {
    wc.shear_x[k] = wc.shear_y[k] = wc.shear_z[k] = 0.0;
    if (model.features.rolling) wc.roll_x[k] = wc.roll_y[k] = wc.roll_z[k] = 0.0;
    return false;
  }
  const Vec3 n = g.normal;
  const double delta = -g.gap_m;
  const double arm = radius - delta;
  const PairConstants& c = model.pair_table[spec.species * model.species.size() + p.species[q]];
  const double wall_bulk_radius = model.species[spec.species].bulk_modulus_Pa() * radius;
  const double m_eff = 1.0 / p.inv_mass_1_kg[q];

  Vec3 v_rel = Vec3(p.vx[q], p.vy[q], p.vz[q]) - wall_surface_velocity(spec, ws, n);
  if (s.domain.deforming()) v_rel += s.domain.velocity_gradient_1_s * (centre - s.domain.origin_m);
  const Vec3 w(p.wx[q], p.wy[q], p.wz[q]);
  const Vec3 v_c = v_rel - arm * w.cross(n);
  const double vn = v_rel.dot(n);
  const Vec3 vt = v_c - vn * n;

  double f_n, k_t;
  if (model.features.hertz) {
    const contact::HertzStiffness hm = contact::hertz_mindlin(c.hertz_E_star_Pa, c.hertz_G_star_Pa, radius, delta);
    f_n = hm.force_N - contact::dashpot(c.two_ndamp, m_eff, hm.normal_tangent_N_m) * vn;
    if (model.law.clamp_normal_force && f_n < 0.0) f_n = 0.0;
    k_t = hm.tangential_N_m;
  } else {
    const double k_n = contact::linear_normal_stiffness(c.norm_k_factor, c.absolute_kn_N_m, wall_bulk_radius,
                                                        p.bulk_radius_N_m[q]);
    f_n = contact::normal_force(k_n, contact::dashpot(c.two_ndamp, m_eff, k_n), delta, -vn,
                                model.law.clamp_normal_force);
    k_t = c.shear_k * k_n;
  }
  const double c_t = c.two_tdamp > 0.0 ? contact::dashpot(c.two_tdamp, m_eff, k_t) : 0.0;
  double shx = wc.shear_x[k], shy = wc.shear_y[k], shz = wc.shear_z[k];
  contact::rotate_into_plane(shx, shy, shz, n.x(), n.y(), n.z());
  shx += vt.x() * dt, shy += vt.y() * dt, shz += vt.z() * dt;
  Vec3 ft;
  contact::tangential_force(k_t, c_t, c.mu * std::abs(f_n), shx, shy, shz, vt.x(), vt.y(), vt.z(), ft.x(), ft.y(), ft.z());
  wc.shear_x[k] = shx, wc.shear_y[k] = shy, wc.shear_z[k] = shz;

  const Vec3 force = f_n * n + ft;
  Vec3 torque = -arm * n.cross(ft);
  if (model.features.rolling && c.mu_rolling > 0.0) {
    Vec3 w_roll = -w;  // wall (i) minus particle (j); the wall does not spin
    w_roll -= w_roll.dot(n) * n;
    double ax = wc.roll_x[k], ay = wc.roll_y[k], az = wc.roll_z[k];
    contact::rotate_into_plane(ax, ay, az, n.x(), n.y(), n.z());
    ax += w_roll.x() * dt, ay += w_roll.y() * dt, az += w_roll.z() * dt;
    const double r_eff = radius;  // R R_wall / (R + R_wall) as R_wall -> infinity
    double mx, my, mz;
    contact::rolling_torque(k_t, r_eff, c.mu_rolling * std::abs(f_n) * r_eff, ax, ay, az, mx, my, mz);
    wc.roll_x[k] = ax, wc.roll_y[k] = ay, wc.roll_z[k] = az;
    torque -= Vec3(mx, my, mz);  // torque on j is minus the torque on i
  }
  wc.force_x[k] = force.x(), wc.force_y[k] = force.y(), wc.force_z[k] = force.z();
  wc.torque_x[k] = torque.x(), wc.torque_y[k] = torque.y(), wc.torque_z[k] = torque.z();
  const Vec3 point = centre - arm * n;
  wc.contact_x[k] = point.x(), wc.contact_y[k] = point.y(), wc.contact_z[k] = point.z();
  return true;
}

void wall_forces(const SimModel& model, SimState& s, double dt) {
  WallContacts& wc = s.wall_contacts;
  const std::ptrdiff_t m = std::ptrdiff_t(wc.size());
#pragma omp parallel for schedule(static) if (m >= kMinParallelItems)
  for (std::ptrdiff_t k = 0; k < m; ++k) wc.touching[k] = wall_kernel(model, s, std::size_t(k), dt) ? 1 : 0;
  for (WallState& w : s.walls) {
    w.force_N = w.torque_Nm = Vec3::Zero();
    w.compressive_force_N = w.contact_stiffness_N_m = w.elastic_compressive_force_N = 0;
  }
  ParticleArrays& p = s.particles;
  for (std::ptrdiff_t k = 0; k < m; ++k) {
    if (!wc.touching[k]) continue;
    const Index q = wc.particle[k];
    const Vec3 f(wc.force_x[k], wc.force_y[k], wc.force_z[k]);
    p.fx[q] += f.x(), p.fy[q] += f.y(), p.fz[q] += f.z();
    p.tx[q] += wc.torque_x[k], p.ty[q] += wc.torque_y[k], p.tz[q] += wc.torque_z[k];
    WallState& w = s.walls[wc.wall[k]];
    const Vec3 point(wc.contact_x[k], wc.contact_y[k], wc.contact_z[k]);
    w.force_N -= f;
    w.torque_Nm -= (point - w.point_m).cross(f);
    const WallGap g = wall_gap(model.walls[wc.wall[k]], w, Vec3(p.x[q], p.y[q], p.z[q]), p.radius_m[q]);
    w.compressive_force_N += f.dot(g.normal);
    if (!model.features.hertz) {
      const WallSpec& spec = model.walls[wc.wall[k]];
      const PairConstants& c = model.pair_table[spec.species * model.species.size() + p.species[q]];
      const double k_n = contact::linear_normal_stiffness(
          c.norm_k_factor, c.absolute_kn_N_m, model.species[spec.species].bulk_modulus_Pa() * p.radius_m[q],
          p.bulk_radius_N_m[q]);
      w.contact_stiffness_N_m += k_n;
      w.elastic_compressive_force_N += k_n * -g.gap_m;
    }
  }
}

}  // namespace

void compute_forces(const SimModel& model, SimState& s, double dt_s) {
  // Every particle's force and torque is assigned by the pair stage (a sum
  // that starts at zero), then the walls add theirs.
  pick_pair_forces(model.features, s.domain.deforming() || model.kernel_affine_compiled_in)(model, s, dt_s);
  wall_forces(model, s, dt_s);
  if (!model.bonds.empty() || !model.pressure_faces.empty()) {
    refresh_id_map(s);
    add_bond_and_face_forces(model, s);
  }
}

}  // namespace soilunit
