// Macroscopic properties from triaxial curves (report Sec. 3.4.4, docs/physics.md §5).
//
// Per test: peak and ultimate deviatoric stress, the mobilised friction angle
// sin(phi) = (s1 - s3)/(s1 + s3) (Eqn 3.2.5.3) at peak (the secant angle
// through the origin) and at the ultimate state (phi_cv), and the peak
// dilation angle. Over several confinements: phi_peak from the K_f line,
// sin(phi) = slope of t = (s1 - s3)/2 against s = (s1 + s3)/2 (Eqn 3.4.4.1),
// the mean secant angle, and Bolton's flow rule phi_peak = phi_cv + 0.8 psi
// (Eqn 3.4.4.2) as a check.
#pragma once

#include <vector>

#include "lab/periodic_tests.hpp"

namespace soilunit::lab {

struct TestProperties {
  double confining_Pa = 0;
  double q_peak_Pa = 0;
  double strain_at_peak = 0;
  double sigma1_peak_Pa = 0, sigma3_peak_Pa = 0;  ///< principal stresses at peak
  /// Mean q over the last `ultimate_window` of the axial strain (large strain).
  double q_ultimate_Pa = 0;
  double sigma1_ultimate_Pa = 0, sigma3_ultimate_Pa = 0;
  double phi_secant_deg = 0;  ///< at peak, through the origin
  double phi_cv_deg = 0;      ///< at the ultimate state
  /// Peak dilation angle, triaxial form sin(psi) = -d/(2 - d), d = d eps_v / d eps_a
  /// (compression positive; Vermeer & de Borst 1984), d from a least-squares
  /// slope over a window of the curve.
  double psi_max_deg = 0;
  /// Secant Young's modulus at half the peak: E50 = (q_peak - q0) / 2 over the
  /// axial strain at which q - q0 first reaches it (q0, eps0: the consolidated
  /// state), the stiffness a modeller reads off a drained triaxial curve.
  double e50_Pa = 0;               ///< NaN where the curve never reaches half its peak
  double strain_at_half_peak = 0;  ///< NaN likewise
  /// Small-strain Poisson ratio, nu = -d eps_r / d eps_a = (1 - d eps_v / d eps_a) / 2
  /// (eps_v = eps_a + 2 eps_r, compression positive), the slope a least-squares fit
  /// over the curve from the consolidated state to the half-peak strain (the
  /// range E50 measures, before dilation sets in); NaN with fewer than three points there.
  double poisson_ratio = 0;
  double max_inertial_number = 0;
  double max_kinetic_energy_ratio = 0;
};

/// ultimate_window: fraction of the final strain averaged for q_ultimate.
TestProperties test_properties(const TriaxialRun& run, double confining_Pa, double ultimate_window = 0.1);

struct CombinedProperties {
  double phi_peak_deg = 0;    ///< K_f line (Eqn 3.4.4.1); with one test, its secant angle
  double kf_intercept_Pa = 0; ///< a of t = a + s tan(alpha); c = a / cos(phi)
  double cohesion_Pa = 0;
  double phi_secant_deg = 0;  ///< mean of the tests' secant angles
  double phi_cv_deg = 0;      ///< K_f line through the ultimate states (through the origin)
  double psi_max_deg = 0;     ///< mean over the tests
  double bolton_phi_peak_deg = 0;  ///< phi_cv + 0.8 psi_max (Eqn 3.4.4.2)
};

CombinedProperties combine(const std::vector<TestProperties>& tests);

/// Least-squares line y = a + b x; returns {a, b}.
std::pair<double, double> fit_line(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace soilunit::lab
