// `soilunit assemble` end to end through the binary: a layer from a lab
// config, layers from a library's rows (by id, by query, by nearest state),
// the files of the report, and bad scenes refused with nothing written.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "../cli_fixture.hpp"

#include "../calibrator/campaign_cli_fixture.hpp"

namespace soilunit {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

class AssembleCli : public test::CliFixture {
 protected:
  AssembleCli() : CliFixture("soilunit_assemble_") {}
  json summary(const std::string& out) const { return json::parse(std::ifstream(dir_ / out / "summary.json")); }
};

// Soft grains (the report's Table 3.4.1.2 material), packed at 2 kPa.
constexpr const char* kUnit = R"({
  "specimen": {"particles": 200, "seed": 3, "grains": [{"name": "a", "radius_m": 0.0025}]},
  "packing": {"pressure_Pa": 2000, "pair_defaults": {"ShearK": 0.9, "NDAMP": 0.7, "TDAMP": 0.4, "mu_sliding": 0.3}},
  "triaxial": {"confining_Pa": [50000], "max_axial_strain": 0.01,
               "pair_defaults": {"ShearK": 0.9, "NDAMP": 0.7, "TDAMP": 0.4, "mu_sliding": 0.5}}
})";

TEST_F(AssembleCli, ALayerFromALabConfigSettlesAndCarriesItsWeight) {
  write("unit.json", kUnit);
  const std::string scene = write("scene.json", R"({
    "container": {"shape": "periodic_box", "tiles_x": 2, "tiles_y": 2},
    "regions": [{"name": "sand", "z_m": [0, 0.04], "unit": {"lab_config": "unit.json", "phi_peak_deg": 30}}],
    "tile_packing_max_steps": 1500000,
    "revs": {"radius_m": 0.01, "height_m": 0.01},
    "grid": {"cells": [1, 1, 4]}
  })");
  ASSERT_EQ(run("assemble \"" + scene + "\" --out \"" + (dir_ / "out").string() + "\""), 0) << log();
  const json s = summary("out");
  EXPECT_TRUE(s["settle"]["converged"].get<bool>());
  const json& g = s["geostatic"];
  const std::size_t n = g["particles"].get<std::size_t>();
  EXPECT_GT(n, 1000u);
  EXPECT_EQ(s["spheres_dropped"].get<int>(), 0);  // whole tiles in a periodic box: no seam
  // The tile's packing met its stop rule, at the unit's 2 kPa within the
  // compression's 1% stress tolerance, and says so.
  const json& tile = s.at("tiles").at(0);
  EXPECT_TRUE(tile.at("packing_converged").get<bool>()) << tile.dump();
  EXPECT_EQ(tile.at("particles").get<int>(), 200);
  EXPECT_NEAR(tile.at("mean_stress_Pa").get<double>(), 2000, 20) << tile.dump();
  // The scene's step limit replaced the unit's own 2,000,000 (the tile needs
  // far fewer: the same packing either way).
  EXPECT_EQ(tile.at("packing_max_steps").get<std::uint64_t>(), 1'500'000u);
  // The periodic layer's vertical stress is its overburden: the two middle
  // cells of the grid (a quarter of the depth each, ~2 diameters) read
  // within 10% (the unit test's slab of 1/3 depth reads within 2%; a thinner
  // cell smears more of its ends).
  for (int k = 1; k <= 2; ++k) {
    const json& cell = g["grid"][k];
    const double sigma = cell["sigma_zz_Pa"].get<double>(), over = cell["overburden_Pa"].get<double>();
    EXPECT_NEAR(sigma, over, 0.10 * over) << cell.dump();
    EXPECT_GT(cell["K0"].get<double>(), 0.0);
    EXPECT_NEAR(cell["jaky_K0"].get<double>(), 1 - std::sin(30 * M_PI / 180), 1e-12);
  }
  // Porosity of the region against the whole body's (which counts the rough surface as void).
  const double region_porosity = g["regions"][0]["porosity"].get<double>();
  EXPECT_GT(region_porosity, 0.3);
  EXPECT_LT(region_porosity, g["porosity"].get<double>());
  // The body is saved like a specimen, with its regions.
  const json body = json::parse(std::ifstream(dir_ / "out" / "body.json"));
  EXPECT_EQ(body["provenance"]["region_of_species"], json::array({0, 1}));
  std::ifstream vtk(dir_ / "out" / "body.vtk");
  std::string line;
  bool points = false;
  while (std::getline(vtk, line)) points = points || line == "POINTS " + std::to_string(n) + " double";
  EXPECT_TRUE(points);
  for (const char* f : {"revs.csv", "grid.csv", "regions.csv"}) EXPECT_TRUE(fs::exists(dir_ / "out" / f)) << f;

  // The saved body is reused: measured again (settled from rest, its
  // tangential springs reloaded by the first steps) and exported, untiled.
  const std::string saved = (dir_ / "out" / "body.json").string();
  ASSERT_EQ(run("assemble \"" + scene + "\" --body \"" + saved + "\" --out \"" + (dir_ / "again").string() + "\""), 0)
      << log();
  EXPECT_EQ(log().find("tile of"), std::string::npos) << log();
  const json again = summary("again");
  EXPECT_EQ(again["geostatic"]["particles"].get<std::size_t>(), n);
  EXPECT_LT(again["settle"]["steps"].get<std::uint64_t>(), s["settle"]["steps"].get<std::uint64_t>());
  // Spheres at rest barely move while the springs reload: the porosity of a
  // body at rest again within a thousandth of the saved one's.
  EXPECT_NEAR(again["geostatic"]["porosity"].get<double>(), g["porosity"].get<double>(), 1e-3);
  ASSERT_EQ(run("assemble \"" + scene + "\" --body \"" + saved + "\" --export lammps --out \"" + (dir_ / "deck").string() +
                "\""),
            0)
      << log();
  std::ifstream data(dir_ / "deck" / "body.data");
  bool atoms = false;
  while (std::getline(data, line)) atoms = atoms || line == std::to_string(n) + " atoms";
  EXPECT_TRUE(atoms);
  // Another container's scene refuses it, naming the file and the key.
  const std::string other = write("other.json", R"({
    "container": {"shape": "periodic_box", "size_x_m": 0.05, "size_y_m": 0.05},
    "regions": [{"name": "sand", "z_m": [0, 0.04], "unit": {"lab_config": "unit.json"}}],
    "revs": {"radius_m": 0.01, "height_m": 0.01}})");
  EXPECT_EQ(run("assemble \"" + other + "\" --body \"" + saved + "\" --out \"" + (dir_ / "other").string() + "\""), 2);
  EXPECT_NE(log().find(saved + ": /provenance/container"), std::string::npos) << log();
  EXPECT_FALSE(fs::exists(dir_ / "other"));
}

