#include "evaluation_results.hpp"

#include <cmath>
#include <cstdio>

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

StrengthOutcome strength_results(const lab::LabConfig& lab, const lab::Specimen& specimen) {
  StrengthOutcome out;
  std::vector<lab::TestProperties> props;
  json per = json::object();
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
                                {"max_inertial_number", t.properties.max_inertial_number}};
    out.tests.push_back(std::move(t));
  }
  const lab::CombinedProperties c = lab::combine(props);
  out.results = {{"phi_peak_deg", c.phi_peak_deg}, {"phi_secant_deg", c.phi_secant_deg},
                 {"phi_cv_deg", c.phi_cv_deg},     {"psi_max_deg", c.psi_max_deg},
                 {"cohesion_Pa", c.cohesion_Pa},   {"bolton_phi_peak_deg", c.bolton_phi_peak_deg},
                 {"tests", per}};
  // Per-confinement peaks also as top-level numbers, so q_peak goals are
  // averaged over seeds and scored like the angles.
  for (std::size_t k = 0; k < props.size(); ++k)
    out.results[q_peak_goal_name(lab.confining_Pa[k])] = props[k].q_peak_Pa;
  return out;
}

Properties properties_of(const json& results) {
  Properties p;
  for (const auto& [k, v] : results.items())
    if (v.is_number()) p[k] = v.get<double>();
  return p;
}

}  // namespace soilunit::calibrator
