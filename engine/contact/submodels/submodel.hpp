// What a contact sub-model of an engine dialect is (docs/physics.md §8).
//
// A sub-model is a type in its own file: its name in scene files, its kind,
// the parameters it reads from its slot of DialectPairParameters (by
// position: key, unit, allowed values), and its arithmetic for one contact:
//   normal:     elastic(p, contact) -> ElasticNormal;
//               energy_J(p, delta, r_eff); stiffness_N_m(p) where constant;
//               tangential_stiffness_N_m(p) where it sets k_t (LIGGGHTS)
//   damping:    dashpots(normal p, contact, elastic) -> Dashpots
//   tangential: has_history, kept_apart (optional: the history survives
//               separation); step(p, limit, s, n, v_t, dt, f_t);
//               energy_J(p, |s|^2, r_eff); stiffness_N_m(p) where constant
//   rolling:    has_history, resists, kept_apart and history_even (optional);
//               step(p, limit, r_eff, h, n, w_i - w_j, dt,
//               torque on i); energy_J(p, |h|^2, r_eff)
// The registry (registry.hpp) lists the types of each dialect; the force
// stage is compiled for the chosen combination, so a scene pays only for the
// sub-models it names. The report's own law (the lsdyna dialect) keeps its
// coefficient table and batched kernels (contact/law.inc).
//
// Conventions are the engine's (contact/law.inc): n is the unit normal from
// i to j, "relative" means j relative to i, a force is the force on j, a
// torque the torque on i; overlap delta > 0 is contact.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <limits>

#include "core/coefficients.hpp"
#include "core/dialect.hpp"

namespace soilunit::contact {

enum class SubModelKind { kNormal, kDamping, kTangential, kRolling };

/// One parameter a sub-model reads: its key in scene files, unit, what it
/// is (for messages) and the values allowed.
struct SubModelParameter {
  const char* key;
  const char* unit;
  const char* quantity;
  AllowedValues allowed;
};

inline constexpr double kUnbounded = std::numeric_limits<double>::infinity();
inline constexpr AllowedValues kPositiveValue{0.0, kUnbounded, false, true};
inline constexpr AllowedValues kNonNegativeValue{0.0, kUnbounded};

/// What every sub-model of a contact may read.
struct DialectContact {
  double delta_m;   ///< overlap, > 0
  double r_eff_m;   ///< R_i R_j / (R_i + R_j)
  double m_eff_kg;  ///< m_i m_j / (m_i + m_j); the free one's mass where one is fixed
};

/// The elastic normal force and what damping and friction read from it.
struct ElasticNormal {
  double force_N;           ///< repulsive > 0
  double stiffness_N_m;     ///< the normal model's current stiffness (LAMMPS's knfac)
  double contact_radius_m;  ///< a = sqrt(delta R_eff)
  /// LIGGGHTS's normal models also set the tangential stiffness; 0 where the
  /// tangential model has its own (LAMMPS).
  double tangential_stiffness_N_m = 0.0;
};

/// The dashpots a damping model gives [N s/m].
struct Dashpots {
  double normal_N_s_m;
  double tangential_N_s_m = 0.0;  ///< LIGGGHTS's gamma_t; 0 where the tangential model scales eta_n (LAMMPS)
};

/// Whether a model keeps its history once the spheres part (kept_apart).
template <class Model>
constexpr bool keeps_history_apart() {
  if constexpr (requires { Model::kept_apart; }) return Model::kept_apart;
  return false;
}

/// What tangential and rolling sub-models read of the contact's normal part.
struct FrictionLimit {
  double normal_force_N;           ///< |F_N| that the Coulomb caps scale (LAMMPS's Fncrit)
  double damping_prefactor_N_s_m;  ///< the normal dashpot eta_n, which LAMMPS's tangential one scales
  double elastic_normal_force_N;   ///< the spring's part of F_N (LIGGGHTS's cdt rolling)
  double tangential_stiffness_N_m; ///< ElasticNormal::tangential_stiffness_N_m
  double tangential_damping_N_s_m; ///< Dashpots::tangential_N_s_m
};

}  // namespace soilunit::contact
