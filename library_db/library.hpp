// The soil-unit library: one SQLite file holding calibration campaigns, every
// evaluation they ran, the calibrated soil units and their stress–strain
// curves (docs/physics.md §6, issue 4).
//
// Integrity: WAL journal (readers never block the campaign writing), foreign
// keys on, and every evaluation and every soil unit (with its curves and the
// campaign's status) written in one transaction: a killed process leaves
// each row whole or absent. A campaign is run by one process at a time (its
// lock row, campaign_lock.hpp).
// Schema: versioned by PRAGMA user_version; migrations run in order on open
// (schema.cpp), so an old library file opens in a newer soilunit.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "process_identity.hpp"
#include "sqlite_handle.hpp"

namespace soilunit::library {

using nlohmann::json;

/// Schema version this build writes (and migrates older files to).
int current_schema_version();

struct CampaignRecord {
  std::int64_t id = 0;
  std::string name;
  std::string target_hash;  ///< of the canonical target JSON: the same target resumes the same campaign
  json target;
  std::string status;  ///< "running", "done", "failed" (a verification run became unstable)
  std::string created_at;
};

struct EvaluationRecord {
  std::int64_t id = 0;
  std::int64_t campaign_id = 0;
  std::string stage;       ///< "density", "strength", "verify"
  std::string params_key;  ///< canonical JSON of the parameter point (the cache key)
  json params;
  json results;
  double objective = 0;
  std::string status = "ok";  ///< "ok" or "unstable" (a finite penalty was scored)
  std::int64_t particles = 0;
  std::int64_t steps = 0;
  double wall_s = 0;
  std::int64_t threads = 1;
  std::string created_at;
};

struct CurveRecord {
  double confining_Pa = 0;
  json series;  ///< {"axial_strain": [...], "q_Pa": [...], "volumetric_strain": [...], ...}
};

/// A library row: the fields of report Table 3.4.4.1 (reference/library_table_3_4_4_1.json
/// names them) plus uncertainty and provenance, all in `row`; the columns
/// queries filter on are copied out of it.
struct SoilUnitRecord {
  std::int64_t id = 0;
  std::optional<std::int64_t> campaign_id;
  std::string source;  ///< "soilunit" or "report"
  json row;
  std::string created_at;
};

struct SoilUnitFilter {
  std::optional<std::string> density_state, psd, source;
  std::optional<double> phi_min_deg, phi_max_deg;        ///< on phi_peak_deg
  std::optional<double> d_rel_min_pct, d_rel_max_pct;    ///< on relative_density_pct
  std::optional<std::string> verified_engine;            ///< has a cross-check in this engine ("lammps")
};

/// A soil unit's test rerun in another engine (issue 22): the differences
/// engine - soilunit of the means over the same specimens, and the whole
/// comparison (per seed and confinement) in `result`.
struct CrosscheckRecord {
  std::int64_t id = 0;
  std::int64_t soil_unit_id = 0;
  std::string engine;          ///< "lammps"
  std::string engine_version;  ///< as the engine prints it: "LAMMPS 29 Sep 2021 - Update 2"
  std::string deck_hash;       ///< FNV-1a of every deck file, in order
  double delta_phi_peak_deg = 0, delta_phi_cv_deg = 0, delta_e0 = 0;
  double wall_s = 0;           ///< the engine's runs
  json result;
  std::string created_at;
};

/// A soil unit's parameters rerun on the full-size REV (the report's 100 mm x
/// 200 mm specimen, by solids volume): phi_peak there and its difference from
/// the row's calibration-size value; every property, per seed and
/// confinement, beside the row's in `result`.
struct FullSizeCheckRecord {
  std::int64_t id = 0;
  std::int64_t soil_unit_id = 0;
  std::int64_t particles = 0;
  double phi_peak_deg = 0;
  double delta_phi_peak_deg = 0;  ///< full size - calibration size
  double wall_s = 0;
  json result;
  std::string created_at;
};

/// A campaign another live process is running (its lock, take_campaign_lock).
class CampaignBusy : public LibraryError {
 public:
  using LibraryError::LibraryError;
};

class Library {
 public:
  /// Opens (creating if needed) and migrates the library at `path`.
  explicit Library(const std::string& path);

