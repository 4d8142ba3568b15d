// The durability tests' fixture: the uninterrupted tiny campaign as the
// reference, a library compared with it whole, and a run killed at a fault
// point (library_db/fault_points.hpp) then run again.
#pragma once

#include <gtest/gtest.h>
#include <signal.h>

#include <filesystem>
#include <string>
#include <vector>

#include "campaign_cli_fixture.hpp"
#include "library.hpp"
#include "sqlite_handle.hpp"

namespace soilunit {

inline std::string integrity(const std::filesystem::path& db) {
  library::Connection c(db.string());
  library::Statement s = c.prepare("PRAGMA integrity_check");
  return s.step() ? s.text(0) : "no answer";
}

class CampaignDurability : public CampaignCli {
 protected:
  /// The library the uninterrupted campaign leaves (once per test).
  void run_whole() {
    ASSERT_EQ(run("whole.db", "whole.log"), 0) << read("whole.log");
    library::Library lib((dir_ / "whole.db").string());
    ASSERT_EQ(lib.campaigns().size(), 1u);
    whole_ = lib.evaluations(lib.campaigns()[0].id);
    ASSERT_EQ(lib.soil_units().size(), 1u);
    whole_row_ = lib.soil_units()[0].row;
    whole_curves_ = lib.curves(lib.soil_units()[0].id);
    ASSERT_FALSE(whole_curves_.empty());
  }

  /// The library at `db` is the uninterrupted run's, whole and unlocked.
  void expect_same_as_whole(const std::string& db, const std::string& what) {
    library::Library lib((dir_ / db).string());
    ASSERT_EQ(lib.campaigns().size(), 1u) << what;
    const library::CampaignRecord c = lib.campaigns()[0];
    EXPECT_EQ(c.status, "done") << what;
    const std::vector<library::EvaluationRecord> got = lib.evaluations(c.id);
    ASSERT_EQ(got.size(), whole_.size()) << what << ": an evaluation lost or repeated";
    for (std::size_t k = 0; k < got.size(); ++k) {
      EXPECT_EQ(got[k].stage, whole_[k].stage) << what << ", evaluation " << k;
      EXPECT_EQ(got[k].params_key, whole_[k].params_key) << what << ", evaluation " << k;
      EXPECT_EQ(got[k].results, whole_[k].results) << what << ", evaluation " << k;
      EXPECT_EQ(got[k].objective, whole_[k].objective) << what << ", evaluation " << k;
    }
    const std::vector<library::SoilUnitRecord> units = lib.soil_units();
    ASSERT_EQ(units.size(), 1u) << what << ": one soil unit";
    EXPECT_EQ(units[0].row, whole_row_) << what;
    const std::vector<library::CurveRecord> curves = lib.curves(units[0].id);
    ASSERT_EQ(curves.size(), whole_curves_.size()) << what << ": the unit's curves, once";
    for (std::size_t k = 0; k < curves.size(); ++k) {
      EXPECT_EQ(curves[k].confining_Pa, whole_curves_[k].confining_Pa) << what;
      EXPECT_EQ(curves[k].series, whole_curves_[k].series) << what;
    }
    EXPECT_FALSE(lib.campaign_lock_owner(c.id).has_value()) << what << ": the lock is released";
    EXPECT_EQ(integrity(dir_ / db), "ok") << what;
  }

  /// Kills a run at `fault` ("NAME" or "NAME:K"), runs it again, and
  /// checks the library against the uninterrupted one; with `third_run`,
  /// once more, which must find the unit and add nothing.
  void kill_and_rerun(const std::string& fault, const std::string& db, bool third_run) {
    int signal = 0;
    const int code = run(db, "fault.log", "tiny.json", "SOILUNIT_FAULT_AT=" + fault, &signal);
    ASSERT_EQ(signal, SIGKILL) << fault << " (exit " << code << "): the fault must kill the run\n" << read("fault.log");
    EXPECT_NE(read("fault.log").find("killed at " + fault.substr(0, fault.find(':'))), std::string::npos);
    EXPECT_EQ(integrity(dir_ / db), "ok") << fault << ": the killed library";
    {
      // What the kill left is consistent by itself (the rerun would mend a
      // unit stored under "running", so check before it): a unit exactly when
      // the campaign is "done", never two.
      library::Library killed((dir_ / db).string());
      const std::size_t units = killed.soil_units().size();
      EXPECT_LE(units, 1u) << fault;
      if (!killed.campaigns().empty()) {
        EXPECT_EQ(units == 1, killed.campaigns()[0].status == "done") << fault << ": a unit without its status";
      }
    }
    ASSERT_EQ(run(db, "rerun.log"), 0) << fault << "\n" << read("rerun.log");
    expect_same_as_whole(db, "killed at " + fault);
    if (!third_run) return;
    ASSERT_EQ(run(db, "third.log"), 0) << read("third.log");
    EXPECT_NE(read("third.log").find("already finished"), std::string::npos) << read("third.log");
    expect_same_as_whole(db, "run again after " + fault);
  }

  std::vector<library::EvaluationRecord> whole_;
  nlohmann::json whole_row_;
  std::vector<library::CurveRecord> whole_curves_;
};

}  // namespace soilunit
