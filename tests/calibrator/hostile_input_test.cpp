// Hostile input refused up front, by name (label unit, issue 23 items 4-7):
// each case here passed, wrapped, or failed later with a library's raw
// message before. Every refusal names the file (or option), the key and the
// value, exits 2 (5 for a file that is not a soilunit library), and leaves
// nothing written.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <iterator>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>
#include <sqlite3.h>

#include "core/error.hpp"
#include "export/library_export.hpp"
#include "io/scene_config.hpp"
#include "lab/lab_config.hpp"
#include "library.hpp"
#include "target.hpp"

namespace soilunit {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

/// The InputError's text, or "" if none was thrown.
template <class F>
std::string refusal(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

json ball_drop() {
  std::ifstream in(std::string(SOILUNIT_SOURCE_DIR) + "/configs/ball_drop.json");
  return json::parse(in);
}

Scene scene_of(const json& j) { return parse_scene(j.dump(), "scene.json", fs::temp_directory_path()); }

constexpr const char* kLab = R"({
  "specimen": {"particles": 120, "grains": [{"name": "a", "radius_m": 0.0025}]},
  "packing": {"pressure_Pa": 10000}, "triaxial": {"confining_Pa": [70000]}})";

TEST(HostileInput, NumbersPastADoubleNameTheFile) {
  // Was: exit 1, "[json.exception.out_of_range.406] number overflow", no file.
  const std::string why = refusal([] { parse_scene(R"({"duration_s": 1e999})", "scene.json", "."); });
  EXPECT_NE(why.find("scene.json: malformed JSON: number overflow parsing '1e999'"), std::string::npos) << why;
  EXPECT_EQ(why.find("[json.exception"), std::string::npos) << why;
}

TEST(HostileInput, ARunLengthPastAnyMachineIsRefused) {
  // Was: 1e300 s ran 0 steps (the step count wrapped) and exited 0.
  json j = ball_drop();
  j["duration_s"] = 1e300;
  std::string why = refusal([&] { scene_of(j); });
  EXPECT_NE(why.find("scene.json: /duration_s: 1e+300 is not allowed"), std::string::npos) << why;
  j.erase("duration_s");
  j["steps"] = 1e18;
  why = refusal([&] { scene_of(j); });
  EXPECT_NE(why.find("/steps"), std::string::npos) << why;
}

TEST(HostileInput, CountsBeyondTheMachinesMemoryAreRefusedBeforeAllocation) {
  // Was: a lattice or a random count of 1e9 allocated (or spun) until the
  // machine gave out. 1e12 spheres need 2 PB: refused on any machine.
  json j = ball_drop();
  j["particles"] = json::array({{{"lattice", {{"species", "sphere"}, {"radius_m", 0.001}, {"origin_m", {0, 0, 0}},
                                              {"spacing_m", 0.002}, {"counts", {10000, 10000, 10000}}}}}});
  std::string why = refusal([&] { scene_of(j); });
  EXPECT_NE(why.find("/particles/0/lattice/counts: [10000,10000,10000] is not allowed: 1000000000000 particles need "
                     "about 2.05 PB"),
            std::string::npos)
      << why;
  EXPECT_NE(why.find("available"), std::string::npos) << why;
  // Site counts whose product overflows 64 bits are refused too, not wrapped.
  j["particles"][0]["lattice"]["counts"] = {4294967296, 4294967296, 2};
  why = refusal([&] { scene_of(j); });
  EXPECT_NE(why.find("/particles/0/lattice/counts"), std::string::npos) << why;
  j["particles"] = json::array({{{"random", {{"species", "sphere"}, {"radius_m", 0.001}, {"count", 1000000000000},
                                             {"region_min_m", {-0.1, -0.1, -0.1}}, {"region_max_m", {0.1, 0.1, 1.3}}}}}});
  why = refusal([&] { scene_of(j); });
  EXPECT_NE(why.find("/particles/0/random/count: 1000000000000 is not allowed"), std::string::npos) << why;
  // A site count past any machine capped by max_count: 10 spheres, at once
  // (the outer loops ran through 1.8e19 empty rows).
  json capped = j;
  capped["particles"] = json::array({{{"lattice", {{"species", "sphere"}, {"radius_m", 0.001}, {"origin_m", {0, 0, 0.05}},
                                                   {"spacing_m", {0.05, 0.005, 0.05}}, {"counts", {1, 4294967296, 4294967296}},
                                                   {"max_count", 10}}}}});
  {
    const auto start = std::chrono::steady_clock::now();
    EXPECT_EQ(scene_of(capped).state.particles.size(), 10u);
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 1.0);
  }
  // Within memory but past what random insertion can place: refused at once
  // (it spun through 1,000 attempts a sphere before). 0.2 x 0.2 x 1.4 m of
  // 1 mm spheres at a solid fraction of 0.5 is 6.7 million spheres.
  j["particles"][0]["random"]["count"] = 6700000;
  const auto start = std::chrono::steady_clock::now();
  why = refusal([&] { scene_of(j); });
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 1.0);
  EXPECT_NE(why.find("/particles/0/random/count: 6700000 spheres of at least 0.001 m would fill 0.5"),
            std::string::npos)
      << why;
  EXPECT_NE(why.find("random insertion jams near 0.38"), std::string::npos) << why;
  json lab = json::parse(kLab);
  lab["specimen"]["particles"] = 1000000000000;
  why = refusal([&] { lab::parse_lab_config(lab.dump(), "lab.json"); });
  EXPECT_NE(why.find("lab.json: /specimen/particles: 1000000000000 is not allowed"), std::string::npos) << why;
}