TEST_F(AssembleCli, ATileWhosePackingStoppedShortIsRefusedUnlessTheSceneAllowsIt) {
  // 2,000 steps leave the 200-sphere gas far from its 2 kPa (the full packing
  // takes tens of thousands): the region would start from an unfinished packing.
  json unit = json::parse(kUnit);
  unit["packing"]["max_steps"] = 2000;
  write("short.json", unit.dump());
  write("unit.json", kUnit);
  const std::string out = (dir_ / "out").string();
  const std::string refused = write("refused.json", R"({
    "container": {"shape": "periodic_box", "tiles_x": 2, "tiles_y": 2},
    "regions": [{"name": "lower", "z_m": [0, 0.01], "unit": {"lab_config": "short.json", "mu_sliding": 0.4}},
                {"name": "upper", "z_m": [0.01, 0.02], "unit": {"lab_config": "short.json", "mu_sliding": 0.5}}],
    "revs": {"radius_m": 0.01, "height_m": 0.01}
  })");
  EXPECT_EQ(run("assemble \"" + refused + "\" --out \"" + out + "\""), 3) << log();
  // Both tiles are named, each with the friction the scene gave it: one run
  // tells every unit that needs more steps.
  const std::string short_json = (dir_ / "short.json").string();
  EXPECT_NE(log().find(refused + ": the tile of " + short_json +
                       " at mu_sliding 0.4 did NOT meet its packing's stop rule in 2000 steps (axial stresses "),
            std::string::npos)
      << log();
  EXPECT_NE(log().find("; the tile of " + short_json + " at mu_sliding 0.5 did NOT meet its packing's stop rule in 2000 steps"),
            std::string::npos)
      << log();
  EXPECT_NE(log().find("Pa against its 2000 Pa within 1%"), std::string::npos) << log();
  EXPECT_NE(log().find("): set the scene's tile_packing_max_steps above that step count (each unit's own packing.max_steps "
                       "now) or raise packing.max_steps in the lab config, or set allow_unfinished_tiles"),
            std::string::npos)
      << log();
  EXPECT_EQ(log().find("settled:"), std::string::npos) << log();  // refused before the settle
  EXPECT_FALSE(fs::exists(dir_ / "out"));

  // The scene's limit replaces the unit's own (2,000,000 here): the remedy a
  // library row's recipe, which the scene cannot edit, leaves.
  const std::string limited = write("limited.json", R"({
    "container": {"shape": "periodic_box", "tiles_x": 2, "tiles_y": 2},
    "tile_packing_max_steps": 2000,
    "regions": [{"name": "sand", "z_m": [0, 0.02], "unit": {"lab_config": "unit.json"}}],
    "revs": {"radius_m": 0.01, "height_m": 0.01}
  })");
  EXPECT_EQ(run("assemble \"" + limited + "\" --out \"" + out + "\""), 3) << log();
  EXPECT_NE(log().find(limited + ": the tile of " + (dir_ / "unit.json").string() +
                       " did NOT meet its packing's stop rule in 2000 steps"),
            std::string::npos)
      << log();
  EXPECT_NE(log().find("): raise the scene's tile_packing_max_steps, or set"), std::string::npos) << log();
  EXPECT_FALSE(fs::exists(dir_ / "out"));

  // Allowed, the tile is used as it stands, with a warning, and the run goes
  // on to the settle (which 1,000 steps do not finish).
  const std::string allowed = write("allowed.json", R"({
    "container": {"shape": "periodic_box", "tiles_x": 2, "tiles_y": 2},
    "allow_unfinished_tiles": true,
    "regions": [{"name": "sand", "z_m": [0, 0.02], "unit": {"lab_config": "short.json"}}],
    "settle": {"max_steps": 1000},
    "revs": {"radius_m": 0.01, "height_m": 0.01}
  })");
  EXPECT_EQ(run("assemble \"" + allowed + "\" --out \"" + out + "\""), 3) << log();
  EXPECT_NE(log().find("  warning: the tile of " + short_json +
                       " did NOT meet its packing's stop rule in 2000 steps"),
            std::string::npos)
      << log();
  EXPECT_NE(log().find("the region starts from an unfinished packing (allow_unfinished_tiles)"), std::string::npos)
      << log();
  EXPECT_NE(log().find("did not reach equilibrium within settle.max_steps = 1000"), std::string::npos) << log();

  // Bad values are refused naming the key.
  const std::string bad = write("bad.json", R"({
    "container": {"shape": "periodic_box", "tiles_x": 2, "tiles_y": 2},
    "allow_unfinished_tiles": "yes",
    "regions": [{"name": "sand", "z_m": [0, 0.02], "unit": {"lab_config": "unit.json"}}]
  })");
  EXPECT_EQ(run("assemble \"" + bad + "\" --out \"" + out + "\""), 2) << log();
  EXPECT_NE(log().find(bad + ": /allow_unfinished_tiles: expected true or false, got \"yes\""), std::string::npos) << log();
  const std::string fraction = write("fraction.json", R"({
    "container": {"shape": "periodic_box", "tiles_x": 2, "tiles_y": 2},
    "tile_packing_max_steps": 1.5,
    "regions": [{"name": "sand", "z_m": [0, 0.02], "unit": {"lab_config": "unit.json"}}]
  })");
  EXPECT_EQ(run("assemble \"" + fraction + "\" --out \"" + out + "\""), 2) << log();
  EXPECT_NE(log().find(fraction + ": /tile_packing_max_steps: "), std::string::npos) << log();
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

