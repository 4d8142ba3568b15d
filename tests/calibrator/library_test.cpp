// The SQLite library: schema and migrations, evaluations as a cache,
// all-or-nothing writes, filters, and export round trips.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <mutex>
#include <filesystem>
#include <sstream>
#include <thread>
#include <vector>

#include <sqlite3.h>

#include "export/library_export.hpp"
#include "library.hpp"

namespace soilunit {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

class LibraryTest : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = (fs::temp_directory_path() /
             ("soilunit_lib_" + std::to_string(::getpid()) + "_" +
              ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".db"))
                .string();
    clean();
  }
  void TearDown() override { clean(); }
  void clean() {
    for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(path_ + suffix);
  }
  std::string path_;
};

json sample_row(const std::string& state, double phi, double d_rel) {
  return {{"density_state", state}, {"psd", "mono"}, {"radius_1_m", 0.0025}, {"radius_2_m", nullptr},
          {"n_spheres", 400},        {"void_ratio", 0.7}, {"relative_density_pct", d_rel},
          {"sliding_friction", {0.5}}, {"rolling_friction", {0.1}}, {"shear_jamming", {0.0}},
          {"young_1_Pa", 1.724e8},   {"poisson_1", 0.17}, {"ndamp", 0.7}, {"tdamp", 0.4}, {"normk", 1.0},
          {"sheark", 0.9},           {"q_peak_Pa", {{"70000", 1.2e5}, {"140000", 2.5e5}}},
          {"q_ultimate_Pa", {{"70000", 7.6e4}, {"140000", 1.56e5}}}, {"phi_peak_deg", phi}, {"phi_cv_deg", 21.0}};
}

TEST_F(LibraryTest, NewFileIsMigratedToTheCurrentSchemaInWalMode) {
  library::Library lib(path_);
  EXPECT_EQ(lib.schema_version(), library::current_schema_version());
  EXPECT_GE(library::current_schema_version(), 1);
  EXPECT_TRUE(fs::exists(path_ + "-wal")) << "WAL journal expected";
  // Reopening runs no migration twice.
  library::Library again(path_);
  EXPECT_EQ(again.schema_version(), library::current_schema_version());
}

TEST_F(LibraryTest, AVersionOneFileGainsTheCrosscheckTableAndKeepsItsRows) {
  std::int64_t id = 0;
  {
    library::Library lib(path_);
    library::SoilUnitRecord u;
    u.source = "soilunit";
    u.row = sample_row("loose", 22.0, 7.0);
    id = lib.store_soil_unit(u, {});
  }
  // Back to schema 1 as a file written before cross-checks (and campaign locks) existed.
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path_.c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, "DROP TABLE crosschecks; DROP TABLE campaign_locks; DROP TABLE full_size_checks; "
                             "PRAGMA user_version = 1;",
                         nullptr, nullptr, nullptr),
            SQLITE_OK);
  sqlite3_close(db);
  library::Library lib(path_);
  EXPECT_EQ(lib.schema_version(), library::current_schema_version());
  EXPECT_EQ(lib.schema_version(), 4);
  EXPECT_TRUE(lib.full_size_checks(id).empty()) << "migration 4 made the table";
  library::FullSizeCheckRecord f;
  f.soil_unit_id = id, f.particles = 14000, f.phi_peak_deg = 22.4, f.delta_phi_peak_deg = 0.4, f.wall_s = 300;
  f.result = {{"seeds", {3}}};
  lib.store_full_size_check(f);
  ASSERT_EQ(lib.full_size_checks(id).size(), 1u);
  EXPECT_EQ(lib.full_size_checks(id)[0].particles, 14000);
  EXPECT_EQ(lib.full_size_checks(id)[0].result, f.result);
  ASSERT_TRUE(lib.soil_unit(id).has_value());
  EXPECT_TRUE(lib.crosschecks(id).empty());
  library::CrosscheckRecord c;
  c.soil_unit_id = id, c.engine = "lammps", c.engine_version = "LAMMPS 29 Sep 2021 - Update 2", c.deck_hash = "00ff";
  c.delta_phi_peak_deg = 0.3, c.delta_phi_cv_deg = -0.1, c.delta_e0 = 0.002, c.wall_s = 12;
  c.result = {{"seeds", {3, 4, 5}}};
  lib.store_crosscheck(c);
  const std::vector<library::CrosscheckRecord> back = lib.crosschecks(id);
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(library::crosscheck_summary(back[0]),
            "LAMMPS 29 Sep 2021 - Update 2: dphi_peak +0.30 deg, dphi_cv -0.10 deg, de0 +0.0020 (3 seeds, deck 00ff)");
  library::SoilUnitFilter verified;
  verified.verified_engine = "lammps";
  EXPECT_EQ(lib.soil_units(verified).size(), 1u);
  verified.verified_engine = "liggghts";
  EXPECT_TRUE(lib.soil_units(verified).empty());
}

