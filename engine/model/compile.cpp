#include "model/compile.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "contact/kernels.hpp"
#include "contact/relations.hpp"
#include "contact/submodels/registry.hpp"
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

void validate_walls(const SimModel& m);

/// Species, and the report's pair coefficients under the lsdyna dialect.
void validate_species_and_pairs(const SimModel& m) {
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
  if (m.law.dialect != Dialect::kLsDyna) return;  // validate_dialect checks the pairs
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
  validate_walls(m);
}

void validate_particles(const SimModel& m, const SimState& s) {
  const std::string& file = m.source;
  const std::size_t n = m.species.size();
  const ParticleArrays& p = s.particles;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!(p.radius_m[i] > 0))
      throw InputError(file, "/particles", "particle " + std::to_string(p.id[i]) + " has radius " +
                                               number(p.radius_m[i]) + " m; radius_m must be > 0");
    if (p.species[i] >= n)
      throw InputError(file, "/particles", "particle " + std::to_string(p.id[i]) + " names species " +
                                               std::to_string(p.species[i]) + "; only " + std::to_string(n) + " exist");
  }
  if (!(m.local_damping >= 0 && m.local_damping < 1))
    throw InputError(file, "/local_damping", number(m.local_damping) + " is not allowed; must be in [0, 1)");
  if (!(m.skin_m >= 0)) throw InputError(file, "/skin_m", number(m.skin_m) + " is not allowed; must be >= 0");
}

void validate_walls(const SimModel& m) {
  const std::string& file = m.source;
  const std::size_t n = m.species.size();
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
}

