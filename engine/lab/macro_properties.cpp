#include "lab/macro_properties.hpp"

#include <algorithm>
#include <cmath>

#include "core/types.hpp"

namespace soilunit::lab {
namespace {

double degrees(double radians) { return radians * 180.0 / kPi; }

double mobilised_angle_deg(double s1, double s3) { return s1 + s3 > 0 ? degrees(std::asin((s1 - s3) / (s1 + s3))) : 0.0; }

/// E50 and the small-strain Poisson ratio (TestProperties), measured from
/// the curve's first point.
void half_peak_stiffness(const std::vector<TriaxialPoint>& c, TestProperties& t) {
  const TriaxialPoint& start = c.front();
  const double half_Pa = 0.5 * (t.q_peak_Pa - start.q_Pa);
  t.e50_Pa = t.poisson_ratio = t.strain_at_half_peak = std::nan("");
  if (!(half_Pa > 0)) return;
  std::size_t k = 1;
  while (k < c.size() && c[k].q_Pa - start.q_Pa < half_Pa) ++k;
  if (k == c.size()) return;
  // Linear between the points either side of the crossing.
  const double q_a = c[k - 1].q_Pa - start.q_Pa, q_b = c[k].q_Pa - start.q_Pa;
  const double w = q_b > q_a ? (half_Pa - q_a) / (q_b - q_a) : 1.0;
  const double strain = c[k - 1].axial_strain + w * (c[k].axial_strain - c[k - 1].axial_strain) - start.axial_strain;
  t.strain_at_half_peak = strain;
  if (strain > 0) t.e50_Pa = half_Pa / strain;
  std::vector<double> x, y;
  for (std::size_t j = 0; j <= k && c[j].axial_strain - start.axial_strain <= strain; ++j)
    x.push_back(c[j].axial_strain), y.push_back(c[j].volumetric_strain);
  if (x.size() >= 3) t.poisson_ratio = 0.5 * (1 - fit_line(x, y).second);
}

}  // namespace

std::pair<double, double> fit_line(const std::vector<double>& x, const std::vector<double>& y) {
  const double n = double(x.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t k = 0; k < x.size(); ++k) sx += x[k], sy += y[k], sxx += x[k] * x[k], sxy += x[k] * y[k];
  const double den = n * sxx - sx * sx;
  if (x.size() < 2 || den == 0) return {0.0, n > 0 && sx != 0 ? sy / sx : 0.0};
  const double b = (n * sxy - sx * sy) / den;
  return {(sy - b * sx) / n, b};
}

TestProperties test_properties(const TriaxialRun& run, double confining_Pa, double ultimate_window) {
  TestProperties t;
  t.confining_Pa = confining_Pa;
  const std::vector<TriaxialPoint>& c = run.curve;
  t.e50_Pa = t.poisson_ratio = t.strain_at_half_peak = std::nan("");  // unmeasured until measured
  if (c.empty()) return t;
  const auto peak = std::max_element(c.begin(), c.end(), [](const auto& a, const auto& b) { return a.q_Pa < b.q_Pa; });
  t.q_peak_Pa = peak->q_Pa;
  t.strain_at_peak = peak->axial_strain;
  t.sigma1_peak_Pa = peak->sigma_axial_Pa;
  t.sigma3_peak_Pa = peak->sigma_lateral_Pa;
  t.phi_secant_deg = mobilised_angle_deg(t.sigma1_peak_Pa, t.sigma3_peak_Pa);

  const double final_strain = c.back().axial_strain;
  double q = 0, s1 = 0, s3 = 0;
  int count = 0;
  for (const TriaxialPoint& pt : c) {
    if (pt.axial_strain < (1 - ultimate_window) * final_strain) continue;
    q += pt.q_Pa, s1 += pt.sigma_axial_Pa, s3 += pt.sigma_lateral_Pa, ++count;
  }
  if (count) t.q_ultimate_Pa = q / count, t.sigma1_ultimate_Pa = s1 / count, t.sigma3_ultimate_Pa = s3 / count;
  t.phi_cv_deg = mobilised_angle_deg(t.sigma1_ultimate_Pa, t.sigma3_ultimate_Pa);

  // Dilatancy: slope of eps_v against eps_a over a window of 1% axial strain
  // (enough points to average out the noise of a few thousand grains).
  const double window = 0.01;
  double best = 0;
  for (std::size_t a = 0; a < c.size(); ++a) {
    std::vector<double> x, y;
    for (std::size_t b = a; b < c.size() && c[b].axial_strain <= c[a].axial_strain + window; ++b)
      x.push_back(c[b].axial_strain), y.push_back(c[b].volumetric_strain);
    if (x.size() < 3 || x.back() - x.front() < 0.5 * window) continue;
    const double d = fit_line(x, y).second;
    best = std::max(best, -d / (2 - d));
  }
  t.psi_max_deg = degrees(std::asin(std::clamp(best, -1.0, 1.0)));
  half_peak_stiffness(c, t);
  for (const TriaxialPoint& pt : c) {
    t.max_inertial_number = std::max(t.max_inertial_number, pt.inertial_number);
    if (pt.axial_strain > 0) t.max_kinetic_energy_ratio = std::max(t.max_kinetic_energy_ratio, pt.kinetic_energy_ratio);
  }
  return t;
}

CombinedProperties combine(const std::vector<TestProperties>& tests) {
  CombinedProperties c;
  if (tests.empty()) return c;
  std::vector<double> s, t, s_cv, t_cv;
  for (const TestProperties& x : tests) {
    s.push_back(0.5 * (x.sigma1_peak_Pa + x.sigma3_peak_Pa));
    t.push_back(0.5 * (x.sigma1_peak_Pa - x.sigma3_peak_Pa));
    s_cv.push_back(0.5 * (x.sigma1_ultimate_Pa + x.sigma3_ultimate_Pa));
    t_cv.push_back(0.5 * (x.sigma1_ultimate_Pa - x.sigma3_ultimate_Pa));
    c.phi_secant_deg += x.phi_secant_deg / double(tests.size());
    c.psi_max_deg += x.psi_max_deg / double(tests.size());
  }
  if (tests.size() == 1) {
    c.phi_peak_deg = tests[0].phi_secant_deg;
  } else {
    const auto [a, slope] = fit_line(s, t);
    c.phi_peak_deg = degrees(std::asin(std::clamp(slope, -1.0, 1.0)));
    c.kf_intercept_Pa = a;
    c.cohesion_Pa = a / std::cos(std::asin(std::clamp(slope, -1.0, 1.0)));
  }
  // Critical state is cohesionless: the ultimate K_f line passes through the origin.
  double num = 0, den = 0;
  for (std::size_t k = 0; k < s_cv.size(); ++k) num += s_cv[k] * t_cv[k], den += s_cv[k] * s_cv[k];
  c.phi_cv_deg = den > 0 ? degrees(std::asin(std::clamp(num / den, -1.0, 1.0))) : 0.0;
  c.bolton_phi_peak_deg = c.phi_cv_deg + 0.8 * c.psi_max_deg;
  return c;
}

}  // namespace soilunit::lab
