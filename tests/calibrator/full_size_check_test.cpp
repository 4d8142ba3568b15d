// The full-size check: the report's REV particle count in closed form and
// against the report's own specimens, and a row's check stored with it and
// shown by show and the Markdown export.
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <tuple>

#include "campaign.hpp"
#include "core/types.hpp"
#include "full_size_check.hpp"
#include "library.hpp"
#include "soilunit_cli.hpp"
#include "target.hpp"

namespace soilunit {
namespace {

namespace fs = std::filesystem;
using test::soilunit_cli;
using nlohmann::json;

lab::SpecimenSpec specimen(std::vector<std::pair<double, double>> radius_and_fraction) {
  lab::SpecimenSpec s;
  for (const auto& [r, f] : radius_and_fraction) {
    lab::GrainClass g;
    g.radius_m = r, g.volume_fraction = f;
    s.grains.push_back(g);
  }
  return s;
}

TEST(FullSizeCheck, TheReportsRevHoldsItsCylindersSolids) {
  // Mono R 2.5 mm at e 0.88: (pi 0.05^2 0.2 / 1.88) / (4/3 pi 0.0025^3).
  const double mono = (kPi * 0.05 * 0.05 * 0.2 / 1.88) / (4.0 / 3.0 * kPi * std::pow(0.0025, 3));
  EXPECT_EQ(calibrator::report_rev_particles(specimen({{0.0025, 1.0}}), 0.88), std::uint64_t(std::llround(mono)));
  // The report's own specimens (Table 3.4.4.1): 13,350 mono spheres at e 0.88 and 26,110 binary
  // (R 2.5/1.5 mm, 80/20 by volume) at e 0.60. Counting the solids of the cylinder gives 4.4% fewer
  // mono spheres and 0.9% fewer binary ones (the report's specimens were packed a little denser
  // than their row's e, or slightly larger); 5% bounds both.
  EXPECT_NEAR(double(calibrator::report_rev_particles(specimen({{0.0025, 1.0}}), 0.88)), 13350, 0.05 * 13350);
  EXPECT_NEAR(double(calibrator::report_rev_particles(specimen({{0.0025, 0.8}, {0.0015, 0.2}}), 0.60)), 26110,
              0.05 * 26110);
}


/// Counts the rows a query returns.
int count_rows(sqlite3* db, const std::string& sql) {
  int n = 0;
  sqlite3_exec(
      db, sql.c_str(), [](void* count, int, char**, char**) { return ++*static_cast<int*>(count), 0; }, &n, nullptr);
  return n;
}

/// The first column of the first row a query returns, as a number.
double query_number(sqlite3* db, const std::string& sql) {
  double value = std::nan("");
  sqlite3_exec(
      db, sql.c_str(),
      [](void* out, int, char** text, char**) { return *static_cast<double*>(out) = std::atof(text[0]), 0; }, &value,
      nullptr);
  return value;
}

/// The numbers in the cells of a Markdown table line ("| a | 1.5 | ..."), by column.
std::vector<double> cell_numbers(const std::string& line) {
  std::vector<double> cells;
  std::stringstream in(line);
  std::string cell;
  std::getline(in, cell, '|');  // before the first bar
  while (std::getline(in, cell, '|')) cells.push_back(std::atof(cell.c_str()));
  return cells;
}

/// scripts/campaign_cost.py on the library in `dir`: one line for its one
/// finished campaign, with the library's evaluation counts per stage, its
/// evaluations' time split into packing, consolidation and shearing, and its
/// latest full-size check.
void expect_cost_table_matches_library(const fs::path& dir) {
  const std::string cmd = "python3 \"" + std::string(SOILUNIT_SOURCE_DIR) + "/scripts/campaign_cost.py\" \"" +
                          (dir / "lib.db").string() + "\" --seconds > \"" + (dir / "cost.md").string() + "\" 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  std::stringstream text;
  text << std::ifstream(dir / "cost.md").rdbuf();
  std::vector<std::string> lines;
  for (std::string line; std::getline(text, line);)
    if (line.rfind("| small |", 0) == 0) lines.push_back(line);
  ASSERT_EQ(lines.size(), 1u) << text.str();
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open_v2((dir / "lib.db").string().c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  const auto stage = [&](const char* name) {
    return count_rows(db, std::string("SELECT 1 FROM evaluations WHERE stage = '") + name + "'");
  };
  std::ostringstream expected;
  expected << "| 150 | " << stage("density") << " / " << stage("strength") << " / " << stage("verify") << " |";
  const std::string counts = expected.str();
  EXPECT_GT(stage("strength"), 0);
  EXPECT_NE(lines[0].find(counts), std::string::npos) << lines[0] << " against " << counts;
  // Columns 3-7: wall, packing, consolidation, shearing, overhead [s]. The
  // three parts split the evaluations' own wall times (each printed to
  // 0.05 s); the campaign's wall, from other clocks, holds them.
  const std::vector<double> cells = cell_numbers(lines[0]);
  ASSERT_GE(cells.size(), 8u) << lines[0];
  const double evaluations_s = query_number(db, "SELECT sum(wall_s) FROM evaluations WHERE stage != 'warm-start'");
  EXPECT_NEAR(cells[4] + cells[5] + cells[6], evaluations_s, 0.15) << lines[0];
  EXPECT_GT(cells[5], 0.0) << "no consolidation time: " << lines[0];
  EXPECT_GT(cells[6], 0.0) << "no shearing time: " << lines[0];
  EXPECT_GE(cells[3] + 1.0, evaluations_s) << lines[0];
  sqlite3_close(db);
  library::Library lib((dir / "lib.db").string());
  const library::FullSizeCheckRecord latest = lib.full_size_checks(1).back();
  char full[64];
  std::snprintf(full, sizeof full, "(%+.2f deg, %d spheres)", latest.delta_phi_peak_deg, int(latest.particles));
  EXPECT_NE(lines[0].find(full), std::string::npos) << lines[0] << " against " << full;
  EXPECT_NE(lines[0].find("(30 ± 10)"), std::string::npos) << lines[0];
}

TEST(FullSizeCheck, IsStoredWithTheRowAndShown) {
  const fs::path dir = fs::temp_directory_path() / ("soilunit_fullsize_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const json t = json::parse(R"({
    "name": "small", "psd": "mono",
    "lab": {
      "specimen": {"particles": 150, "grains": [{"name": "a", "radius_m": 0.0025}]},
      "packing": {"pressure_Pa": 20000, "pair_defaults": {"mu_sliding": 0.3}},
      "triaxial": {"confining_Pa": [60000], "max_axial_strain": 0.02, "record_every_strain": 0.002,
                   "pair_defaults": {"mu_sliding": 0.5}}
    },
    "free": [{"name": "test.mu_sliding", "bounds": [0.1, 1.0]}],
    "goals": {"phi_peak_deg": {"value": 30, "tolerance": 10}},
    "budget": {"strength_evaluations": 1},
    "seeds": {"calibration": [1], "verification": [2]},
    "full_size_check": {"particles": 300}
  })");
  std::ofstream(dir / "small.json") << t.dump();
  const std::string db = " --db \"" + (dir / "lib.db").string() + "\"";
  auto [code, out] = soilunit_cli("calibrate \"" + (dir / "small.json").string() + "\"" + db, dir / "log");
  ASSERT_EQ(code, 0) << out;
  EXPECT_NE(out.find("full-size check of soil unit 1"), std::string::npos) << out;
  {
    library::Library lib((dir / "lib.db").string());
    const std::vector<library::FullSizeCheckRecord> checks = lib.full_size_checks(1);
    ASSERT_EQ(checks.size(), 1u);
    const library::FullSizeCheckRecord& c = checks[0];
    EXPECT_EQ(c.particles, 300);
    const json row = lib.soil_unit(1)->row;
    // The difference is the full-size value less the row's, each as stored.
    EXPECT_DOUBLE_EQ(c.delta_phi_peak_deg, c.phi_peak_deg - row["phi_peak_deg"].get<double>());
    EXPECT_DOUBLE_EQ(c.result["calibration_size"]["e0"].get<double>(), row["void_ratio"].get<double>());
    EXPECT_EQ(c.result["seeds"], json::array({2})) << "the row's first verification seed";
    EXPECT_TRUE(c.result["full_size"]["q_peak_Pa"]["60000"].is_number());
  }
  // Not part of the campaign's identity, and not repeated: the same command only reports it.
  std::tie(code, out) = soilunit_cli("calibrate \"" + (dir / "small.json").string() + "\"" + db, dir / "log");
  ASSERT_EQ(code, 0) << out;
  EXPECT_NE(out.find("has its full-size check: 300 spheres (seed 2)"), std::string::npos) << out;
  std::tie(code, out) = soilunit_cli("show 1" + db, dir / "log");
  EXPECT_NE(out.find("full-size check 1 ("), std::string::npos) << out;
  std::tie(code, out) = soilunit_cli("export --format markdown" + db, dir / "log");
  EXPECT_NE(out.find("| full-size REV check | 300 spheres: phi_peak"), std::string::npos) << out;
  // The command on its own, with two seeds: a second record.
  std::tie(code, out) = soilunit_cli("fullsize 1 --particles 200 --seeds 3,4" + db, dir / "log");
  ASSERT_EQ(code, 0) << out;
  EXPECT_NE(out.find("200 spheres (seeds 3, 4)"), std::string::npos) << out;
  std::tie(code, out) = soilunit_cli("fullsize 9" + db, dir / "log");
  EXPECT_EQ(code, 2) << out;
  expect_cost_table_matches_library(dir);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace soilunit
