// Tests for engine/io/scene_config.cpp (and, end to end through the binary,
// engine/io/output.cpp and cli/cmd_run.cpp).
//
// Every scene is a raw JSON string written to a temporary file, so the file
// name in the error messages is checked too. Expected numbers are worked out
// here independently (mixing means, the seeded uniform draws, the row counts).
#include <gtest/gtest.h>
#include <thread>
#include <chrono>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "io/output.hpp"
#include "io/scene_config.hpp"
#include "../input_error_check.hpp"

namespace soilunit {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

/// A fresh folder per test, removed afterwards.
class SceneConfigTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("soilunit_scene_test_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string write(const std::string& name, const std::string& text) const {
    const fs::path path = dir_ / name;
    std::ofstream(path) << text;
    return path.string();
  }

  /// Runs f, which must throw InputError whose message holds every piece.
  static void expect_input_error(const std::function<void()>& f, const std::vector<std::string>& pieces) {
    test::expect_input_error(f, pieces);
  }

  fs::path dir_;
};

/// One sand sphere in a 1 m box; a valid scene the error tests modify.
json minimal_scene() {
  return json::parse(R"({
    "species": [{"name": "sand", "density_kg_m3": 2650, "youngs_modulus_Pa": 1.724e8, "poisson_ratio": 0.17}],
    "domain": {"size_m": [1, 1, 1]},
    "particles": [{"list": [{"position_m": [0.5, 0.5, 0.5], "radius_m": 0.0025}]}],
    "steps": 10
  })");
}

const char* const kFullScene = R"({
  "description": "every generator and both wall types",
  "species": [
    {"name": "sand", "density_kg_m3": 2650, "youngs_modulus_Pa": 1.724e8, "poisson_ratio": 0.17},
    {"name": "steel", "density_kg_m3": 7800, "youngs_modulus_Pa": 2.0e11, "poisson_ratio": 0.3}
  ],
  "pair_defaults": {"NDAMP": 0.2, "TDAMP": 0.1},
  "pairs": [
    {"species": ["sand", "sand"], "NormK": 1.0, "ShearK": 0.9, "NDAMP": 0.5, "mu_sliding": 0.5, "mu_rolling": 0.1}
  ],
  "contact_law": {"normal": "linear", "friction_combination": "tangent_sum", "clamp_normal_force": false},
  "domain": {"origin_m": [0, 0, 0], "size_m": [0.1, 0.1, 0.2], "periodic": [true, true, false]},
  "walls": [
    {"name": "floor", "type": "plane", "point_m": [0, 0, 0], "normal": [0, 0, 2], "species": "steel"},
    {"name": "drum", "type": "cylinder", "point_m": [0.05, 0.05, 0], "axis": [0, 0, -3], "radius_m": 0.04,
     "species": "steel", "radial_velocity_m_s": -0.01,
     "servo": {"target_pressure_Pa": 1000, "height_m": 0.1, "gain_m_per_s_Pa": 1e-5, "max_speed_m_s": 0.01}}
  ],
  "particles": [
    {"lattice": {"species": "sand", "radius_m": 0.0025, "origin_m": [0.005, 0.005, 0.01], "spacing_m": 0.01,
                 "counts": [3, 2, 2], "jitter_m": 0.0005, "velocity_jitter_m_s": 0.05, "seed": 7}},
    {"list": [{"species": "steel", "position_m": [0.05, 0.05, 0.15], "radius_m": 0.004,
               "velocity_m_s": [0, 0, -1], "angular_velocity_rad_s": [0, 10, 0], "fixed": true}]},
    {"file": {"path": "extra.csv", "species": "sand"}},
    {"random": {"species": "sand", "radius_min_m": 0.002, "radius_max_m": 0.003, "count": 40,
                "region_min_m": [0, 0, 0.03], "region_max_m": [0.1, 0.1, 0.2], "seed": 3}}
  ],
  "gravity_m_s2": [0, 0, -9.81],
  "time_step_factor": 0.3,
  "skin_m": 0.001,
  "local_damping": 0.1,
  "duration_s": 0.01,
  "output": {"csv_every_steps": 5, "vtk": false}
})";