  int schema_version();
  const std::string& path() const { return db_.path(); }

  /// The campaign with this target hash, or a new one.
  CampaignRecord open_campaign(const std::string& name, const std::string& target_hash, const json& target);
  void set_campaign_status(std::int64_t campaign_id, const std::string& status);
  /// Makes `me` the campaign's one runner (table campaign_locks, one
  /// transaction): true if taken now, false if `me` held it already.
  /// A lock whose owner is provably gone (process_identity.hpp) is taken
  /// over, its owner written to *taken_over; so is any with break_lock.
  /// Otherwise CampaignBusy naming the owner's pid, host and since when.
  bool take_campaign_lock(std::int64_t campaign_id, const ProcessIdentity& me, bool break_lock = false,
                          std::optional<ProcessIdentity>* taken_over = nullptr);
  /// Drops the lock if `me` holds it.
  void release_campaign_lock(std::int64_t campaign_id, const ProcessIdentity& me);
  std::optional<ProcessIdentity> campaign_lock_owner(std::int64_t campaign_id);
  std::vector<CampaignRecord> campaigns();

  std::optional<EvaluationRecord> find_evaluation(std::int64_t campaign_id, const std::string& stage,
                                                  const std::string& params_key);
  /// Stores one evaluation (one transaction); returns its id.
  std::int64_t store_evaluation(const EvaluationRecord& e);
  std::vector<EvaluationRecord> evaluations(std::int64_t campaign_id);

  /// Stores a soil unit and its curves in one transaction; returns its id.
  std::int64_t store_soil_unit(const SoilUnitRecord& unit, const std::vector<CurveRecord>& curves);
  /// A campaign's result: its unit and curves, and the campaign marked
  /// "done", in one transaction. If the campaign has a unit already, that
  /// one's id is returned and nothing is added (a campaign has one unit).
  std::int64_t store_campaign_soil_unit(const SoilUnitRecord& unit, const std::vector<CurveRecord>& curves);
  std::vector<SoilUnitRecord> soil_units(const SoilUnitFilter& filter = {});
  std::optional<SoilUnitRecord> soil_unit(std::int64_t id);
  std::vector<CurveRecord> curves(std::int64_t soil_unit_id);
  /// The soil unit a finished campaign stored (the latest, if several).
  std::optional<SoilUnitRecord> soil_unit_of_campaign(std::int64_t campaign_id);
  /// Stores one cross-check (one transaction); returns its id.
  std::int64_t store_crosscheck(const CrosscheckRecord& c);
  std::vector<CrosscheckRecord> crosschecks(std::int64_t soil_unit_id);
  /// Stores one full-size check (one transaction); returns its id.
  std::int64_t store_full_size_check(const FullSizeCheckRecord& c);
  std::vector<FullSizeCheckRecord> full_size_checks(std::int64_t soil_unit_id);
  /// Soil units already stored from the report (import-reference is idempotent).
  std::size_t count_source(const std::string& source);

 private:
  std::int64_t insert_soil_unit(const SoilUnitRecord& unit, const std::vector<CurveRecord>& curves);
  Connection db_;
};

/// One line for people: "LAMMPS 29 Sep 2021 - Update 2: dphi_peak +0.30 deg,
/// dphi_cv +0.69 deg, de0 -0.0003 (3 seeds)".
std::string crosscheck_summary(const CrosscheckRecord& c);

/// Canonical text of a JSON value (sorted keys, shortest round-trip numbers):
/// equal parameter points give equal keys.
std::string canonical(const json& value);
/// FNV-1a 64-bit hash of a text, as 16 hex digits (config hashes, cache keys).
std::string hash_text(const std::string& text);

}  // namespace soilunit::library
