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
#include <fstream>
#include <iterator>
#include <string>
#include <thread>

#include "campaign_durability_fixture.hpp"
#include "core/version.hpp"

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
  /// A 3-rank run under `fault_env` stops non-zero saying `said`, leaves the
  /// library whole with fewer evaluations than the whole run and no unit,
  /// and its rerun ends in the one-process library.
  void expect_stopped_whole_and_resumed(const std::string& db, const std::string& fault_env, const std::string& said,
                                        const std::string& what) {
    EXPECT_NE(run_ranks(3, db, "fault.log", fault_env), 0) << read("fault.log");
    EXPECT_NE(read("fault.log").find(said), std::string::npos) << read("fault.log");
    EXPECT_EQ(integrity(dir_ / db), "ok");
    {
      library::Library stopped((dir_ / db).string());
      ASSERT_EQ(stopped.campaigns().size(), 1u);
      EXPECT_LT(stopped.evaluations(stopped.campaigns()[0].id).size(), whole_.size()) << what << " came before the end";
      EXPECT_TRUE(stopped.soil_units().empty());
    }
    wait_for_lock_owner_to_go(db);
    ASSERT_EQ(run_ranks(3, db, "rerun.log"), 0) << read("rerun.log");
    expect_same_as_whole(db, "rerun after " + what);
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
  expect_stopped_whole_and_resumed("worker.db", "SOILUNIT_FAULT_AT=worker-job:3", "killed at worker-job",
                                   "a worker's kill");
}

