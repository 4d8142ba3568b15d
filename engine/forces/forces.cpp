#include "forces/forces.hpp"

#include <omp.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "contact/kernels.hpp"
#include "contact/submodels/registry.hpp"
#include "forces/bond_forces.hpp"
#include "forces/dialect_kernel.hpp"
#include "forces/pair_batch_simd.hpp"
#include "forces/pair_kernel.hpp"
#include "forces/thread_shares.hpp"

namespace soilunit {
namespace {

using namespace forces_detail;

/// The kernel's view of the state, its per-particle records packed here
/// unless the step's kick-drift pass already did (packed_particles.hpp).
PairView make_view(const CompiledModel& model, SimState& s, double dt) {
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
      vv[kVelStride * i + 6] = p.inv_mass_1_kg[i], vv[kVelStride * i + 7] = p.bulk_radius_N_m[i];
    }
  }
  packed.current = false;  // the caller may change the particles before the next force stage
  PairView v{packed.pos.data(),
             packed.vel.data(),
             p.species.data(),
             model.spec.species.size(),
             model.pair_table.data(),
             model.spec.dialect_pairs.empty() ? nullptr : model.spec.dialect_pairs.data(),
             {},
             s.domain.velocity_gradient_1_s,
             model.spec.law.dialect == Dialect::kLsDyna ? model.spec.law.clamp_normal_force
                                                         : model.spec.law.sub_models.limit_damping,
             dt};
  for (int a = -1; a <= 1; ++a)
    for (int b = -1; b <= 1; ++b)
      for (int c = -1; c <= 1; ++c) v.shift[(a + 1) * 9 + (b + 1) * 3 + (c + 1)] = s.domain.cell_m * Vec3(a, b, c);
  return v;
}

/// Relative cost of a touching candidate against an apart one (the split is
/// a few loads and a compare, a contact the whole law). From profiles of the
/// settling bed on two threads: 1 left the first thread 33% more kernel time
/// than the second, 3 the second 23% more than the first; 2 lies between.
constexpr std::uint64_t kTouchingCost = 2;

/// Each thread's share of the cost for `threads` threads (ForcePlan::shares),
/// equal until learnt.
std::vector<double>& shares_for(ForcePlan& plan, std::size_t threads) {
  if (plan.shares.size() <= threads) plan.shares.resize(threads + 1);
  std::vector<double>& share = plan.shares[threads];
  if (share.size() != threads) share.assign(threads, 1.0 / double(threads));
  return share;
}

