#include "mpi_campaign.hpp"

#include <cstdlib>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "core/version.hpp"
#include "fault_points.hpp"

#ifdef SOILUNIT_HAVE_MPI
#include <mpi.h>
#endif

namespace soilunit {
namespace {

using nlohmann::json;

/// The rank count mpirun (OpenMPI) or a PMI launcher (MPICH, srun) gave
/// this process; 0 if it was started as a plain program. SLURM_NTASKS is
/// not read: a batch script's own shell has it too.
int launched_ranks() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"})
    if (const char* v = std::getenv(name)) return std::atoi(v);
  return 0;
}

std::string this_build() { return std::string("soilunit ") + version() + " (" + git_commit() + ")"; }

}  // namespace

#ifdef SOILUNIT_HAVE_MPI

namespace {

enum Tag : int { kJob = 1, kOutcome = 2, kStop = 3 };

void send_text(const std::string& text, int to, int tag) {
  MPI_Send(text.data(), int(text.size()), MPI_CHAR, to, tag, MPI_COMM_WORLD);
}

/// The next message from `from` (any tag); its tag in *tag.
std::string receive_text(int from, int* tag) {
  MPI_Status status;
  MPI_Probe(from, MPI_ANY_TAG, MPI_COMM_WORLD, &status);
  int count = 0;
  MPI_Get_count(&status, MPI_CHAR, &count);
  std::string text(std::size_t(count), '\0');
  MPI_Recv(text.data(), count, MPI_CHAR, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  *tag = status.MPI_TAG;
  return text;
}

/// A worker's answer: the outcome, or its failure rethrown here as the
/// same kind of error (bad input stays bad input: exit code 2 on any rank).
calibrator::EvaluationOutcome outcome_from_rank(const std::string& text, int rank) {
  const json j = json::parse(text);
  if (!j.contains("failed")) return calibrator::outcome_from_json(j);
  const json& f = j["failed"];
  if (f.contains("path"))
    throw InputError(f["file"].get<std::string>(), f["path"].get<std::string>(), f["message"].get<std::string>());
  throw std::runtime_error("rank " + std::to_string(rank) + " could not compute its evaluation: " +
                           f["what"].get<std::string>());
}

class MpiFarm : public calibrator::EvaluationFarm {
 public:
  explicit MpiFarm(int size) : size_(size) {}
  int workers() const override { return size_; }

  void run(const std::vector<calibrator::EvaluationJob>& jobs, const calibrator::OutcomeSink& sink) override {
    const std::size_t n = jobs.size();
    auto rank_of = [&](std::size_t k) { return int(jobs[k].slot % std::size_t(size_)); };
    std::vector<std::string> texts(n);
    std::vector<MPI_Request> sent;
    for (std::size_t k = 0; k < n; ++k) {
      const int to = rank_of(k);
      if (to == 0) continue;
      texts[k] = calibrator::to_json(jobs[k]).dump();
      sent.emplace_back();
      MPI_Isend(texts[k].data(), int(texts[k].size()), MPI_CHAR, to, kJob, MPI_COMM_WORLD, &sent.back());
    }
    std::vector<std::optional<calibrator::EvaluationOutcome>> done(n);
    std::vector<bool> received(n, false);
    std::size_t next = 0;  // the first outcome not yet handed to the sink
    // A rank's outcomes come back in the order it was given its jobs, so
    // the next message from the rank of the first missing outcome is it.
    auto receive_next = [&](bool wait) {
      std::size_t k = next;
      while (k < n && (done[k] || rank_of(k) == 0)) ++k;
      if (k == n) return false;
      const int from = rank_of(k);
      if (!wait) {
        int ready = 0;
        MPI_Iprobe(from, kOutcome, MPI_COMM_WORLD, &ready, MPI_STATUS_IGNORE);
        if (!ready) return false;
      }
      int tag = 0;
      const std::string text = receive_text(from, &tag);
      received[k] = true;
      done[k] = outcome_from_rank(text, from);
      return true;
    };
    auto flush = [&] {
      while (next < n && done[next]) sink(next, *done[next]), ++next;
    };
    try {
      for (std::size_t k = 0; k < n; ++k) {  // this rank's share
        if (rank_of(k) != 0) continue;
        done[k] = runner_.run(jobs[k]);
        while (receive_next(false)) {
        }
        flush();
      }
      while (next < n) {
        receive_next(true);
        flush();
      }
    } catch (...) {
      // A worker that failed, or a store that did: every job sent still
      // answers (a large answer waits for its receive), so take them all
      // before the failure goes up, and the ranks are left in step.
      for (std::size_t k = 0; k < n; ++k) {
        if (rank_of(k) == 0 || received[k]) continue;
        int tag = 0;
        receive_text(rank_of(k), &tag);
        received[k] = true;
      }
      MPI_Waitall(int(sent.size()), sent.data(), MPI_STATUSES_IGNORE);
      throw;
    }
    MPI_Waitall(int(sent.size()), sent.data(), MPI_STATUSES_IGNORE);
  }

 private:
  int size_;
  calibrator::JobRunner runner_;
};

}  // namespace

CampaignRanks::CampaignRanks() {
  if (launched_ranks() == 0 && !std::getenv("PMIX_RANK")) return;
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  started_ = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  // Only the main thread calls MPI; OpenMP's threads compute between calls.
  if (provided < MPI_THREAD_FUNNELED)
    throw std::runtime_error("the MPI library gives thread level " + std::to_string(provided) +
                             "; soilunit needs MPI_THREAD_FUNNELED (its OpenMP threads run between MPI calls)");
  // An MPI library that is not the launcher's starts every copy as rank 0 of 1.
  if (launched_ranks() > 1 && size_ == 1)
    throw std::runtime_error("started as one of " + std::to_string(launched_ranks()) + " ranks, but this soilunit's "
                             "MPI library sees one: it is not the MPI of the mpirun that started it");
}

CampaignRanks::~CampaignRanks() {
  if (!started_) return;
  if (rank_ == 0) stop_workers(1);  // a no-op after the caller's own stop
  MPI_Finalize();
}

void CampaignRanks::require_one_build() {
  if (size_ == 1) return;
  constexpr int kWidth = 256;
  std::string mine = this_build();
  mine.resize(kWidth - 1);  // the slot always ends in a NUL
  mine.resize(kWidth, '\0');
  std::vector<char> all(rank_ == 0 ? std::size_t(kWidth) * std::size_t(size_) : 0);
  MPI_Gather(mine.data(), kWidth, MPI_CHAR, all.data(), kWidth, MPI_CHAR, 0, MPI_COMM_WORLD);
  if (rank_ != 0) return;
  const std::string own(mine.c_str());
  std::string differ;
  for (int r = 1; r < size_; ++r) {
    const std::string theirs(all.data() + std::size_t(r) * kWidth);
    if (theirs != own) differ += (differ.empty() ? "" : "; ") + ("rank " + std::to_string(r) + " runs " + theirs);
  }
  if (!differ.empty())
    throw std::runtime_error("every rank must run the same soilunit: rank 0 runs " + own + ", " + differ +
                             " (install one build on every node)");
}

int CampaignRanks::serve() {
  calibrator::JobRunner runner;
  for (;;) {
    int tag = 0;
    const std::string text = receive_text(0, &tag);
    if (tag == kStop) return std::atoi(text.c_str());
    library::fault_point("worker-job");
    std::string reply;
    try {
      reply = calibrator::to_json(runner.run(calibrator::job_from_json(json::parse(text)))).dump();
    } catch (const InputError& e) {
      reply = json{{"failed", {{"file", e.file()}, {"path", e.path()}, {"message", e.message()}}}}.dump();
    } catch (const std::exception& e) {
      reply = json{{"failed", {{"what", e.what()}}}}.dump();
    }
    send_text(reply, 0, kOutcome);
  }
}

calibrator::EvaluationFarm* CampaignRanks::farm() {
  if (size_ == 1) return nullptr;
  if (!farm_) farm_ = std::make_unique<MpiFarm>(size_);
  return farm_.get();
}

void CampaignRanks::stop_workers(int exit_code) {
  if (rank_ != 0 || size_ == 1 || stopped_) return;
  stopped_ = true;
  for (int r = 1; r < size_; ++r) send_text(std::to_string(exit_code), r, kStop);
}

#else  // no MPI: one rank

CampaignRanks::CampaignRanks() {
  // PMIx (srun --mpi=pmix) gives no size: any rank of it is refused.
  if (launched_ranks() > 1 || std::getenv("PMIX_RANK"))
    throw std::runtime_error("this soilunit was built without MPI (" + this_build() + "), and was started as one of " +
                             "several ranks, each of which would run the whole campaign: run it without mpirun or "
                             "srun, or rebuild with libopenmpi-dev installed");
}
CampaignRanks::~CampaignRanks() = default;
void CampaignRanks::require_one_build() {}
int CampaignRanks::serve() { return 0; }
calibrator::EvaluationFarm* CampaignRanks::farm() { return nullptr; }
void CampaignRanks::stop_workers(int) {}

#endif

}  // namespace soilunit