// A worker whose computation throws answers {"failed"}: rank 0 names the
// error and stops every rank with a non-zero code, as after a kill.
TEST_F(MpiCampaign, AWorkerWhoseJobFailsStopsTheRunNamingItAndTheRerunLosesAndRepeatsNothing) {
  ASSERT_NO_FATAL_FAILURE(run_whole());
  expect_stopped_whole_and_resumed("failed.db", "SOILUNIT_FAULT_AT=worker-job:3 SOILUNIT_FAULT_THROWS=1",
                                   "could not compute its evaluation: fault injection: an exception at worker-job",
                                   "a worker's failure");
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

/// A library's full-size checks without what depends on the machine (wall
/// times, the thread count).
nlohmann::json full_size_checks_without_timing(library::Library& lib, std::int64_t unit_id) {
  nlohmann::json out = nlohmann::json::array();
  for (const library::FullSizeCheckRecord& c : lib.full_size_checks(unit_id)) {
    nlohmann::json r = c.result;
    r.erase("threads");
    for (nlohmann::json& run : r["runs"]) run.erase("wall_s"), run.erase("packing_wall_s");
    out.push_back({{"particles", c.particles}, {"phi_peak_deg", c.phi_peak_deg}, {"result", r}});
  }
  return out;
}

// Several targets in one call run at once and share the ranks: the second
// one searching from two starts and its full-size check spread over the
// ranks too, the third warm-starting from the library, so it waits for the
// first two as a one-process run would. Each campaign ends as the
// one-process run of the same call leaves it: the same campaign and unit
// ids, the same evaluations in the same order, rows, curves and checks.
TEST_F(MpiCampaign, ThreeTargetsAtOnceOnThreeRanksStoreTheOneProcessLibrary) {
  nlohmann::json second = nlohmann::json::parse(read("tiny.json"));
  second["name"] = "tiny-b";
  second["goals"]["phi_peak_deg"]["value"] = 32;
  second["full_size_check"] = {{"particles", 300}, {"seeds", {7, 8}}};
  second["budget"]["starts"] = 2;  // two points a round
  std::ofstream(dir_ / "second.json") << second.dump();
  nlohmann::json third = nlohmann::json::parse(read("tiny.json"));
  third["name"] = "tiny-c";
  // Inside what the first two sample (phi_peak about 16-26 deg, D_rel 34-47%), so the library can suggest.
  third["goals"]["phi_peak_deg"] = {{"value", 22}, {"tolerance", 5}};  // wide: the surrogate of so few samples is unsure
  third["goals"]["D_rel_pct"] = {{"value", 40}, {"tolerance", 3}};
  third["start"] = "library";
  std::ofstream(dir_ / "third.json") << third.dump();
  auto calibrate_all = [&](const std::string& db, const std::string& exec, const std::string& log) {
    std::string cmd = "OMP_NUM_THREADS=1 " + exec + " \"" + SOILUNIT_BINARY + "\" calibrate";
    for (const char* t : {"tiny.json", "second.json", "third.json"}) cmd += " \"" + (dir_ / t).string() + "\"";
    cmd += " --db \"" + (dir_ / db).string() + "\" > \"" + (dir_ / log).string() + "\" 2>&1";
    return std::system(cmd.c_str());
  };
  ASSERT_EQ(calibrate_all("one.db", "", "one.log"), 0) << read("one.log");
  ASSERT_EQ(calibrate_all("three.db", "mpirun --allow-run-as-root --oversubscribe -np 3", "three.log"), 0)
      << read("three.log");
  const std::string log = read("three.log");
  EXPECT_NE(log.find("[2]   strength 1/4 start 2"), std::string::npos) << "the second target's second search\n" << log;
  // The first two ran at once: the second's density stage began before the first's verification.
  ASSERT_NE(log.find("[2]   density 1/"), std::string::npos) << log;
  EXPECT_LT(log.find("[2]   density 1/"), log.find("[1]   verify seed")) << log;
  library::Library one((dir_ / "one.db").string()), three((dir_ / "three.db").string());
  const std::vector<library::CampaignRecord> campaigns = one.campaigns();
  ASSERT_EQ(campaigns.size(), 3u);
  ASSERT_EQ(three.campaigns().size(), 3u);
  // The third learnt from the first two (not a cold start: the check below would then be empty).
  const std::vector<library::EvaluationRecord> third_one = one.evaluations(campaigns[2].id);
  ASSERT_FALSE(third_one.empty());
  EXPECT_EQ(third_one[0].stage, "warm-start");
  EXPECT_EQ(third_one[0].status, "ok") << third_one[0].results.dump();
  for (std::size_t c = 0; c < 3; ++c) {
    const std::int64_t id = campaigns[c].id;
    EXPECT_EQ(three.campaigns()[c].name, campaigns[c].name);
    EXPECT_EQ(three.campaigns()[c].status, "done");
    const std::vector<library::EvaluationRecord> want = one.evaluations(id), got = three.evaluations(id);
    ASSERT_EQ(got.size(), want.size()) << campaigns[c].name;
    for (std::size_t k = 0; k < got.size(); ++k) {
      EXPECT_EQ(got[k].stage, want[k].stage) << campaigns[c].name << ", evaluation " << k;
      EXPECT_EQ(got[k].params_key, want[k].params_key) << campaigns[c].name << ", evaluation " << k;
      EXPECT_EQ(got[k].results, want[k].results) << campaigns[c].name << ", evaluation " << k;
      EXPECT_EQ(got[k].objective, want[k].objective) << campaigns[c].name << ", evaluation " << k;
    }
    const auto unit_one = one.soil_unit_of_campaign(id), unit_three = three.soil_unit_of_campaign(id);
    ASSERT_TRUE(unit_one && unit_three) << campaigns[c].name;
    EXPECT_EQ(unit_three->id, unit_one->id) << campaigns[c].name << ": the units' ids in the targets' order";
    EXPECT_EQ(unit_three->row, unit_one->row) << campaigns[c].name;
    const std::vector<library::CurveRecord> curves_one = one.curves(unit_one->id), curves_three = three.curves(unit_three->id);
    ASSERT_EQ(curves_three.size(), curves_one.size());
    for (std::size_t k = 0; k < curves_one.size(); ++k) EXPECT_EQ(curves_three[k].series, curves_one[k].series);
    EXPECT_EQ(full_size_checks_without_timing(three, unit_three->id), full_size_checks_without_timing(one, unit_one->id))
        << campaigns[c].name;
  }
  // The second target asked for its check with two seeds: both ran.
  const auto unit = three.soil_unit_of_campaign(campaigns[1].id);
  ASSERT_EQ(three.full_size_checks(unit->id).size(), 1u);
  EXPECT_EQ(three.full_size_checks(unit->id)[0].result["runs"].size(), 2u);
  EXPECT_EQ(integrity(dir_ / "three.db"), "ok");
}

// Ranks that run different builds are refused at start: a copy of this
// binary with its git commit overwritten (the same length, so nothing else
// moves) as rank 1 beside the binary itself as rank 0 (mpirun's MPMD form).
// Rank 0 names both builds, every rank exits with its code, and nothing is
// written.
TEST_F(MpiCampaign, RanksOfDifferentBuildsAreRefusedBeforeAnythingIsWritten) {
  const std::string commit = soilunit::git_commit();
  if (commit.size() < 7 || commit == "unknown") GTEST_SKIP() << "a build without its git commit: nothing to overwrite";
  std::ifstream in(SOILUNIT_BINARY, std::ios::binary);
  std::string image((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string other(commit.size(), 'f');
  std::size_t replaced = 0;
  for (std::size_t at = image.find(commit + '\0'); at != std::string::npos; at = image.find(commit + '\0', at + 1))
    image.replace(at, commit.size(), other), ++replaced;
  ASSERT_GT(replaced, 0u) << "the commit text is in the binary";
  const std::filesystem::path copy = dir_ / "soilunit_other_build";
  std::ofstream(copy, std::ios::binary) << image;
  std::filesystem::permissions(copy, std::filesystem::perms::owner_all);
  const std::string args = " calibrate \"" + (dir_ / "tiny.json").string() + "\" --db \"" + (dir_ / "mixed.db").string() + "\"";
  const std::string cmd = "OMP_NUM_THREADS=1 mpirun --allow-run-as-root --oversubscribe -np 1 \"" +
                          std::string(SOILUNIT_BINARY) + "\"" + args + " : -np 1 \"" + copy.string() + "\"" + args +
                          " > \"" + (dir_ / "mixed.log").string() + "\" 2>&1";
  const int status = std::system(cmd.c_str());
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 1) << status << "\n" << read("mixed.log");
  const std::string log = read("mixed.log");
  EXPECT_NE(log.find("every rank must run the same soilunit: rank 0 runs soilunit " + std::string(soilunit::version()) +
                     " (" + commit + "), rank 1 runs soilunit " + soilunit::version() + " (" + other + ")"),
            std::string::npos) << log;
  EXPECT_FALSE(std::filesystem::exists(dir_ / "mixed.db")) << "nothing written";
}

// A launcher that says it started several ranks (PMI_SIZE, as MPICH's and
// Slurm's PMI set it) while this build's MPI sees one process: another MPI
// than the launcher's, so every copy would run the whole campaign as rank 0.
// Refused before anything is opened.
TEST_F(MpiCampaign, ALauncherWhoseRanksThisMpiCannotSeeIsRefused) {
  const int status = std::system((command("alone.db", "tiny.json", "PMI_SIZE=3") + " > \"" +
                                  (dir_ / "alone.log").string() + "\" 2>&1").c_str());
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 1) << status << "\n" << read("alone.log");
  EXPECT_NE(read("alone.log").find("started as one of 3 ranks, but this soilunit's MPI library sees one"),
            std::string::npos) << read("alone.log");
  EXPECT_FALSE(std::filesystem::exists(dir_ / "alone.db")) << "nothing written";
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
