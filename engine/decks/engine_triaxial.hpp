// The periodic triaxial test of a lab config run by another engine
// (docs/decks.md): write the deck, run each confinement, read the curves
// back and measure them exactly as soilunit measures its own
// (lab::test_properties, lab::combine).
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "decks/engine_curve.hpp"
#include "decks/engine_process.hpp"
#include "lab/lab_config.hpp"
#include "lab/macro_properties.hpp"
#include "lab/specimen.hpp"

namespace soilunit::decks {

/// An engine that is missing, rejected its deck, diverged or stopped early;
/// what() names the engine, the input and the engine's own last error line.
class EngineRunError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct EngineTriaxialResult {
  std::vector<lab::TestProperties> tests;  ///< per confinement, the config's order
  std::vector<double> void_ratio0;         ///< e0 after consolidation, per confinement
  std::vector<EngineTriaxialCurve> curves;
  lab::CombinedProperties combined;
  std::string version;
  double wall_s = 0;  ///< the engine's runs
  std::string deck_text;  ///< every file's name and text, in order (what a deck hash is of)
};

/// EngineRunError unless the program (and mpirun, for ranks > 1) is on PATH.
void require_engine(const EngineProgram& program);

/// std::invalid_argument unless the config's triaxial test has a LAMMPS
/// deck (periodic cell, a law LAMMPS can express): checked before any run.
void require_lammps_triaxial(const lab::LabConfig& config);

/// Writes lammps_triaxial_deck(config, specimen) into `dir` and runs it.
EngineTriaxialResult run_engine_triaxial(const EngineProgram& program, const lab::LabConfig& config,
                                         const lab::Specimen& specimen, const std::filesystem::path& dir);

}  // namespace soilunit::decks