const char* const kExtraCsv =
    "x_m,y_m,z_m,radius_m,vx,vy,vz\n"
    "# a comment line\n"
    "0.02, 0.08, 0.12, 0.003, 0.1, 0.2, 0.3\n"
    "0.05,0.02,0.12,0.002\n";

/// The loader's documented mapping: top 53 bits of std::mt19937_64 -> [0, 1).
double first_uniform(std::uint64_t seed, double lo, double hi) {
  std::mt19937_64 engine(seed);
  return lo + (hi - lo) * static_cast<double>(engine() >> 11) * 0x1.0p-53;
}

TEST_F(SceneConfigTest, FullSceneLoadsWithTheRightCountsAndValues) {
  write("extra.csv", kExtraCsv);
  const std::string file = write("full.json", kFullScene);
  const Scene scene = load_scene(file);
  const SimModel& m = scene.model;
  const ParticleArrays& p = scene.state.particles;

  EXPECT_EQ(m.source, file);
  ASSERT_EQ(m.species.size(), 2u);
  EXPECT_EQ(m.species[1].name, "steel");
  EXPECT_DOUBLE_EQ(m.species[1].poisson_ratio, 0.3);

  // Pairs: sand-sand as given, steel-steel from pair_defaults, the unlike pair mixed.
  ASSERT_EQ(m.pair_coefficients.size(), 4u);
  const PairCoefficients& sand = m.pair_coefficients[0];
  const PairCoefficients& steel = m.pair_coefficients[3];
  const PairCoefficients& mixed = m.pair_coefficients[1];
  EXPECT_DOUBLE_EQ(sand.ndamp, 0.5);
  EXPECT_DOUBLE_EQ(sand.tdamp, 0.1);  // left out of the pair: pair_defaults
  EXPECT_DOUBLE_EQ(sand.shear_k, 0.9);
  EXPECT_DOUBLE_EQ(steel.ndamp, 0.2);
  EXPECT_DOUBLE_EQ(steel.shear_k, 2.0 / 7.0);
  EXPECT_DOUBLE_EQ(mixed.ndamp, 0.35);                         // arithmetic mean
  EXPECT_DOUBLE_EQ(mixed.shear_k, 0.5 * (0.9 + 2.0 / 7.0));
  EXPECT_DOUBLE_EQ(mixed.mu_sliding, 0.0);                     // geometric mean with a frictionless species
  EXPECT_DOUBLE_EQ(m.pair_coefficients[2].ndamp, mixed.ndamp);  // symmetric

  EXPECT_EQ(m.law.friction_combination, FrictionCombination::kTangentSum);
  EXPECT_FALSE(m.law.clamp_normal_force);
  EXPECT_EQ(m.law.normal_law, NormalLaw::kLinear);

  const Domain& d = scene.state.domain;
  EXPECT_TRUE(d.periodic[0] && d.periodic[1] && !d.periodic[2]);
  EXPECT_DOUBLE_EQ(d.cell_m(2, 2), 0.2);
  EXPECT_DOUBLE_EQ(d.cell_m(0, 1), 0.0);

  ASSERT_EQ(m.walls.size(), 2u);
  ASSERT_EQ(scene.state.walls.size(), 2u);
  EXPECT_EQ(m.walls[0].name, "floor");
  EXPECT_EQ(m.walls[0].species, 1);
  EXPECT_DOUBLE_EQ(m.walls[0].direction.z(), 1.0);  // [0, 0, 2] normalised
  EXPECT_EQ(m.walls[1].shape, WallShape::kCylinder);
  EXPECT_DOUBLE_EQ(m.walls[1].direction.z(), -1.0);
  EXPECT_DOUBLE_EQ(scene.state.walls[1].radius_m, 0.04);
  EXPECT_DOUBLE_EQ(scene.state.walls[1].radial_velocity_m_s, -0.01);
  EXPECT_TRUE(m.walls[1].servo.enabled);
  EXPECT_DOUBLE_EQ(m.walls[1].servo.height_m, 0.1);
  EXPECT_TRUE(m.walls[1].inside);

  // 12 lattice sites + 1 listed + 2 from the file + 40 random, ids in that order.
  ASSERT_EQ(p.size(), 55u);
  for (std::size_t i = 0; i < p.size(); ++i) EXPECT_EQ(p.id[i], i);
  // First lattice site: origin plus the first seeded draw in [-jitter, +jitter].
  EXPECT_DOUBLE_EQ(p.x[0], 0.005 + first_uniform(7, -0.0005, 0.0005));
  for (std::size_t i = 0; i < 12; ++i) {
    EXPECT_EQ(p.species[i], 0);
    EXPECT_NEAR(p.z[i], i < 6 ? 0.01 : 0.02, 0.0005 + 1e-15);
    EXPECT_LE(std::abs(p.vx[i]), 0.05);
  }
  // The listed steel sphere.
  EXPECT_EQ(p.species[12], 1);
  EXPECT_EQ(p.fixed[12], 1);
  EXPECT_EQ(p.inv_mass_1_kg[12], 0.0);
  EXPECT_DOUBLE_EQ(p.vz[12], -1.0);
  EXPECT_DOUBLE_EQ(p.wy[12], 10.0);
  EXPECT_DOUBLE_EQ(p.bulk_radius_N_m[12], m.species[1].bulk_modulus_Pa() * 0.004);
  EXPECT_DOUBLE_EQ(p.mass_kg[12], 7800 * 4.0 / 3.0 * kPi * std::pow(0.004, 3));
  // The two file rows (header and comment skipped), one with velocities.
  EXPECT_DOUBLE_EQ(p.x[13], 0.02);
  EXPECT_DOUBLE_EQ(p.vz[13], 0.3);
  EXPECT_DOUBLE_EQ(p.radius_m[14], 0.002);
  EXPECT_DOUBLE_EQ(p.vx[14], 0.0);
  // Random spheres: in the region and their radius range, overlapping nothing,
  // across the periodic x and y boundaries too.
  for (std::size_t i = 15; i < p.size(); ++i) {
    EXPECT_GE(p.radius_m[i], 0.002);
    EXPECT_LE(p.radius_m[i], 0.003);
    EXPECT_GE(p.z[i], 0.03 + p.radius_m[i]);
    EXPECT_LE(p.z[i], 0.2 - p.radius_m[i] + 1e-12);
    for (std::size_t j = 0; j < p.size(); ++j) {
      if (j == i) continue;
      double dx = p.x[i] - p.x[j], dy = p.y[i] - p.y[j];
      dx -= 0.1 * std::round(dx / 0.1);
      dy -= 0.1 * std::round(dy / 0.1);
      const double dz = p.z[i] - p.z[j];
      EXPECT_GE(std::sqrt(dx * dx + dy * dy + dz * dz), p.radius_m[i] + p.radius_m[j]) << i << " vs " << j;
    }
  }

  EXPECT_DOUBLE_EQ(m.gravity_m_s2.z(), -9.81);
  EXPECT_EQ(m.time_step_s, 0.0);
  EXPECT_DOUBLE_EQ(m.time_step_factor, 0.3);
  EXPECT_DOUBLE_EQ(m.skin_m, 0.001);
  EXPECT_DOUBLE_EQ(m.local_damping, 0.1);
  EXPECT_DOUBLE_EQ(scene.run.duration_s, 0.01);
  EXPECT_EQ(scene.run.steps_for(1e-4), 100u);
  EXPECT_EQ(scene.output.csv_every_steps, 5u);
  EXPECT_FALSE(scene.output.vtk);
}

