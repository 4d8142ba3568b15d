// Lab-test config files: the specimen, the packing stage and the test stage
// of a laboratory test, in one JSON document (schema in configs/README.md,
// "Laboratory tests"). Checked like scene files (io/json_reader.hpp): every
// key known, every value range checked, errors name file, key and value.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "core/simulation.hpp"
#include "lab/periodic_tests.hpp"
#include "lab/specimen.hpp"

namespace soilunit::lab {

/// Contact parameters and options of one stage (packing or test).
struct StageModel {
  std::vector<PairCoefficients> pair_coefficients;  ///< species^2, row-major
  double local_damping = 0;                         ///< Cundall non-viscous damping, reported when used
};

struct LabConfig {
  std::string source;  ///< the file name, for messages and provenance
  SpecimenSpec specimen;
  ContactLawOptions law;
  double time_step_factor = kDefaultTimeStepFactor;
  VoidRatioBounds bounds;

  StageModel packing;
  CompressionSettings packing_compression;  ///< pressure_Pa: the packing pressure

  StageModel test;
  std::vector<double> confining_Pa = {70e3, 140e3};
  CompressionSettings consolidation;  ///< pressure_Pa set per confinement
  TriaxialSettings triaxial;          ///< confining_Pa set per confinement

  std::vector<Species> species() const;
  /// A simulation model for one stage on this config's species and law.
  SimModel model_for(const StageModel& stage) const;
};

LabConfig load_lab_config(const std::filesystem::path& path);
LabConfig parse_lab_config(const std::string& json_text, const std::string& source);

}  // namespace soilunit::lab
