// Rank 0 of an MPI campaign (MPI builds only): the campaigns run on threads
// of their own and hand their batches of jobs to farms that all feed one
// dispatcher; the main thread, the only one that calls MPI, gives each idle
// rank its next job and takes the outcomes back, and one more thread
// computes rank 0's own share.
//
// A rank takes, in this order: the first waiting job whose specimen it
// already holds (a triaxial on a seed it packed), the first job whose
// specimen no rank holds, or else the first job waiting (it packs the
// specimen again: the same numbers, a packing's time). Where a job runs
// never changes its outcome, and each campaign stores its outcomes in its
// batches' order, so the library is the one-process run's whatever K is.
#pragma once

#ifdef SOILUNIT_HAVE_MPI

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "evaluation_farm.hpp"

namespace soilunit {

class RankDispatcher {
 public:
  /// `ranks`: the MPI job's size; `threads`: OpenMP threads of rank 0's computing thread.
  RankDispatcher(int ranks, int threads);
  ~RankDispatcher();
  RankDispatcher(const RankDispatcher&) = delete;
  RankDispatcher& operator=(const RankDispatcher&) = delete;

  /// A farm for one campaign thread; any number may be used at once.
  std::unique_ptr<calibrator::EvaluationFarm> farm();

  /// The main thread: sends jobs and takes outcomes until `finished()`
  /// holds and no rank is computing (a cancelled batch's jobs still answer:
  /// a worker must not be left sending when it is stopped).
  void dispatch_until(const std::function<bool()>& finished);

  /// A campaign thread's batch (the farms' run): every outcome to `sink` in
  /// index order. A failed job, or a sink that throws, cancels the batch's
  /// jobs not yet given out and throws.
  void run_batch(const std::vector<calibrator::EvaluationJob>& jobs, const calibrator::OutcomeSink& sink);

 private:
  struct Batch {
    std::vector<calibrator::EvaluationJob> jobs;
    std::vector<std::optional<calibrator::EvaluationOutcome>> outcomes;
    std::vector<std::exception_ptr> failures;
    std::vector<bool> answered;
    bool cancelled = false;
  };
  struct Assignment {
    std::shared_ptr<Batch> batch;
    std::size_t index = 0;
    std::string specimen;  ///< JobRunner::specimen_key of the job
  };

  /// Under mutex_: gives every idle rank a job; the workers' texts to send.
  void assign(std::vector<std::pair<int, std::string>>& to_send);
  std::optional<std::size_t> choose_for(int rank) const;
  /// Under mutex_: rank's job answered.
  void answer(int rank, std::optional<calibrator::EvaluationOutcome> outcome, std::exception_ptr failure);
  void compute_here();

  const int ranks_;
  const int threads_;
  std::mutex mutex_;
  std::condition_variable changed_;      ///< a job waiting, answered, or the end
  std::deque<Assignment> waiting_;
  std::vector<std::optional<Assignment>> computing_;  ///< per rank
  bool local_taken_ = false;              ///< rank 0's job is being computed
  std::map<std::string, int> holder_;     ///< specimen key -> the rank that last packed it
  bool stop_ = false;
  std::thread local_;
};

}  // namespace soilunit

#endif
