// `soilunit convert`: a target in the report's law rewritten in the lammps
// dialect (calibrator/dialect_conversion_of_target.hpp). Each pair must be
// what contact::lammps_equivalent_of_report gives at the species' radii,
// the free parameters must keep their meaning, and what has no LAMMPS form
// must be refused with its path.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "contact/dialect_conversion.hpp"
#include "core/error.hpp"
#include "dialect_conversion_of_target.hpp"
#include "target.hpp"

namespace soilunit {
namespace {

using nlohmann::json;

json shipped(const std::string& name) {
  std::ifstream in(std::string(SOILUNIT_SOURCE_DIR) + "/targets/" + name);
  return json::parse(in);
}

TEST(Convert, BinaryTargetsPairsAreTheConversionAtEachPairsRadii) {
  const json converted = calibrator::lammps_dialect_of(shipped("medium-binary.json"), "medium-binary.json");
  const calibrator::Target report = calibrator::parse_target(shipped("medium-binary.json").dump(), "medium-binary.json");
  const calibrator::Target lammps = calibrator::parse_target(converted.dump(), "converted.json");
  EXPECT_EQ(lammps.name, "medium-binary-lammps");
  ASSERT_EQ(lammps.free.size(), 1u);
  EXPECT_EQ(lammps.free[0].name, "test.mu_s");
  EXPECT_EQ(lammps.lab.law.dialect, Dialect::kLammps);
  const std::size_t n = 2;
  for (const auto& [r, l] : {std::pair{&report.lab.packing, &lammps.lab.packing}, std::pair{&report.lab.test, &lammps.lab.test}})
    for (std::size_t a = 0; a < n; ++a)
      for (std::size_t b = 0; b < n; ++b) {
        const lab::GrainClass& ga = report.lab.specimen.grains[a];
        const lab::GrainClass& gb = report.lab.specimen.grains[b];
        const contact::LammpsEquivalent e = contact::lammps_equivalent_of_report(
            r->pair_coefficients[a * n + b], ga.material, gb.material, ga.radius_m, gb.radius_m, report.lab.law);
        const DialectPairParameters& d = l->dialect_pairs[a * n + b];
        // Through JSON and back: nlohmann writes the shortest round-trip text.
        EXPECT_EQ(d.normal[0], e.pair.normal[0]) << a << b;
        EXPECT_EQ(d.normal[1], e.pair.normal[1]) << a << b;
        EXPECT_EQ(d.tangential[0], e.pair.tangential[0]) << a << b;
        EXPECT_EQ(d.tangential[1], e.pair.tangential[1]) << a << b;
        EXPECT_EQ(d.tangential[2], e.pair.tangential[2]) << a << b;
        EXPECT_EQ(d.rolling[2], r->pair_coefficients[a * n + b].mu_rolling) << a << b;
      }
  // The unlike pair is not LAMMPS's geometric mean of the like ones.
  const auto& t = lammps.lab.test.dialect_pairs;
  EXPECT_NE(t[1].normal[0], std::sqrt(t[0].normal[0] * t[3].normal[0]));
}

TEST(Convert, WhatLammpsCannotExpressIsRefusedWithItsPath) {
  // medium-mono frees mu_sliding with mu_jamming 1: mu_s would be their sum,
  // outside the bounds given for mu_sliding.
  try {
    calibrator::lammps_dialect_of(shipped("medium-mono.json"), "medium-mono.json");
    ADD_FAILURE() << "mu_sliding with jamming became mu_s with the same bounds";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("medium-mono.json: /free/2/name"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("mu_jamming is 1"), std::string::npos) << e.what();
  }
  json no_jamming = shipped("medium-mono.json");
  no_jamming["lab"]["triaxial"]["pair_defaults"]["mu_jamming"] = 0.0;
  try {
    calibrator::lammps_dialect_of(no_jamming, "medium-mono.json");
    ADD_FAILURE() << "mu_jamming has no lammps key";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("medium-mono.json: /free/3/name"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("mu_s = mu_sliding + mu_jamming"), std::string::npos) << e.what();
  }
  json wet = shipped("quickstart.json");
  wet["lab"]["triaxial"]["pair_defaults"]["GAMMA_N_m"] = 0.07;
  wet["lab"]["triaxial"]["pair_defaults"]["VOL"] = 1e-10;
  try {
    calibrator::lammps_dialect_of(wet, "wet.json");
    ADD_FAILURE() << "a capillary bridge has no lammps form";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("wet.json: /lab/triaxial"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("capillary"), std::string::npos) << e.what();
  }
  const json once = calibrator::lammps_dialect_of(shipped("quickstart.json"), "quickstart.json");
  EXPECT_THROW(calibrator::lammps_dialect_of(once, "once.json"), InputError) << "already a dialect";
}

TEST(Convert, ShippedLammpsTargetsAreTheConversionsOfTheReportTargets) {
  // targets/lammps/ holds soilunit convert's output; re-converting must give
  // the same lab sections (a stale copy would calibrate another soil).
  for (const char* name : {"loose.json", "medium-binary.json"}) {
    const json converted = calibrator::lammps_dialect_of(shipped(name), std::string("targets/") + name);
    const json stored = shipped(std::string("lammps/") + name);
    EXPECT_EQ(converted["lab"], stored["lab"]) << name;
    EXPECT_EQ(converted["free"], stored["free"]) << name;
    EXPECT_NO_THROW(calibrator::parse_target(stored.dump(), name));
  }
  EXPECT_NO_THROW(calibrator::parse_target(shipped("lammps/medium-mono.json").dump(), "lammps/medium-mono.json"));
}

}  // namespace
}  // namespace soilunit
