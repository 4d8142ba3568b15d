#include "integrate/integration.hpp"

#include <omp.h>

#include <cmath>
#include <cstddef>

namespace soilunit {
namespace {

/// One particle's half kick, v += dt/2 (f/m + g), w += dt/2 T/I, with
/// optional Cundall local damping (each component of the unbalanced force
/// reduced by alpha |F| against v), on values the caller holds: the separate
/// half kick and the fused kick-drift pass share this arithmetic exactly.
struct HalfKick {
  double h, gx, gy, gz, alpha;
  const double *__restrict im, *__restrict ii, *__restrict mass;
  const double *__restrict fx, *__restrict fy, *__restrict fz, *__restrict tx, *__restrict ty, *__restrict tz;

  HalfKick(const SimModel& m, const ParticleArrays& p, double dt)
      : h(0.5 * dt), gx(m.gravity_m_s2.x()), gy(m.gravity_m_s2.y()), gz(m.gravity_m_s2.z()),
        alpha(m.local_damping), im(p.inv_mass_1_kg.data()), ii(p.inv_inertia_1_kgm2.data()), mass(p.mass_kg.data()),
        fx(p.fx.data()), fy(p.fy.data()), fz(p.fz.data()), tx(p.tx.data()), ty(p.ty.data()), tz(p.tz.data()) {}