TEST_F(LibraryTest, ConcurrentOpenersOfANewFileMigrateItOnce) {
  // A campaign creating a library while another process (a query, a second
  // campaign, the resume test's probe) opens it: every opener must end up on
  // the current schema, none may fail with "table ... already exists".
  // Eight connections race on a fresh file, twenty times over.
  for (int round = 0; round < 20; ++round) {
    clean();
    std::atomic<int> ready{0}, failures{0};
    std::mutex first_error_mutex;
    std::string first_error;
    std::vector<std::thread> openers;
    for (int k = 0; k < 8; ++k)
      openers.emplace_back([&] {
        ++ready;
        while (ready < 8) std::this_thread::yield();
        try {
          library::Library lib(path_);
          if (lib.schema_version() != library::current_schema_version()) ++failures;
        } catch (const library::LibraryError& e) {
          ++failures;
          const std::lock_guard<std::mutex> lock(first_error_mutex);
          if (first_error.empty()) first_error = e.what();
        }
      });
    for (std::thread& t : openers) t.join();
    ASSERT_EQ(failures.load(), 0) << "round " << round << ": " << first_error;
  }
}

TEST_F(LibraryTest, EvaluationsAreACacheKeyedByCampaignStageAndPoint) {
  library::Library lib(path_);
  const library::CampaignRecord c = lib.open_campaign("t", "hash-1", {{"a", 1}});
  EXPECT_EQ(lib.open_campaign("t", "hash-1", {{"a", 1}}).id, c.id) << "the same target resumes its campaign";
  EXPECT_NE(lib.open_campaign("t", "hash-2", {{"a", 2}}).id, c.id);
  library::EvaluationRecord e;
  e.campaign_id = c.id, e.stage = "density", e.params = {{"x", 0.25}}, e.params_key = library::canonical(e.params);
  e.results = {{"D_rel_pct", 41.5}}, e.objective = 0.3, e.particles = 400, e.steps = 1000, e.wall_s = 1.5;
  lib.store_evaluation(e);
  const auto hit = lib.find_evaluation(c.id, "density", library::canonical(json{{"x", 0.25}}));
  ASSERT_TRUE(hit.has_value());
  EXPECT_EQ(hit->results, e.results);
  EXPECT_FALSE(lib.find_evaluation(c.id, "strength", e.params_key).has_value());
  // Storing the same point twice is refused: an evaluation is never repeated.
  EXPECT_THROW(lib.store_evaluation(e), library::LibraryError);
  EXPECT_EQ(lib.evaluations(c.id).size(), 1u);
}

TEST_F(LibraryTest, FiltersSelectByStateFrictionAngleAndDensity) {
  library::Library lib(path_);
  for (auto [state, phi, d] : {std::tuple{"loose", 21.0, 7.0}, {"medium-dense", 35.0, 56.0}, {"dense", 38.0, 56.0}})
    lib.store_soil_unit({0, std::nullopt, "soilunit", sample_row(state, phi, d), ""}, {});
  library::SoilUnitFilter f;
  f.phi_min_deg = 34;
  EXPECT_EQ(lib.soil_units(f).size(), 2u);
  f.density_state = "dense";
  ASSERT_EQ(lib.soil_units(f).size(), 1u);
  EXPECT_EQ(lib.soil_units(f)[0].row["phi_peak_deg"], 38.0);
  library::SoilUnitFilter g;
  g.d_rel_max_pct = 10;
  EXPECT_EQ(lib.soil_units(g).size(), 1u);
}