TEST_F(AssembleCli, ABodyThatDoesNotReachEquilibriumWritesNothing) {
  write("unit.json", kUnit);
  const std::string scene = write("scene.json", R"({
    "container": {"shape": "periodic_box", "tiles_x": 2, "tiles_y": 2},
    "regions": [{"name": "sand", "z_m": [0, 0.03], "unit": {"lab_config": "unit.json"}}],
    "settle": {"max_steps": 1000, "unbalanced_force_tolerance": 0.0125},
    "revs": {"radius_m": 0.01, "height_m": 0.01}
  })");
  // A folder from an earlier run stays as it was: the staged outputs are dropped.
  fs::create_directories(dir_ / "out");
  std::ofstream(dir_ / "out" / "summary.json") << "{\"earlier\": true}";
  EXPECT_EQ(run("assemble \"" + scene + "\" --out \"" + (dir_ / "out").string() + "\""), 3) << log();
  EXPECT_NE(log().find("did not reach equilibrium within settle.max_steps = 1000"), std::string::npos) << log();
  // It names both criteria's last values beside their keys as the scene set
  // them; 1,000 steps into the fall the grains still move, far above 1e-6.
  EXPECT_NE(log().find("the unbalanced-force ratio "), std::string::npos) << log();
  EXPECT_NE(log().find("(settle.unbalanced_force_tolerance 0.0125"), std::string::npos) << log();
  EXPECT_NE(log().find("(settle.kinetic_energy_tolerance 1e-06, above it)"), std::string::npos) << log();
  // No soft start here: the stiffening stages' damping is not offered.
  EXPECT_EQ(log().find("stiffening_local_damping"), std::string::npos) << log();
  EXPECT_EQ(summary("out"), json::parse(R"({"earlier": true})"));
  EXPECT_FALSE(fs::exists(dir_ / "out" / "body.json"));
}