TEST_F(SceneConfigTest, GenerationIsDeterministicBySeed) {
  write("extra.csv", kExtraCsv);
  const std::string file = write("full.json", kFullScene);
  const Scene a = load_scene(file);
  const Scene b = load_scene(file);
  EXPECT_EQ(a.state.particles.x, b.state.particles.x);
  EXPECT_EQ(a.state.particles.radius_m, b.state.particles.radius_m);
  EXPECT_EQ(a.state.particles.vz, b.state.particles.vz);

  json other = json::parse(kFullScene);
  other["particles"][3]["random"]["seed"] = 4;
  const Scene c = load_scene(write("other.json", other.dump()));
  EXPECT_NE(a.state.particles.x.back(), c.state.particles.x.back());
  EXPECT_EQ(a.state.particles.x.front(), c.state.particles.x.front());  // the lattice kept its seed
}

TEST_F(SceneConfigTest, MalformedJsonNamesTheFileAndBytePosition) {
  const std::string file = write("broken.json", "{\n  \"species\": [\n    {\"name\": \"sand\",}\n  ]\n}\n");
  expect_input_error([&] { load_scene(file); }, {file, "malformed JSON at byte", "line 3"});
}

TEST_F(SceneConfigTest, ADirectoryIsRefusedByName) {
  // Read as a file, a directory gives empty text and "malformed JSON ...
  // unexpected end of input", which names neither the mistake nor the fix.
  const fs::path folder = dir_ / "scenes";
  fs::create_directories(folder);
  expect_input_error([&] { load_scene(folder); }, {folder.string(), "is a directory, not a scene file"});
  expect_input_error([&] { load_scene(dir_ / "absent.json"); }, {"absent.json", "cannot open the scene file"});
}