/// Under another engine's dialect: registered sub-models, every pair's
/// parameters within what each sub-model allows, and flat walls only (the
/// dialects' wall law is the engines' plane walls', physics.md §8.3).
void validate_dialect(const SimModel& m) {
  const std::string& file = m.source;
  const std::size_t n = m.species.size();
  if (m.law.dialect == Dialect::kLsDyna) return;
  const char* dialect = contact::dialect_name(m.law.dialect);
  // The dialects' wall is flat, as LAMMPS's and LIGGGHTS's planes (their
  // curved walls take another R_eff); curved ones need the lsdyna dialect.
  for (std::size_t w = 0; w < m.walls.size(); ++w)
    if (m.walls[w].shape != WallShape::kPlane)
      throw InputError(file, "/walls/" + std::to_string(w),
                       "wall \"" + m.walls[w].name + "\" is not a plane: the " + dialect +
                           " dialect's wall law is the flat wall's; curved walls need the lsdyna dialect");
  validate_walls(m);
  if (m.dialect_pairs.size() != n * n)
    throw InputError(file, "/pairs", "need " + std::string(dialect) + " parameters for all " + std::to_string(n * n) +
                                         " species pairs");
  try {
    (void)contact::chosen_sub_model(m.law.dialect, m.law.sub_models, contact::SubModelKind::kDamping);
  } catch (const std::out_of_range&) {
    throw InputError(file, "/contact_law/damping", "no such sub-model in the " + std::string(dialect) + " dialect");
  }
  const std::array<contact::SubModelKind, 3> kinds{contact::SubModelKind::kNormal, contact::SubModelKind::kTangential,
                                                   contact::SubModelKind::kRolling};
  for (std::size_t k = 0; k < n * n; ++k) {
    const DialectPairParameters& c = m.dialect_pairs[k];
    const std::array<const double*, 3> slots{c.normal.data(), c.tangential.data(), c.rolling.data()};
    const std::string at = "/pairs/" + m.species[k / n].name + "-" + m.species[k % n].name;
    for (std::size_t slot = 0; slot < kinds.size(); ++slot) {
      const contact::SubModelInfo* info = nullptr;
      try {
        info = &contact::chosen_sub_model(m.law.dialect, m.law.sub_models, kinds[slot]);
      } catch (const std::out_of_range&) {
        throw InputError(file, "/contact_law/" + std::string(contact::kind_name(kinds[slot])),
                         "no such sub-model in the " + std::string(dialect) + " dialect");
      }
      for (std::size_t q = 0; q < info->parameters.size(); ++q) {
        const contact::SubModelParameter& param = info->parameters[q];
        if (!param.allowed.contains(slots[slot][q]))
          throw InputError(file, at + "/" + param.key,
                           number(slots[slot][q]) + " is not allowed; " + param.quantity + " of " + info->name +
                               " must be " + param.allowed.describe());
      }
    }
  }
  // (after the sub-models are known to exist)
  const contact::SubModelInfo& normal_model =
      contact::chosen_sub_model(m.law.dialect, m.law.sub_models, contact::SubModelKind::kNormal);
  for (std::size_t w = 0; w < m.walls.size(); ++w)
    if (m.walls[w].servo.enabled && m.walls[w].servo.stiffness_fraction > 0 && !normal_model.stiffness_N_m)
      throw InputError(file, "/walls/" + std::to_string(w) + "/servo/stiffness_fraction",
                       std::string("the stiffness-scaled servo reads a constant normal stiffness, which ") +
                           normal_model.name + " has not; give a fixed gain (stiffness_fraction 0)");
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

/// The critical step (Eqn 2.4.1.4, or its form for a dialect's constant
/// normal stiffness) and the tangential springs' and dashpots' limits.
struct TimeLimits {
  double critical_s = std::numeric_limits<double>::infinity();
  double damping_s = std::numeric_limits<double>::infinity();
  double spring_s = std::numeric_limits<double>::infinity();
  double rolling_s = std::numeric_limits<double>::infinity();  ///< a dialect's rolling spring and dashpot
};

double sphere_mass_kg(const Species& s, double r) { return s.density_kg_m3 * 4.0 / 3.0 * kPi * r * r * r; }

/// The report's law: the Cundall step over the species in use at their
/// smallest radius; the tangential limits over species pairs.
TimeLimits report_time_limits(const CompiledModel& cm, const std::vector<double>& smallest) {
  const SimModel& m = cm.spec;
  const std::size_t n = m.species.size();
  TimeLimits t;
  for (std::size_t k = 0; k < n; ++k) {
    if (smallest[k] == 1e300) continue;
    const Species& sp = m.species[k];
    t.critical_s = std::min(t.critical_s, contact::cundall_critical_step_s(sp.density_kg_m3, smallest[k],
                                                                           sp.bulk_modulus_Pa(),
                                                                           m.pair_coefficients[k * n + k].norm_k));
  }
  // Strong tangential damping has its own explicit stability limit (the
  // Cundall step knows only the springs): at TDAMP 1 and f = 0.2 a packing
  // never settles.
  if (cm.features.hertz) return t;
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = 0; b < n; ++b) {
      if (smallest[a] == 1e300 || smallest[b] == 1e300) continue;
      const PairConstants& c = cm.pair_table[a * n + b];
      const Species& sa = m.species[a];
      const Species& sb = m.species[b];
      const double k_n = contact::linear_normal_stiffness(c.norm_k_factor, c.absolute_kn_N_m,
                                                          sa.bulk_modulus_Pa() * smallest[a],
                                                          sb.bulk_modulus_Pa() * smallest[b]);
      const double ma = sphere_mass_kg(sa, smallest[a]), mb = sphere_mass_kg(sb, smallest[b]);
      t.damping_s = std::min(t.damping_s, contact::tangential_dashpot_stable_step_s(0.5 * c.two_tdamp, c.shear_k, k_n,
                                                                                     ma, mb));
      t.spring_s = std::min(t.spring_s, contact::tangential_spring_stable_step_s(c.shear_k, k_n, ma, mb));
    }
  return t;
}