TEST_F(AssembleCli, TheSameSceneGivesTheSameBodyOnOneAndTwoThreads) {
  write("unit.json", kUnit);
  const std::string scene = write("scene.json", R"({
    "container": {"shape": "periodic_box", "tiles_x": 2, "tiles_y": 2},
    "regions": [{"name": "sand", "z_m": [0, 0.025], "unit": {"lab_config": "unit.json"}}],
    "revs": {"radius_m": 0.01, "height_m": 0.01}
  })");
  ASSERT_EQ(run("assemble \"" + scene + "\" --threads 1 --out \"" + (dir_ / "one").string() + "\""), 0) << log();
  ASSERT_EQ(run("assemble \"" + scene + "\" --threads 2 --out \"" + (dir_ / "two").string() + "\""), 0) << log();
  const json a = summary("one"), b = summary("two");
  EXPECT_EQ(a["settle"]["steps"], b["settle"]["steps"]);
  EXPECT_EQ(a["geostatic"], b["geostatic"]);  // every number to the bit
  std::ifstream one(dir_ / "one" / "body.json"), two(dir_ / "two" / "body.json");
  std::stringstream x, y;
  x << one.rdbuf(), y << two.rdbuf();
  EXPECT_EQ(x.str(), y.str());
}

TEST_F(AssembleCli, RegionsFromTheLibraryByIdQueryAndNearestStateAndARequestNoRowMeets) {
  write("tiny.json", with_fractions(tiny_target()));
  const std::string db = (dir_ / "lib.db").string();
  ASSERT_EQ(run("calibrate \"" + (dir_ / "tiny.json").string() + "\" --db \"" + db + "\""), 0) << log();
  // The row the campaign stored, as `query --json` prints it.
  ASSERT_EQ(run("query --db \"" + db + "\" --json"), 0) << log();
  std::string text = log();
  const json rows = json::parse(text.substr(text.find('[')));
  ASSERT_EQ(rows.size(), 1u);
  const double phi = rows[0]["phi_peak_deg"].get<double>(), d = rows[0]["relative_density_pct"].get<double>();
  const double e = rows[0]["void_ratio"].get<double>();
  const std::string near = R"({"near": {"phi_peak_deg": )" + std::to_string(phi + 0.5) + R"(, "D_rel_pct": )" +
                           std::to_string(d - 1) + "}}";
  const std::string scene = write("scene.json", R"({
    "container": {"shape": "periodic_box", "tiles_x": 2, "tiles_y": 2},
    "regions": [{"name": "lower", "z_m": [0, 0.012], "unit": {"id": 1}},
                {"name": "middle", "z_m": [0.012, 0.024], "unit": {"query": {"state": "loose"}}},
                {"name": "upper", "z_m": [0.024, 0.036], "unit": )" + near + R"(}],
    "settle": {"max_steps": 400000},
    "revs": {"radius_m": 0.005, "height_m": 0.01}
  })");
  ASSERT_EQ(run("assemble \"" + scene + "\" --db \"" + db + "\" --out \"" + (dir_ / "out").string() + "\""), 0)
      << log();
  const json s = summary("out");
  // Three ways of naming one row: one unit, one tile pattern, no seam between the layers.
  EXPECT_EQ(s["spheres_dropped"].get<int>(), 0);
  for (const json& r : s["geostatic"]["regions"]) {
    EXPECT_EQ(r["soil_unit_id"].get<int>(), 1) << r.dump();
    EXPECT_NEAR(r["library_porosity"].get<double>(), e / (1 + e), 1e-12);
    EXPECT_NEAR(r["phi_peak_deg"].get<double>(), phi, 1e-12);
  }

  // A state no row lies near: refused with the nearest row, nothing written.
  const std::string far = write("far.json", R"({
    "container": {"shape": "cylinder", "radius_m": 0.02},
    "regions": [{"z_m": [0, 0.02], "unit": {"near": {"phi_peak_deg": 60, "D_rel_pct": 90}}}]
  })");
  EXPECT_EQ(run("assemble \"" + far + "\" --db \"" + db + "\" --out \"" + (dir_ / "far_out").string() + "\""), 2);
  for (const char* piece : {"far.json", "/regions/0/unit/near", "nearest", "id 1"})
    EXPECT_NE(log().find(piece), std::string::npos) << piece << " missing from: " << log();
  EXPECT_FALSE(fs::exists(dir_ / "far_out"));
}

