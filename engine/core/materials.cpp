#include "core/materials.hpp"

#include <cmath>
#include <stdexcept>

#include "core/types.hpp"

namespace soilunit {

double combined_friction(double mu_sliding, double mu_jamming, FrictionCombination rule) {
  if (rule == FrictionCombination::kAdditive) return mu_sliding + mu_jamming;
  const double angle = std::atan(mu_sliding) + std::atan(mu_jamming);
  // Past 90 degrees the tangent-sum rule has no meaning: the contact cannot slide.
  return angle >= kPi / 2 ? 1e30 : std::tan(angle);
}

std::vector<PairConstants> build_pair_table(const std::vector<Species>& species,
                                            const std::vector<PairCoefficients>& coefficients,
                                            const ContactLawOptions& options) {
  const std::size_t n = species.size();
  if (coefficients.size() != n * n)
    throw std::invalid_argument("build_pair_table: need one coefficient set per species pair");
  std::vector<PairConstants> table(n * n);
  for (std::size_t a = 0; a < n; ++a) {
    for (std::size_t b = 0; b < n; ++b) {
      const PairCoefficients& c = coefficients[a * n + b];
      PairConstants& p = table[a * n + b];
      if (c.norm_k > 0) {
        p.norm_k_factor = c.norm_k;
        p.absolute_kn_N_m = 0;
      } else {
        p.norm_k_factor = 0;
        p.absolute_kn_N_m = -c.norm_k;
      }
      p.shear_k = c.shear_k;
      p.two_ndamp = 2.0 * c.ndamp;
      p.two_tdamp = 2.0 * c.tdamp;
      p.mu = combined_friction(c.mu_sliding, c.mu_jamming, options.friction_combination);
      p.mu_rolling = c.mu_rolling;
      const double theta_rad = c.capillary_angle_deg * kPi / 180.0;
      p.capillary_force_N_m = 2.0 * kPi * c.capillary_gamma_N_m * std::cos(theta_rad);
      p.capillary_volume_factor = c.capillary_gamma_N_m > 0 ? 4.0 / 3.0 * kPi * c.capillary_vol / 10.0 : 0.0;
      p.capillary_rupture_factor = 1.0 + 0.5 * theta_rad;
      const Species& si = species[a];
      const Species& sj = species[b];
      const double inv_e = (1 - si.poisson_ratio * si.poisson_ratio) / si.youngs_modulus_Pa +
                           (1 - sj.poisson_ratio * sj.poisson_ratio) / sj.youngs_modulus_Pa;
      const double inv_g = (2 - si.poisson_ratio) / si.shear_modulus_Pa() +
                           (2 - sj.poisson_ratio) / sj.shear_modulus_Pa();
      p.hertz_E_star_Pa = 1.0 / inv_e;
      p.hertz_G_star_Pa = 1.0 / inv_g;
    }
  }
  return table;
}

}  // namespace soilunit