TEST_F(SceneConfigTest, UnknownNestedKeyIsRejectedWithItsPath) {
  json scene = minimal_scene();
  scene["walls"] = json::parse(R"([{"type": "plane", "point_m": [0, 0, 0], "normal": [0, 0, 1],
                                     "servo": {"target_pressure_Pa": 1e3, "area_m2": 1, "gain_m_per_s_Pa": 1e-6,
                                               "max_speed_m_s": 0.1, "gain": 2}}])");
  const std::string file = write("unknown.json", scene.dump());
  try {
    load_scene(file);
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), file);
    EXPECT_EQ(e.path(), "/walls/0/servo/gain");
    EXPECT_NE(std::string(e.what()).find("unknown key \"gain\""), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("gain_m_per_s_Pa"), std::string::npos) << "lists the allowed keys";
  }
}

TEST_F(SceneConfigTest, DuplicateKeyIsRejected) {
  const std::string file =
      write("dup.json", R"({"species": [{"name": "a", "poisson_ratio": 0.1, "poisson_ratio": 0.2}]})");
  expect_input_error([&] { load_scene(file); }, {file, "/species/0/poisson_ratio", "duplicate key"});
}

/// One wrong value each: the message must name the file, the key path, the value and the rule.
struct BadValue {
  const char* pointer;  ///< where to put the value in minimal_scene()
  const char* value;    ///< JSON text of the value
  const char* path;     ///< expected path in the message
  const char* shown;    ///< expected value text in the message
  const char* rule;     ///< expected piece of the allowed range
};

