// LAMMPS decks without LAMMPS (label unit): the data file, the per-pair
// coefficients, the periodic triaxial inputs and the reader of their curves,
// checked against the specimen and config they were made from. The engines
// label runs them in LAMMPS (tests/engines/crosscheck_lammps_test.cpp).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "contact/dialect_conversion.hpp"
#include "decks/engine_curve.hpp"
#include "decks/engine_triaxial.hpp"
#include "decks/lammps_deck.hpp"
#include "decks/periodic_triaxial_input.hpp"
#include "lab/lab_config.hpp"
#include "lab/lab_program.hpp"
#include "lab/periodic_tests.hpp"

namespace soilunit {
namespace {

namespace fs = std::filesystem;

constexpr const char* kBinary = R"({
  "specimen": {"particles": 60, "seed": 2, "grains": [
    {"name": "big", "radius_m": 0.0025, "volume_fraction": 0.7, "density_kg_m3": 2650},
    {"name": "small", "radius_m": 0.0015, "volume_fraction": 0.3, "density_kg_m3": 2000, "youngs_modulus_Pa": 3e8}]},
  "packing": {"pressure_Pa": 10000, "pair_defaults": {"ShearK": 0.9, "NDAMP": 0.7, "TDAMP": 0.4, "mu_sliding": 0.3}},
  "triaxial": {"confining_Pa": [70000, 140000], "max_axial_strain": 0.05,
               "pair_defaults": {"ShearK": 0.9, "NDAMP": 0.7, "TDAMP": 0.4, "mu_sliding": 0.5, "mu_rolling": 0.1}}
})";

