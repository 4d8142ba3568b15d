// What one evaluation of a campaign measured, as the JSON the library
// stores and the numbers its goals score: the packing's results, the
// triaxial tests' per-confinement and combined strength, and the objective.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "lab/lab_program.hpp"
#include "target.hpp"

namespace soilunit::calibrator {

/// Measured properties of one evaluation, by goal property name.
using Properties = std::map<std::string, double>;

/// The sum of squared, tolerance-scaled misses over the goals;
/// kUnstablePenalty where a goal's property is missing or not finite.
double objective_of(const std::vector<const Goal*>& goals, const Properties& measured);

/// The packing's results as the library stores them.
nlohmann::json pack_results(const lab::PackResult& r);

struct StrengthOutcome {
  nlohmann::json results;
  std::vector<lab::TriaxialTest> tests;
  std::uint64_t steps = 0;
};

/// Runs the lab's triaxial tests at each confinement on the specimen; with
/// measured curves, also their misfit ("curve_misfit", overall and per test).
StrengthOutcome strength_results(const lab::LabConfig& lab, const lab::Specimen& specimen,
                                 const std::vector<MeasuredCurve>& measured = {});

/// The numbers of a results object, by key.
Properties properties_of(const nlohmann::json& results);

}  // namespace soilunit::calibrator