TEST_F(SceneConfigTest, OutOfRangeValuesAreRejectedWithPathValueAndRange) {
  const BadValue cases[] = {
      {"/species/0/poisson_ratio", "0.5", "/species/0/poisson_ratio", "0.5 is not allowed", "[0, 0.5)"},
      {"/species/0/poisson_ratio", "-0.1", "/species/0/poisson_ratio", "-0.1", "[0, 0.5)"},
      {"/species/0/density_kg_m3", "0", "/species/0/density_kg_m3", "0 is not allowed", "> 0"},
      {"/species/0/youngs_modulus_Pa", "-1e9", "/species/0/youngs_modulus_Pa", "-1000000000.0", "> 0"},
      {"/particles/0/list/0/radius_m", "-0.002", "/particles/0/list/0/radius_m", "-0.002", "> 0"},
      {"/pairs", R"([{"species": ["sand", "sand"], "NDAMP": 1.5}])", "/pairs/0/NDAMP", "1.5", "[0, 1]"},
      {"/pairs", R"([{"species": ["sand", "sand"], "TDAMP": -0.1}])", "/pairs/0/TDAMP", "-0.1", "[0, 1]"},
      {"/pairs", R"([{"species": ["sand", "sand"], "ShearK": 0}])", "/pairs/0/ShearK", "0", "> 0"},
      {"/pairs", R"([{"species": ["sand", "sand"], "NormK": 0}])", "/pairs/0/NormK", "0 is not allowed", "< 0"},
      {"/pairs", R"([{"species": ["sand", "sand"], "mu_sliding": -0.5}])", "/pairs/0/mu_sliding", "-0.5", ">= 0"},
      {"/pairs", R"([{"species": ["sand", "sand"], "ANG_deg": 90}])", "/pairs/0/ANG_deg", "90", "[0, 90)"},
      {"/pairs", R"([{"species": ["sand", "clay"]}])", "/pairs/0/species/1", "\"clay\"", "defined species: \"sand\""},
      {"/pair_defaults", R"({"mu_rolling": -1})", "/pair_defaults/mu_rolling", "-1", ">= 0"},
      {"/time_step_factor", "0", "/time_step_factor", "0 is not allowed", "(0, 1]"},
      {"/time_step_factor", "1.5", "/time_step_factor", "1.5", "(0, 1]"},
      {"/steps", "-3", "/steps", "-3", "whole number >= 0"},
      {"/local_damping", "1", "/local_damping", "1 is not allowed", "[0, 1)"},
      {"/contact_law", R"({"normal": "hooke"})", "/contact_law/normal", "\"hooke\"", "\"hertz_mindlin\""},
      {"/particles/0/list/0/species", "\"clay\"", "/particles/0/list/0/species", "\"clay\"", "defined species"},
  };
  for (const BadValue& c : cases) {
    SCOPED_TRACE(std::string(c.pointer) + " = " + c.value);
    json scene = minimal_scene();
    scene[json::json_pointer(c.pointer)] = json::parse(c.value);
    const std::string file = write("bad.json", scene.dump());
    try {
      load_scene(file);
      ADD_FAILURE() << "no InputError";
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_EQ(e.path(), c.path) << what;
      EXPECT_EQ(what.rfind(file + ": " + c.path + ": ", 0), 0u) << what;
      EXPECT_NE(what.find(c.shown), std::string::npos) << what;
      EXPECT_NE(what.find(c.rule), std::string::npos) << what;
    }
  }
}

TEST_F(SceneConfigTest, ZeroDirectionIsRejected) {
  json scene = minimal_scene();
  scene["walls"] = json::parse(R"([{"type": "plane", "point_m": [0, 0, 0], "normal": [0, 0, 0]}])");
  const std::string file = write("wall.json", scene.dump());
  expect_input_error([&] { load_scene(file); }, {file, "/walls/0/normal", "[0,0,0]", "non-zero"});
}

TEST_F(SceneConfigTest, TimeStepAboveCriticalIsRejectedBySimulation) {
  // R = 2.5 mm, E = 1.724e8 Pa, nu = 0.17: dt_c = 1.77e-5 s (docs/physics.md).
  json scene = minimal_scene();
  scene["time_step_s"] = 1e-3;
  const std::string file = write("dt.json", scene.dump());
  Scene loaded = load_scene(file);  // the loader cannot know dt_c; the engine checks it
  expect_input_error([&] { Simulation sim(std::move(loaded.model), std::move(loaded.state)); },
                     {file, "/time_step_s", "0.001", "1.77"});
}