/// Plans the force stage's split for `threads` threads (ForcePlan): runs of
/// whole owners, each thread's learnt share of the cost (thread_shares.hpp),
/// the touching state of the last step (or the history a rebuild carried
/// over) standing in for this one's; then marks how each particle's j side
/// arrives (JSide): gathered where a pair comes from another thread's owners,
/// late where one comes from an owner above the particle (across size
/// levels), inline otherwise; and, for a gathered particle, which of its
/// pairs the lowest thread that sends it any sums as it goes (all of that
/// thread's, the first of the particle's ascending j side).
void plan_force_stage(PairContacts& pc, std::size_t n, int threads) {
  ForcePlan& plan = pc.plan;
  std::vector<std::uint64_t> cost(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    std::uint64_t c = 0;
    for (std::uint32_t k = pc.owner_offsets[i]; k < pc.owner_offsets[i + 1]; ++k)
      c += pc.touching[k] != 0 ? kTouchingCost : 1;
    cost[i + 1] = cost[i] + c;
  }
  // What the last plan's owner loops took, learnt for its thread count first.
  const std::size_t timed = plan.timing.size();
  if (timed > 1) shares_for(plan, timed) = learned_shares(shares_for(plan, timed), plan.timing);
  const std::vector<double>& share = shares_for(plan, std::size_t(threads));
  plan.first_owner.assign(std::size_t(threads) + 1, std::uint32_t(n));
  plan.first_owner[0] = 0;
  double before = 0;  // the shares of the threads before t
  for (int t = 1; t < threads; ++t) {
    before += share[std::size_t(t) - 1];
    const auto target = std::uint64_t(std::llround(double(cost[n]) * before));
    plan.first_owner[t] = std::uint32_t(std::lower_bound(cost.begin(), cost.end() - 1, target) - cost.begin());
  }
  plan.timing.assign(std::size_t(threads), OwnerLoopTiming{});
  for (int t = 0; t < threads; ++t) plan.timing[t].cost = cost[plan.first_owner[t + 1]] - cost[plan.first_owner[t]];
  plan.j_side.assign(n, kJSideInline);
  std::vector<std::uint32_t>& summed_below = plan.j_summed_below;
  summed_below.assign(n, ForcePlan::kNoneStored);  // first: the lowest sending thread
  for (int t = 0; t < threads; ++t) {
    const std::uint32_t begin = plan.first_owner[t], end = plan.first_owner[t + 1];
    for (std::uint32_t k = pc.owner_offsets[begin]; k < pc.owner_offsets[end]; ++k) {
      const Index j = pc.j[k];
      const std::uint8_t side = j < begin || j >= end ? kJSideGathered : pc.i[k] > j ? kJSideLate : kJSideInline;
      plan.j_side[j] = std::max(plan.j_side[j], side);
      if (summed_below[j] == ForcePlan::kNoneStored) summed_below[j] = std::uint32_t(t);
    }
  }
  for (std::size_t q = 0; q < n; ++q)  // then: the end of that thread's pairs
    summed_below[q] = plan.j_side[q] == kJSideGathered ? pc.owner_offsets[plan.first_owner[summed_below[q] + 1]]
                                                       : ForcePlan::kNoneStored;
  plan.unfinished.clear();
  plan.first_unfinished.assign(std::size_t(threads) + 1, 0);
  for (int t = 0; t < threads; ++t) {
    for (std::uint32_t q = plan.first_owner[t]; q < plan.first_owner[t + 1]; ++q)
      if (plan.j_side[q] != kJSideInline) plan.unfinished.push_back(q);
    plan.first_unfinished[t + 1] = std::uint32_t(plan.unfinished.size());
  }
  plan.threads = threads;
}

/// The widest batched kernel (pair_batch_simd.hpp) this build runs on this
/// processor: 8 pairs per vector (AVX-512), 4 (AVX2), or 1 (scalar only).
int processor_kernel_lanes() {
#ifdef SOILUNIT_HAVE_SIMD_KERNEL
  static const int lanes = __builtin_cpu_supports("avx512f") ? 8 : __builtin_cpu_supports("avx2") ? 4 : 1;
  return lanes;
#else
  return 1;
#endif
}

using WallKernelFn = bool (*)(const CompiledModel&, SimState&, std::size_t, double);
bool wall_kernel(const CompiledModel& model, SimState& s, std::size_t k, double dt);
template <class Kernel>
bool dialect_wall_kernel(const CompiledModel& model, SimState& s, std::size_t k, double dt);
template <WallKernelFn Wall>
void wall_contacts_of(const CompiledModel& model, SimState& s, double dt, std::ptrdiff_t begin, std::ptrdiff_t end);

/// The report's law over a range of owners: the batched kernel where it
/// implements the scene's features and `lanes` allows, else the scalar one.
template <bool Rolling, bool Capillary, bool Hertz, bool Affine>
struct ReportOwnerRange {
  static constexpr bool kBatchable = !Capillary && !Hertz;  // what the batched kernel implements
  static constexpr WallKernelFn kWall = &wall_kernel;
  static void run(const PairView& v, const PairColumns& cols, const ForceSink& out, std::ptrdiff_t i_begin,
                  std::ptrdiff_t i_end, [[maybe_unused]] int lanes) {
#ifdef SOILUNIT_HAVE_SIMD_KERNEL
    if constexpr (kBatchable) {
      if (lanes >= 8) return avx512::owner_range<Rolling, Affine>(v, cols, out, i_begin, i_end);
      if (lanes >= 4) return avx2::owner_range<Rolling, Affine>(v, cols, out, i_begin, i_end);
    }
#endif
    owner_range_scalar<ReportPairKernel<Rolling, Capillary, Hertz, Affine>>(v, cols, out, i_begin, i_end);
  }
};