  template <bool Damped>
  void apply(std::ptrdiff_t i, double& ux, double& uy, double& uz, double& qx, double& qy, double& qz) const {
    double ax = fx[i] + mass[i] * gx, ay = fy[i] + mass[i] * gy, az = fz[i] + mass[i] * gz;
    double bx = tx[i], by = ty[i], bz = tz[i];
    if constexpr (Damped) {
      auto damp = [a = alpha](double f, double v) { return v == 0 ? f : f - a * std::abs(f) * (v > 0 ? 1 : -1); };
      ax = damp(ax, ux), ay = damp(ay, uy), az = damp(az, uz);
      bx = damp(bx, qx), by = damp(by, qy), bz = damp(bz, qz);
    }
    ux += h * ax * im[i], uy += h * ay * im[i], uz += h * az * im[i];
    qx += h * bx * ii[i], qy += h * by * ii[i], qz += h * bz * ii[i];
  }
};

/// The half kick of every free particle. Returns true if any velocity became
/// non-finite.
template <bool Damped>
bool half_kick(const SimModel& m, SimState& s, double dt) {
  ParticleArrays& p = s.particles;
  const ForcePlan& plan = s.pairs.plan;
  const HalfKick kick(m, p, dt);
  const std::size_t n = p.size();
  const std::uint8_t* __restrict fixed = p.fixed.data();
  double *__restrict vx = p.vx.data(), *__restrict vy = p.vy.data(), *__restrict vz = p.vz.data();
  double *__restrict wx = p.wx.data(), *__restrict wy = p.wy.data(), *__restrict wz = p.wz.data();
  int bad = 0;
#pragma omp parallel reduction(| : bad) if (std::ptrdiff_t(n) >= kMinParallelItems)
  {
    const auto [begin, end] = plan.particles_of(omp_get_thread_num(), omp_get_num_threads(), n);
    for (std::ptrdiff_t i = std::ptrdiff_t(begin); i < std::ptrdiff_t(end); ++i) {
      if (fixed[i]) continue;
      double ux = vx[i], uy = vy[i], uz = vz[i], qx = wx[i], qy = wy[i], qz = wz[i];
      kick.apply<Damped>(i, ux, uy, uz, qx, qy, qz);
      vx[i] = ux, vy[i] = uy, vz[i] = uz, wx[i] = qx, wy[i] = qy, wz[i] = qz;
      // x - x is 0 for finite x and NaN for NaN or Inf: one test for all six.
      const double probe = (ux - ux) + (uy - uy) + (uz - uz) + (qx - qx) + (qy - qy) + (qz - qz);
      bad |= probe == 0.0 ? 0 : 1;
    }
  }
  return bad != 0;
}

bool half_kick_dispatch(const SimModel& m, SimState& s, double dt) {
  return m.local_damping > 0 ? half_kick<true>(m, s, dt) : half_kick<false>(m, s, dt);
}

/// The first half kick and the drift in one pass over the particles, which
/// also writes the pair kernel's packed records (packed_particles.hpp) from
/// the values it has in registers: the same arithmetic, per particle and in
/// the same order, as a half kick followed by a drift, so the results are
/// those of the separate passes, with two fewer sweeps over the columns.
template <bool Damped, bool Deforming>
void kick_drift_pack(const SimModel& m, SimState& s, double dt) {
  ParticleArrays& p = s.particles;
  const HalfKick kick(m, p, dt);
  const Mat3 l = s.domain.velocity_gradient_1_s;
  const Vec3 o = s.domain.origin_m;
  const std::ptrdiff_t n = std::ptrdiff_t(p.size());
  PackedParticles& packed = s.packed;
  packed.pos.resize(std::size_t(n) * kPosStride);
  packed.vel.resize(std::size_t(n) * kVelStride);
  double* __restrict pp = packed.pos.data();
  double* __restrict vv = packed.vel.data();
  const std::uint8_t* __restrict fixed = p.fixed.data();
  const double* __restrict im = p.inv_mass_1_kg.data();
  const double* __restrict radius = p.radius_m.data();
  const double* __restrict bulk_radius = p.bulk_radius_N_m.data();
  double *__restrict vx = p.vx.data(), *__restrict vy = p.vy.data(), *__restrict vz = p.vz.data();
  double *__restrict wx = p.wx.data(), *__restrict wy = p.wy.data(), *__restrict wz = p.wz.data();
  double *__restrict x = p.x.data(), *__restrict y = p.y.data(), *__restrict z = p.z.data();
  const ForcePlan& plan = s.pairs.plan;
#pragma omp parallel if (n >= kMinParallelItems)
  {
    const auto [begin, end] = plan.particles_of(omp_get_thread_num(), omp_get_num_threads(), std::size_t(n));
    for (std::ptrdiff_t i = std::ptrdiff_t(begin); i < std::ptrdiff_t(end); ++i) {
      double ux = vx[i], uy = vy[i], uz = vz[i], qx = wx[i], qy = wy[i], qz = wz[i];
      double px = x[i], py = y[i], pz = z[i];
      if (!fixed[i]) {
        kick.apply<Damped>(i, ux, uy, uz, qx, qy, qz);
        vx[i] = ux, vy[i] = uy, vz[i] = uz, wx[i] = qx, wy[i] = qy, wz[i] = qz;
        double sx = ux, sy = uy, sz = uz;
        if constexpr (Deforming) {
          const Vec3 affine = l * (Vec3(px, py, pz) - o);
          sx += affine.x(), sy += affine.y(), sz += affine.z();
        }
        px += sx * dt, py += sy * dt, pz += sz * dt;
        x[i] = px, y[i] = py, z[i] = pz;
      }
      double* rec = pp + kPosStride * i;
      rec[0] = px, rec[1] = py, rec[2] = pz, rec[3] = radius[i];
      double* vel = vv + kVelStride * i;
      vel[0] = ux, vel[1] = uy, vel[2] = uz, vel[3] = qx, vel[4] = qy, vel[5] = qz;
      vel[6] = im[i], vel[7] = bulk_radius[i];
    }
  }
  if constexpr (Deforming) s.domain.cell_m = (Mat3::Identity() + l * dt) * s.domain.cell_m;
  packed.current = true;
}

void kick_drift_pack_dispatch(const SimModel& m, SimState& s, double dt) {
  const bool damped = m.local_damping > 0, deforming = s.domain.deforming();
  if (damped) {
    deforming ? kick_drift_pack<true, true>(m, s, dt) : kick_drift_pack<true, false>(m, s, dt);
  } else {
    deforming ? kick_drift_pack<false, true>(m, s, dt) : kick_drift_pack<false, false>(m, s, dt);
  }
}

}  // namespace

bool half_kick(const CompiledModel& model, SimState& state) {
  return half_kick_dispatch(model.spec, state, model.dt_s);
}

void kick_drift_pack(const CompiledModel& model, SimState& state) {
  kick_drift_pack_dispatch(model.spec, state, model.dt_s);
}

}  // namespace soilunit