lab::Specimen gas_specimen(const lab::LabConfig& config) {
  lab::Specimen s;
  s.species = config.species();
  s.state = lab::make_random_gas(config.specimen);
  return s;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

const decks::DeckFile& file_named(const decks::EngineDeck& deck, const std::string& name) {
  for (const decks::DeckFile& f : deck.files)
    if (f.name == name) return f;
  throw std::runtime_error("no deck file " + name);
}

TEST(LammpsDeck, DataFileHoldsEverySphereWithItsTypeDiameterAndDensity) {
  const lab::LabConfig config = lab::parse_lab_config(kBinary, "binary.json");
  const lab::Specimen specimen = gas_specimen(config);
  const std::vector<std::string> lines = lines_of(decks::lammps_data_file(specimen, config));
  const ParticleArrays& p = specimen.state.particles;
  ASSERT_GT(p.size(), 0u);
  EXPECT_EQ(lines[2], std::to_string(p.size()) + " atoms");
  EXPECT_EQ(lines[3], "2 atom types");
  std::size_t atoms = 0;
  for (std::size_t k = 0; k < lines.size(); ++k) {
    if (lines[k] != "Atoms # sphere") continue;
    for (std::size_t i = 0; i < p.size(); ++i) {
      std::istringstream row(lines[k + 2 + i]);
      std::size_t id = 0, type = 0;
      double diameter = 0, density = 0, x = 0, y = 0, z = 0;
      ASSERT_TRUE(row >> id >> type >> diameter >> density >> x >> y >> z) << lines[k + 2 + i];
      EXPECT_EQ(id, i + 1);
      EXPECT_EQ(type, std::size_t(p.species[i]) + 1);
      // %.17g round-trips a double exactly.
      EXPECT_EQ(diameter, 2 * p.radius_m[i]);
      EXPECT_EQ(density, config.specimen.grains[p.species[i]].material.density_kg_m3);
      EXPECT_EQ(x, p.x[i]);
      EXPECT_EQ(y, p.y[i]);
      EXPECT_EQ(z, p.z[i]);
      ++atoms;
    }
  }
  EXPECT_EQ(atoms, p.size());
  // The box is the periodic cell.
  std::istringstream zline(lines[6]);
  double lo = 0, hi = 0;
  zline >> lo >> hi;
  EXPECT_EQ(hi - lo, specimen.state.domain.cell_m(2, 2));
}

TEST(LammpsDeck, ReportLawConvertsPerTypePairAtTheSpeciesRadii) {
  const lab::LabConfig config = lab::parse_lab_config(kBinary, "binary.json");
  const std::vector<std::string> lines = decks::lammps_pair_coeff_lines(config, config.test);
  ASSERT_EQ(lines.size(), 3u);  // 1-1, 1-2, 2-2
  const std::size_t n = 2;
  for (std::size_t a = 0, k = 0; a < n; ++a)
    for (std::size_t b = a; b < n; ++b, ++k) {
      const lab::GrainClass& ga = config.specimen.grains[a];
      const lab::GrainClass& gb = config.specimen.grains[b];
      const contact::LammpsEquivalent e = contact::lammps_equivalent_of_report(
          config.test.pair_coefficients[a * n + b], ga.material, gb.material, ga.radius_m, gb.radius_m, config.law);
      std::istringstream row(lines[k]);
      std::string word, normal, damping_kw, damping, tangential_kw, tangential, rolling_kw, rolling, limit;
      std::size_t i = 0, j = 0;
      double kn = 0, eta = 0, kt = 0, xgt = 0, mu = 0, kr = 0, gr = 0, mur = 0;
      ASSERT_TRUE(row >> word >> i >> j >> normal >> kn >> eta >> damping_kw >> damping >> tangential_kw >> tangential >>
                  kt >> xgt >> mu >> rolling_kw >> rolling >> kr >> gr >> mur >> limit)
          << lines[k];
      EXPECT_EQ(i, a + 1);
      EXPECT_EQ(j, b + 1);
      EXPECT_EQ(normal, "hooke");
      EXPECT_EQ(damping, "velocity");
      EXPECT_EQ(tangential, "linear_history");
      EXPECT_EQ(rolling, "sds");
      EXPECT_EQ(limit, "limit_damping");
      EXPECT_EQ(kn, e.pair.normal[0]);
      EXPECT_EQ(eta, e.pair.normal[1]);
      EXPECT_EQ(kt, e.pair.tangential[0]);
      EXPECT_EQ(xgt, e.pair.tangential[1]);
      EXPECT_EQ(mu, e.pair.tangential[2]);
      EXPECT_EQ(kr, e.pair.rolling[0]);
      EXPECT_EQ(mur, e.pair.rolling[2]);
    }
  // Unlike radii give an unlike k_n: the conversion was made per pair.
  EXPECT_NE(lines[0].substr(lines[0].find("hooke")), lines[1].substr(lines[1].find("hooke")));
}

TEST(LammpsDeck, LammpsDialectWritesTheConfigsOwnParameters) {
  std::ifstream in(std::string(SOILUNIT_SOURCE_DIR) + "/configs/triaxial_periodic_lammps.json");
  std::stringstream text;
  text << in.rdbuf();
  const lab::LabConfig config = lab::parse_lab_config(text.str(), "triaxial_periodic_lammps.json");
  const std::vector<std::string> lines = decks::lammps_pair_coeff_lines(config, config.test);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0], "pair_coeff 1 1 hooke 108838 4.3011200000000001 damping velocity tangential linear_history "
                      "97954.5 0.54210499999999995 1 rolling sds 97954.5 0 0.10000000000000001 limit_damping");
}

