#include "lab/cell_servo.hpp"

#include <algorithm>

namespace soilunit::lab {

void steer_cell(Domain& domain, const CellControl& c, const StressReport& stress, double dt_s) {
  Mat3 l = Mat3::Zero();
  for (int a = 0; a < 3; ++a) {
    if (!c.stress_controlled[a]) {
      l(a, a) = c.strain_rate_1_s[a];
      continue;
    }
    const double error_Pa = stress.stress_Pa(a, a) - c.target_stress_Pa[a];
    const double response_Pa_s = stress.axial_stiffness_Pa[a] * dt_s + stress.axial_viscosity_Pa_s[a];
    // No contacts: no estimate; move at the cap toward the target.
    const double rate = response_Pa_s > 0 ? c.gain * error_Pa / response_Pa_s
                                          : (error_Pa > 0 ? c.max_strain_rate_1_s : -c.max_strain_rate_1_s);
    l(a, a) = std::clamp(rate, -c.max_strain_rate_1_s, c.max_strain_rate_1_s);
  }
  domain.velocity_gradient_1_s = l;
}

}  // namespace soilunit::lab
