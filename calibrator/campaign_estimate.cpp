#include "campaign_estimate.hpp"

#include <algorithm>

namespace soilunit::calibrator {
namespace {

enum class Kind { kPacking, kTriaxial, kOther };

/// A packing's point names the packing parameters only; a triaxial's also
/// the test's (campaign.cpp); the warm start's record is neither.
Kind kind_of(const library::EvaluationRecord& e) {
  if (e.stage == "warm-start" || !e.params.is_object() || !e.params.contains("packing")) return Kind::kOther;
  return e.params.contains("test") ? Kind::kTriaxial : Kind::kPacking;
}

struct CostSums {
  double core_s = 0;
  std::size_t n = 0;
  void add(const library::EvaluationRecord& e, std::size_t particles) {
    if (e.status != "ok" || !(e.wall_s > 0) || e.particles <= 0) return;
    core_s += e.wall_s * double(std::max<std::int64_t>(e.threads, 1)) * double(particles) / double(e.particles);
    ++n;
  }
};

EvaluationCost cost_of(const CostSums& compatible, const CostSums& all) {
  const bool use_compatible = compatible.n > 0;
  const CostSums& s = use_compatible ? compatible : all;
  EvaluationCost c;
  c.samples = s.n, c.compatible = use_compatible;
  c.core_s = s.n ? s.core_s / double(s.n) : 0.0;
  return c;
}

/// The compatibility key of a stored campaign's target, if it still parses.
std::optional<std::string> stored_compatibility_key(const library::CampaignRecord& c) {
  try {
    return compatibility_key(parse_target(c.target.dump(), "campaign " + std::to_string(c.id) + " of the library"));
  } catch (const std::exception&) {
    return std::nullopt;  // a target of an older schema: its costs still count among all
  }
}

std::size_t remaining(std::size_t at_most, std::size_t stored) { return at_most - std::min(at_most, stored); }

}  // namespace

CampaignEstimate estimate_campaign(const Target& target, library::Library* library) {
  CampaignEstimate out;
  out.target = target.source, out.name = target.name;
  out.full_size_check = target.full_size_check;
  out.crosschecks = target.crosscheck_engines.size();
  const std::size_t calibration = target.calibration_seeds.size(), verification = target.verification_seeds.size();
  const std::size_t density_at_most = target.free_in(Stage::kPacking).empty() ? 0 : target.density_evaluations * target.starts * calibration;
  const std::size_t strength_at_most = target.free_in(Stage::kTest).empty() ? 0 : target.strength_evaluations * target.starts * calibration;

  std::size_t stored_density = 0, stored_strength = 0, stored_verify_packings = 0, stored_verify_triaxials = 0;
  CostSums packing_compatible, packing_all, triaxial_compatible, triaxial_all;
  const std::size_t particles = target.lab.specimen.particles;
  if (library) {
    const std::string hash = library::hash_text(target.canonical_text);
    const std::string key = compatibility_key(target);
    for (const library::CampaignRecord& c : library->campaigns()) {
      const bool mine = c.target_hash == hash;
      if (mine) {
        out.campaign_id = c.id;
        if (auto unit = library->soil_unit_of_campaign(c.id)) out.soil_unit_id = unit->id;
      }
      const bool compatible = mine || stored_compatibility_key(c) == key;
      for (const library::EvaluationRecord& e : library->evaluations(c.id)) {
        const Kind k = kind_of(e);
        if (mine) {
          ++out.stored;
          if (e.stage == "density") ++stored_density;
          if (e.stage == "strength") ++stored_strength;
          if (e.stage == "verify" && k == Kind::kPacking) ++stored_verify_packings;
          if (e.stage == "verify" && k == Kind::kTriaxial) ++stored_verify_triaxials;
        }
        if (k == Kind::kPacking) {
          packing_all.add(e, particles);
          if (compatible) packing_compatible.add(e, particles);
        } else if (k == Kind::kTriaxial) {
          triaxial_all.add(e, particles);
          if (compatible) triaxial_compatible.add(e, particles);
        }
      }
    }
  }
  out.packing_cost = cost_of(packing_compatible, packing_all);
  out.triaxial_cost = cost_of(triaxial_compatible, triaxial_all);
  if (out.soil_unit_id) {
    out.core_hours = 0.0;  // finished: `calibrate` reports the stored unit
    return out;
  }
  const std::size_t strength_left = remaining(strength_at_most, stored_strength);
  const std::size_t verify_triaxials_left = remaining(verification, stored_verify_triaxials);
  out.packings = remaining(density_at_most, stored_density) + remaining(verification, stored_verify_packings);
  out.triaxials = strength_left + verify_triaxials_left;
  // Each triaxial's specimen is packed once per seed and process, not
  // stored; the first verification seed's programme is rerun for its
  // curves when it is served from the library.
  const std::size_t curve_reruns = stored_verify_triaxials > 0 ? 1 : 0;  // and its specimen
  out.specimens = (strength_left ? calibration : 0) + verify_triaxials_left + curve_reruns;
  const std::size_t packing_runs = out.packings + out.specimens, triaxial_runs = out.triaxials + curve_reruns;
  if ((packing_runs && !out.packing_cost.samples) || (triaxial_runs && !out.triaxial_cost.samples)) return out;
  out.core_hours = (double(packing_runs) * out.packing_cost.core_s + double(triaxial_runs) * out.triaxial_cost.core_s) / 3600;
  return out;
}

}  // namespace soilunit::calibrator
