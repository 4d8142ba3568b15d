// Several NLopt searches side by side, so one stage offers the farm several
// candidate points at once. NLopt's algorithms ask for one point at a time
// (each waits for its score before choosing the next), so the searches run
// in lockstep: each round, every search still going proposes its next
// point, and one call scores all of them together (one batch: the points x
// the calibration seeds). A search's proposals depend on its own scores
// only, so the rounds, and what is stored, are the same however and
// wherever the batch is computed.
//
// Search 0 starts where the target says; search j >= 1 at the j-th point
// of the Halton sequence in the unit cube (deterministic, spread evenly
// over the bounds; a point on search 0's start is skipped). Each may spend the stage's whole budget: M starts cost
// up to M times the evaluations of one, in at most the budget's rounds.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace soilunit::calibrator {

struct LockstepSettings {
  std::string algorithm;               ///< NLopt name, derivative-free (LN_SBPLX, ...)
  std::vector<double> start;           ///< search 0's start, in the unit cube
  std::size_t searches = 1;
  std::size_t evaluations_each = 1;    ///< NLopt's maxeval per search
  double good_enough = 0;              ///< a score at or below it ends every search
  double step = 0.2, xtol = 1e-3;      ///< NLopt's initial step and absolute x tolerance
};

/// One round's proposals: `points[k]` by search `searches[k]` (ascending).
/// Returns their scores in the same order; `stop` set to true ends every
/// search after this round (the scores are still handed back).
using RoundScorer = std::function<std::vector<double>(const std::vector<std::vector<double>>& points,
                                                      const std::vector<std::size_t>& searches, bool& stop)>;

/// Runs the searches until each has ended (its budget, its tolerance, a
/// good-enough score anywhere, or `stop`). An exception from `score` ends
/// every search and is rethrown here as it was.
void run_lockstep(const LockstepSettings& settings, const RoundScorer& score);

/// The start of search j in the unit cube (j = 0: `start`; then the Halton
/// points, those within `xtol` of `start` in every coordinate skipped).
std::vector<double> lockstep_start(const std::vector<double>& start, std::size_t j, double xtol);

}  // namespace soilunit::calibrator
