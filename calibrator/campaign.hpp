// A calibration campaign: NLopt drives the lab tests until the goals of a
// target are met, every evaluation is stored in the library, and the final
// parameter set is re-measured on fresh seeds and stored as a soil unit.
//
// Stages (each its own NLopt run, issue 4): density first (packing.*
// parameters against D_rel / e, one packing per evaluation), then strength
// (test.* parameters against the angles, on the specimen packed with the best
// density parameters), then verification on K seeds (mean and standard
// deviation of every property).
//
// Determinism and resumption: the objective is deterministic (fixed seeds,
// results independent of the thread count), and every evaluation is stored
// under its canonical parameter point before the optimizer sees it. Run the
// same target again after a crash or kill and NLopt retraces the same points,
// each served from the library, until it reaches the first point never
// stored: no evaluation is lost or repeated. One process runs a campaign at
// a time (its lock), and a campaign stores one unit.
#pragma once

#include <cstdint>
#include <functional>
#include <set>
#include <iosfwd>
#include <stdexcept>
#include <vector>

#include "library.hpp"
#include "target.hpp"

namespace soilunit::calibrator {

class EvaluationFarm;

/// Objective of an evaluation whose run became unstable: finite, so the
/// optimizer backs away instead of crashing.
inline constexpr double kUnstablePenalty = 1e6;

struct CampaignResult {
  std::int64_t campaign_id = 0;
  std::int64_t soil_unit_id = 0;
  nlohmann::json row;  ///< the stored soil unit
  std::size_t computed = 0;           ///< evaluations run now
  std::size_t served_from_library = 0;  ///< evaluations found already stored
  double wall_s = 0;
};

struct CampaignOptions {
  /// false: no search, the free parameters' start values are verified as
  /// they stand (soilunit suggest --verify).
  bool search = true;
  /// true: the unit is stored only if every goal is met on the verification
  /// seeds; otherwise the campaign ends "rejected", its evaluations kept, and
  /// GoalsNotMet is thrown.
  bool require_goals_met = false;
  /// Where the independent evaluations are computed (the calibration seeds
  /// of one objective call, the verification runs); null: in this process.
  /// Results are the same whichever farm computes them.
  EvaluationFarm* farm = nullptr;
  /// Set where several campaigns of one call run at once (over MPI): it
  /// returns once every earlier target of the call has stored its unit or
  /// ended. Called before the warm start asks the library and before the
  /// unit is stored, so both happen as in a one-process run, which runs the
  /// targets in order: the same suggestion, the units' ids in the targets'
  /// order.
  std::function<void()> wait_for_earlier_targets;
  /// Campaigns the warm start does not learn from: the call's later targets
  /// not done when the call began (a one-process run has not run them yet).
  std::set<std::int64_t> later_targets;
};

/// A verification that missed a goal under CampaignOptions::require_goals_met.
class GoalsNotMet : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The campaign row of `target` (created if new; the same target always
/// names the same campaign).
library::CampaignRecord open_campaign_of(const Target& target, library::Library& library);

/// Runs (or resumes) the campaign of `target` in `library`; progress lines go
/// to `log` (one per evaluation: stage, k of n, objective, best, ETA). Holds
/// the campaign's lock while it runs (library::CampaignLock: CampaignBusy
/// if another live process runs it); the unit, its curves and the status
/// "done" are stored in one transaction.
CampaignResult run_campaign(const Target& target, library::Library& library, std::ostream& log,
                            const CampaignOptions& options = {});

/// One stored evaluation's objective against its stage's goals (a packing's
/// against the density goals, a triaxial's against the strength goals):
/// what the library stores with it and the evaluation table prints;
/// kUnstablePenalty for an unstable one. The optimizer's objective is the
/// same function of the mean over the calibration seeds.
double evaluation_objective(const Target& target, const library::EvaluationRecord& e);

/// The per-evaluation table and one-line summary printed at the end.
void print_evaluation_table(const Target& target, const std::vector<library::EvaluationRecord>& evaluations,
                            std::ostream& out);

}  // namespace soilunit::calibrator