TEST_F(AssembleCli, TheLammpsDeckCarriesTheBodyItsLawItsWallsAndTheStopRule) {
  write("unit.json", kUnit);
  const std::string scene = write("scene.json", R"({
    "container": {"shape": "periodic_box", "tiles_x": 2, "tiles_y": 2},
    "regions": [{"name": "sand", "z_m": [0, 0.02], "unit": {"lab_config": "unit.json"}}],
    "settle": {"max_steps": 10000, "check_every_steps": 400},
    "revs": {"radius_m": 0.01, "height_m": 0.01}
  })");
  ASSERT_EQ(run("assemble \"" + scene + "\" --export lammps --out \"" + (dir_ / "deck").string() + "\""), 0) << log();
  std::ifstream data_in(dir_ / "deck" / "body.data"), deck_in(dir_ / "deck" / "in.settle");
  std::stringstream data, deck;
  data << data_in.rdbuf(), deck << deck_in.rdbuf();
  std::size_t atoms = 0;
  std::sscanf(data.str().substr(data.str().find('\n') + 2).c_str(), "%zu atoms", &atoms);
  EXPECT_GT(atoms, 400u);  // four 200-sphere tiles, 0.02 m of their height
  std::size_t rows = 0;
  for (std::string row; std::getline(data, row);) rows += std::count(row.begin(), row.end(), ' ') == 6;
  EXPECT_EQ(rows, atoms);  // id type diameter density x y z, one row a sphere
  for (const char* piece : {"boundary p p f", "pair_style granular", "pair_coeff 1 1 hooke ", "zplane 0 NULL",
                            "fix gravity all gravity 9.81", "variable chunk loop 25", "run 400",
                            "compute stress all stress/atom NULL pair", "dump_modify final sort id format float %.17g"})
    EXPECT_NE(deck.str().find(piece), std::string::npos) << piece << " missing from:\n" << deck.str();
  // The wall's dashpot is the pair's against an infinite mass: sqrt 2 times the pair's (one material).
  const std::string text = deck.str();
  auto eta_after = [&](const std::string& head) {
    const std::size_t at = text.find(head);
    double k = 0, eta = 0;
    std::sscanf(text.c_str() + at + head.size(), "%lf %lf", &k, &eta);
    return eta;
  };
  EXPECT_NEAR(eta_after("wall/gran granular hooke ") / eta_after("pair_coeff 1 1 hooke "), std::sqrt(2.0), 1e-12);

  // Refused before anything is packed: a cylinder, and local damping.
  const std::string cylinder = write("cylinder.json", R"({
    "container": {"shape": "cylinder", "radius_m": 0.02},
    "regions": [{"z_m": [0, 0.02], "unit": {"lab_config": "unit.json"}}], "revs": {"radius_m": 0.01}})");
  EXPECT_EQ(run("assemble \"" + cylinder + "\" --export lammps --out \"" + (dir_ / "c").string() + "\""), 2);
  EXPECT_NE(log().find("/container/shape"), std::string::npos) << log();
  EXPECT_EQ(log().find("tile of"), std::string::npos) << log();
  const std::string damped = write("damped.json", R"({
    "container": {"shape": "periodic_box", "tiles_x": 2, "tiles_y": 2},
    "regions": [{"z_m": [0, 0.02], "unit": {"lab_config": "unit.json"}}], "settle": {"local_damping": 0.5},
    "revs": {"radius_m": 0.01}})");
  EXPECT_EQ(run("assemble \"" + damped + "\" --export lammps --out \"" + (dir_ / "d").string() + "\""), 2);
  EXPECT_NE(log().find("/settle/local_damping"), std::string::npos) << log();
  const std::string soft = write("soft.json", R"({
    "container": {"shape": "periodic_box", "tiles_x": 2, "tiles_y": 2},
    "regions": [{"z_m": [0, 0.02], "unit": {"lab_config": "unit.json"}}], "settle": {"soft_start_stiffness": 0.1},
    "revs": {"radius_m": 0.01}})");
  EXPECT_EQ(run("assemble \"" + soft + "\" --export lammps --out \"" + (dir_ / "s").string() + "\""), 2);
  EXPECT_NE(log().find("/settle/soft_start_stiffness"), std::string::npos) << log();
  EXPECT_EQ(log().find("tile of"), std::string::npos) << log();
}

