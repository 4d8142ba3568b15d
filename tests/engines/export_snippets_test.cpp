// `soilunit export --format lammps|liggghts` against the engines themselves
// (label engines): a soil unit's snippet, wrapped in the few lines that
// place two spheres of each type and run, must be accepted and run by
// Debian's lmp and liggghts (the snippets of earlier builds were rejected:
// a NaN k_n for NormK < 0, LIGGGHTS's missing characteristicVelocity and
// its restitution floor). And the numbers are the conversion's
// (docs/physics.md §8.4), spot-checked here for a binary row with
// one-element friction arrays, which must hold for both types.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "export/library_export.hpp"

namespace soilunit {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

library::SoilUnitRecord binary_row(double norm_k) {
  library::SoilUnitRecord u;
  u.id = 7;
  u.source = "soilunit";
  u.row = {{"density_state", "dense"}, {"psd", "binary"}, {"radius_1_m", 0.0025}, {"radius_2_m", 0.0015625},
           {"particle_density_kg_m3", 2650}, {"young_1_Pa", 1.724e8}, {"young_2_Pa", 1.724e8}, {"poisson_1", 0.17},
           {"poisson_2", 0.17}, {"ndamp", 0.7}, {"tdamp", 0.4}, {"normk", norm_k}, {"sheark", 0.9},
           {"sliding_friction", {0.45}}, {"rolling_friction", {0.1}}, {"shear_jamming", {0.05}}};
  return u;
}

/// Runs `engine` on the snippet with three spheres of the two types, two of
/// them touching from the start; true when it ran.
bool runs(const std::string& engine, const std::string& snippet, std::string& log_tail) {
  const fs::path dir = fs::temp_directory_path() / ("soilunit_snippet_" + engine + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ostringstream deck;
  const bool liggghts = engine == "liggghts";
  deck << (liggghts ? "atom_style granular\nnewton off\ncommunicate single vel yes\n"
                    : "atom_style sphere\ncomm_modify vel yes\n")
       << "units si\natom_modify map array\nboundary f f f\n"
       << "region box block -0.05 0.05 -0.05 0.05 -0.05 0.05 units box\ncreate_box 2 box\n"
       << "create_atoms 1 single 0 0 0 units box\ncreate_atoms 2 single 0.0001 0 0.0040 units box\n"
       << "create_atoms 1 single 0 0.0001 0.0095 units box\n"
       << "set type 1 diameter 0.005\nset type 2 diameter 0.003125\nset group all density 2650\n"
       << snippet << "neighbor 0.001 bin\nfix move all nve/sphere\nfix fall all gravity 9.81 vector 0 0 -1\n"
       << "timestep 1e-7\nthermo 1000\nrun 3000\n";
  std::ofstream(dir / "in.deck") << deck.str();
  const std::string command = "cd '" + dir.string() + "' && " + (liggghts ? "liggghts" : "lmp") +
                              " -in in.deck -log log.txt -echo none -screen none";
  const bool ok = std::system(command.c_str()) == 0;
  std::ifstream log(dir / "log.txt");
  std::string line;
  while (std::getline(log, line))
    if (!line.empty()) log_tail = line;
  fs::remove_all(dir);
  return ok;
}

TEST(ExportSnippets, LammpsRunsTheSnippetOfABinaryRow) {
  for (double norm_k : {1.0, -1.0e5}) {  // relative, and absolute k_N (NormK < 0)
    const std::string snippet = export_units({binary_row(norm_k)}, "lammps");
    EXPECT_EQ(snippet.find("nan"), std::string::npos) << snippet;
    std::string last;
    EXPECT_TRUE(runs("lammps", snippet, last)) << "lmp rejected:\n" << snippet << "\nlast log line: " << last;
  }
  // The 1-2 pair has the one-element arrays' friction, sliding + jamming, and the rolling friction.
  const std::string snippet = export_units({binary_row(1.0)}, "lammps");
  const std::size_t at = snippet.find("pair_coeff 1 2");
  ASSERT_NE(at, std::string::npos) << snippet;
  const std::string line = snippet.substr(at, snippet.find('\n', at) - at);
  EXPECT_NE(line.find(" 0.5 rolling sds"), std::string::npos) << line;
  EXPECT_NE(line.find(" 0 0.1 limit_damping"), std::string::npos) << line;
}

TEST(ExportSnippets, LiggghtsRunsTheSnippetOfABinaryRow) {
  const std::string snippet = export_units({binary_row(1.0)}, "liggghts");
  std::string last;
  EXPECT_TRUE(runs("liggghts", snippet, last)) << "liggghts rejected:\n" << snippet << "\nlast log line: " << last;
  EXPECT_NE(snippet.find("coefficientFriction peratomtypepair 2 0.5 0.5 0.5 0.5"), std::string::npos) << snippet;
}

TEST(ExportSnippets, OneSoilUnitPerEngineInputAndNoLostDamping) {
  EXPECT_THROW(export_units({binary_row(1.0), binary_row(1.0)}, "lammps"), std::invalid_argument);
  library::SoilUnitRecord lost = binary_row(1.0);
  lost.row["ndamp"] = 0.0;  // TDAMP 0.4 would be lost: LAMMPS scales the tangential dashpot by the normal one
  try {
    export_units({lost}, "lammps");
    ADD_FAILURE() << "NDAMP 0 with TDAMP > 0 was exported";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("soil unit 7"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("TDAMP"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace soilunit
