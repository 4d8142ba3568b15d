#include "model/compile.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "contact/kernels.hpp"
#include "contact/relations.hpp"
#include "core/coefficients.hpp"
#include "core/error.hpp"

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
    for (const PairCoefficientInfo& info : pair_coefficient_table()) {
      const double x = c.*info.member;
      if (!info.allowed.contains(x))
        throw InputError(file, at + "/" + info.key,
                         number(x) + " is not allowed; must be " + info.allowed.describe() +
                             (*info.note ? std::string(": ") + info.note : std::string()));
    }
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
double bond_critical_step_s(const SimModel& m, const SimState& s) {
  if (m.bonds.empty() && m.pressure_faces.empty()) return std::numeric_limits<double>::infinity();
  if (s.domain.any_periodic() || s.domain.deforming())
    throw InputError(m.source, m.bonds.empty() ? "/pressure_faces" : "/bonds",
                     "bonds and pressure faces need a non-periodic, non-deforming domain");
  const IdMap ids = id_map_of(s.particles);
  const std::vector<Index>& at = ids.index_of_id;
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

Features detect_features(const SimModel& m, const Features& compiled_in) {
  Features f;
  for (const PairCoefficients& c : m.pair_coefficients) {
    f.rolling = f.rolling || c.mu_rolling > 0;
    f.capillary = f.capillary || (c.capillary_gamma_N_m > 0 && c.capillary_vol > 0);
  }
  f.hertz = m.law.normal_law == NormalLaw::kHertzMindlin;
  f.rolling = f.rolling || compiled_in.rolling;
  f.capillary = f.capillary || compiled_in.capillary;
  return f;
}

}  // namespace

CompiledModel compile_model(SimModel spec, const SimState& state, const Features& compiled_in) {
  CompiledModel cm;
  cm.spec = std::move(spec);
  const SimModel& m = cm.spec;
  validate(m, state);
  cm.pair_table = build_pair_table(m.species, m.pair_coefficients, m.law);
  cm.features = detect_features(m, compiled_in);
  const ParticleArrays& p = state.particles;
  const std::size_t n = m.species.size();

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
    const Species& sp = m.species[k];
    dt_c = std::min(dt_c, contact::cundall_critical_step_s(sp.density_kg_m3, smallest[k], sp.bulk_modulus_Pa(),
                                                           m.pair_coefficients[k * n + k].norm_k));
  }
  cm.critical_time_step_s = dt_c;
  cm.bond_time_step_s = bond_critical_step_s(m, state);
  dt_c = std::min(dt_c, cm.bond_time_step_s);
  // Strong tangential damping has its own explicit stability limit (the
  // Cundall step knows only the springs): at TDAMP 1 and f = 0.2 a packing
  // never settles.
  double dt_damp = std::numeric_limits<double>::infinity();
  double dt_spring = std::numeric_limits<double>::infinity();
  if (!cm.features.hertz) {
    for (std::size_t a = 0; a < n; ++a)
      for (std::size_t b = 0; b < n; ++b) {
        if (smallest[a] == 1e300 || smallest[b] == 1e300) continue;
        const PairConstants& c = cm.pair_table[a * n + b];
        const Species& sa = m.species[a];
        const Species& sb = m.species[b];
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
  cm.damping_time_step_s = dt_damp;
  cm.tangential_spring_time_step_s = dt_spring;
  if (m.time_step_s > 0) {
    if (m.time_step_s > dt_c * (1 + 1e-12))
      throw InputError(m.source, "/time_step_s",
                       number(m.time_step_s) + " s is above the critical step dt_c = " + number(dt_c) +
                           " s (Cundall, Eqn 2.4.1.4); allowed: (0, " + number(dt_c) + "] s");
    if (m.time_step_s > dt_damp * (1 + 1e-12))
      throw InputError(m.source, "/time_step_s",
                       number(m.time_step_s) + " s is above the stability limit of the tangential dashpots, " +
                           number(dt_damp) + " s (TDAMP too strong for this step); allowed: (0, " + number(dt_damp) +
                           "] s, or lower TDAMP");
    if (m.time_step_s > dt_spring * (1 + 1e-12))
      throw InputError(m.source, "/time_step_s",
                       number(m.time_step_s) + " s is above the stability limit of the tangential springs, " +
                           number(dt_spring) + " s (ShearK too large for this step); allowed: (0, " +
                           number(dt_spring) + "] s, or lower ShearK");
    cm.dt_s = m.time_step_s;
  } else {
    if (!(m.time_step_factor > 0 && m.time_step_factor <= 1))
      throw InputError(m.source, "/time_step_factor",
                       number(m.time_step_factor) + " is not allowed; must be in (0, 1]");
    cm.dt_s = m.time_step_factor * dt_c;
    if (cm.dt_s > dt_damp) {
      cm.dt_s = dt_damp;
      cm.time_step_limited_by_damping = true;
    }
    if (cm.dt_s > dt_spring) {
      cm.dt_s = dt_spring;
      cm.time_step_limited_by_damping = false;
      cm.time_step_limited_by_tangential_spring = true;
    }
  }
  if (p.size() == 0) cm.dt_s = m.time_step_s > 0 ? m.time_step_s : 1e-6;
  cm.skin_m = m.skin_m != 0 ? m.skin_m : p.size() ? 0.5 * r_min : 1e-3;

  cm.capillary_margin_m = 0;
  if (cm.features.capillary) {
    for (const PairConstants& c : cm.pair_table) {
      if (c.capillary_volume_factor <= 0) continue;
      const double volume = c.capillary_volume_factor * 2 * r_max * r_max * r_max;
      cm.capillary_margin_m = std::max(cm.capillary_margin_m,
                                       contact::capillary_rupture_distance(c.capillary_rupture_factor, volume));
    }
  }
  return cm;
}

}  // namespace soilunit
