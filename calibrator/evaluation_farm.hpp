// Where a campaign's independent evaluations are computed: the seeds of one
// objective call, the verification runs, the full-size check's seeds. A job names everything its result
// depends on (the target's canonical text, the parameter values, the seed),
// so any process computes the same numbers (the engine is deterministic
// whatever the thread count); only the campaign's own process stores them.
//
// LocalFarm computes the jobs in order in this process; the MPI farm
// (cli/mpi_campaign.hpp) spreads them over the ranks of `mpirun`.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "lab/specimen.hpp"
#include "target.hpp"

namespace soilunit::calibrator {

using ParameterValues = std::map<std::string, double>;

enum class JobKind {
  kPacking,   ///< a packing (density stage and verification)
  kTriaxial,  ///< a triaxial programme on the specimen packed with `packing` values
  kFullSize,  ///< a packing and its triaxial programme at `particles` spheres (full_size_check.hpp)
};

/// One evaluation to compute.
struct EvaluationJob {
  std::string target_text;  ///< Target::canonical_text
  JobKind kind = JobKind::kPacking;
  ParameterValues packing;  ///< the packing-stage values (of the point, or the calibrated ones)
  ParameterValues test;     ///< the test-stage values (triaxial and full size)
  std::uint64_t seed = 0;
  std::uint64_t particles = 0;  ///< full size only: the specimen's sphere count
  bool curves = false;      ///< return the programme's curves too (the unit stores its first seed's)
};

/// What the campaign stores of a computed evaluation.
struct EvaluationOutcome {
  nlohmann::json results;
  std::string status = "ok";  ///< "ok", or "unstable" (results {"error": ...})
  std::int64_t particles = 0;
  std::int64_t steps = 0;
  double wall_s = 0;
  std::int64_t threads = 1;
  nlohmann::json curves = nlohmann::json::array();  ///< [{"confining_Pa", "series"}] if the job asked
};

nlohmann::json to_json(const EvaluationJob& job);
EvaluationJob job_from_json(const nlohmann::json& j);
nlohmann::json to_json(const EvaluationOutcome& outcome);
EvaluationOutcome outcome_from_json(const nlohmann::json& j);

/// Computes jobs; keeps each seed's packed specimen for the triaxials that
/// follow on it (a process computes the seeds it is given again and again).
class JobRunner {
 public:
  EvaluationOutcome run(const EvaluationJob& job);
  /// The key of the specimen a triaxial job runs on ("" for the other
  /// kinds, which keep none): a farm sends a job where its specimen is.
  static std::string specimen_key(const EvaluationJob& job);

 private:
  const Target& target_of(const std::string& text);
  const lab::Specimen& specimen_of(const Target& target, const ParameterValues& packing, std::uint64_t seed);
  std::map<std::string, std::unique_ptr<Target>> targets_;  ///< by canonical text
  std::map<std::string, lab::Specimen> specimens_;          ///< by target, packing values and seed
};

/// Called with each job's index and outcome, in index order.
using OutcomeSink = std::function<void(std::size_t, const EvaluationOutcome&)>;

class EvaluationFarm {
 public:
  virtual ~EvaluationFarm() = default;
  /// Processes that compute (1: this one alone).
  virtual int workers() const = 0;
  /// Computes every job and hands each outcome to `sink` in index order,
  /// each as soon as it and all before it are back.
  virtual void run(const std::vector<EvaluationJob>& jobs, const OutcomeSink& sink) = 0;
};

class LocalFarm : public EvaluationFarm {
 public:
  int workers() const override { return 1; }
  void run(const std::vector<EvaluationJob>& jobs, const OutcomeSink& sink) override;

 private:
  JobRunner runner_;
};

}  // namespace soilunit::calibrator
