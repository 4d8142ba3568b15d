// What a set of targets will cost before it runs (`calibrate --dry-run`):
// the evaluations each campaign can still compute, at most, and the
// core-hours they take at the library's own record of past costs.
//
// The count is an upper bound: NLopt stops a stage at its budget
// (density_evaluations, strength_evaluations, one objective call each
// measuring every calibration seed) or earlier, when the objective meets
// its stop value. A campaign already in the library computes only what it
// has not stored (a resumed optimizer retraces stored points for free).
//
// The specimens are counted once per seed, as one process packs them (an
// MPI campaign may pack a seed's on more than one rank).
//
// The cost of one evaluation is the mean, over the library's stored
// evaluations of its kind (a packing, or a triaxial programme), of wall_s
// times the threads it ran on, scaled linearly by the specimen's spheres.
// Campaigns on the same response surface (compatibility_key: the same
// specimen, grains, law and test) are used where there are any; otherwise
// every campaign's. A stored triaxial's time includes its specimen's packing
// where its process packed it first, so the sum errs high.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "library.hpp"
#include "target.hpp"

namespace soilunit::calibrator {

/// Mean core-seconds of one evaluation of a kind, and what it rests on.
struct EvaluationCost {
  double core_s = 0;
  std::size_t samples = 0;   ///< stored evaluations averaged (0: no estimate)
  bool compatible = false;   ///< from campaigns of the same response surface only
};

struct CampaignEstimate {
  std::string target;  ///< the target's file
  std::string name;
  std::optional<std::int64_t> campaign_id;  ///< none: a new campaign
  std::optional<std::int64_t> soil_unit_id;  ///< finished: nothing left to compute
  std::size_t stored = 0;  ///< evaluations already in the library
  // At most, still to compute:
  std::size_t packings = 0;      ///< density-stage and verification packings (stored)
  std::size_t triaxials = 0;     ///< strength-stage and verification triaxial programmes (stored)
  std::size_t specimens = 0;     ///< packings of the specimens the triaxials run on (not stored)
  EvaluationCost packing_cost, triaxial_cost;
  bool full_size_check = false;  ///< runs after the unit is stored; not in core_hours
  std::size_t crosschecks = 0;   ///< engines; not in core_hours
  std::optional<double> core_hours;  ///< none where the library has no cost of a kind needed

  std::size_t evaluations() const { return packings + triaxials; }
};

/// The estimate of one target against the library (read only: no campaign
/// is opened). `library` may be null: a library that does not exist yet.
CampaignEstimate estimate_campaign(const Target& target, library::Library* library);

}  // namespace soilunit::calibrator
