// Speed-against-error study of the periodic triaxial programme (issue 5):
// the same material tested at several numerical settings (specimen size,
// shearing rate, time-step factor, local damping), each on several seeds, and
// every result compared with the finest setting.
//
// The finest setting is the most particles, the slowest rate, the smallest
// time-step factor and the least damping listed. Its seed-to-seed spread is
// the noise floor: an error below it is not a measured error at all.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "lab/lab_config.hpp"

namespace soilunit::lab {

/// One numerical setting of the programme. The material and the stage
/// parameters stay those of the config.
struct StudySetting {
  std::uint64_t particles = 0;
  double inertial_number = 0;   ///< shearing rate, as the inertial number at the confinement
  double time_step_factor = 0;  ///< dt = factor * dt_c (both stages)
  double local_damping = 0;     ///< Cundall local damping of the test stage (the packing keeps the config's)
  bool operator==(const StudySetting&) const = default;
};

/// The values each knob takes. An empty list means "the config's value".
struct StudySweep {
  std::vector<std::uint64_t> particles;
  std::vector<double> inertial_number;
  std::vector<double> time_step_factor;
  std::vector<double> local_damping;
};

enum class StudyDesign {
  kOneAtATime,  ///< the finest setting, then each knob varied alone from it
  kFull,        ///< every combination
};

/// Reads "particles=500,1000,rate=5e-4,1e-3,dt_factor=0.2,damping=0": a
/// name starts a knob, bare values add to the last one (`rate` is the
/// shearing inertial number). Several texts add up. Bad names or values:
/// InputError naming the option, the value and what is allowed.
StudySweep parse_sweep(const std::vector<std::string>& texts);

/// The config's values fill the empty lists.
StudySweep complete_sweep(StudySweep sweep, const LabConfig& config);
StudySetting finest_setting(const StudySweep& sweep);
/// The settings to run, the finest first, none repeated.
std::vector<StudySetting> study_settings(const StudySweep& sweep, StudyDesign design);

/// `config` at `setting`, packed from `seed`.
LabConfig config_at(const LabConfig& config, const StudySetting& setting, std::uint64_t seed);

/// One programme (pack + every confinement) at one setting and seed.
struct StudyRun {
  StudySetting setting;
  std::uint64_t seed = 0;
  bool stable = true;      ///< false: the run blew up (see error)
  std::string error;
  double phi_peak_deg = 0;  ///< K_f line over the confinements
  double phi_cv_deg = 0;
  double e0 = 0;                       ///< packed void ratio
  std::vector<double> q_peak_Pa;       ///< per confinement
  double max_inertial_number = 0;
  double pack_wall_s = 0, test_wall_s = 0;
  std::uint64_t steps = 0;  ///< packing + consolidation + shearing
};

/// Errors of a setting's seed-mean against the finest setting's seed-mean.
struct StudyRow {
  StudySetting setting;
  int seeds = 0, unstable = 0;
  double phi_peak_deg = 0, phi_cv_deg = 0, e0 = 0, q_peak_Pa = 0;  ///< means (q_peak: over confinements too)
  double wall_s = 0;                                               ///< mean per seed, packing included
  double error_phi_peak_deg = 0, error_phi_cv_deg = 0, error_e0 = 0;
  double error_q_peak_pct = 0;  ///< mean |relative error| over confinements
  double max_inertial_number = 0;
};

struct NoiseFloor {
  int seeds = 0;
  double phi_peak_deg = 0, phi_cv_deg = 0, e0 = 0, q_peak_pct = 0;  ///< sample std dev over seeds
};

struct StudySummary {
  std::vector<StudyRow> rows;  ///< rows[0]: the finest setting
  NoiseFloor noise;
};

/// Summarises runs (grouped by setting, in the order of `settings`).
/// settings[0] is the reference.
StudySummary summarise_study(const std::vector<StudySetting>& settings, const std::vector<StudyRun>& runs);

/// Runs one setting on one seed; a SimulationError becomes stable = false.
/// A packed specimen depends on (particles, time-step factor, seed) only, so
/// callers may pass a cache to reuse it across rates and damping values.
struct PackCache;
StudyRun run_study_point(const LabConfig& config, const StudySetting& setting, std::uint64_t seed,
                         PackCache* cache = nullptr);

struct PackCache {
  struct Entry {
    StudySetting key;  ///< inertial_number and local_damping zeroed
    std::uint64_t seed = 0;
    Specimen specimen;
    double void_ratio = 0, wall_s = 0;
    std::uint64_t steps = 0;
  };
  std::vector<Entry> entries;
};

}  // namespace soilunit::lab
