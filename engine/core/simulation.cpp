#include "core/simulation.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "contact/kernels.hpp"
#include "contact/relations.hpp"
#include "core/error.hpp"
#include "forces/bond_forces.hpp"
#include "forces/forces.hpp"
#include "neighbor/neighbor_list.hpp"

namespace soilunit {
namespace {

std::string number(double x) {
  std::ostringstream out;
  out.precision(6);
  out << x;
  return out.str();
}

void validate(const SimModel& m, const SimState& s) {
  const std::string& file = m.source;
  const std::size_t n = m.species.size();
  if (n == 0) throw InputError(file, "/species", "at least one species is required");
  for (std::size_t k = 0; k < n; ++k) {
    const Species& sp = m.species[k];
    const std::string at = "/species/" + std::to_string(k);
    if (!(sp.density_kg_m3 > 0))
      throw InputError(file, at + "/density_kg_m3", number(sp.density_kg_m3) + " is not allowed; must be > 0");
    if (!(sp.youngs_modulus_Pa > 0))
      throw InputError(file, at + "/youngs_modulus_Pa", number(sp.youngs_modulus_Pa) + " is not allowed; must be > 0");
    if (!(sp.poisson_ratio >= 0 && sp.poisson_ratio < 0.5))
      throw InputError(file, at + "/poisson_ratio",
                       number(sp.poisson_ratio) + " is not allowed; Poisson's ratio must be in [0, 0.5)");
  }
  if (m.pair_coefficients.size() != n * n)
    throw InputError(file, "/pairs", "need coefficients for all " + std::to_string(n * n) + " species pairs");
  for (std::size_t k = 0; k < n * n; ++k) {
    const PairCoefficients& c = m.pair_coefficients[k];
    const std::string at = "/pairs/" + m.species[k / n].name + "-" + m.species[k % n].name;
    auto in01 = [&](double x, const char* key) {
      if (!(x >= 0 && x <= 1)) throw InputError(file, at + "/" + key, number(x) + " is not allowed; must be in [0, 1]");
    };
    in01(c.ndamp, "NDAMP");
    in01(c.tdamp, "TDAMP");
    if (c.norm_k == 0 || !std::isfinite(c.norm_k))
      throw InputError(file, at + "/NormK", number(c.norm_k) + " is not allowed; must be non-zero");
    if (!(c.shear_k > 0)) throw InputError(file, at + "/ShearK", number(c.shear_k) + " is not allowed; must be > 0");
    for (auto [x, key] : {std::pair{c.mu_sliding, "mu_sliding"}, {c.mu_jamming, "mu_jamming"},
                          {c.mu_rolling, "mu_rolling"}, {c.capillary_gamma_N_m, "GAMMA_N_m"}, {c.capillary_vol, "VOL"}})
      if (!(x >= 0)) throw InputError(file, at + "/" + key, number(x) + " is not allowed; must be >= 0");
    if (!(c.capillary_angle_deg >= 0 && c.capillary_angle_deg < 90))
      throw InputError(file, at + "/ANG_deg", number(c.capillary_angle_deg) + " is not allowed; must be in [0, 90)");
  }
  const ParticleArrays& p = s.particles;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!(p.radius_m[i] > 0))
      throw InputError(file, "/particles", "particle " + std::to_string(p.id[i]) + " has radius " +
                                               number(p.radius_m[i]) + " m; radius_m must be > 0");
    if (p.species[i] >= n)
      throw InputError(file, "/particles", "particle " + std::to_string(p.id[i]) + " names species " +
                                               std::to_string(p.species[i]) + "; only " + std::to_string(n) + " exist");
  }
  for (std::size_t w = 0; w < m.walls.size(); ++w) {
    const WallSpec& spec = m.walls[w];
    const std::string at = "/walls/" + std::to_string(w);
    if (spec.species >= n) throw InputError(file, at + "/species", "unknown species " + std::to_string(spec.species));
    if (std::abs(spec.direction.norm() - 1.0) > 1e-9)
      throw InputError(file, at, "direction must be a unit vector");
    if (spec.shape != WallShape::kPlane && !(spec.radius_m > 0))
      throw InputError(file, at + "/radius_m", number(spec.radius_m) + " is not allowed; must be > 0");
    if (spec.servo.enabled && spec.servo.stiffness_fraction != 0 &&
        !(spec.servo.stiffness_fraction > 0 && spec.servo.stiffness_fraction < 1))
      throw InputError(file, at + "/servo/stiffness_fraction",
                       number(spec.servo.stiffness_fraction) + " is not allowed; must be in (0, 1) (0: fixed gain)");
    if (spec.servo.enabled && spec.servo.stiffness_fraction > 0 && m.law.normal_law == NormalLaw::kHertzMindlin)
      throw InputError(file, at + "/servo/stiffness_fraction", "the stiffness-scaled servo reads the linear law's k_N");
    if (spec.shape == WallShape::kRing) {
      if (!(spec.ring.axial_min_m < spec.ring.axial_max_m))
        throw InputError(file, at + "/axial_max_m", "the ring's axial extent is empty; axial_max_m must exceed axial_min_m");
      if (spec.ring.flange_outer_radius_m != 0 && !(spec.ring.flange_outer_radius_m > spec.radius_m))
        throw InputError(file, at + "/flange_outer_radius_m",
                         number(spec.ring.flange_outer_radius_m) + " is not allowed; 0 (no flange) or > radius_m");
      if (spec.servo.enabled || spec.radial_velocity_m_s != 0)
        throw InputError(file, at, "a ring takes a prescribed translation only (no servo, no radial velocity)");
    }
  }
  if (!(m.local_damping >= 0 && m.local_damping < 1))
    throw InputError(file, "/local_damping", number(m.local_damping) + " is not allowed; must be in [0, 1)");
  if (!(m.skin_m >= 0)) throw InputError(file, "/skin_m", number(m.skin_m) + " is not allowed; must be >= 0");
}

