// Lab-test config files: the specimen, the packing stage and the test stage
// of a laboratory test, in one JSON document (schema in configs/README.md,
// "Laboratory tests"). Checked like scene files (io/json_reader.hpp): every
// key known, every value range checked, errors name file, key and value.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "lab/deposition.hpp"
#include "lab/direct_shear.hpp"
#include "lab/membrane_triaxial.hpp"
#include "lab/periodic_tests.hpp"
#include "lab/specimen.hpp"
#include "step/simulation.hpp"

namespace soilunit::lab {

/// Contact parameters and options of one stage (packing or test).
struct StageModel {
  std::vector<PairCoefficients> pair_coefficients;  ///< species^2, row-major (the lsdyna dialect)
  std::vector<DialectPairParameters> dialect_pairs;  ///< species^2, row-major, under another dialect
  double local_damping = 0;                         ///< Cundall non-viscous damping, reported when used
};

/// How the specimen is made: isotropic compression in a periodic cell (the
/// calibration default, no walls) or gravity deposition into a rigid cylinder
/// (the report's funnel packing; direct shear specimens).
enum class PackingMethod { kIsotropicPeriodic, kGravityCylinder };

enum class TriaxialApparatus { kPeriodicCell, kMembrane };
const char* apparatus_name(TriaxialApparatus a);  ///< "periodic_cell" or "membrane"
/// The test's name in a summary's or a library row's provenance:
/// "triaxial_periodic" or "triaxial_membrane".
const char* triaxial_test_name(TriaxialApparatus a);

struct LabConfig {
  std::string source;  ///< the file name, for messages and provenance
  SpecimenSpec specimen;
  ContactLawOptions law;
  double time_step_factor = kDefaultTimeStepFactor;
  VoidRatioBounds bounds;

  StageModel packing;
  PackingMethod packing_method = PackingMethod::kIsotropicPeriodic;
  CompressionSettings packing_compression;  ///< isotropic: pressure_Pa is the packing pressure
  CylinderContainer container;              ///< gravity_cylinder: the vessel (and the shear box)
  DepositionSettings deposition;            ///< gravity_cylinder: gravity and the stop rule

  StageModel test;
  std::vector<double> confining_Pa = {70e3, 140e3};
  CompressionSettings consolidation;  ///< pressure_Pa set per confinement
  TriaxialSettings triaxial;          ///< confining_Pa set per confinement
  bool has_triaxial = false;          ///< the file has a "triaxial" section
  /// The triaxial apparatus: the wall-free periodic cell (the calibration
  /// default) or plates and a bonded-sphere membrane (membrane_triaxial.hpp).
  TriaxialApparatus apparatus = TriaxialApparatus::kPeriodicCell;
  MembraneTriaxialSettings membrane;  ///< apparatus kMembrane only

  bool has_direct_shear = false;      ///< the file has a "direct_shear" section (its stage replaces `test`)
  std::vector<double> normal_stress_Pa = {54.5e3, 109e3, 163.5e3};
  DirectShearSettings direct_shear;   ///< normal_stress_Pa set per test

  std::vector<Species> species() const;
  /// A simulation model for one stage on this config's species and law.
  SimModel model_for(const StageModel& stage) const;
};

LabConfig load_lab_config(const std::filesystem::path& path);
LabConfig parse_lab_config(const std::string& json_text, const std::string& source);

}  // namespace soilunit::lab
