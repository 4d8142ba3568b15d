// The LS-DYNA specimen deck parsed back (label unit). LS-DYNA cannot run
// here, so the check is against the layout soilunit documents with its
// sources, docs/lsdyna_keywords.md (lsdyna_layout.hpp reads its tables):
// every data line of the deck is cut into their columns, every field must
// hold a value of its kind or be blank, and every value must be the
// specimen's or the config's.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "decks/engine_triaxial.hpp"
#include "lsdyna_layout.hpp"
#include "decks/keyword_fields.hpp"
#include "decks/lsdyna_deck.hpp"
#include "lab/lab_config.hpp"
#include "lab/lab_program.hpp"

namespace soilunit {
namespace {

using namespace lsdyna_layout;

constexpr const char* kBinary = R"({
  "specimen": {"particles": 120, "seed": 2, "grains": [
    {"name": "big", "radius_m": 0.0025, "volume_fraction": 0.7, "density_kg_m3": 2650},
    {"name": "small", "radius_m": 0.0015, "volume_fraction": 0.3, "density_kg_m3": 2000, "youngs_modulus_Pa": 3e8,
     "poisson_ratio": 0.25}]},
  "packing": {"pressure_Pa": 10000, "pair_defaults": {"ShearK": 0.9, "NDAMP": 0.7, "TDAMP": 0.4, "mu_sliding": 0.3}},
  "triaxial": {"confining_Pa": [70000], "max_axial_strain": 0.05,
               "pair_defaults": {"ShearK": 0.9, "NDAMP": 0.7, "TDAMP": 0.4, "mu_sliding": 0.45, "mu_jamming": 0.05,
                                 "mu_rolling": 0.1, "NormK": 0.8, "GAMMA_N_m": 0.072, "VOL": 0.01, "ANG_deg": 10}}
})";