/// Bonds and faces must name particles of the state, bonds with a positive
/// rest length and stiffness; returns the bond Cundall step (infinite without bonds).
double bond_critical_step_s(const SimModel& m, SimState& s) {
  if (m.bonds.empty() && m.pressure_faces.empty()) return std::numeric_limits<double>::infinity();
  if (s.domain.any_periodic() || s.domain.deforming())
    throw InputError(m.source, m.bonds.empty() ? "/pressure_faces" : "/bonds",
                     "bonds and pressure faces need a non-periodic, non-deforming domain");
  refresh_id_map(s);
  const std::vector<Index>& at = s.ids.index_of_id;
  auto known = [&](ParticleId id) { return id < at.size() && at[id] != IdMap::kUnmapped; };
  std::vector<double> stiffness(s.particles.size(), 0.0);
  for (std::size_t k = 0; k < m.bonds.size(); ++k) {
    const Bond& b = m.bonds[k];
    const std::string where = "/bonds/" + std::to_string(k);
    if (!known(b.a) || !known(b.b) || b.a == b.b)
      throw InputError(m.source, where, "bond " + std::to_string(b.a) + "-" + std::to_string(b.b) +
                                            " must join two different particles of the scene");
    if (!(b.rest_length_m > 0) || !(b.stiffness_N_m > 0) || !(b.damping_ratio >= 0 && b.damping_ratio <= 1))
      throw InputError(m.source, where, "rest length " + number(b.rest_length_m) + " m and stiffness " +
                                            number(b.stiffness_N_m) + " N/m must be > 0, damping ratio " +
                                            number(b.damping_ratio) + " in [0, 1]");
    stiffness[at[b.a]] += b.stiffness_N_m;
    stiffness[at[b.b]] += b.stiffness_N_m;
  }
  for (std::size_t k = 0; k < m.pressure_faces.size(); ++k) {
    const PressureFace& f = m.pressure_faces[k];
    if (!known(f.a) || !known(f.b) || !known(f.c))
      throw InputError(m.source, "/pressure_faces/" + std::to_string(k), "a face corner is not a particle of the scene");
  }
  double dt = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < stiffness.size(); ++i)
    if (stiffness[i] > 0 && s.particles.inv_mass_1_kg[i] > 0)
      dt = std::min(dt, 0.2 * kPi * std::sqrt(s.particles.mass_kg[i] / stiffness[i]));
  return dt;
}

Features detect_features(const SimModel& m) {
  Features f;
  for (const PairCoefficients& c : m.pair_coefficients) {
    f.rolling = f.rolling || c.mu_rolling > 0;
    f.capillary = f.capillary || (c.capillary_gamma_N_m > 0 && c.capillary_vol > 0);
  }
  f.hertz = m.law.normal_law == NormalLaw::kHertzMindlin;
  f.rolling = f.rolling || m.kernel_compiled_in.rolling;
  f.capillary = f.capillary || m.kernel_compiled_in.capillary;
  return f;
}

}  // namespace

