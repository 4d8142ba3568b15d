// Species (bulk material of a set of spheres) and the species-pair contact
// coefficients of the LS-DYNA linear DEM model (docs/physics.md §2, report Sec. 2.4).
//
// Users give coefficients with the report's names (NormK, ShearK, NDAMP, ...)
// per species pair; pairs they leave out are mixed from the two self-pairs
// (mix_pair_coefficients). The hot loop never sees these structs: it reads the
// flat PairConstants table built once by build_pair_table().
#pragma once

#include <string>
#include <vector>

#include "core/dialect.hpp"

namespace soilunit {

struct Species {
  std::string name;
  double density_kg_m3 = 2650.0;      ///< rho, > 0
  double youngs_modulus_Pa = 1.724e8; ///< E, > 0
  double poisson_ratio = 0.17;        ///< nu, in [0, 0.5)

  /// K = E / (3 (1 - 2 nu)), Eqn 2.4.1.3 [Pa]
  double bulk_modulus_Pa() const { return youngs_modulus_Pa / (3.0 * (1.0 - 2.0 * poisson_ratio)); }
  /// G = E / (2 (1 + nu)) [Pa], used by the Hertz–Mindlin law only
  double shear_modulus_Pa() const { return youngs_modulus_Pa / (2.0 * (1.0 + poisson_ratio)); }
};

/// Contact coefficients of one species pair, in the report's terms.
struct PairCoefficients {
  double norm_k = 1.0;            ///< NormK [-]; < 0: |NormK| is k_N itself [N/m] (Eqn 2.4.1.1)
  double shear_k = 2.0 / 7.0;     ///< ShearK = k_T/k_N [-] (Eqn 2.4.1.2); 2/7 equalises periods
  double ndamp = 0.0;             ///< NDAMP, fraction of critical normal damping, [0, 1]
  double tdamp = 0.0;             ///< TDAMP, fraction of critical tangential damping, [0, 1]
  double mu_sliding = 0.0;        ///< coefficient of sliding friction mu_0 + mu_1, >= 0
  double mu_jamming = 0.0;        ///< shear jamming coefficient mu_2 (Sec. 2.1.8), >= 0
  double mu_rolling = 0.0;        ///< coefficient of rolling friction, >= 0 (Eqn 2.1.7.5)
  double capillary_gamma_N_m = 0.0;    ///< GAMMA, surface tension [N/m]; 0 disables the bridge
  double capillary_vol = 0.0;          ///< VOL, bridge volume parameter of Eqn 2.4.7.10 [-]
  double capillary_angle_deg = 0.0;    ///< ANG, contact angle theta [deg], [0, 90)
};

/// How sliding friction and the jamming increment combine (docs/physics.md §2).
enum class FrictionCombination {
  kAdditive,    ///< mu = mu_sliding + mu_jamming (Eqn 2.1.8.1), the default
  kTangentSum,  ///< mu = tan(atan mu_sliding + atan mu_jamming) (Eqn 2.1.2.3)
};

enum class NormalLaw {
  kLinear,        ///< LS-DYNA linear spring–dashpot (Sec. 2.3.3), the default
  kHertzMindlin,  ///< nonlinear Hertz normal + Mindlin no-slip tangential (Sec. 2.4.2–2.4.3)
};

/// Options of the contact law that hold for the whole scene.
struct ContactLawOptions {
  NormalLaw normal_law = NormalLaw::kLinear;
  FrictionCombination friction_combination = FrictionCombination::kAdditive;
  /// Clamp the total normal force at zero so the dashpot never pulls spheres
  /// together (docs/physics.md §2). Off only for comparisons with the unclamped
  /// restitution formula, Eqn 2.4.5.2.
  bool clamp_normal_force = true;
  /// Whose law: the report's (the coefficients above) or another engine's,
  /// composed of the sub-models named in sub_models (core/dialect.hpp).
  Dialect dialect = Dialect::kLsDyna;
  SubModelChoice sub_models;
};

/// Per-pair numbers the force kernel reads; one entry per ordered species pair.
struct PairConstants {
  double norm_k_factor = 1.0;  ///< NormK if > 0 (scales K_iR_iK_jR_j/(K_iR_i+K_jR_j)); else 0
  double absolute_kn_N_m = 0;  ///< |NormK| when NormK < 0, else 0
  double shear_k = 2.0 / 7.0;
  double two_ndamp = 0.0;      ///< 2 NDAMP, so c_N = two_ndamp sqrt(m_eff k_N) (Eqn 2.4.1.14)
  double two_tdamp = 0.0;
  double mu = 0.0;             ///< combined sliding + jamming coefficient
  double mu_rolling = 0.0;
  double capillary_force_N_m = 0;   ///< 2 pi GAMMA cos(theta): F_max = this * R (Eqn 2.4.7.10)
  double capillary_volume_factor = 0;  ///< 4/3 pi VOL/10: V = this * (r_i^3 + r_j^3) (Eqn 2.4.7.10)
  double capillary_rupture_factor = 0; ///< (1 + theta/2): s_rupture = this * V^(1/3) (Lian et al. 1993)
  double hertz_E_star_Pa = 0;  ///< 1/E* = (1-nu_i^2)/E_i + (1-nu_j^2)/E_j
  double hertz_G_star_Pa = 0;  ///< 1/G* = (2-nu_i)/G_i + (2-nu_j)/G_j
};

/// Combined coefficient of friction under the chosen rule.
double combined_friction(double mu_sliding, double mu_jamming, FrictionCombination rule);

/// Coefficients of an unlike pair (a, b) given only the self pairs (a, a) and
/// (b, b), each by its mixing rule (core/coefficients.hpp): arithmetic mean of
/// NormK, ShearK, NDAMP, TDAMP, VOL and ANG; geometric mean of the friction
/// coefficients and of GAMMA (so a frictionless species makes a frictionless
/// pair, as a geometric mean of zero is zero). Defined with the table.
PairCoefficients mix_pair_coefficients(const PairCoefficients& a, const PairCoefficients& b);

/// Flat n*n table for the hot loop; coefficients is n*n, row-major, symmetric.
std::vector<PairConstants> build_pair_table(const std::vector<Species>& species,
                                            const std::vector<PairCoefficients>& coefficients,
                                            const ContactLawOptions& options);

}  // namespace soilunit
