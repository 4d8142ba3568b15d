#include "evaluation_results.hpp"

#include <cmath>
#include <cstdio>
#include <map>

#include "campaign.hpp"
#include "core/text_format.hpp"

namespace soilunit::calibrator {
namespace {

using nlohmann::json;

}  // namespace

double objective_of(const std::vector<const Goal*>& goals, const Properties& measured) {
  double sum = 0;
  for (const Goal* g : goals) {
    const auto it = measured.find(g->property);
    if (it == measured.end() || !std::isfinite(it->second)) return kUnstablePenalty;
    const double z = (it->second - g->value) / g->tolerance;
    sum += z * z;
  }
  return sum;
}

json pack_results(const lab::PackResult& r) {
  return {{"void_ratio", r.void_ratio},
          {"D_rel_pct", 100 * r.relative_density},
          {"coordination", r.coordination},
          {"mechanical_coordination", r.mechanical_coordination},
          {"converged", r.compression.converged},
          {"steps", r.compression.steps},
          {"time_step_s", r.time_step_s}};
}

StrengthOutcome strength_results(const lab::LabConfig& lab, const lab::Specimen& specimen,
                                 const std::vector<MeasuredCurve>& measured) {
  StrengthOutcome out;
  MisfitSum misfit;
  std::vector<lab::TestProperties> props;
  json per = json::object(), per_confinement = json::object();
  for (double sigma3 : lab.confining_Pa) {
    lab::TriaxialTest t = lab::run_triaxial(lab, specimen, sigma3);
    props.push_back(t.properties);
    out.steps += t.run.steps + t.consolidation.steps;
    per[brief(sigma3, "%.0f")] = {{"q_peak_Pa", t.properties.q_peak_Pa},
                                {"q_ultimate_Pa", t.properties.q_ultimate_Pa},
                                {"strain_at_peak", t.properties.strain_at_peak},
                                {"phi_secant_deg", t.properties.phi_secant_deg},
                                {"e0", t.void_ratio0},
                                {"D_rel0_pct", 100 * t.relative_density0},
                                {"max_inertial_number", t.properties.max_inertial_number},
                                // Steps, not seconds: results are deterministic (a rerun stores the same).
                                {"consolidation_steps", t.consolidation.steps},
                                {"shear_steps", t.run.steps}};
    // Per-confinement properties, also as top-level numbers ("E50_Pa@70000")
    // so their goals are averaged over seeds and scored like the angles.
    // An unmeasured one (NaN: no half-peak crossing) is stored as null.
    const std::map<std::string, double> properties = {
        {"q_peak_Pa", t.properties.q_peak_Pa},        {"q_ultimate_Pa", t.properties.q_ultimate_Pa},
        {"E50_Pa", t.properties.e50_Pa},              {"poisson_ratio", t.properties.poisson_ratio},
        {"psi_max_deg", t.properties.psi_max_deg},    {"phi_cv_deg", t.properties.phi_cv_deg}};
    for (const auto& [key, value] : properties) {
      const json v = std::isfinite(value) ? json(value) : json(nullptr);
      per[brief(sigma3, "%.0f")][key] = v;
      per_confinement[confinement_goal_name(key, sigma3)] = v;
    }
    per[brief(sigma3, "%.0f")]["strain_at_half_peak"] = t.properties.strain_at_half_peak;
    for (const MeasuredCurve& m : measured) {
      if (std::abs(m.confining_Pa - sigma3) > 0.5) continue;
      const MisfitSum one = curve_misfit(m, t.run.curve);
      per[brief(sigma3, "%.0f")]["curve_misfit"] = std::isfinite(one.rms()) ? json(one.rms()) : json(nullptr);
      misfit.squared += one.squared, misfit.count += one.count;
    }
    out.tests.push_back(std::move(t));
  }
  const lab::CombinedProperties c = lab::combine(props);
  out.results = {{"phi_peak_deg", c.phi_peak_deg}, {"phi_secant_deg", c.phi_secant_deg},
                 {"phi_cv_deg", c.phi_cv_deg},     {"psi_max_deg", c.psi_max_deg},
                 {"cohesion_Pa", c.cohesion_Pa},   {"bolton_phi_peak_deg", c.bolton_phi_peak_deg},
                 {"tests", per}};
  for (const auto& [key, value] : per_confinement.items()) out.results[key] = value;
  if (!measured.empty()) out.results["curve_misfit"] = std::isfinite(misfit.rms()) ? json(misfit.rms()) : json(nullptr);
  return out;
}

Properties properties_of(const json& results) {
  Properties p;
  for (const auto& [k, v] : results.items())
    if (v.is_number()) p[k] = v.get<double>();
  return p;
}

}  // namespace soilunit::calibrator