TEST(LsdynaDeck, EveryFieldIsWhereTheDocumentedLayoutPutsItAndHoldsItsValue) {
  const auto layout = documented_layout();
  for (const char* k : {"*TITLE", "*CONTROL_DISCRETE_ELEMENT", "*CONTROL_TERMINATION", "*CONTROL_TIMESTEP",
                        "*DATABASE_BINARY_D3PLOT", "*DATABASE_GLSTAT", "*PART", "*SECTION_SOLID", "*MAT_ELASTIC",
                        "*NODE", "*ELEMENT_DISCRETE_SPHERE"})
    ASSERT_TRUE(layout.count(k) && !layout.at(k).cards.empty()) << k << " is not documented";
  const lab::LabConfig config = lab::parse_lab_config(kBinary, "binary.json");
  const lab::Specimen specimen = lab::pack_specimen(config).specimen;
  const decks::EngineDeck deck = decks::lsdyna_specimen_deck(config, specimen);
  ASSERT_EQ(deck.files.size(), 1u);
  EXPECT_EQ(deck.files[0].name, "specimen.k");
  const std::string& text = deck.files[0].text;
  EXPECT_EQ(text.rfind("*KEYWORD\n", 0), 0u);
  EXPECT_EQ(text.substr(text.size() - 5), "*END\n");
  const auto blocks = keyword_blocks(text);
  const PairCoefficients& c = config.test.pair_coefficients.front();
  const ParticleArrays& p = specimen.state.particles;
  const double dt = Simulation(config.model_for(config.test), specimen.state).dt_s();
  std::size_t parts = 0, materials = 0, nodes = 0, spheres = 0;
  std::map<std::string, int> seen;
  for (const auto& [keyword, lines] : blocks) {
    ++seen[keyword];
    if (keyword == "*KEYWORD" || keyword == "*END") {
      EXPECT_TRUE(lines.empty()) << keyword;
      continue;
    }
    ASSERT_TRUE(layout.count(keyword)) << keyword << " is written but not documented";
    const Keyword& documented = layout.at(keyword);
    if (documented.repeated < 0) {
      ASSERT_EQ(lines.size(), documented.cards.size()) << keyword << ": one line per documented card";
    }
    for (std::size_t k = 0; k < lines.size(); ++k) {
      const auto f = cut(lines[k], documented.card_of_line(k), keyword);
      if (keyword == "*TITLE") {
        EXPECT_NE(f.at("TITLE").find("binary.json, seed 2"), std::string::npos) << f.at("TITLE");
      } else if (keyword == "*CONTROL_DISCRETE_ELEMENT" && k == 0) {
        EXPECT_NEAR(real_of(f, "NDAMP"), c.ndamp, k10ColumnTolerance * c.ndamp);
        EXPECT_NEAR(real_of(f, "TDAMP"), c.tdamp, k10ColumnTolerance * c.tdamp);
        EXPECT_NEAR(real_of(f, "FRICS"), 0.5, k10ColumnTolerance);  // 0.45 + 0.05, the additive rule
        EXPECT_NEAR(real_of(f, "FRICR"), 0.1, k10ColumnTolerance * 0.1);
        EXPECT_NEAR(real_of(f, "NORMK"), 0.8, k10ColumnTolerance * 0.8);
        EXPECT_NEAR(real_of(f, "SHEARK"), 0.9, k10ColumnTolerance * 0.9);
        EXPECT_EQ(integer_of(f, "CAP"), 1);
        EXPECT_EQ(f.at("MXNSC"), "");
      } else if (keyword == "*CONTROL_DISCRETE_ELEMENT" && k == 1) {
        EXPECT_NEAR(real_of(f, "GAMMA"), 0.072, k10ColumnTolerance * 0.072);
        EXPECT_NEAR(real_of(f, "VOL"), 0.01, k10ColumnTolerance * 0.01);
        EXPECT_NEAR(real_of(f, "ANG"), 10, k10ColumnTolerance * 10);
        EXPECT_EQ(f.at("GAP"), "");
        EXPECT_EQ(integer_of(f, "IGNORE"), 0);
        EXPECT_EQ(f.at("NBUF"), "");
        EXPECT_EQ(f.at("PARALLEL"), "");
      } else if (keyword == "*CONTROL_DISCRETE_ELEMENT" && k == 2) {
        EXPECT_EQ(integer_of(f, "LNORM"), 0);
        EXPECT_EQ(integer_of(f, "LSHEAR"), 0);
        EXPECT_NEAR(real_of(f, "FRICD"), 0.5, k10ColumnTolerance);
        EXPECT_EQ(real_of(f, "DC"), 0.0);
        EXPECT_EQ(f.at("NCRB"), "");
        EXPECT_EQ(real_of(f, "BT"), 0.0);
        EXPECT_EQ(real_of(f, "DT"), 1e20);
      } else if (keyword == "*CONTROL_TERMINATION") {
        EXPECT_EQ(real_of(f, "ENDTIM"), 0.0);
        for (const char* blank : {"ENDCYC", "DTMIN", "ENDENG", "ENDMAS", "NOSOL"}) EXPECT_EQ(f.at(blank), "") << blank;
      } else if (keyword == "*CONTROL_TIMESTEP") {
        EXPECT_NEAR(real_of(f, "DTINIT"), dt, k10ColumnTolerance * dt);
        EXPECT_EQ(real_of(f, "TSSFAC"), 0.9);
      } else if (keyword == "*DATABASE_BINARY_D3PLOT") {
        EXPECT_NEAR(real_of(f, "DT"), 100 * dt, k10ColumnTolerance * 100 * dt);
      } else if (keyword == "*DATABASE_GLSTAT") {
        EXPECT_NEAR(real_of(f, "DT"), 100 * dt, k10ColumnTolerance * 100 * dt);
        EXPECT_EQ(integer_of(f, "BINARY"), 1);
      } else if (keyword == "*PART" && k == 1) {
        EXPECT_EQ(integer_of(f, "PID"), (long long)(parts + 1));
        EXPECT_EQ(integer_of(f, "SECID"), 1);
        EXPECT_EQ(integer_of(f, "MID"), (long long)(parts + 1));
        ++parts;
      } else if (keyword == "*PART" && k == 0) {
        EXPECT_EQ(f.at("HEADING"), "species " + config.specimen.grains[parts].material.name);
      } else if (keyword == "*SECTION_SOLID") {
        EXPECT_EQ(integer_of(f, "SECID"), 1);
        EXPECT_EQ(integer_of(f, "ELFORM"), 1);
      } else if (keyword == "*MAT_ELASTIC") {
        const Species& m = config.specimen.grains[materials].material;
        EXPECT_EQ(integer_of(f, "MID"), (long long)(materials + 1));
        EXPECT_NEAR(real_of(f, "RO"), m.density_kg_m3, k10ColumnTolerance * m.density_kg_m3);
        EXPECT_NEAR(real_of(f, "E"), m.youngs_modulus_Pa, k10ColumnTolerance * m.youngs_modulus_Pa);
        EXPECT_NEAR(real_of(f, "PR"), m.poisson_ratio, k10ColumnTolerance * m.poisson_ratio);
        ++materials;
      } else if (keyword == "*NODE") {
        const std::size_t i = nodes++;
        EXPECT_EQ(integer_of(f, "NID"), (long long)(i + 1));
        EXPECT_NEAR(real_of(f, "X"), p.x[i], k16ColumnTolerance * std::abs(p.x[i]));
        EXPECT_NEAR(real_of(f, "Y"), p.y[i], k16ColumnTolerance * std::abs(p.y[i]));
        EXPECT_NEAR(real_of(f, "Z"), p.z[i], k16ColumnTolerance * std::abs(p.z[i]));
      } else if (keyword == "*ELEMENT_DISCRETE_SPHERE") {
        const std::size_t i = spheres++;
        const double r = p.radius_m[i];
        const double m = config.specimen.grains[p.species[i]].material.density_kg_m3 * 4.0 / 3.0 * M_PI * r * r * r;
        EXPECT_EQ(integer_of(f, "NID"), (long long)(i + 1));
        EXPECT_EQ(integer_of(f, "PID"), (long long)(p.species[i] + 1));
        EXPECT_NEAR(real_of(f, "MASS"), m, k10ColumnTolerance * m);
        EXPECT_NEAR(real_of(f, "INERTIA"), 0.4 * m * r * r, k10ColumnTolerance * 0.4 * m * r * r);
        EXPECT_NEAR(real_of(f, "RADIUS"), r, k10ColumnTolerance * r);
      }
    }
  }
  EXPECT_EQ(parts, 2u);
  EXPECT_EQ(materials, 2u);
  EXPECT_EQ(nodes, p.size());
  EXPECT_EQ(spheres, p.size());
  EXPECT_EQ(seen["*CONTROL_DISCRETE_ELEMENT"], 1);
  EXPECT_EQ(seen["*NODE"], 1);
  if (::testing::Test::HasFailure()) std::cout << text.substr(0, 3000);
}