Simulation::Simulation(SimModel model, SimState state) : model_(std::move(model)), state_(std::move(state)) {
  validate(model_, state_);
  model_.pair_table = build_pair_table(model_.species, model_.pair_coefficients, model_.law);
  model_.features = detect_features(model_);
  const ParticleArrays& p = state_.particles;
  const std::size_t n = model_.species.size();

  // Critical step: the minimum over the species in use, at their smallest radius (Eqn 2.4.1.4).
  std::vector<double> smallest(n, 1e300);
  double r_min = 1e300, r_max = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    smallest[p.species[i]] = std::min(smallest[p.species[i]], p.radius_m[i]);
    r_min = std::min(r_min, p.radius_m[i]);
    r_max = std::max(r_max, p.radius_m[i]);
  }
  double dt_c = 1e300;
  for (std::size_t k = 0; k < n; ++k) {
    if (smallest[k] == 1e300) continue;
    const Species& sp = model_.species[k];
    dt_c = std::min(dt_c, contact::cundall_critical_step_s(sp.density_kg_m3, smallest[k], sp.bulk_modulus_Pa(),
                                                           model_.pair_coefficients[k * n + k].norm_k));
  }
  model_.critical_time_step_s = dt_c;
  model_.bond_time_step_s = bond_critical_step_s(model_, state_);
  dt_c = std::min(dt_c, model_.bond_time_step_s);
  // Strong tangential damping has its own explicit stability limit (the
  // Cundall step knows only the springs): at TDAMP 1 and f = 0.2 a packing
  // never settles.
  double dt_damp = std::numeric_limits<double>::infinity();
  double dt_spring = std::numeric_limits<double>::infinity();
  if (!model_.features.hertz) {
    for (std::size_t a = 0; a < n; ++a)
      for (std::size_t b = 0; b < n; ++b) {
        if (smallest[a] == 1e300 || smallest[b] == 1e300) continue;
        const PairConstants& c = model_.pair_table[a * n + b];
        const Species& sa = model_.species[a];
        const Species& sb = model_.species[b];
        const double k_n = contact::linear_normal_stiffness(c.norm_k_factor, c.absolute_kn_N_m,
                                                            sa.bulk_modulus_Pa() * smallest[a],
                                                            sb.bulk_modulus_Pa() * smallest[b]);
        auto mass = [](const Species& s, double r) { return s.density_kg_m3 * 4.0 / 3.0 * kPi * r * r * r; };
        dt_damp = std::min(dt_damp, contact::tangential_dashpot_stable_step_s(
                                        0.5 * c.two_tdamp, c.shear_k, k_n, mass(sa, smallest[a]), mass(sb, smallest[b])));
        dt_spring = std::min(dt_spring, contact::tangential_spring_stable_step_s(c.shear_k, k_n, mass(sa, smallest[a]),
                                                                                 mass(sb, smallest[b])));
      }
  }
  model_.damping_time_step_s = dt_damp;
  model_.tangential_spring_time_step_s = dt_spring;
  if (model_.time_step_s > 0) {
    if (model_.time_step_s > dt_c * (1 + 1e-12))
      throw InputError(model_.source, "/time_step_s",
                       number(model_.time_step_s) + " s is above the critical step dt_c = " + number(dt_c) +
                           " s (Cundall, Eqn 2.4.1.4); allowed: (0, " + number(dt_c) + "] s");
    if (model_.time_step_s > dt_damp * (1 + 1e-12))
      throw InputError(model_.source, "/time_step_s",
                       number(model_.time_step_s) + " s is above the stability limit of the tangential dashpots, " +
                           number(dt_damp) + " s (TDAMP too strong for this step); allowed: (0, " + number(dt_damp) +
                           "] s, or lower TDAMP");
    if (model_.time_step_s > dt_spring * (1 + 1e-12))
      throw InputError(model_.source, "/time_step_s",
                       number(model_.time_step_s) + " s is above the stability limit of the tangential springs, " +
                           number(dt_spring) + " s (ShearK too large for this step); allowed: (0, " +
                           number(dt_spring) + "] s, or lower ShearK");
    dt_s_ = model_.time_step_s;
  } else {
    if (!(model_.time_step_factor > 0 && model_.time_step_factor <= 1))
      throw InputError(model_.source, "/time_step_factor",
                       number(model_.time_step_factor) + " is not allowed; must be in (0, 1]");
    dt_s_ = model_.time_step_factor * dt_c;
    if (dt_s_ > dt_damp) {
      dt_s_ = dt_damp;
      model_.time_step_limited_by_damping = true;
    }
    if (dt_s_ > dt_spring) {
      dt_s_ = dt_spring;
      model_.time_step_limited_by_damping = false;
      model_.time_step_limited_by_tangential_spring = true;
    }
  }
  if (p.size() == 0) dt_s_ = model_.time_step_s > 0 ? model_.time_step_s : 1e-6;
  if (model_.skin_m == 0) model_.skin_m = p.size() ? 0.5 * r_min : 1e-3;

  model_.capillary_margin_m = 0;
  if (model_.features.capillary) {
    for (const PairConstants& c : model_.pair_table) {
      if (c.capillary_volume_factor <= 0) continue;
      const double volume = c.capillary_volume_factor * 2 * r_max * r_max * r_max;
      model_.capillary_margin_m = std::max(model_.capillary_margin_m,
                                           contact::capillary_rupture_distance(c.capillary_rupture_factor, volume));
    }
  }

  state_.walls.resize(model_.walls.size());
  for (std::size_t w = 0; w < model_.walls.size(); ++w) {
    WallState& ws = state_.walls[w];
    ws.point_m = model_.walls[w].point_m;
    ws.radius_m = model_.walls[w].radius_m;
    ws.velocity_m_s = model_.walls[w].velocity_m_s;
    ws.radial_velocity_m_s = model_.walls[w].radial_velocity_m_s;
  }
  rebuild_neighbor_lists(model_, state_);
  compute_forces();
}