/// A dialect: the same Cundall form, 0.2 pi sqrt(m_eff / k_n), over the
/// species pairs in use at their smallest radius, where the normal model's
/// stiffness is constant, and the tangential spring's limit where its is;
/// infinite otherwise (then the scene must give time_step_s); and the
/// tangential dashpot's limit where the damping model's dashpots do not
/// depend on the overlap (as the report's law: at x_gamma_t ~ 1 the packing
/// of a loose state chattered at the Cundall step and never settled).
TimeLimits dialect_time_limits(const SimModel& m, const std::vector<double>& smallest) {
  const std::size_t n = m.species.size();
  const contact::SubModelInfo& normal = contact::chosen_sub_model(m.law.dialect, m.law.sub_models,
                                                                  contact::SubModelKind::kNormal);
  const contact::SubModelInfo& tangential = contact::chosen_sub_model(m.law.dialect, m.law.sub_models,
                                                                      contact::SubModelKind::kTangential);
  const contact::SubModelInfo& damping = contact::chosen_sub_model(m.law.dialect, m.law.sub_models,
                                                                   contact::SubModelKind::kDamping);
  const contact::SubModelInfo& rolling = contact::chosen_sub_model(m.law.dialect, m.law.sub_models,
                                                                   contact::SubModelKind::kRolling);
  // The tangential spring: the tangential model's own, or the normal model's (LIGGGHTS).
  const auto tangential_stiffness = [&](const DialectPairParameters& c) {
    return tangential.stiffness_N_m           ? tangential.stiffness_N_m(c.tangential.data())
           : normal.tangential_stiffness_N_m ? normal.tangential_stiffness_N_m(c.normal.data())
                                             : 0.0;
  };
  TimeLimits t;
  const auto rolling_limit = [&](const DialectPairParameters& c, double k_t, double r_eff, double ia, double ib) {
    if (rolling.rolling_spring_N_m)
      t.rolling_s = std::min(t.rolling_s, contact::rolling_spring_stable_step_s(
                                              rolling.rolling_spring_N_m(c.rolling.data(), k_t), r_eff, ia, ib));
    if (rolling.rolling_dashpot_N_s_m)
      t.rolling_s = std::min(t.rolling_s, contact::rolling_dashpot_stable_step_s(
                                              rolling.rolling_dashpot_N_s_m(c.rolling.data()), r_eff, ia, ib));
  };
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = 0; b < n; ++b) {
      if (smallest[a] == 1e300 || smallest[b] == 1e300) continue;
      const DialectPairParameters& c = m.dialect_pairs[a * n + b];
      const double ma = sphere_mass_kg(m.species[a], smallest[a]), mb = sphere_mass_kg(m.species[b], smallest[b]);
      if (normal.stiffness_N_m)
        t.critical_s = std::min(t.critical_s, 0.2 * kPi * std::sqrt(ma * mb / (ma + mb) / normal.stiffness_N_m(c.normal.data())));
      const double k_t = tangential_stiffness(c);
      if (k_t > 0) t.spring_s = std::min(t.spring_s, contact::tangential_spring_stable_step_s(1.0, k_t, ma, mb));
      if (damping.constant_dashpots) {
        const contact::Dashpots d = damping.constant_dashpots(c.normal.data(), ma * mb / (ma + mb));
        // LIGGGHTS names the tangential dashpot; LAMMPS scales the normal one.
        const double c_t = d.tangential_N_s_m > 0 ? d.tangential_N_s_m
                           : tangential.dashpot_ratio ? tangential.dashpot_ratio(c.tangential.data()) * d.normal_N_s_m
                                                      : 0.0;
        t.damping_s = std::min(t.damping_s, contact::tangential_dashpot_stable_step_of_s(c_t, ma, mb));
      }
      // The rolling spring and dashpot of the relative rotation (I = 2/5 m R^2).
      const double r_eff = smallest[a] * smallest[b] / (smallest[a] + smallest[b]);
      rolling_limit(c, k_t, r_eff, 0.4 * ma * smallest[a] * smallest[a], 0.4 * mb * smallest[b] * smallest[b]);
    }
  // A flat wall's rolling contact: R_eff = R and the wall does not turn (1/I
  // = 0), twice as stiff a mode as a like pair's.
  const double kInfinite = std::numeric_limits<double>::infinity();
  for (const WallSpec& wall : m.walls)
    for (std::size_t b = 0; b < n; ++b) {
      if (smallest[b] == 1e300) continue;
      const DialectPairParameters& c = m.dialect_pairs[wall.species * n + b];
      const double r = smallest[b];
      rolling_limit(c, tangential_stiffness(c), r, kInfinite, 0.4 * sphere_mass_kg(m.species[b], r) * r * r);
    }
  return t;
}

Features detect_features(const SimModel& m, const Features& compiled_in) {
  Features f;
  for (const PairCoefficients& c : m.pair_coefficients) {
    f.rolling = f.rolling || c.mu_rolling > 0;
    f.capillary = f.capillary || (c.capillary_gamma_N_m > 0 && c.capillary_vol > 0);
  }
  f.hertz = m.law.dialect == Dialect::kLsDyna && m.law.normal_law == NormalLaw::kHertzMindlin;
  if (m.law.dialect != Dialect::kLsDyna) {
    const contact::SubModelInfo& rolling =
        contact::chosen_sub_model(m.law.dialect, m.law.sub_models, contact::SubModelKind::kRolling);
    f.rolling = rolling.has_history;
    f.rolling_history_even = rolling.history_even;
  }
  f.rolling = f.rolling || compiled_in.rolling;
  f.capillary = f.capillary || compiled_in.capillary;
  return f;
}

}  // namespace