TEST(LsdynaDeck, RefusesWhatOneControlCardCannotHold) {
  const lab::LabConfig config = lab::parse_lab_config(kBinary, "binary.json");
  // Another friction for one pair: LS-DYNA's card holds one for the model.
  lab::LabConfig mixed = config;
  mixed.test.pair_coefficients[1].mu_sliding = 0.6;
  mixed.test.pair_coefficients[2].mu_sliding = 0.6;
  try {
    decks::lsdyna_coefficients(mixed, mixed.test);
    ADD_FAILURE() << "unlike pairs were written as one";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("binary.json: species pair big-small"), std::string::npos) << e.what();
  }
  lab::LabConfig lammps = config;
  lammps.law.dialect = Dialect::kLammps;
  EXPECT_THROW(decks::lsdyna_coefficients(lammps, lammps.test), std::invalid_argument);
  lab::LabConfig hertz = config;
  hertz.law.normal_law = NormalLaw::kHertzMindlin;
  EXPECT_THROW(decks::lsdyna_coefficients(hertz, hertz.test), std::invalid_argument);
  // The triaxial deck refuses the same laws before it carves anything.
  EXPECT_THROW(decks::triaxial_deck("lsdyna", lammps, lab::Specimen{}), std::invalid_argument);
}

TEST(KeywordFields, RealsKeepTheDigitsTheirColumnsHoldAndNeverSpill) {
  EXPECT_EQ(decks::real_field(0.0025, 10, "R"), "    0.0025");
  EXPECT_EQ(decks::real_field(1e20, 10, "DT"), "      1e20");
  EXPECT_EQ(decks::real_field(7, 10, "X"), "        7.");
  EXPECT_EQ(decks::real_field(1.7343557e-4, 10, "M"), "1.73436e-4");  // compact exponent: 6 digits, not 5
  EXPECT_EQ(decks::real_field(-1.23456789e-12, 10, "X").size(), 10u);
  EXPECT_NEAR(std::stod(decks::real_field(-1.23456789e-12, 10, "X")), -1.23456789e-12, 5e-4 * 1.23456789e-12);
  EXPECT_EQ(decks::real_field(0.0123456789012345, 16, "X"), "0.01234567890123");
  EXPECT_THROW(decks::real_field(std::nan(""), 10, "X"), std::invalid_argument);
  EXPECT_EQ(decks::integer_field(12345678, 8, "NID"), "12345678");
  EXPECT_THROW(decks::integer_field(123456789, 8, "NID"), std::invalid_argument);
  EXPECT_EQ(decks::text_field("abc", 5), "abc  ");
}

}  // namespace
}  // namespace soilunit
