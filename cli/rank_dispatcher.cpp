#include "rank_dispatcher.hpp"

#ifdef SOILUNIT_HAVE_MPI

#include <omp.h>

#include <chrono>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "mpi_messages.hpp"

namespace soilunit {
namespace {

using nlohmann::json;
using calibrator::EvaluationJob;
using calibrator::EvaluationOutcome;

/// A worker's answer: the outcome, or its failure rethrown here as the
/// same kind of error (bad input stays bad input: exit code 2 on any rank).
EvaluationOutcome outcome_from_rank(const std::string& text, int rank) {
  const json j = json::parse(text);
  if (!j.contains("failed")) return calibrator::outcome_from_json(j);
  const json& f = j["failed"];
  if (f.contains("path"))
    throw InputError(f["file"].get<std::string>(), f["path"].get<std::string>(), f["message"].get<std::string>());
  throw std::runtime_error("rank " + std::to_string(rank) + " could not compute its evaluation: " +
                           f["what"].get<std::string>());
}

class DispatchedFarm : public calibrator::EvaluationFarm {
 public:
  DispatchedFarm(RankDispatcher& dispatcher, int ranks) : dispatcher_(dispatcher), ranks_(ranks) {}
  int workers() const override { return ranks_; }
  void run(const std::vector<EvaluationJob>& jobs, const calibrator::OutcomeSink& sink) override {
    dispatcher_.run_batch(jobs, sink);
  }

 private:
  RankDispatcher& dispatcher_;
  int ranks_;
};

}  // namespace

RankDispatcher::RankDispatcher(int ranks, int threads)
    : ranks_(ranks), threads_(threads), computing_(std::size_t(ranks)), local_([this] { compute_here(); }) {}

RankDispatcher::~RankDispatcher() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  changed_.notify_all();
  local_.join();
}

std::unique_ptr<calibrator::EvaluationFarm> RankDispatcher::farm() {
  return std::make_unique<DispatchedFarm>(*this, ranks_);
}

void RankDispatcher::run_batch(const std::vector<EvaluationJob>& jobs, const calibrator::OutcomeSink& sink) {
  const std::size_t n = jobs.size();
  auto batch = std::make_shared<Batch>();
  batch->jobs = jobs;
  batch->outcomes.resize(n), batch->failures.resize(n), batch->answered.resize(n, false);
  {
    std::lock_guard lock(mutex_);
    for (std::size_t k = 0; k < n; ++k) waiting_.push_back({batch, k, calibrator::JobRunner::specimen_key(jobs[k])});
  }
  changed_.notify_all();
  auto cancel = [&] {
    std::lock_guard lock(mutex_);
    batch->cancelled = true;  // its waiting jobs are dropped; those out still answer, unread
  };
  for (std::size_t k = 0; k < n; ++k) {
    std::unique_lock lock(mutex_);
    changed_.wait(lock, [&] { return batch->answered[k]; });
    if (batch->failures[k]) {
      lock.unlock();
      cancel();
      std::rethrow_exception(batch->failures[k]);
    }
    EvaluationOutcome outcome = std::move(*batch->outcomes[k]);
    lock.unlock();
    try {
      sink(k, outcome);
    } catch (...) {
      cancel();
      throw;
    }
  }
}

std::optional<std::size_t> RankDispatcher::choose_for(int rank) const {
  std::optional<std::size_t> unheld, first;
  for (std::size_t i = 0; i < waiting_.size(); ++i) {
    const std::string& key = waiting_[i].specimen;
    const auto held = key.empty() ? holder_.end() : holder_.find(key);
    if (held != holder_.end() && held->second == rank) return i;
    if (!unheld && held == holder_.end()) unheld = i;
    if (!first) first = i;
  }
  return unheld ? unheld : first;
}

void RankDispatcher::assign(std::vector<std::pair<int, std::string>>& to_send) {
  std::erase_if(waiting_, [](const Assignment& a) { return a.batch->cancelled; });
  for (int r = 0; r < ranks_ && !waiting_.empty(); ++r) {
    if (computing_[std::size_t(r)]) continue;
    const std::optional<std::size_t> i = choose_for(r);
    Assignment a = std::move(waiting_[*i]);
    waiting_.erase(waiting_.begin() + std::ptrdiff_t(*i));
    if (!a.specimen.empty()) holder_[a.specimen] = r;
    if (r > 0) to_send.emplace_back(r, calibrator::to_json(a.batch->jobs[a.index]).dump());
    computing_[std::size_t(r)] = std::move(a);
    if (r == 0) changed_.notify_all();  // the computing thread
  }
}

void RankDispatcher::answer(int rank, std::optional<EvaluationOutcome> outcome, std::exception_ptr failure) {
  Assignment& a = *computing_[std::size_t(rank)];
  a.batch->outcomes[a.index] = std::move(outcome);
  a.batch->failures[a.index] = failure;
  a.batch->answered[a.index] = true;
  computing_[std::size_t(rank)].reset();
  changed_.notify_all();
}

void RankDispatcher::dispatch_until(const std::function<bool()>& finished) {
  std::vector<std::pair<int, std::string>> to_send;
  for (;;) {
    {
      std::lock_guard lock(mutex_);
      assign(to_send);
      bool busy = false;
      for (const auto& c : computing_) busy = busy || c.has_value();
      if (!busy && finished()) return;
    }
    for (const auto& [rank, text] : to_send) mpi_messages::send_text(text, rank, mpi_messages::kJob);
    to_send.clear();
    bool answered = false;
    for (int ready = 1; ready;) {
      MPI_Status status;
      MPI_Iprobe(MPI_ANY_SOURCE, mpi_messages::kOutcome, MPI_COMM_WORLD, &ready, &status);
      if (!ready) break;
      const std::string text = mpi_messages::receive_announced(status);
      std::optional<EvaluationOutcome> outcome;
      std::exception_ptr failure;
      try {
        outcome = outcome_from_rank(text, status.MPI_SOURCE);
      } catch (...) {
        failure = std::current_exception();
      }
      std::lock_guard lock(mutex_);
      answer(status.MPI_SOURCE, std::move(outcome), failure);
      answered = true;
    }
    // Woken at once by a new batch or rank 0's answer; the workers' answers
    // are polled for (every millisecond: jobs take seconds).
    if (!answered) {
      std::unique_lock lock(mutex_);
      changed_.wait_for(lock, std::chrono::milliseconds(1));
    }
  }
}

void RankDispatcher::compute_here() {
  omp_set_num_threads(threads_);
  calibrator::JobRunner runner;
  for (;;) {
    const EvaluationJob* job = nullptr;
    {
      std::unique_lock lock(mutex_);
      changed_.wait(lock, [&] { return stop_ || (computing_[0] && !local_taken_); });
      if (stop_) return;
      local_taken_ = true;
      job = &computing_[0]->batch->jobs[computing_[0]->index];  // kept alive by computing_[0]
    }
    std::optional<EvaluationOutcome> outcome;
    std::exception_ptr failure;
    try {
      outcome = runner.run(*job);
    } catch (...) {
      failure = std::current_exception();
    }
    std::lock_guard lock(mutex_);
    local_taken_ = false;
    answer(0, std::move(outcome), failure);
  }
}

}  // namespace soilunit

#endif
