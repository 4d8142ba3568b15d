#include "lab/cell_servo.hpp"

#include <algorithm>

namespace soilunit::lab {

void steer_cell(Domain& domain, CellControl& c, const ServoReading& stress, double dt_s) {
  Mat3 l = Mat3::Zero();
  for (int a = 0; a < 3; ++a) {
    if (!c.stress_controlled[a]) {
      l(a, a) = c.strain_rate_1_s[a];
      continue;
    }
    const double error_Pa = stress.normal_stress_Pa[a] - c.target_stress_Pa[a];
    const double response_Pa_s = stress.axial_stiffness_Pa[a] * dt_s + stress.axial_viscosity_Pa_s[a];
    if (!(response_Pa_s > 0)) {
      // No contacts: no estimate; move at the cap toward the target.
      l(a, a) = error_Pa > 0 ? c.max_strain_rate_1_s : -c.max_strain_rate_1_s;
      continue;
    }
    const double normalised = error_Pa / response_Pa_s;
    const double integral = c.integral_rate_1_s[a] + c.integral_gain * normalised;
    const double rate = c.gain * normalised + integral;
    // Conditional integration (anti-windup): the term only grows while the
    // output is within the cap.
    if (std::abs(rate) < c.max_strain_rate_1_s) c.integral_rate_1_s[a] = integral;
    l(a, a) = std::clamp(rate, -c.max_strain_rate_1_s, c.max_strain_rate_1_s);
  }
  domain.velocity_gradient_1_s = l;
}

}  // namespace soilunit::lab
