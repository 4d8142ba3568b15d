// Nothing stored is lost or doubled (label unit, issue 23):
//   - the process is killed at every fault point of a campaign in turn
//     (library_db/fault_points.hpp) and run again; the library then equals
//     an uninterrupted run's: the same evaluations in the same order with
//     the same numbers, one soil unit, status "done", no lock left,
//     integrity_check ok;
//   - a campaign is run by one process at a time: a second `calibrate` of a
//     campaign a live process holds stops with exit 7 and names the owner;
//     a lock whose owner is provably gone is taken over.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "campaign.hpp"
#include "campaign_durability_fixture.hpp"
#include "fault_points.hpp"
#include "library.hpp"
#include "process_identity.hpp"
#include "sqlite_handle.hpp"
#include "target.hpp"

namespace soilunit {
namespace {

using nlohmann::json;

TEST_F(CampaignDurability, AKillAtEveryFaultPointThenARerunGivesTheUninterruptedLibrary) {
  run_whole();
  ASSERT_GE(whole_.size(), 6u);
  for (int k = 0; k < library::kFaultPointCount; ++k) {
    const std::string point = library::kFaultPoints[k];
    // After the unit's transaction, a third run must find the unit and add
    // nothing (the defect: a kill between the unit and its status stored it twice).
    kill_and_rerun(point, "fault" + std::to_string(k) + ".db", point.rfind("unit-", 0) == 0);
  }
}

TEST_F(CampaignDurability, ASecondRunnerOfALiveCampaignStopsAndNamesTheOwner) {
  const calibrator::Target target = calibrator::load_target(dir_ / "tiny.json");
  const library::ProcessIdentity me = library::this_process();  // alive: this test
  std::int64_t id = 0;
  {
    library::Library lib((dir_ / "busy.db").string());
    id = calibrator::open_campaign_of(target, lib).id;
    ASSERT_TRUE(lib.take_campaign_lock(id, me));
  }
  EXPECT_EQ(run("busy.db", "busy.log"), 7) << "kExitCampaignBusy (commands.hpp)\n" << read("busy.log");
  EXPECT_NE(read("busy.log").find("is being run by process " + std::to_string(me.pid) + " on " + me.host),
            std::string::npos)
      << read("busy.log");
  // --break-lock is for a lock held on another host, not a live one here.
  const int status = std::system((command("busy.db") + " --break-lock > \"" + (dir_ / "break.log").string() +
                                  "\" 2>&1").c_str());
  EXPECT_EQ(WEXITSTATUS(status), 7) << read("break.log");
  EXPECT_NE(read("break.log").find("which is still running"), std::string::npos) << read("break.log");
  {
    library::Library lib((dir_ / "busy.db").string());
    EXPECT_TRUE(lib.evaluations(id).empty()) << "the second runner computed nothing";
    EXPECT_EQ(lib.campaign_lock_owner(id)->pid, me.pid) << "and left the owner's lock alone";
    // Reads go on while the campaign is held.
    EXPECT_TRUE(lib.soil_units().empty());
    lib.release_campaign_lock(id, me);
  }
  run_whole();
  ASSERT_EQ(run("busy.db", "free.log"), 0) << read("free.log");
  expect_same_as_whole("busy.db", "after the owner let go");
}

TEST_F(CampaignDurability, ALockWhoseOwnerIsGoneIsTakenOverAndOneOnAnotherHostNeedsBreakLock) {
  run_whole();
  const calibrator::Target target = calibrator::load_target(dir_ / "tiny.json");
  // A process that has exited: its pid names no process now.
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  ASSERT_GT(child, 0);
  ::waitpid(child, nullptr, 0);
  library::ProcessIdentity gone = library::this_process();
  gone.pid = child;
  // A live pid (this test's) started at another time: a reused pid.
  library::ProcessIdentity reused = library::this_process();
  reused.start = "another-boot/1";
  // A process on another host: never provably gone.
  library::ProcessIdentity remote{1, "another-host.example", ""};
  EXPECT_TRUE(library::provably_gone(gone));
  EXPECT_EQ(library::provably_gone(reused), !library::this_process().start.empty());
  EXPECT_FALSE(library::provably_gone(remote));
  EXPECT_FALSE(library::provably_gone(library::this_process()));

  for (const auto& [name, owner] : {std::pair{"gone", gone}, std::pair{"remote", remote}}) {
    const std::string db = std::string(name) + ".db";
    {
      library::Library lib((dir_ / db).string());
      ASSERT_TRUE(lib.take_campaign_lock(calibrator::open_campaign_of(target, lib).id, owner));
    }
    if (std::string(name) == "remote") {
      EXPECT_EQ(run(db, "remote.log"), 7) << read("remote.log");
      EXPECT_NE(read("remote.log").find("another-host.example"), std::string::npos) << read("remote.log");
      EXPECT_NE(read("remote.log").find("--break-lock"), std::string::npos) << read("remote.log");
      const int status = std::system((command(db) + " --break-lock > \"" + (dir_ / "broken.log").string() +
                                      "\" 2>&1").c_str());
      ASSERT_EQ(WEXITSTATUS(status), 0) << read("broken.log");
      EXPECT_NE(read("broken.log").find("took over the lock of process 1 on another-host.example"), std::string::npos)
          << read("broken.log");
    } else {
      ASSERT_EQ(run(db, "gone.log"), 0) << read("gone.log");
      EXPECT_NE(read("gone.log").find("took over the lock of process " + std::to_string(child)), std::string::npos)
          << read("gone.log");
    }
    expect_same_as_whole(db, name);
  }
}

TEST(CampaignUnit, ACampaignStoresOneUnitAndItsStatusInOneTransaction) {
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() / ("soilunit_unit_once_" + std::to_string(::getpid()) + ".db");
  std::filesystem::remove(path);
  {
    library::Library lib(path.string());
    const std::int64_t id = lib.open_campaign("c", "hash", json::object()).id;
    library::SoilUnitRecord u;
    u.campaign_id = id, u.source = "soilunit", u.row = {{"density_state", "loose"}, {"phi_peak_deg", 30.0}};
    const std::int64_t first = lib.store_campaign_soil_unit(u, {{60000, {{"q_Pa", {1, 2}}}}});
    EXPECT_EQ(lib.campaigns()[0].status, "done");
    // A second store (a rerun after a kill in an older soilunit) adds nothing.
    u.row["phi_peak_deg"] = 31.0;
    EXPECT_EQ(lib.store_campaign_soil_unit(u, {{60000, {{"q_Pa", {3}}}}}), first);
    ASSERT_EQ(lib.soil_units().size(), 1u);
    EXPECT_EQ(lib.soil_units()[0].row["phi_peak_deg"], 30.0);
    EXPECT_EQ(lib.curves(first).size(), 1u);
  }
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace soilunit
