// `mpirun -np K soilunit calibrate ...`: rank 0 runs the campaigns and alone
// opens the library; every rank, rank 0 included, computes its share of
// each batch of independent evaluations (calibrator/evaluation_farm.hpp).
// Job k of a batch goes to rank k mod K, so a rank keeps computing the same
// seeds and keeps their specimens. The outcomes come back to rank 0, which
// stores them in the batch's order: the library ends as a one-process run
// of the same targets leaves it, whatever K is.
//
// Without `mpirun` (or in a build without MPI) there is one rank and the
// campaign computes everything itself, as it always did.
#pragma once

#include <exception>
#include <memory>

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
  /// Rank 0: the farm over every rank (null with one rank: compute here).
  calibrator::EvaluationFarm* farm();
  /// Rank 0: ends every worker's serve() with `exit_code` (once).
  void stop_workers(int exit_code);

 private:
  int rank_ = 0, size_ = 1;
  bool started_ = false, stopped_ = false;
  std::unique_ptr<calibrator::EvaluationFarm> farm_;
};

}  // namespace soilunit