TEST_F(LibraryTest, SoilUnitWithCurvesIsStoredWholeOrNotAtAll) {
  library::Library lib(path_);
  // A curve whose series cannot be serialised (NaN is not JSON) is not a
  // risk here, so provoke a failure inside the transaction instead: a
  // foreign key to a campaign that does not exist.
  library::SoilUnitRecord bad{0, 424242, "soilunit", sample_row("loose", 21, 7), ""};
  EXPECT_THROW(lib.store_soil_unit(bad, {{70e3, {{"q_Pa", {1, 2}}}}}), library::LibraryError);
  EXPECT_TRUE(lib.soil_units().empty()) << "no half-written soil unit";
  const std::int64_t id =
      lib.store_soil_unit({0, std::nullopt, "soilunit", sample_row("loose", 21, 7), ""}, {{70e3, {{"q_Pa", {1, 2}}}}});
  EXPECT_EQ(lib.curves(id).size(), 1u);
}

TEST_F(LibraryTest, JsonAndCsvExportsRoundTrip) {
  library::Library lib(path_);
  lib.store_soil_unit({0, std::nullopt, "soilunit", sample_row("loose", 21.25, 7.5), ""}, {});
  lib.store_soil_unit({0, std::nullopt, "report", sample_row("dense", 38.0, 56.0), ""}, {});
  const std::vector<library::SoilUnitRecord> units = lib.soil_units();

  const json back = json::parse(export_units(units, "json"));
  ASSERT_EQ(back.size(), 2u);
  for (std::size_t k = 0; k < units.size(); ++k) {
    json row = back[k];
    EXPECT_EQ(row["id"], units[k].id);
    EXPECT_EQ(row["source"], units[k].source);
    for (const char* drop : {"id", "source", "created_at"}) row.erase(drop);
    EXPECT_EQ(row, units[k].row);
  }

  std::istringstream csv(export_units(units, "csv"));
  std::string line;
  std::getline(csv, line);
  std::vector<std::string> header;
  for (std::stringstream h(line); std::getline(h, line, ',');) header.push_back(line);
  EXPECT_EQ(header, csv_columns());
  for (const library::SoilUnitRecord& u : units) {
    std::getline(csv, line);
    std::vector<std::string> cells;
    std::stringstream c(line);
    for (std::string cell; std::getline(c, cell, ',');) cells.push_back(cell);
    if (line.back() == ',') cells.push_back("");
    ASSERT_EQ(cells.size(), header.size()) << line;
    auto column = [&](const std::string& name) {
      return cells[std::size_t(std::find(header.begin(), header.end(), name) - header.begin())];
    };
    EXPECT_EQ(std::stod(column("phi_peak_deg")), u.row["phi_peak_deg"].get<double>());
    EXPECT_EQ(std::stod(column("relative_density_pct")), u.row["relative_density_pct"].get<double>());
    EXPECT_EQ(std::stod(column("q_peak_Pa_140000")), u.row["q_peak_Pa"]["140000"].get<double>());
    EXPECT_EQ(column("density_state"), u.row["density_state"].get<std::string>());
    EXPECT_EQ(column("radius_2_m"), "") << "null stays empty";
    EXPECT_EQ(column("contact_law"), "lsdyna");  // the report's law
  }
}

TEST_F(LibraryTest, DemCodeExportsCarryTheReportsParameterNames) {
  library::Library lib(path_);
  lib.store_soil_unit({0, std::nullopt, "soilunit", sample_row("loose", 21, 7), ""}, {});
  const auto units = lib.soil_units();
  const std::string dyna = export_units(units, "lsdyna");
  EXPECT_NE(dyna.find("*CONTROL_DISCRETE_ELEMENT"), std::string::npos);
  EXPECT_NE(dyna.find("NDAMP     TDAMP      FRIC     FRICR     NORMK    SHEARK"), std::string::npos);
  EXPECT_NE(dyna.find("*MAT_ELASTIC"), std::string::npos);
  const std::string lammps = export_units(units, "lammps");
  EXPECT_NE(lammps.find("pair_style granular"), std::string::npos);
  // k_N of two like spheres = K R / 2 (Eqn 2.4.1.1): the report's 1.09e5 N/m for R = 2.5 mm.
  EXPECT_NE(lammps.find("hooke 108"), std::string::npos) << lammps;
  EXPECT_NE(export_units(units, "liggghts").find("pair_style gran model hooke"), std::string::npos);
  EXPECT_NE(export_units(units, "markdown").find("| coefficient of sliding friction |"), std::string::npos);
}

}  // namespace
}  // namespace soilunit
