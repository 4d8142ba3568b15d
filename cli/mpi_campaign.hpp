// `mpirun -np K soilunit calibrate ...`: rank 0 runs the campaigns, all the
// targets of the call at once, and alone opens the library; every rank,
// rank 0 included, computes jobs of their batches of independent
// evaluations (calibrator/evaluation_farm.hpp) as it falls idle
// (rank_dispatcher.hpp). The outcomes come back to rank 0, where each
// campaign stores them in its batches' order: every campaign ends as a
// one-process run of the same targets leaves it, whatever K is.
//
// Without `mpirun` (or in a build without MPI) there is one rank and the
// campaign computes everything itself, as it always did.
#pragma once

#include <exception>
#include <functional>
#include <memory>
#include <vector>

#include "evaluation_farm.hpp"

namespace soilunit {

/// A worker rank's end when rank 0 stopped the run with a failure: the
/// worker exits with rank 0's code, and rank 0 alone gives the message.
class RankStopped : public std::exception {
 public:
  explicit RankStopped(int exit_code) : exit_code_(exit_code) {}
  int exit_code() const { return exit_code_; }
  const char* what() const noexcept override { return "rank 0 stopped the run"; }

 private:
  int exit_code_;
};

class CampaignRanks {
 public:
  /// Starts MPI if this process was launched by mpirun (or srun); a build
  /// without MPI launched as several ranks is refused (each would run the
  /// whole campaign), with a message on every rank.
  CampaignRanks();
  ~CampaignRanks();
  CampaignRanks(const CampaignRanks&) = delete;
  CampaignRanks& operator=(const CampaignRanks&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }
  /// Every rank runs the same soilunit (version and git commit): rank 0
  /// throws naming the ranks that differ; the others learn it from the
  /// stop that follows.
  void require_one_build();
  /// Rank > 0: computes the jobs rank 0 sends until it stops them; returns
  /// the exit code rank 0 gives.
  int serve();
  /// Rank 0 of several: runs every campaign at once, each on its own
  /// thread with a farm over every rank, and returns when all have ended:
  /// each one's failure (null where none), in their order.
  std::vector<std::exception_ptr> run_concurrently(
      const std::vector<std::function<void(calibrator::EvaluationFarm&)>>& campaigns);
  /// Rank 0: ends every worker's serve() with `exit_code` (once).
  void stop_workers(int exit_code);

 private:
  int rank_ = 0, size_ = 1;
  bool started_ = false, stopped_ = false;
};

}  // namespace soilunit
