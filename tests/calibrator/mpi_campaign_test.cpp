// `mpirun -np K soilunit calibrate` (cli/mpi_campaign.hpp), run for real with
// OpenMPI on this machine (oversubscribed): the library a K-rank run leaves
// is the one-process run's, evaluation by evaluation and bit for bit, and a
// run whose worker or rank 0 is killed resumes to that library with nothing
// lost or repeated. Label "mpi" (ctest -L mpi).
#include <gtest/gtest.h>

#include <signal.h>

#include <sys/wait.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <thread>

#include "campaign_durability_fixture.hpp"

namespace soilunit {
namespace {

class MpiCampaign : public CampaignDurability {
 protected:
  void SetUp() override {
    CampaignDurability::SetUp();
    // Two calibration and two verification seeds: every batch has work for
    // two ranks (the durability tests' target has one of each).
    nlohmann::json t = tiny_target();
    t["seeds"] = {{"calibration", {1, 2}}, {"verification", {7, 8}}};
    std::ofstream(dir_ / "tiny.json") << with_fractions(t);
  }
  /// mpirun may return before every rank it killed has gone: the rerun
  /// would find the lock's owner alive (and stop, "campaign busy").
  void wait_for_lock_owner_to_go(const std::string& db) const {
    library::Library lib((dir_ / db).string());
    const auto owner = lib.campaign_lock_owner(lib.campaigns().at(0).id);
    if (!owner) return;
    for (int k = 0; k < 300 && ::kill(pid_t(owner->pid), 0) == 0; ++k)
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  /// `mpirun -np K` of the same command; its exit code.
  int run_ranks(int ranks, const std::string& db, const std::string& log, const std::string& env = "") const {
    const std::string mpirun = "mpirun --allow-run-as-root --oversubscribe -np " + std::to_string(ranks);
    return std::system((command(db, "tiny.json", env, mpirun.c_str()) + " > \"" + (dir_ / log).string() + "\" 2>&1").c_str());
  }
};

TEST_F(MpiCampaign, TwoAndThreeRanksStoreTheOneProcessLibraryBitForBit) {
  ASSERT_NO_FATAL_FAILURE(run_whole());
  for (int ranks : {2, 3}) {
    const std::string db = "ranks_" + std::to_string(ranks) + ".db", log = "ranks.log";
    ASSERT_EQ(run_ranks(ranks, db, log), 0) << read(log);
    EXPECT_NE(read(log).find("calibrate on " + std::to_string(ranks) + " MPI ranks"), std::string::npos) << read(log);
    expect_same_as_whole(db, std::to_string(ranks) + " ranks");
  }
}

TEST_F(MpiCampaign, AKilledWorkerStopsTheRunAndTheRerunLosesAndRepeatsNothing) {
  ASSERT_NO_FATAL_FAILURE(run_whole());
  // Each worker dies at its third job: mid-way through the density stage.
  EXPECT_NE(run_ranks(3, "worker.db", "fault.log", "SOILUNIT_FAULT_AT=worker-job:3"), 0) << read("fault.log");
  EXPECT_NE(read("fault.log").find("killed at worker-job"), std::string::npos) << read("fault.log");
  EXPECT_EQ(integrity(dir_ / "worker.db"), "ok");
  {
    library::Library killed((dir_ / "worker.db").string());
    ASSERT_EQ(killed.campaigns().size(), 1u);
    EXPECT_LT(killed.evaluations(killed.campaigns()[0].id).size(), whole_.size()) << "the kill came before the end";
    EXPECT_TRUE(killed.soil_units().empty());
  }
  wait_for_lock_owner_to_go("worker.db");
  ASSERT_EQ(run_ranks(3, "worker.db", "rerun.log"), 0) << read("rerun.log");
  expect_same_as_whole("worker.db", "rerun after a worker's kill");
}

TEST_F(MpiCampaign, AKilledRankZeroLeavesTheLibraryWholeAndTheRerunResumes) {
  ASSERT_NO_FATAL_FAILURE(run_whole());
  EXPECT_NE(run_ranks(3, "rank0.db", "fault.log", "SOILUNIT_FAULT_AT=evaluation-stored:5"), 0) << read("fault.log");
  EXPECT_NE(read("fault.log").find("killed at evaluation-stored"), std::string::npos) << read("fault.log");
  EXPECT_EQ(integrity(dir_ / "rank0.db"), "ok");
  {
    library::Library killed((dir_ / "rank0.db").string());
    EXPECT_EQ(killed.evaluations(killed.campaigns()[0].id).size(), 5u) << "the fifth store was the last";
  }
  wait_for_lock_owner_to_go("rank0.db");
  ASSERT_EQ(run_ranks(3, "rank0.db", "rerun.log"), 0) << read("rerun.log");
  expect_same_as_whole("rank0.db", "rerun after rank 0's kill");
}

// Bad input on rank 0 (here: another live process runs the campaign) gives
// its message there, and every rank the same non-zero exit code.
TEST_F(MpiCampaign, ALockedCampaignStopsEveryRankWithRankZerosMessageAndCode) {
  ASSERT_EQ(std::system((command("busy.db") + " > \"" + (dir_ / "owner.log").string() + "\" 2>&1 &").c_str()), 0);
  bool locked = false;
  for (int k = 0; k < 300 && !locked; ++k) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    if (!std::filesystem::exists(dir_ / "busy.db")) continue;
    library::Library lib((dir_ / "busy.db").string());
    locked = !lib.campaigns().empty() && lib.campaign_lock_owner(lib.campaigns()[0].id).has_value();
  }
  ASSERT_TRUE(locked) << read("owner.log");
  const int status = run_ranks(3, "busy.db", "busy.log");
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 7) << status << "\n" << read("busy.log");
  EXPECT_NE(read("busy.log").find("soilunit: campaign busy:"), std::string::npos) << read("busy.log");
  wait_for_lock_owner_to_go("busy.db");  // the one-process run finishes on its own
}

}  // namespace
}  // namespace soilunit