/// A dialect's kernel over a range of owners (scalar only).
template <class Kernel>
struct ScalarOwnerRange {
  static constexpr bool kBatchable = false;
  static constexpr WallKernelFn kWall = &dialect_wall_kernel<Kernel>;
  static void run(const PairView& v, const PairColumns& cols, const ForceSink& out, std::ptrdiff_t i_begin,
                  std::ptrdiff_t i_end, int) {
    owner_range_scalar<Kernel>(v, cols, out, i_begin, i_end);
  }
};

template <class OwnerRange>
void pair_forces(const CompiledModel& model, int max_lanes, SimState& s, double dt) {
  const PairView v = make_view(model, s, dt);
  PairContacts& pc = s.pairs;
  const PairColumns cols = columns_of(pc);
  ParticleArrays& p = s.particles;
  const std::ptrdiff_t n = std::ptrdiff_t(p.size());
  if (pc.j_sums.size() != std::size_t(n) * 8) pc.j_sums.assign(std::size_t(n) * 8, 0.0);
  if (s.record_pair_forces) s.servo_sums.resize(std::size_t(n) * kServoColumns);
  double* servo_sums = s.record_pair_forces ? s.servo_sums.data() : nullptr;
  const int lanes = OwnerRange::kBatchable ? std::min(max_lanes, processor_kernel_lanes()) : 1;
  double *__restrict fx = p.fx.data(), *__restrict fy = p.fy.data(), *__restrict fz = p.fz.data();
  double *__restrict tx = p.tx.data(), *__restrict ty = p.ty.data(), *__restrict tz = p.tz.data();
  const PairLoad* __restrict loads = pc.load.data();
  double* __restrict js = pc.j_sums.data();
#pragma omp parallel if (n >= kMinParallelItems)
  {
    const int t = omp_get_thread_num(), threads = omp_get_num_threads();
#pragma omp single
    if (pc.plan.threads != threads || pc.plan.j_side.size() != std::size_t(n))
      plan_force_stage(pc, std::size_t(n), threads);
    // (the implicit barrier of single publishes the plan)
    const ForcePlan& plan = pc.plan;
    const ForceSink out{fx, fy, fz, tx, ty, tz, js, pc.load.data(), plan.j_side.data(), plan.j_summed_below.data(),
                        pc.owner_offsets.data(), static_cast<std::uint32_t>(pc.size()), s.record_pair_forces,
                        servo_sums};
    const std::ptrdiff_t i_begin = plan.first_owner[t], i_end = plan.first_owner[t + 1];
    const auto loop_start = std::chrono::steady_clock::now();
    OwnerRange::run(v, cols, out, i_begin, i_end, lanes);
    if (threads > 1) {  // the owner loop's time, for the next plan's shares
      pc.plan.timing[std::size_t(t)].busy_s +=
          std::chrono::duration<double>(std::chrono::steady_clock::now() - loop_start).count();
#pragma omp barrier
    }
    // (every sum and stored load is written before any gather). The owner
    // loop has finished its inline particles; each thread adds the j sides
    // of its others: the sums (of its own pairs, or of a gathered particle's
    // lowest sender), then a gathered particle's stored loads, in ascending
    // pair order. The sums are reset as they are read, so they are zero for
    // the next stage.
    const std::uint8_t* __restrict j_side = plan.j_side.data();
    const std::uint32_t* __restrict summed_below = plan.j_summed_below.data();
    const std::uint32_t* __restrict unfinished = plan.unfinished.data();
    const std::uint32_t u_end = plan.first_unfinished[std::size_t(t) + 1];
    for (std::uint32_t u = plan.first_unfinished[std::size_t(t)]; u < u_end; ++u) {
      // A gathered particle's sums come from the other core: ask for a few
      // ahead, so their misses overlap (no effect on results).
      if (u + kPrefetchAhead < u_end) __builtin_prefetch(js + 8 * std::size_t(unfinished[u + kPrefetchAhead]), 1);
      const std::uint32_t q = unfinished[u];
      double* sq = js + 8 * std::size_t(q);
      double gx = sq[0], gy = sq[1], gz = sq[2], gtx = sq[3], gty = sq[4], gtz = sq[5];  // j side, ascending pairs
      sq[0] = sq[1] = sq[2] = sq[3] = sq[4] = sq[5] = 0.0;
      if (j_side[q] == kJSideGathered) {
        for (std::uint32_t e = pc.j_offsets[q]; e < pc.j_offsets[q + 1]; ++e) {
          const std::uint32_t k = pc.j_pairs[e];
          if (k < summed_below[q] || cols.touching[k] == kApart) continue;
          const PairLoad& load = loads[k];
          gx += load.force_N[0], gy += load.force_N[1], gz += load.force_N[2];
          gtx += load.torque_j_Nm[0], gty += load.torque_j_Nm[1], gtz += load.torque_j_Nm[2];
        }
      }
      fx[q] += gx, fy[q] += gy, fz[q] += gz;
      tx[q] += gtx, ty[q] += gty, tz[q] += gtz;
    }
    // The walls' share of the same particles, on the same core (their lines
    // are this core's; a static split of the wall contacts sent half of them
    // to the core that owns none of a floor's particles).
    wall_contacts_of<OwnerRange::kWall>(model, s, dt, i_begin, i_end);
  }
  s.servo_sums_current = s.record_pair_forces;
}