TEST(HostileInput, ABudgetPastTheOptimizersCountIsRefused) {
  // Was: 4294967297 became 1 in NLopt's int (and the ETA went negative).
  std::ifstream in(std::string(SOILUNIT_SOURCE_DIR) + "/targets/quickstart.json");
  json t = json::parse(in);
  t["budget"]["density_evaluations"] = 4294967297;
  const std::string why = refusal([&] { calibrator::parse_target(t.dump(), "t.json"); });
  EXPECT_NE(why.find("t.json: /budget/density_evaluations: 4294967297 is not allowed"), std::string::npos) << why;
}

TEST(HostileInput, AGrainRadiusPastAnySoilIsRefusedByName) {
  // Was: exit 1, "chosen_sub_model: no such sub-model", from the step's message.
  json lab = json::parse(kLab);
  lab["specimen"]["grains"][0]["radius_m"] = 1e200;
  const std::string why = refusal([&] { lab::parse_lab_config(lab.dump(), "lab.json"); });
  EXPECT_NE(why.find("lab.json: /specimen/grains/0/radius_m: 1e+200 is not allowed"), std::string::npos) << why;
}

TEST(HostileInput, DuplicateConfinementsAndMissingFractionsAreNamed) {
  // Was: the second curve overwrote the first.
  json lab = json::parse(kLab);
  lab["triaxial"]["confining_Pa"] = {70000, 140000, 70000};
  std::string why = refusal([&] { lab::parse_lab_config(lab.dump(), "lab.json"); });
  EXPECT_NE(why.find("lab.json: /triaxial/confining_Pa/2: 70000 is given twice (also at /triaxial/confining_Pa/0)"),
            std::string::npos)
      << why;
  // Was: "the volume fractions sum to -2".
  lab = json::parse(kLab);
  lab["specimen"]["grains"] = {{{"name", "big"}, {"radius_m", 0.0025}}, {{"name", "small"}, {"radius_m", 0.0015}}};
  why = refusal([&] { lab::parse_lab_config(lab.dump(), "lab.json"); });
  EXPECT_NE(why.find("grain class \"big\" needs a \"volume_fraction\""), std::string::npos) << why;
  EXPECT_EQ(why.find("sum to -"), std::string::npos) << why;
}