TEST_F(AssembleCli, GeostaticReadsADumpAndRefusesOneThatIsMalformedOrUnsettled) {
  write("unit.json", kUnit);
  const std::string scene = write("scene.json", R"({
    "container": {"shape": "periodic_box", "tiles_x": 2, "tiles_y": 2},
    "regions": [{"name": "sand", "z_m": [0, 0.02], "unit": {"lab_config": "unit.json"}}],
    "revs": {"radius_m": 0.004, "height_m": 0.005}, "grid": {"cells": [1, 1, 2]}
  })");
  // Two spheres stacked on the axis, the upper one's weight through their contact:
  // LAMMPS's per-atom stress gives each half of -(dz f_z) = -(0.005 m x 0.001 N).
  const std::string head = "ITEM: TIMESTEP\n100\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS pp pp ff\n-0.01 0.01\n-0.01 "
                           "0.01\n-0.001 0.05\nITEM: ATOMS id type radius mass x y z vx vy vz c_stress[1] c_stress[2] "
                           "c_stress[3] c_stress[4] c_stress[5] c_stress[6]\n";
  write("dump/body.dump", "");
  fs::create_directories(dir_ / "dump");
  write("dump/body.dump", head + "1 1 0.0025 1e-4 0 0 0.0025 0 0 0 0 0 -2.5e-6 0 0 0\n"
                                 "2 1 0.0025 1e-4 0 0 0.0075 0 0 0 0 0 -2.5e-6 0 0 0\n");
  write("dump/settle.txt", "100 0.001 1e-7 1\n");
  ASSERT_EQ(run("geostatic \"" + (dir_ / "dump" / "body.dump").string() + "\" --scene \"" + scene + "\" --out \"" +
                (dir_ / "geo").string() + "\""),
            0)
      << log();
  const json g = summary("geo")["geostatic"];
  EXPECT_EQ(g["particles"].get<int>(), 2);
  // Both spheres' moments in the lower cell (0 to 0.005 m holds the lower centre): +2.5e-6 N m
  // of compression over the cell's volume, 0.02 x 0.02 x H_s / 2.
  const double cell_volume = 0.02 * 0.02 * g["surface_height_m"].get<double>() / 2;
  EXPECT_NEAR(g["grid"][0]["sigma_zz_Pa"].get<double>(), 2.5e-6 / cell_volume, 1e-9 * 2.5e-6 / cell_volume);

  write("dump/settle.txt", "100000 0.2 3e-4 0\n");
  EXPECT_EQ(run("geostatic \"" + (dir_ / "dump" / "body.dump").string() + "\" --scene \"" + scene + "\" --out \"" +
                (dir_ / "geo2").string() + "\""),
            2);
  EXPECT_NE(log().find("did not reach equilibrium"), std::string::npos) << log();
  write("dump/settle.txt", "100 0.001 1e-7 1\n");
  write("dump/body.dump", head + "1 1 0.0025 1e-4 0 0 0.0025 0 0 0 0 0 -2.5e-6 0 0 0\n2 1 0.0025 1e-4 0 0 nan 0 0 0\n");
  EXPECT_EQ(run("geostatic \"" + (dir_ / "dump" / "body.dump").string() + "\" --scene \"" + scene + "\" --out \"" +
                (dir_ / "geo3").string() + "\""),
            2);
  for (const char* piece : {"body.dump", "line 11", "expected 16 finite numbers"})
    EXPECT_NE(log().find(piece), std::string::npos) << piece << " missing from: " << log();
  EXPECT_FALSE(fs::exists(dir_ / "geo3"));
}

