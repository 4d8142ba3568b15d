// What the library predicts for a state it has not calibrated
// (`soilunit suggest`, `query --near`, warm-started campaigns).
//
// Every stored evaluation is a sample of (micro parameters -> macroscopic
// response). Campaigns whose targets differ only in tunable coefficients
// (same specimen, grains, law, apparatus and test settings: compatibility_key)
// sample one response surface; over each such group two Gaussian processes
// (gaussian_process.hpp) are fitted: D_rel against the packing parameters
// (packings), phi_peak against all parameters (triaxial tests). The
// suggestion is the parameter point that minimises the expected squared miss
//   E = ((mu_phi - phi*)^2 + sd_phi^2) / tol_phi^2 + ((mu_D - D*)^2 + sd_D^2) / tol_D^2
// inside the box the group has sampled (a surrogate does not extrapolate).
// A request outside the sampled responses, or one the surrogate cannot
// promise within its tolerances, is refused (CannotSuggest) with the rows
// nearest to it.
#pragma once

#include <cstdint>
#include <map>
#include <set>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "library.hpp"
#include "target.hpp"

namespace soilunit::calibrator {

struct SuggestRequest {
  double phi_peak_deg = 0;
  double d_rel_pct = 0;
  double phi_tolerance_deg = 1;  ///< the library targets' phi_peak tolerance
  double d_rel_tolerance_pct = 3;  ///< and their D_rel tolerance
  std::optional<std::string> psd;      ///< "mono" or "binary"; any if unset
  std::optional<std::string> dialect;  ///< "lsdyna" (the report's law), "lammps", "liggghts"; any if unset
  /// Only campaigns with this compatibility key (a warm start: its own target's).
  std::optional<std::string> group_key;
  /// Parameters held at these values, not searched (a warm start's fixed coefficients).
  std::map<std::string, double> pinned;
  /// Campaigns not to learn from even when done (a warm start: the later
  /// targets of its call, which a one-process run has not run yet).
  std::set<std::int64_t> excluded_campaigns;
};

/// A soil unit and its distance to a requested state, in tolerance units:
/// sqrt(((phi - phi*) / tol_phi)^2 + ((D - D*) / tol_D)^2).
struct RankedUnit {
  library::SoilUnitRecord unit;
  double distance = 0;
};

/// Rows matching `filter`, nearest first (rows without both numbers last, left out).
std::vector<RankedUnit> rank_units_near(library::Library& library, double phi_peak_deg, double d_rel_pct,
                                        double phi_tolerance_deg, double d_rel_tolerance_pct,
                                        const library::SoilUnitFilter& filter = {});

struct PredictedProperty {
  double mean = 0;
  double sd = 0;       ///< the surrogate's uncertainty of the mean response
  double seed_sd = 0;  ///< scatter of one specimen about it (the fitted noise)
};

struct Suggestion {
  std::string group_key;
  std::vector<std::int64_t> campaign_ids;  ///< the campaigns whose evaluations were fitted
  std::size_t density_samples = 0, strength_samples = 0;
  std::string psd, dialect;
  std::uint64_t particles = 0;
  /// The searched parameters at the suggested point, and those the group
  /// never varied (or the request pinned), at their value.
  std::map<std::string, double> parameters, fixed;
  /// Per searched parameter, its sampled range, and the range around the
  /// suggestion over which E stays within 1 of its minimum (one tolerance
  /// unit): a warm start's search box.
  std::map<std::string, std::pair<double, double>> sampled_box, confidence_box;
  PredictedProperty phi_peak_deg, d_rel_pct;
  double expected_miss = 0;  ///< E at the suggestion
  std::pair<double, double> sampled_phi_deg, sampled_d_rel_pct;  ///< min, max over the samples
  /// The newest campaign's target of the group (a verify run's template).
  nlohmann::json template_target;
};

/// The library cannot answer: outside its samples, or not within tolerance.
class CannotSuggest : public std::runtime_error {
 public:
  CannotSuggest(const std::string& why, std::vector<RankedUnit> nearest)
      : std::runtime_error(why), nearest(std::move(nearest)) {}
  std::vector<RankedUnit> nearest;
};

/// The suggestion for `request` from the group that predicts it best.
Suggestion suggest(library::Library& library, const SuggestRequest& request);

/// The request as a calibration target on the suggestion's template: free
/// the searched parameters within `bounds` (the sampled or the confidence
/// box), starting at the suggestion, with goals phi_peak and D_rel at the
/// request's values and tolerances, and the given verification seeds.
nlohmann::json target_from_suggestion(const Suggestion& s, const SuggestRequest& request,
                                      const std::map<std::string, std::pair<double, double>>& bounds,
                                      const std::vector<std::uint64_t>& verification_seeds, const std::string& name);

/// One line for people: "phi_peak 33.02 +- 0.41 deg (seed scatter 0.6), D_rel 45.1 +- 0.8% (...)".
std::string prediction_summary(const Suggestion& s);

nlohmann::json suggestion_json(const Suggestion& s);

}  // namespace soilunit::calibrator