TEST_F(SceneConfigTest, ParticlesOutsideTheDomainAreNamed) {
  {
    json scene = minimal_scene();
    scene["particles"][0]["list"][0]["position_m"] = {0.5, 0.5, 1.25};
    const std::string file = write("list.json", scene.dump());
    expect_input_error([&] { load_scene(file); },
                       {file, "/particles/0/list/0/position_m", "particle 0 (list entry 0)", "z = 1.25", "[0, 1] m"});
  }
  {
    // Five layers 0.3 m apart from z = 0.1 reach z = 1.3 in a 1 m box; x is periodic, so x = 1.3 is fine.
    json scene = minimal_scene();
    scene["domain"]["periodic"] = {true, false, false};
    scene["particles"] = json::parse(R"([{"lattice": {"radius_m": 0.01, "origin_m": [0.1, 0.1, 0.1],
                                           "spacing_m": 0.3, "counts": [5, 1, 5]}}])");
    const std::string file = write("lattice.json", scene.dump());
    expect_input_error([&] { load_scene(file); },
                       {file, "/particles/0/lattice", "particle 20 (lattice site (0, 0, 4))", "z = 1.3"});
  }
  {
    json scene = minimal_scene();
    scene["particles"] = json::parse(R"([{"file": {"path": "out.csv"}}])");
    write("out.csv", "0.5,0.5,0.5,0.01\n0.5,-0.5,0.5,0.01\n");
    const std::string file = write("file.json", scene.dump());
    expect_input_error([&] { load_scene(file); }, {file, "/particles/0/file/path", "out.csv line 2", "y = -0.5"});
  }
  {
    // A first row of numbers holding a NaN is a bad row, not a header (it
    // was skipped as one, silently dropping the sphere).
    json scene = minimal_scene();
    scene["particles"] = json::parse(R"([{"file": {"path": "nan.csv"}}])");
    write("nan.csv", "0.5,nan,0.5,0.01\n0.5,0.6,0.5,0.01\n");
    const std::string file = write("nan.json", scene.dump());
    expect_input_error([&] { load_scene(file); }, {file, "/particles/0/file/path", "nan.csv line 1", "0.5,nan,0.5,0.01"});
    // A real header still is one.
    write("header.csv", "x_m, y_m, z_m, radius_m\n0.5,0.6,0.5,0.01\n");
    scene["particles"] = json::parse(R"([{"file": {"path": "header.csv"}}])");
    EXPECT_EQ(load_scene(write("header.json", scene.dump())).state.particles.size(), 1u);
  }
}

TEST_F(SceneConfigTest, PeriodicAxesWrapPositionsIntoTheCell) {
  json scene = minimal_scene();
  scene["domain"]["periodic"] = {true, true, false};
  scene["particles"][0]["list"][0]["position_m"] = {1.25, -0.25, 0.5};
  const Scene loaded = load_scene(write("wrap.json", scene.dump()));
  EXPECT_DOUBLE_EQ(loaded.state.particles.x[0], 0.25);
  EXPECT_DOUBLE_EQ(loaded.state.particles.y[0], 0.75);
}

std::string read_all(const fs::path& path);  // below, with the binary's tests

TEST_F(SceneConfigTest, AbandonedAtomicFileLeavesNothing) {
  const fs::path path = dir_ / "series.csv";
  const fs::path temporary = dir_ / ("series.csv.tmp-" + std::to_string(::getpid()));
  // A user's own "series.csv.tmp" is not the writer's scratch file.
  std::ofstream(dir_ / "series.csv.tmp") << "mine";
  {
    AtomicFile file(path);
    file.stream() << "half a row";
    EXPECT_TRUE(fs::exists(temporary));
  }
  EXPECT_FALSE(fs::exists(path));
  EXPECT_FALSE(fs::exists(temporary));
  EXPECT_EQ(read_all(dir_ / "series.csv.tmp"), "mine");
}