TEST(LammpsDeck, TriaxialDeckHasOneInputPerConfinementAtTheConfigsRate) {
  const lab::LabConfig config = lab::parse_lab_config(kBinary, "binary.json");
  // A packed specimen: the servo is scaled by its contact network.
  const lab::Specimen specimen = lab::pack_specimen(config).specimen;
  const decks::EngineDeck deck = decks::lammps_triaxial_deck(config, specimen);
  ASSERT_EQ(deck.runs.size(), 2u);
  EXPECT_EQ(deck.runs[0].input, "in.triaxial_70000Pa");
  EXPECT_EQ(deck.runs[1].curve, "curve_140000Pa.txt");
  EXPECT_EQ(file_named(deck, "specimen.data").text, decks::lammps_data_file(specimen, config));
  const lab::GrainScale g = lab::grain_scale(config.model_for(config.test), specimen.state);
  for (const decks::DeckRun& run : deck.runs) {
    const std::string& in = file_named(deck, run.input).text;
    const std::size_t at = in.find("z erate ");
    ASSERT_NE(at, std::string::npos);
    // To rounding: the mean diameter is summed in the simulation's (sorted) particle order.
    const double rate = lab::strain_rate_for_inertial_number(config.triaxial.inertial_number, g, run.confining_Pa);
    EXPECT_NEAR(-std::stod(in.substr(at + 8)), rate, 1e-13 * rate);
    EXPECT_NE(in.find("variable P equal " + std::to_string(int(run.confining_Pa))), std::string::npos);
    EXPECT_NE(in.find("read_data specimen.data"), std::string::npos);
    EXPECT_NE(in.find("SOILUNIT_DONE"), std::string::npos);
  }
}

TEST(LammpsDeck, ConfinementsThatDifferByAFractionGetFilesOfTheirOwn) {
  lab::LabConfig config = lab::parse_lab_config(kBinary, "binary.json");
  config.confining_Pa = {70000, 70000.25, 70000.5, 1.5e5};
  const std::vector<decks::DeckRun> runs = decks::periodic_triaxial_runs(config, "lammps");
  ASSERT_EQ(runs.size(), 4u);
  EXPECT_EQ(runs[0].input, "in.triaxial_70000Pa");
  EXPECT_EQ(runs[1].input, "in.triaxial_70000p25Pa");
  EXPECT_EQ(runs[2].curve, "curve_70000p5Pa.txt");
  EXPECT_EQ(runs[3].log, "log_150000Pa.lammps");
}

TEST(LammpsDeck, RefusesWhatLammpsCannotRun) {
  lab::LabConfig liggghts = lab::parse_lab_config(kBinary, "binary.json");
  liggghts.law.dialect = Dialect::kLiggghts;  // its pair gran is not LAMMPS's pair granular
  EXPECT_THROW(decks::lammps_pair_coeff_lines(liggghts, liggghts.test), std::invalid_argument);
  lab::LabConfig membrane = lab::parse_lab_config(kBinary, "binary.json");
  membrane.apparatus = lab::TriaxialApparatus::kMembrane;
  EXPECT_THROW(decks::lammps_triaxial_deck(membrane, gas_specimen(membrane)), std::invalid_argument);
  EXPECT_THROW(decks::require_triaxial_deck("lammps", membrane), std::invalid_argument);
  // A gas has no contact network to scale the servo by.
  const lab::LabConfig config = lab::parse_lab_config(kBinary, "binary.json");
  try {
    decks::lammps_triaxial_deck(config, gas_specimen(config));
    ADD_FAILURE() << "a deck of a gas was written";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("binary.json: the specimen has no contact network"), std::string::npos)
        << e.what();
  }
  std::string capillary = kBinary;
  capillary.replace(capillary.find("\"mu_rolling\": 0.1"), 0, "\"GAMMA_N_m\": 0.07, \"VOL\": 1e-10, ");
  const lab::LabConfig wet = lab::parse_lab_config(capillary, "wet.json");
  try {
    decks::lammps_pair_coeff_lines(wet, wet.test);
    ADD_FAILURE() << "a capillary bridge has no LAMMPS form";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("wet.json"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("capillary"), std::string::npos) << e.what();
  }
}

class CurveFile : public ::testing::Test {
 protected:
  fs::path write(const std::string& text) {
    path_ = fs::temp_directory_path() / ("soilunit_curve_" + std::to_string(::getpid()) + ".txt");
    std::ofstream(path_) << text;
    return path_;
  }
  void TearDown() override { fs::remove(path_); }
  fs::path path_;
};