using PairForceFn = void (*)(const CompiledModel&, int max_lanes, SimState&, double);

template <bool R, bool C, bool H>
PairForceFn pick_affine(bool affine) {
  return affine ? &pair_forces<ReportOwnerRange<R, C, H, true>> : &pair_forces<ReportOwnerRange<R, C, H, false>>;
}
template <bool R, bool C>
PairForceFn pick_hertz(bool hertz, bool affine) {
  return hertz ? pick_affine<R, C, true>(affine) : pick_affine<R, C, false>(affine);
}
template <bool R>
PairForceFn pick_capillary(bool capillary, bool hertz, bool affine) {
  return capillary ? pick_hertz<R, true>(hertz, affine) : pick_hertz<R, false>(hertz, affine);
}
PairForceFn pick_report_forces(const Features& f, bool affine) {
  return f.rolling ? pick_capillary<true>(f.capillary, f.hertz, affine)
                   : pick_capillary<false>(f.capillary, f.hertz, affine);
}

/// The type at `index` of a registry list, handed to `pick` as a template
/// argument; null where the index is out of range.
template <class... Models, class Pick>
PairForceFn pick_among(contact::SubModelList<Models...>, std::size_t index, Pick pick) {
  PairForceFn chosen = nullptr;
  std::size_t k = 0;
  ((k++ == index ? (chosen = pick.template operator()<Models>(), 0) : 0), ...);
  return chosen;
}

/// The force stage compiled for a dialect's chosen sub-models.
template <class Registry>
PairForceFn pick_dialect_forces(const SubModelChoice& c, bool affine) {
  return pick_among(typename Registry::Normal{}, c.normal, [&]<class N>() {
    return pick_among(typename Registry::Damping{}, c.damping, [&]<class D>() {
      return pick_among(typename Registry::Tangential{}, c.tangential, [&]<class T>() {
        return pick_among(typename Registry::Rolling{}, c.rolling, [&]<class R>() {
          return affine ? &pair_forces<ScalarOwnerRange<DialectPairKernel<Registry, N, D, T, R, true>>>
                        : &pair_forces<ScalarOwnerRange<DialectPairKernel<Registry, N, D, T, R, false>>>;
        });
      });
    });
  });
}

