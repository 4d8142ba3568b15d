#include "mpi_campaign.hpp"

#include <cstdio>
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
#include <omp.h>

#include <atomic>
#include <thread>

#include "mpi_messages.hpp"
#include "rank_dispatcher.hpp"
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

using namespace mpi_messages;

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
    std::string reply;
    try {
      library::fault_point("worker-job");  // inside: a thrown fault is this job's failure
      reply = calibrator::to_json(runner.run(calibrator::job_from_json(json::parse(text)))).dump();
    } catch (const InputError& e) {
      reply = json{{"failed", {{"file", e.file()}, {"path", e.path()}, {"message", e.message()}}}}.dump();
    } catch (const std::exception& e) {
      reply = json{{"failed", {{"what", e.what()}}}}.dump();
    } catch (...) {
      reply = json{{"failed", {{"what", "an unknown error"}}}}.dump();
    }
    send_text(reply, 0, kOutcome);
  }
}

std::vector<std::exception_ptr> CampaignRanks::run_concurrently(
    const std::vector<std::function<void(calibrator::EvaluationFarm&)>>& campaigns) {
  const int threads = omp_get_max_threads();
  std::vector<std::exception_ptr> failures(campaigns.size());
  std::atomic<std::size_t> ended{0};
  RankDispatcher dispatcher(size_, threads);
  std::vector<std::thread> running;
  for (std::size_t k = 0; k < campaigns.size(); ++k)
    running.emplace_back([&, k] {
      omp_set_num_threads(threads);
      try {
        const std::unique_ptr<calibrator::EvaluationFarm> farm = dispatcher.farm();
        campaigns[k](*farm);
      } catch (...) {
        failures[k] = std::current_exception();
      }
      ++ended;
    });
  try {
    dispatcher.dispatch_until([&] { return ended == campaigns.size(); });
  } catch (const std::exception& e) {
    // Rank 0 can no longer hand out jobs or take outcomes: the campaign
    // threads would wait for ever. Every stored evaluation is whole, and
    // the same command resumes.
    std::fprintf(stderr, "soilunit: error: rank 0 lost track of its ranks (%s); aborting every rank\n", e.what());
    std::fflush(stderr);
    MPI_Abort(MPI_COMM_WORLD, 1);
  }
  for (std::thread& t : running) t.join();
  return failures;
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
std::vector<std::exception_ptr> CampaignRanks::run_concurrently(
    const std::vector<std::function<void(calibrator::EvaluationFarm&)>>&) {
  throw std::logic_error("run_concurrently needs several ranks");
}
void CampaignRanks::stop_workers(int) {}

#endif

}  // namespace soilunit