CompiledModel compile_model(SimModel spec, const SimState& state, const Features& compiled_in) {
  CompiledModel cm;
  cm.spec = std::move(spec);
  const SimModel& m = cm.spec;
  validate_species_and_pairs(m);
  validate_particles(m, state);
  validate_dialect(m);
  if (m.law.dialect == Dialect::kLsDyna) cm.pair_table = build_pair_table(m.species, m.pair_coefficients, m.law);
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
  const TimeLimits limits = m.law.dialect == Dialect::kLsDyna ? report_time_limits(cm, smallest) : dialect_time_limits(m, smallest);
  cm.critical_time_step_s = limits.critical_s;
  cm.bond_time_step_s = bond_critical_step_s(m, state);
  const double dt_c = std::min(limits.critical_s, cm.bond_time_step_s);
  const double dt_damp = limits.damping_s, dt_spring = limits.spring_s;
  cm.damping_time_step_s = dt_damp;
  cm.tangential_spring_time_step_s = dt_spring;
  cm.rolling_time_step_s = limits.rolling_s;
  if (m.time_step_s > 0) {
    if (m.time_step_s > dt_c * (1 + 1e-12))
      throw InputError(m.source, "/time_step_s",
                       number(m.time_step_s) + " s is above the critical step dt_c = " + number(dt_c) +
                           " s (Cundall, Eqn 2.4.1.4); allowed: (0, " + number(dt_c) + "] s");
    if (m.time_step_s > dt_damp * (1 + 1e-12))
      throw InputError(m.source, "/time_step_s",
                       number(m.time_step_s) + " s is above the stability limit of the tangential dashpots, " +
                           number(dt_damp) + " s (the tangential dashpot, TDAMP or the dialect's x_gamma_t / gamma_t, is too strong "
                           "for this step); allowed: (0, " + number(dt_damp) + "] s, or lower the tangential damping");
    if (m.time_step_s > dt_spring * (1 + 1e-12))
      throw InputError(m.source, "/time_step_s",
                       number(m.time_step_s) + " s is above the stability limit of the tangential springs, " +
                           number(dt_spring) + " s (tangential stiffness too large for this step); allowed: (0, " +
                           number(dt_spring) + "] s, or lower ShearK (k_t)");
    if (m.time_step_s > limits.rolling_s * (1 + 1e-12))
      throw InputError(m.source, "/time_step_s",
                       number(m.time_step_s) + " s is above the stability limit of the rolling springs and dashpots, " +
                           number(limits.rolling_s) + " s (the rolling model's k_roll or gamma_roll is too large for "
                           "this step); allowed: (0, " + number(limits.rolling_s) + "] s");
    cm.dt_s = m.time_step_s;
  } else {
    if (!(m.time_step_factor > 0 && m.time_step_factor <= 1))
      throw InputError(m.source, "/time_step_factor",
                       number(m.time_step_factor) + " is not allowed; must be in (0, 1]");
    cm.dt_s = m.time_step_factor * dt_c;
    if (!std::isfinite(cm.dt_s) && p.size() > 0)
      throw InputError(m.source, "/time_step_s",
                       m.law.dialect == Dialect::kLsDyna
                           ? std::string("the critical step is not a finite number (a radius, density or stiffness far "
                                         "out of range?); check them, or give time_step_s")
                           : std::string("the ") +
                                 contact::chosen_sub_model(m.law.dialect, m.law.sub_models,
                                                           contact::SubModelKind::kNormal).name +
                                 " normal model has no constant stiffness to derive a step from; give time_step_s");
    if (cm.dt_s > dt_damp) {
      cm.dt_s = dt_damp;
      cm.time_step_limited_by_damping = true;
    }
    if (cm.dt_s > dt_spring) {
      cm.dt_s = dt_spring;
      cm.time_step_limited_by_damping = false;
      cm.time_step_limited_by_tangential_spring = true;
    }
    if (cm.dt_s > limits.rolling_s) {
      cm.dt_s = limits.rolling_s;
      cm.time_step_limited_by_damping = cm.time_step_limited_by_tangential_spring = false;
      cm.time_step_limited_by_rolling = true;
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