PairForceFn pick_pair_forces(const CompiledModel& model, bool affine) {
  const ContactLawOptions& law = model.spec.law;
  PairForceFn chosen = nullptr;
  switch (law.dialect) {
    case Dialect::kLsDyna: chosen = pick_report_forces(model.features, affine); break;
    case Dialect::kLammps: chosen = pick_dialect_forces<contact::LammpsSubModels>(law.sub_models, affine); break;
    case Dialect::kLiggghts: chosen = pick_dialect_forces<contact::LiggghtsSubModels>(law.sub_models, affine); break;
  }
  if (!chosen) throw std::logic_error("compute_forces: the scene's sub-models are not registered");
  return chosen;
}

/// A wall contact's geometry and the particle's motion against it, or false
/// where the sphere does not touch the wall (or cannot move): its history is
/// cleared then, as both other engines clear theirs on separation.
bool wall_touch(const CompiledModel& model, SimState& s, std::size_t k, forces_detail::WallTouch& t) {
  WallContacts& wc = s.wall_contacts;
  const ParticleArrays& p = s.particles;
  const Index q = wc.particle[k];
  const WallSpec& spec = model.spec.walls[wc.wall[k]];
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
  Vec3 v_rel = Vec3(p.vx[q], p.vy[q], p.vz[q]) - wall_surface_velocity(spec, ws, n);
  if (s.domain.deforming()) v_rel += s.domain.velocity_gradient_1_s * (centre - s.domain.origin_m);
  t = {n.x(), n.y(), n.z(), -g.gap_m, v_rel.x(), v_rel.y(), v_rel.z(), p.wx[q], p.wy[q], p.wz[q], radius,
       1.0 / p.inv_mass_1_kg[q]};
  return true;
}

/// Stores a touching wall contact's load and its contact point (on the
/// wall's surface, for the wall's torque).
void store_wall_load(SimState& s, std::size_t k, const forces_detail::WallTouch& t, const Vec3& force,
                     const Vec3& torque) {
  WallContacts& wc = s.wall_contacts;
  const ParticleArrays& p = s.particles;
  const Index q = wc.particle[k];
  wc.force_x[k] = force.x(), wc.force_y[k] = force.y(), wc.force_z[k] = force.z();
  wc.torque_x[k] = torque.x(), wc.torque_y[k] = torque.y(), wc.torque_z[k] = torque.z();
  const double arm = t.radius_m - t.delta_m;
  wc.contact_x[k] = p.x[q] - arm * t.nx, wc.contact_y[k] = p.y[q] - arm * t.ny, wc.contact_z[k] = p.z[q] - arm * t.nz;
}

