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

/// std::invalid_argument unless the config's triaxial test has a deck for
/// the engine ("lammps", "liggghts": a periodic cell, a law the engine can
/// express): checked before any run.
void require_triaxial_deck(const std::string& engine, const lab::LabConfig& config);

/// The engine's triaxial deck: the periodic cell for lammps and liggghts
/// (lammps_triaxial_deck, liggghts_triaxial_deck), the membrane apparatus
/// for lsdyna, which has no periodic boundary for spheres
/// (lsdyna_triaxial_deck).
EngineDeck triaxial_deck(const std::string& engine, const lab::LabConfig& config, const lab::Specimen& specimen);
/// The engine's specimen deck ("lammps", "liggghts", "lsdyna").
EngineDeck specimen_deck(const std::string& engine, const lab::LabConfig& config, const lab::Specimen& specimen);

/// Writes triaxial_deck(program.engine, config, specimen) into `dir` and runs it.
EngineTriaxialResult run_engine_triaxial(const EngineProgram& program, const lab::LabConfig& config,
                                         const lab::Specimen& specimen, const std::filesystem::path& dir);

}  // namespace soilunit::decks