TEST_F(CurveFile, StrainsStressesAndVoidRatioFollowFromTheRows) {
  const fs::path f = write("# step lx ly lz sxx syy szz\n# consolidation_steps 1234\n"
                           "0 0.02 0.02 0.02 70000 70000 70000\n"
                           "100 0.0201 0.0202 0.019 69000 71000 150000\n");
  lab::GrainScale g;
  g.mean_diameter_m = 0.005, g.mean_density_kg_m3 = 2650;
  const double solids = 0.6 * 8e-6;
  const decks::EngineTriaxialCurve c = decks::read_engine_triaxial_curve(f, solids, 0.5, g);
  ASSERT_EQ(c.run.curve.size(), 2u);
  EXPECT_EQ(c.consolidation_steps, 1234u);
  EXPECT_EQ(c.run.steps, 100u);
  EXPECT_DOUBLE_EQ(c.void_ratio0, 8e-6 / solids - 1);
  const lab::TriaxialPoint& p = c.run.curve[1];
  EXPECT_DOUBLE_EQ(p.axial_strain, 1 - 0.019 / 0.02);
  // The reader's V0 is 0.02^3 in floating point, not the literal 8e-6.
  EXPECT_NEAR(p.volumetric_strain, 1 - 0.0201 * 0.0202 * 0.019 / 8e-6, 1e-14);
  EXPECT_DOUBLE_EQ(p.sigma_lateral_Pa, 70000);
  EXPECT_DOUBLE_EQ(p.q_Pa, 80000);
  EXPECT_DOUBLE_EQ(p.p_Pa, (69000 + 71000 + 150000) / 3.0);
  EXPECT_DOUBLE_EQ(p.inertial_number, 0.5 * 0.005 * std::sqrt(2650 / p.p_Pa));
}

TEST_F(CurveFile, ARepeatedStepKeepsItsFirstRow) {
  // LAMMPS's fix print writes at its setup too: step 0 twice, the second
  // after the shearing velocities were set. The deck's own first row counts.
  const fs::path f = write("0 0.02 0.02 0.02 70000 70000 70000\n0 0.02 0.02 0.02 70000 70000 90000\n"
                           "100 0.02 0.02 0.019 70000 70000 150000\n");
  lab::GrainScale g;
  const decks::EngineTriaxialCurve c = decks::read_engine_triaxial_curve(f, 1e-6, 0.5, g);
  ASSERT_EQ(c.run.curve.size(), 2u);
  EXPECT_DOUBLE_EQ(c.run.curve[0].q_Pa, 0.0);
  EXPECT_DOUBLE_EQ(c.run.curve[1].q_Pa, 80000.0);
}

TEST_F(CurveFile, MalformedDivergedOrShortCurvesNameTheFileAndLine) {
  lab::GrainScale g;
  const auto message = [&](const std::string& text) {
    try {
      decks::read_engine_triaxial_curve(write(text), 1e-6, 0.5, g);
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  std::string m = message("0 0.02 0.02 0.02 70000 70000 70000\n5 0.02 0.02 70000 70000 70000\n");
  EXPECT_NE(m.find(path_.string() + ":2: expected 7 numbers"), std::string::npos) << m;
  m = message("0 0.02 0.02 0.02 70000 70000 70000\n5 0.02 0.02 0.02 nan 70000 70000\n");
  EXPECT_NE(m.find(":2: a value is not finite"), std::string::npos) << m;
  EXPECT_NE(m.find("diverged"), std::string::npos) << m;
  m = message("# only a header\n0 0.02 0.02 0.02 70000 70000 70000\n");
  EXPECT_NE(m.find("1 curve rows"), std::string::npos) << m;
  m = message("# consolidation_steps many\n0 0.02 0.02 0.02 70000 70000 70000\n");
  EXPECT_NE(m.find(":1: expected a step count"), std::string::npos) << m;
  m = message("0 0.02 0.02 0.02 70000 70000 70000\n-5 0.02 0.02 0.02 70000 70000 70000\n");
  EXPECT_NE(m.find(":2: the step"), std::string::npos) << m;
}

}  // namespace
}  // namespace soilunit