TEST_F(SceneConfigTest, AtomicFileNeverReplacesWhatIsNotARegularFile) {
  // A symlink is followed: its target gets the text, the link stays a link.
  std::ofstream(dir_ / "target.txt") << "old";
  fs::create_symlink(dir_ / "target.txt", dir_ / "link.txt");
  {
    AtomicFile file(dir_ / "link.txt");
    file.stream() << "new";
    file.commit();
  }
  EXPECT_TRUE(fs::is_symlink(dir_ / "link.txt"));
  EXPECT_EQ(read_all(dir_ / "target.txt"), "new");
  // A link to a file not yet there, relative: the file is made, the link kept.
  fs::create_symlink("made.txt", dir_ / "dangling.txt");
  {
    AtomicFile file(dir_ / "dangling.txt");
    file.stream() << "made";
    file.commit();
  }
  EXPECT_TRUE(fs::is_symlink(dir_ / "dangling.txt"));
  EXPECT_EQ(read_all(dir_ / "made.txt"), "made");
  // A FIFO (as a device) is written in place, not renamed over: before, the
  // node became a regular file (as root, /dev/full did).
  const fs::path fifo = dir_ / "pipe";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const fs::path received = dir_ / "received.txt";
  std::system(("timeout 10 cat \"" + fifo.string() + "\" > \"" + received.string() + "\" &").c_str());
  {
    AtomicFile file(fifo);
    file.stream() << "through the pipe";
    file.commit();
  }
  EXPECT_TRUE(fs::is_fifo(fifo)) << "the FIFO was replaced";
  for (int k = 0; k < 500 && read_all(received) != "through the pipe"; ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  EXPECT_EQ(read_all(received), "through the pipe");
  // A directory is refused, by name.
  try {
    AtomicFile file(dir_);
    ADD_FAILURE() << "a directory was opened as a file";
  } catch (const OutputError& e) {
    EXPECT_NE(std::string(e.what()).find("is a directory"), std::string::npos) << e.what();
  }
}

// ---------------------------------------------------------------------------
// The binary, end to end

int run_binary(const std::string& arguments, const fs::path& log) {
  const std::string command =
      std::string("\"") + SOILUNIT_BINARY + "\" " + arguments + " > \"" + log.string() + "\" 2>&1";
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string read_all(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

bool empty_or_absent(const fs::path& dir) { return !fs::exists(dir) || fs::is_empty(dir); }

TEST_F(SceneConfigTest, BinaryExitsWithInputErrorAndWritesNothing) {
  json scene = minimal_scene();
  scene["species"][0]["poisson_ratio"] = 0.5;
  const std::string file = write("bad.json", scene.dump());
  const fs::path out = dir_ / "out";
  const int code = run_binary("run \"" + file + "\" --out \"" + out.string() + "\"", dir_ / "log.txt");
  EXPECT_EQ(code, 2);
  const std::string log = read_all(dir_ / "log.txt");
  EXPECT_NE(log.find(file + ": /species/0/poisson_ratio: 0.5 is not allowed"), std::string::npos) << log;
  EXPECT_TRUE(empty_or_absent(out));
}

TEST_F(SceneConfigTest, EveryRefusedCommandLineExitsWithTheInputErrorCode) {
  // CLI11's own codes (106 a missing command, 109 an extra argument, 104 a
  // value that does not convert) were undocumented; all are bad input, 2.
  const fs::path log = dir_ / "cli.txt";
  EXPECT_EQ(run_binary("bogus", log), 2);
  EXPECT_NE(read_all(log).find("unknown command \"bogus\"; the commands are run, bench"), std::string::npos)
      << read_all(log);
  EXPECT_EQ(run_binary("query --bogus", log), 2) << read_all(log);
  EXPECT_NE(read_all(log).find("--bogus"), std::string::npos) << read_all(log);
  EXPECT_EQ(run_binary("show not-a-number", log), 2) << read_all(log);
  EXPECT_EQ(run_binary("run", log), 2) << read_all(log);  // a required argument missing
  EXPECT_EQ(run_binary("", log), 2) << read_all(log);     // no command at all
  EXPECT_EQ(run_binary("--version", log), 0) << read_all(log);
  EXPECT_EQ(run_binary("calibrate --help", log), 0) << read_all(log);
  EXPECT_NE(read_all(log).find("--break-lock"), std::string::npos) << read_all(log);
}

TEST_F(SceneConfigTest, BinaryFailingMidRunLeavesNoHalfWrittenOutput) {
  // A sphere shot at 100 m/s leaves the 1 m box (non-periodic) after ~150 steps,
  // after the first CSV rows and snapshots have been written to the staging folder.
  json scene = minimal_scene();
  scene["particles"][0]["list"][0]["velocity_m_s"] = {100, 0, 0};
  scene["steps"] = 2000;
  scene["output"] = {{"csv_every_steps", 10}, {"vtk_every_steps", 20}};
  const std::string file = write("escape.json", scene.dump());
  const fs::path out = dir_ / "out";
  const int code = run_binary("run \"" + file + "\" --out \"" + out.string() + "\"", dir_ / "log.txt");
  EXPECT_EQ(code, 3) << read_all(dir_ / "log.txt");
  EXPECT_TRUE(empty_or_absent(out));
}

/// Rows of a CSV file (header excluded), each checked to have the header's column count.
std::size_t csv_rows(const fs::path& path) {
  std::ifstream in(path);
  std::string header, line;
  std::getline(in, header);
  const auto columns = std::count(header.begin(), header.end(), ',');
  std::size_t rows = 0;
  while (std::getline(in, line)) {
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), columns) << line;
    ++rows;
  }
  return rows;
}

/// Number of points of a legacy VTK POLYDATA file, after checking its structure.
std::size_t vtk_points(const fs::path& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "# vtk DataFile Version 3.0");
  std::string word;
  std::size_t points = 0, point_data = 0;
  std::vector<std::string> arrays;
  while (in >> word) {
    if (word == "POINTS") {
      std::string type;
      in >> points >> type;
      for (std::size_t k = 0; k < 3 * points; ++k) {
        double v;
        EXPECT_TRUE(in >> v) << "coordinate " << k;
      }
    } else if (word == "POINT_DATA") {
      in >> point_data;
    } else if (word == "SCALARS" || word == "VECTORS") {
      in >> word;
      arrays.push_back(word);
    }
  }
  EXPECT_EQ(point_data, points);
  const std::vector<std::string> expected = {"radius_m", "species", "id", "contacts", "velocity_m_s",
                                             "angular_velocity_rad_s"};
  EXPECT_EQ(arrays, expected);
  return points;
}

