// Cross-checks (issue 22, docs/decks.md): a lab config's periodic triaxial
// test, or a library row's, run by soilunit and by another engine on the
// same specimens, measured alike, and the differences stored with the row.
//
// The specimens are packed by soilunit (a deck carries the packed specimen,
// so both engines start from the same spheres); each engine then
// consolidates and shears them itself. The differences are engine - soilunit
// of the means over the seeds.
#pragma once

#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "lab/lab_config.hpp"
#include "library.hpp"
#include "target.hpp"

namespace soilunit::calibrator {

struct CrosscheckOptions {
  std::string engine = "lammps";
  int ranks = 1;                     ///< > 1: the engine runs under mpirun -np ranks
  std::vector<std::uint64_t> seeds;  ///< empty: the target's verification seeds (a lab config: its own seed)
  std::filesystem::path work_dir;    ///< decks and engine logs, one folder per seed (kept)
};

struct CrosscheckOutcome {
  double delta_phi_peak_deg = 0, delta_phi_cv_deg = 0, delta_psi_max_deg = 0, delta_e0 = 0;
  std::string engine_version;
  std::string deck_hash;
  double engine_wall_s = 0, soilunit_wall_s = 0;
  nlohmann::json result;  ///< per seed and confinement, the means, the costs per particle-step
};

/// Both engines on each seed's specimen of `config`.
CrosscheckOutcome crosscheck_lab(const lab::LabConfig& config, const CrosscheckOptions& options, std::ostream& log);

/// What a calibrated soil unit was measured with: its campaign's target and
/// the lab config with the calibrated parameters applied.
struct SoilUnitLab {
  library::SoilUnitRecord unit;
  Target target;
  std::map<std::string, double> parameters;  ///< by free-parameter name
  lab::LabConfig config;
};
/// std::invalid_argument for a missing row, a row with no campaign (the
/// report's rows) or a campaign with no verification record.
SoilUnitLab soil_unit_lab(library::Library& library, std::int64_t soil_unit_id);

/// A soil unit's campaign target with its calibrated parameters, on its
/// verification seeds (or options.seeds); stored in the library (one
/// transaction, after every run has finished). std::invalid_argument for a
/// row that has no campaign (the report's rows) or no verification record.
CrosscheckOutcome crosscheck_soil_unit(library::Library& library, std::int64_t soil_unit_id,
                                       const CrosscheckOptions& options, std::ostream& log);

}  // namespace soilunit::calibrator