/// The binary on arguments, in a scratch folder.
class HostileCommandLine : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("soilunit_hostile_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  int run(const std::string& arguments) {
    const std::string command = "cd \"" + dir_.string() + "\" && \"" + SOILUNIT_BINARY + "\" " + arguments +
                                " > out.txt 2>&1";
    const int status = std::system(command.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  std::string out() const {
    std::ifstream in(dir_ / "out.txt");
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
  fs::path dir_;
};

TEST_F(HostileCommandLine, NonFiniteAndOverflowingValuesAreRefused) {
  ASSERT_EQ(run("import-reference --db lib.db"), 0) << out();
  // Was: nan accepted and no rows returned; the huge ID became INT64_MAX.
  EXPECT_EQ(run("query --db lib.db --phi-min nan"), 2) << out();
  EXPECT_NE(out().find("--phi-min: \"nan\" is not a finite number"), std::string::npos) << out();
  EXPECT_EQ(run("show 99999999999999999999 --db lib.db"), 2) << out();
  EXPECT_NE(out().find("\"99999999999999999999\" is not a row ID"), std::string::npos) << out();
  EXPECT_EQ(run("triaxial lab.json --confining nan"), 2) << out();
  EXPECT_NE(out().find("\"nan\" is not a finite number"), std::string::npos) << out();
  EXPECT_EQ(run("query --db lib.db --phi-min 30"), 0) << out();  // a real filter still works
}

TEST_F(HostileCommandLine, ReadingCommandsNeedAnExistingSoilunitLibrary) {
  // Was: a mistyped --db created an empty library and answered "0 soil units".
  EXPECT_EQ(run("query --db typo.db"), 2) << out();
  EXPECT_NE(out().find("typo.db: --db: no library here"), std::string::npos) << out();
  EXPECT_FALSE(fs::exists(dir_ / "typo.db"));
  EXPECT_EQ(run("show 1 --db typo.db"), 2) << out();
  EXPECT_EQ(run("export --format csv --db typo.db"), 2) << out();
  EXPECT_FALSE(fs::exists(dir_ / "typo.db"));
  // Was: another program's SQLite file gained soilunit's tables (and WAL).
  const fs::path other = dir_ / "other.db";
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(other.c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, "CREATE TABLE people (name TEXT)", nullptr, nullptr, nullptr), SQLITE_OK);
  sqlite3_close(db);
  // Its user_version is its own business: 2 is not soilunit's schema 2.
  ASSERT_EQ(sqlite3_open(other.c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, "PRAGMA user_version = 2", nullptr, nullptr, nullptr), SQLITE_OK);
  sqlite3_close(db);
  std::ifstream before_in(other, std::ios::binary);
  const std::string bytes_before((std::istreambuf_iterator<char>(before_in)), std::istreambuf_iterator<char>());
  const auto size_before = fs::file_size(other);
  EXPECT_EQ(run("query --db other.db"), 5) << out();
  EXPECT_NE(out().find("other.db: an SQLite database of another program (tables: people)"), std::string::npos)
      << out();
  EXPECT_EQ(run("import-reference --db other.db"), 5) << out();
  EXPECT_EQ(fs::file_size(other), size_before);
  std::ifstream after_in(other, std::ios::binary);
  EXPECT_EQ(std::string((std::istreambuf_iterator<char>(after_in)), std::istreambuf_iterator<char>()), bytes_before)
      << "the other program's file was changed (its journal mode, its tables)";
}

TEST_F(HostileCommandLine, AReferenceTableRowWithoutItsRadiusIsRefusedWhole) {
  std::ifstream in(std::string(SOILUNIT_SOURCE_DIR) + "/library_db/reference/library_table_3_4_4_1.json");
  json table = json::parse(in);
  table["rows"][2].erase("radius_1_m");
  std::ofstream(dir_ / "table.json") << table.dump();
  // Was: stored, and `export --format markdown` then exited 1 with type_error.302.
  EXPECT_EQ(run("import-reference --db lib.db --file table.json"), 2) << out();
  EXPECT_NE(out().find("table.json: /rows/2/radius_1_m: a row needs \"radius_1_m\" as a positive number"),
            std::string::npos)
      << out();
  EXPECT_FALSE(fs::exists(dir_ / "lib.db")) << "nothing stored, not even an empty library";
  // A row already in a library without it (an older soilunit stored it)
  // prints as "-" instead of failing the whole export.
  {
    library::Library lib((dir_ / "old.db").string());
    library::SoilUnitRecord u;
    u.source = "report";
    u.row = table["rows"][2];
    lib.store_soil_unit(u, {});
  }
  EXPECT_EQ(run("export --format markdown --db old.db"), 0) << out();
  EXPECT_NE(out().find("| R1 / R2 [mm] | - |"), std::string::npos) << out();
}

}  // namespace
}  // namespace soilunit