void Simulation::rebuild_neighbors() { rebuild_neighbor_lists(model_, state_); }

bool Simulation::needs_rebuild() const { return neighbor_lists_stale(model_, state_); }

void Simulation::compute_forces() { soilunit::compute_forces(model_, state_, dt_s_); }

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

bool half_kick(const SimModel& m, SimState& s, double dt) {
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

void kick_drift_pack(const SimModel& m, SimState& s, double dt) {
  const bool damped = m.local_damping > 0, deforming = s.domain.deforming();
  if (damped) {
    deforming ? kick_drift_pack<true, true>(m, s, dt) : kick_drift_pack<true, false>(m, s, dt);
  } else {
    deforming ? kick_drift_pack<false, true>(m, s, dt) : kick_drift_pack<false, false>(m, s, dt);
  }
}

}  // namespace

void Simulation::report_non_finite() const {
  const ParticleArrays& p = state_.particles;
  // Report the bad particle with the smallest id so the message is reproducible.
  std::size_t worst = p.size();
  for (std::size_t i = 0; i < p.size(); ++i) {
    const bool ok = std::isfinite(p.vx[i]) && std::isfinite(p.vy[i]) && std::isfinite(p.vz[i]) &&
                    std::isfinite(p.wx[i]) && std::isfinite(p.wy[i]) && std::isfinite(p.wz[i]);
    if (!ok && (worst == p.size() || p.id[i] < p.id[worst])) worst = i;
  }
  std::ostringstream msg;
  msg << "non-finite velocity of particle " << p.id[worst] << " at step " << state_.step << " (t = " << state_.time_s
      << " s, position (" << p.x[worst] << ", " << p.y[worst] << ", " << p.z[worst] << ") m); likely cause: dt = "
      << dt_s_ << " s too large for the stiffest contact (critical " << model_.critical_time_step_s
      << " s), or a huge initial overlap";
  throw SimulationError(msg.str());
}

void Simulation::step() {
  if (hook_) hook_(*this);
  kick_drift_pack(model_, state_, dt_s_);
  for (std::size_t w = 0; w < model_.walls.size(); ++w) advance_wall(model_.walls[w], state_.walls[w], dt_s_);
  if (needs_rebuild()) rebuild_neighbor_lists(model_, state_);
  compute_forces();
  const bool bad = half_kick(model_, state_, dt_s_);
  state_.time_s += dt_s_;
  ++state_.step;
  if (bad) report_non_finite();
}

void Simulation::run(std::uint64_t steps) {
  for (std::uint64_t k = 0; k < steps; ++k) step();
}

}  // namespace soilunit