TEST_F(SceneConfigTest, BinaryRunWritesParsableCsvAndVtk) {
  json scene = minimal_scene();
  scene["particles"][0]["list"].push_back({{"position_m", {0.5, 0.5, 0.505}}, {"radius_m", 0.0025}});
  scene["walls"] = json::parse(R"([{"name": "floor", "type": "plane", "point_m": [0, 0, 0], "normal": [0, 0, 1]}])");
  scene["gravity_m_s2"] = {0, 0, -9.81};
  scene["steps"] = 25;
  scene["output"] = {{"csv_every_steps", 10}, {"vtk_every_steps", 10}};
  const std::string file = write("good.json", scene.dump());
  const fs::path out = dir_ / "out";
  // What a killed run left: its staging folder, its pid gone (a child that
  // has exited). A live process's (this test's) is another run's, and stays.
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  ::waitpid(child, nullptr, 0);
  char host[256] = {};
  ::gethostname(host, sizeof host - 1);
  const std::string here = std::string(".partial-") + host + "-";
  fs::create_directories(out / (here + std::to_string(child)));
  std::ofstream(out / (here + std::to_string(child)) / "series.csv") << "half";
  // A live run's, and another host's (a shared folder: its pids are not ours), stay.
  const fs::path live = out / (here + std::to_string(::getpid()));
  const fs::path remote = out / (".partial-another-host.example-" + std::to_string(child));
  fs::create_directories(live);
  fs::create_directories(remote);
  const int code = run_binary("run \"" + file + "\" --out \"" + out.string() + "\" --threads 1", dir_ / "log.txt");
  ASSERT_EQ(code, 0) << read_all(dir_ / "log.txt");
  EXPECT_TRUE(fs::exists(live)) << "a live process's staging folder was removed";
  EXPECT_TRUE(fs::exists(remote)) << "another host's staging folder was removed";
  EXPECT_FALSE(fs::exists(out / (here + std::to_string(child)))) << "the killed run's staging folder stayed";
  fs::remove(live);
  fs::remove(remote);

  // Samples at steps 0, 10, 20 and the last step, 25.
  EXPECT_EQ(csv_rows(out / "series.csv"), 4u);
  const std::string header = read_all(out / "series.csv").substr(0, read_all(out / "series.csv").find('\n'));
  EXPECT_NE(header.find("floor_compressive_force_N"), std::string::npos) << header;
  for (const char* name : {"particles_000000.vtk", "particles_000010.vtk", "particles_000020.vtk",
                           "particles_000025.vtk"})
    EXPECT_EQ(vtk_points(out / name), 2u) << name;
  const json summary = json::parse(read_all(out / "summary.json"));
  EXPECT_EQ(summary["steps"], 25);
  // Nothing temporary is left beside the results.
  std::size_t files = 0;
  for (const auto& entry : fs::directory_iterator(out)) {
    ++files;
    EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos);
    EXPECT_EQ(entry.path().filename().string().find(".partial"), std::string::npos);
  }
  EXPECT_EQ(files, 6u);  // series.csv, summary.json, 4 snapshots: the abandoned staging folder is gone
}

}  // namespace
}  // namespace soilunit