/// One wall contact in the report's law; the wall plays sphere i, the
/// particle plays j. The wall is flat and infinitely heavy: contact point on
/// its surface (arm R - delta), R_eff = R for rolling and Hertz. Only the
/// linear k_N follows the image-sphere convention of walls.hpp.
bool wall_kernel(const CompiledModel& model, SimState& s, std::size_t k, double dt) {
  forces_detail::WallTouch t;
  if (!wall_touch(model, s, k, t)) return false;
  WallContacts& wc = s.wall_contacts;
  const ParticleArrays& p = s.particles;
  const Index q = wc.particle[k];
  const WallSpec& spec = model.spec.walls[wc.wall[k]];
  const Vec3 n(t.nx, t.ny, t.nz);
  const double radius = t.radius_m, delta = t.delta_m, m_eff = t.mass_kg;
  const double arm = radius - delta;
  const PairConstants& c = model.pair_table[spec.species * model.spec.species.size() + p.species[q]];
  const double wall_bulk_radius = model.spec.species[spec.species].bulk_modulus_Pa() * radius;
  const Vec3 v_rel(t.vx, t.vy, t.vz);
  const Vec3 w(t.wx, t.wy, t.wz);
  const Vec3 v_c = v_rel - arm * w.cross(n);
  const double vn = v_rel.dot(n);
  const Vec3 vt = v_c - vn * n;

  const bool clamp = model.spec.law.clamp_normal_force;
  const contact::NormalResult normal =
      model.features.hertz
          ? contact::hertz_normal(c.hertz_E_star_Pa, c.hertz_G_star_Pa, c.two_ndamp, c.two_tdamp, radius, m_eff,
                                  delta, vn, clamp)
          : contact::linear_normal(c.norm_k_factor, c.absolute_kn_N_m, c.shear_k, c.two_ndamp, c.two_tdamp,
                                   wall_bulk_radius, p.bulk_radius_N_m[q], m_eff, delta, vn, clamp);
  double shx = wc.shear_x[k], shy = wc.shear_y[k], shz = wc.shear_z[k];
  Vec3 ft;
  contact::tangential_step(normal, c.mu, shx, shy, shz, n.x(), n.y(), n.z(), vt.x(), vt.y(), vt.z(), dt, ft.x(),
                           ft.y(), ft.z());
  wc.shear_x[k] = shx, wc.shear_y[k] = shy, wc.shear_z[k] = shz;

  const Vec3 force = normal.f_n * n + ft;
  Vec3 torque = -arm * n.cross(ft);
  if (model.features.rolling && c.mu_rolling > 0.0) {
    Vec3 w_roll = -w;  // wall (i) minus particle (j); the wall does not spin
    w_roll -= w_roll.dot(n) * n;
    double ax = wc.roll_x[k], ay = wc.roll_y[k], az = wc.roll_z[k];
    const double r_eff = radius;  // R R_wall / (R + R_wall) as R_wall -> infinity
    double mx, my, mz;
    contact::rolling_step(normal, c.mu_rolling, r_eff, ax, ay, az, n.x(), n.y(), n.z(), w_roll.x(), w_roll.y(),
                          w_roll.z(), dt, mx, my, mz);
    wc.roll_x[k] = ax, wc.roll_y[k] = ay, wc.roll_z[k] = az;
    torque -= Vec3(mx, my, mz);  // torque on j is minus the torque on i
  }
  store_wall_load(s, k, t, force, torque);
  return true;
}

/// One wall contact in a dialect: the kernel's wall law (dialect_kernel.hpp)
/// on the wall's and the particle's species pair.
template <class Kernel>
bool dialect_wall_kernel(const CompiledModel& model, SimState& s, std::size_t k, double dt) {
  forces_detail::WallTouch t;
  if (!wall_touch(model, s, k, t)) return false;
  WallContacts& wc = s.wall_contacts;
  const std::size_t n = model.spec.species.size();
  const DialectPairParameters& c =
      model.spec.dialect_pairs[model.spec.walls[wc.wall[k]].species * n + s.particles.species[wc.particle[k]]];
  double shear[3] = {wc.shear_x[k], wc.shear_y[k], wc.shear_z[k]};
  double roll[3] = {0, 0, 0};
  if (model.features.rolling) roll[0] = wc.roll_x[k], roll[1] = wc.roll_y[k], roll[2] = wc.roll_z[k];
  forces_detail::WallLoad load;
  Kernel::wall(c, model.spec.law.sub_models.limit_damping, dt, t, shear, roll, load);
  wc.shear_x[k] = shear[0], wc.shear_y[k] = shear[1], wc.shear_z[k] = shear[2];
  if (model.features.rolling) wc.roll_x[k] = roll[0], wc.roll_y[k] = roll[1], wc.roll_z[k] = roll[2];
  store_wall_load(s, k, t, Vec3(load.fx, load.fy, load.fz), Vec3(load.tx, load.ty, load.tz));
  return true;
}