TEST_F(AssembleCli, BadScenesAreRefusedNamingTheKeyAndNothingIsWritten) {
  write("unit.json", kUnit);
  struct Case {
    const char* scene;
    std::vector<std::string> pieces;
  };
  std::vector<Case> cases = {
      {R"({"container": {"shape": "cylinder", "radius_m": 0.02},
           "regions": [{"name": "a", "z_m": [0, 0.02], "unit": {"lab_config": "unit.json"}},
                       {"name": "b", "z_m": [0.01, 0.03], "unit": {"lab_config": "unit.json"}}]})",
       {"/regions/1", "overlaps region \"a\""}},
      {R"({"container": {"shape": "cylinder", "radius_m": 0.02},
           "regions": [{"z_m": [0, 0.02], "unit": {"id": 4}}]})",
       {"/regions/0/unit", "no library was given"}},
      {R"({"container": {"shape": "cone", "radius_m": 0.02}, "regions": []})",
       {"/container/shape", "\"cone\"", "\"cylinder\", \"box\" or \"periodic_box\""}},
      {R"({"container": {"shape": "cylinder", "radius_m": 0.02},
           "regions": [{"z_m": [0, 0.02], "unit": {"lab_config": "unit.json", "id": 2}}]})",
       {"/regions/0/unit", "exactly one of"}},
      {R"({"container": {"shape": "cylinder", "radius_m": 0.02},
           "regions": [{"z_m": [0.02, 0.01], "unit": {"lab_config": "unit.json"}}]})",
       {"/regions/0", "above its bottom corner"}},
      {R"({"container": {"shape": "box", "size_x_m": 0.04, "size_y_m": 0.04},
           "regions": [{"box_m": {"lo": [0.1, 0.1, 0], "hi": [0.2, 0.2, 0.01]}, "unit": {"lab_config": "unit.json"}}]})",
       {"/regions/0", "outside the container"}},
      {R"({"container": {"shape": "cylinder", "radius_m": 0.02},
           "regions": [{"z_m": [0, 0.02], "unit": {"lab_config": "unit.json"}}], "settle": {"soft_start_stiffness": 0}})",
       {"/settle/soft_start_stiffness", "the soft start's stiffness factor"}},
      {R"({"container": {"shape": "cylinder", "radius_m": 0.02},
           "regions": [{"z_m": [0, 0.02], "unit": {"lab_config": "unit.json"}}],
           "settle": {"soft_start_stiffness": 0.1, "stiffening_local_damping": 1}})",
       {"/settle/stiffening_local_damping", "the stiffening stages' local damping"}},
  };
  // A soft start scales the report's law's NormK: a unit in LAMMPS's dialect has none.
  cases.push_back({R"({"container": {"shape": "cylinder", "radius_m": 0.02},
           "regions": [{"z_m": [0, 0.02], "unit": {"lab_config": ")" SOILUNIT_SOURCE_DIR
                   R"(/configs/triaxial_periodic_lammps.json"}}], "settle": {"soft_start_stiffness": 0.1}})",
                   {"/settle/soft_start_stiffness", "0.1 scales the report's law's NormK", "only 1 is allowed"}});
  // A body past any machine's memory: refused from the tiles' number density, before it is allocated.
  cases.push_back({R"({"container": {"shape": "cylinder", "radius_m": 100},
           "regions": [{"z_m": [0, 100], "unit": {"lab_config": "unit.json"}}]})",
                   {"/regions", "would hold about", "particles need about"}});
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const std::string scene = write("bad" + std::to_string(k) + ".json", cases[k].scene);
    const fs::path out = dir_ / ("out" + std::to_string(k));
    EXPECT_EQ(run("assemble \"" + scene + "\" --db \"" + (dir_ / "none.db").string() + "\" --out \"" + out.string() + "\""), 2)
        << log();
    for (const std::string& piece : cases[k].pieces)
      EXPECT_NE(log().find(piece), std::string::npos) << "case " << k << ": \"" << piece << "\" missing from: " << log();
    EXPECT_NE(log().find("bad" + std::to_string(k) + ".json"), std::string::npos) << log();
    EXPECT_FALSE(fs::exists(out)) << "case " << k;
  }
}

}  // namespace
}  // namespace soilunit