/// The wall contacts of the particles [begin, end), ascending: each
/// contact's kernel, and its force and torque added to its particle, after
/// the particle's pair forces (the order of the sums for any split).
template <WallKernelFn Wall>
void wall_contacts_of(const CompiledModel& model, SimState& s, double dt, std::ptrdiff_t begin, std::ptrdiff_t end) {
  WallContacts& wc = s.wall_contacts;
  ParticleArrays& p = s.particles;
  const std::size_t m = wc.size();
  for (std::size_t k = 0; k < m; ++k) {
    const Index q = wc.particle[k];
    if (std::ptrdiff_t(q) < begin || std::ptrdiff_t(q) >= end) continue;
    wc.touching[k] = Wall(model, s, k, dt) ? 1 : 0;
    if (!wc.touching[k]) continue;
    p.fx[q] += wc.force_x[k], p.fy[q] += wc.force_y[k], p.fz[q] += wc.force_z[k];
    p.tx[q] += wc.torque_x[k], p.ty[q] += wc.torque_y[k], p.tz[q] += wc.torque_z[k];
  }
}

/// What the particles push on the walls (WallState), summed in contact
/// order on one thread, so the same bits for any thread count.
void wall_reactions(const CompiledModel& model, SimState& s) {
  const WallContacts& wc = s.wall_contacts;
  const std::ptrdiff_t m = std::ptrdiff_t(wc.size());
  for (WallState& w : s.walls) {
    w.force_N = w.torque_Nm = Vec3::Zero();
    w.compressive_force_N = w.contact_stiffness_N_m = w.elastic_compressive_force_N = 0;
  }
  const ParticleArrays& p = s.particles;
  double (*dialect_stiffness)(const double*) =
      model.spec.law.dialect == Dialect::kLsDyna
          ? nullptr
          : contact::chosen_sub_model(model.spec.law.dialect, model.spec.law.sub_models, contact::SubModelKind::kNormal)
                .stiffness_N_m;
  for (std::ptrdiff_t k = 0; k < m; ++k) {
    if (!wc.touching[k]) continue;
    const Index q = wc.particle[k];
    const Vec3 f(wc.force_x[k], wc.force_y[k], wc.force_z[k]);
    WallState& w = s.walls[wc.wall[k]];
    const Vec3 point(wc.contact_x[k], wc.contact_y[k], wc.contact_z[k]);
    w.force_N -= f;
    w.torque_Nm -= (point - w.point_m).cross(f);
    const WallGap g = wall_gap(model.spec.walls[wc.wall[k]], w, Vec3(p.x[q], p.y[q], p.z[q]), p.radius_m[q]);
    w.compressive_force_N += f.dot(g.normal);
    if (model.spec.law.dialect != Dialect::kLsDyna) {
      // A dialect's constant normal stiffness, where its normal model has one.
      if (!dialect_stiffness) continue;
      const std::size_t n = model.spec.species.size();
      const double k_n = dialect_stiffness(
          model.spec.dialect_pairs[model.spec.walls[wc.wall[k]].species * n + p.species[q]].normal.data());
      w.contact_stiffness_N_m += k_n;
      w.elastic_compressive_force_N += k_n * -g.gap_m;
    } else if (!model.features.hertz) {
      const WallSpec& spec = model.spec.walls[wc.wall[k]];
      const PairConstants& c = model.pair_table[spec.species * model.spec.species.size() + p.species[q]];
      const double k_n = contact::linear_normal_stiffness(
          c.norm_k_factor, c.absolute_kn_N_m, model.spec.species[spec.species].bulk_modulus_Pa() * p.radius_m[q],
          p.bulk_radius_N_m[q]);
      w.contact_stiffness_N_m += k_n;
      w.elastic_compressive_force_N += k_n * -g.gap_m;
    }
  }
}

}  // namespace

int simd_pair_kernel_lanes() { return processor_kernel_lanes(); }

void compute_forces(const CompiledModel& model, const KernelOptions& kernel, SimState& s) {
  // Every particle's force and torque is assigned by the pair stage (a sum
  // that starts at zero), which then adds the walls'.
  pick_pair_forces(model, s.domain.deforming() || kernel.affine_compiled_in)(model, kernel.max_lanes, s, model.dt_s);
  wall_reactions(model, s);
  if (!model.spec.bonds.empty() || !model.spec.pressure_faces.empty()) {
    refresh_id_map(s);
    add_bond_and_face_forces(model.spec, s);
  }
}

}  // namespace soilunit
