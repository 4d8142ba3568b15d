#include "library.hpp"

#include "core/version.hpp"
#include "fault_points.hpp"

#include <chrono>
#include <cstdio>
#include <ctime>
#include <thread>

namespace soilunit::library {
namespace {

/// Migration k brings a file from user_version k to k + 1.
const char* const kMigrations[] = {
    R"sql(
CREATE TABLE campaigns (
  id INTEGER PRIMARY KEY,
  name TEXT NOT NULL,
  target_hash TEXT NOT NULL UNIQUE,
  target_json TEXT NOT NULL,
  status TEXT NOT NULL,
  soilunit_version TEXT NOT NULL,
  git_commit TEXT NOT NULL,
  created_at TEXT NOT NULL
);
CREATE TABLE evaluations (
  id INTEGER PRIMARY KEY,
  campaign_id INTEGER NOT NULL REFERENCES campaigns(id) ON DELETE CASCADE,
  stage TEXT NOT NULL,
  params_key TEXT NOT NULL,
  params_json TEXT NOT NULL,
  results_json TEXT NOT NULL,
  objective REAL NOT NULL,
  status TEXT NOT NULL,
  particles INTEGER NOT NULL,
  steps INTEGER NOT NULL,
  wall_s REAL NOT NULL,
  threads INTEGER NOT NULL,
  created_at TEXT NOT NULL,
  UNIQUE (campaign_id, stage, params_key)
);
CREATE TABLE soil_units (
  id INTEGER PRIMARY KEY,
  campaign_id INTEGER REFERENCES campaigns(id) ON DELETE SET NULL,
  source TEXT NOT NULL,
  density_state TEXT,
  psd TEXT,
  relative_density_pct REAL,
  void_ratio REAL,
  phi_peak_deg REAL,
  phi_cv_deg REAL,
  row_json TEXT NOT NULL,
  created_at TEXT NOT NULL
);
CREATE INDEX soil_units_state ON soil_units (density_state, psd);
CREATE TABLE curves (
  id INTEGER PRIMARY KEY,
  soil_unit_id INTEGER NOT NULL REFERENCES soil_units(id) ON DELETE CASCADE,
  confining_Pa REAL NOT NULL,
  series_json TEXT NOT NULL
);
)sql",
    // 1 -> 2: cross-checks of soil units in other engines (issue 22).
    R"sql(
CREATE TABLE crosschecks (
  id INTEGER PRIMARY KEY,
  soil_unit_id INTEGER NOT NULL REFERENCES soil_units(id) ON DELETE CASCADE,
  engine TEXT NOT NULL,
  engine_version TEXT NOT NULL,
  deck_hash TEXT NOT NULL,
  delta_phi_peak_deg REAL NOT NULL,
  delta_phi_cv_deg REAL NOT NULL,
  delta_e0 REAL NOT NULL,
  wall_s REAL NOT NULL,
  result_json TEXT NOT NULL,
  soilunit_version TEXT NOT NULL,
  git_commit TEXT NOT NULL,
  created_at TEXT NOT NULL
);
CREATE INDEX crosschecks_unit ON crosschecks (soil_unit_id, engine);
)sql",
    // 2 -> 3: a campaign is run by one process at a time (issue 23).
    R"sql(
CREATE TABLE campaign_locks (
  campaign_id INTEGER PRIMARY KEY REFERENCES campaigns(id) ON DELETE CASCADE,
  pid INTEGER NOT NULL,
  host TEXT NOT NULL,
  process_start TEXT NOT NULL,
  taken_at TEXT NOT NULL
);
)sql",
    // 3 -> 4: a soil unit's parameters rerun on the full-size REV (issue 24).
    R"sql(
CREATE TABLE full_size_checks (
  id INTEGER PRIMARY KEY,
  soil_unit_id INTEGER NOT NULL REFERENCES soil_units(id) ON DELETE CASCADE,
  particles INTEGER NOT NULL,
  phi_peak_deg REAL NOT NULL,
  delta_phi_peak_deg REAL NOT NULL,
  wall_s REAL NOT NULL,
  result_json TEXT NOT NULL,
  soilunit_version TEXT NOT NULL,
  git_commit TEXT NOT NULL,
  created_at TEXT NOT NULL
);
CREATE INDEX full_size_checks_unit ON full_size_checks (soil_unit_id);
)sql",
};

std::string now_utc() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buffer;
}

std::optional<double> number_field(const json& row, const char* key) {
  if (row.contains(key) && row[key].is_number()) return row[key].get<double>();
  return std::nullopt;
}

EvaluationRecord read_evaluation(const Statement& s) {
  EvaluationRecord e;
  e.id = s.integer(0), e.campaign_id = s.integer(1), e.stage = s.text(2), e.params_key = s.text(3);
  e.params = json::parse(s.text(4)), e.results = json::parse(s.text(5)), e.objective = s.real(6);
  e.status = s.text(7), e.particles = s.integer(8), e.steps = s.integer(9), e.wall_s = s.real(10);
  e.threads = s.integer(11), e.created_at = s.text(12);
  return e;
}

constexpr const char* kEvaluationColumns =
    "id, campaign_id, stage, params_key, params_json, results_json, objective, status, particles, steps, wall_s, "
    "threads, created_at";

SoilUnitRecord read_unit(const Statement& s) {
  SoilUnitRecord u;
  u.id = s.integer(0);
  if (!s.is_null(1)) u.campaign_id = s.integer(1);
  u.source = s.text(2), u.row = json::parse(s.text(3)), u.created_at = s.text(4);
  return u;
}

}  // namespace

int current_schema_version() { return int(sizeof kMigrations / sizeof kMigrations[0]); }

std::string canonical(const json& value) { return value.dump(); }  // nlohmann objects are key-sorted

std::string crosscheck_summary(const CrosscheckRecord& c) {
  char b[256];
  const std::size_t seeds = c.result.contains("seeds") ? c.result["seeds"].size() : 0;
  std::snprintf(b, sizeof b, ": dphi_peak %+.2f deg, dphi_cv %+.2f deg, de0 %+.4f (%zu seed%s, deck %s)",
                c.delta_phi_peak_deg, c.delta_phi_cv_deg, c.delta_e0, seeds, seeds == 1 ? "" : "s",
                c.deck_hash.c_str());
  return (c.engine_version.empty() ? c.engine : c.engine_version) + b;
}

std::string hash_text(const std::string& text) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) h = (h ^ c) * 1099511628211ull;
  char buffer[17];
  std::snprintf(buffer, sizeof buffer, "%016llx", static_cast<unsigned long long>(h));
  return buffer;
}

Library::Library(const std::string& path) : db_(path) {
  // Another program's database is refused before anything is written to it
  // (the WAL switch below rewrites its header; migrations would add tables).
  // One read transaction: the version and the tables of one snapshot (another
  // opener may be migrating the new file meanwhile).
  {
    std::string tables;
    bool ours = false;
    int version = 0;
    db_.execute("BEGIN");
    try {
      version = schema_version();
      Statement s = db_.prepare("SELECT name FROM sqlite_master WHERE type = 'table' ORDER BY name");
      while (s.step()) {
        tables += (tables.empty() ? "" : ", ") + s.text(0);
        ours = ours || s.text(0) == "campaigns";
      }
    } catch (const LibraryError&) {
      db_.execute("ROLLBACK");
      throw;
    }
    db_.execute("COMMIT");
    // A file with tables but no campaigns table is not a soilunit library,
    // whatever its user_version says (other programs set it too).
    if (!tables.empty() && !ours)
      throw LibraryError(path + ": an SQLite database of another program (tables: " + tables +
                         "), not a soilunit library; give --db a file of its own");
    if (version > current_schema_version())
      throw LibraryError(path + ": library schema version " + std::to_string(version) +
                         " is newer than this soilunit (" + std::to_string(current_schema_version()) +
                         "); upgrade soilunit");
  }
  // Switching a new file to WAL needs an exclusive lock, and SQLite does not
  // call the busy handler for it: while another opener holds the file the
  // pragma fails at once with "database is locked". Retry for up to 10 s.
  for (int attempt = 0;; ++attempt) {
    try {
      db_.execute("PRAGMA journal_mode = WAL");
      break;
    } catch (const LibraryError& e) {
      if (attempt >= 1000 || std::string(e.what()).find("database is locked") == std::string::npos) throw;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  db_.execute("PRAGMA foreign_keys = ON");
  const int have = schema_version();
  if (have > current_schema_version())
    throw LibraryError(path + ": library schema version " + std::to_string(have) + " is newer than this soilunit (" +
                       std::to_string(current_schema_version()) + "); upgrade soilunit");
  while (schema_version() < current_schema_version()) {
    Transaction t(db_);  // BEGIN IMMEDIATE: one migrating process at a time
    // Read again under the write lock: another process opening the same new
    // file may have migrated it meanwhile (seen as "table campaigns already
    // exists" when a reader opened a library its campaign was creating).
    const int v = schema_version();
    if (v >= current_schema_version()) break;
    db_.execute(kMigrations[v]);
    db_.execute("PRAGMA user_version = " + std::to_string(v + 1));
    t.commit();
  }
}

int Library::schema_version() {
  Statement s = db_.prepare("PRAGMA user_version");
  s.step();
  return int(s.integer(0));
}

CampaignRecord Library::open_campaign(const std::string& name, const std::string& target_hash, const json& target) {
  Transaction t(db_);
  {
    Statement s = db_.prepare(
        "INSERT OR IGNORE INTO campaigns (name, target_hash, target_json, status, soilunit_version, git_commit, "
        "created_at) VALUES (?, ?, ?, 'running', ?, ?, ?)");
    s.bind(1, name).bind(2, target_hash).bind(3, canonical(target)).bind(4, std::string(version()));
    s.bind(5, std::string(git_commit())).bind(6, now_utc()).run();
  }
  Statement s = db_.prepare("SELECT id, name, target_hash, target_json, status, created_at FROM campaigns WHERE target_hash = ?");
  s.bind(1, target_hash);
  if (!s.step()) db_.fail("campaign vanished");
  CampaignRecord c{s.integer(0), s.text(1), s.text(2), json::parse(s.text(3)), s.text(4), s.text(5)};
  t.commit();
  return c;
}

bool Library::take_campaign_lock(std::int64_t campaign_id, const ProcessIdentity& me, bool break_lock,
                                 std::optional<ProcessIdentity>* taken_over) {
  Transaction t(db_);  // BEGIN IMMEDIATE: two takers queue here
  Statement s = db_.prepare("SELECT pid, host, process_start, taken_at FROM campaign_locks WHERE campaign_id = ?");
  s.bind(1, campaign_id);
  if (s.step()) {
    ProcessIdentity owner{s.integer(0), s.text(1), s.text(2)};
    const std::string since = s.text(3);
    if (owner.pid == me.pid && owner.host == me.host && owner.start == me.start) return false;  // ours already
    if (break_lock && owner.host == me.host && !provably_gone(owner))
      throw CampaignBusy(db_.path() + ": campaign " + std::to_string(campaign_id) + " is being run by process " +
                         std::to_string(owner.pid) + " on this host (since " + since +
                         "), which is still running; --break-lock takes only a lock held on another host");
    if (!break_lock && !provably_gone(owner))
      throw CampaignBusy(db_.path() + ": campaign " + std::to_string(campaign_id) + " is being run by process " +
                         std::to_string(owner.pid) + " on " + owner.host + " (since " + since +
                         "); wait for it to finish. If that process is gone and ran on another host, rerun with "
                         "--break-lock");
    if (taken_over) *taken_over = owner;
  }
  Statement w = db_.prepare(
      "INSERT OR REPLACE INTO campaign_locks (campaign_id, pid, host, process_start, taken_at) VALUES (?, ?, ?, ?, ?)");
  w.bind(1, campaign_id).bind(2, std::int64_t(me.pid)).bind(3, me.host).bind(4, me.start).bind(5, now_utc()).run();
  t.commit();
  return true;
}

void Library::release_campaign_lock(std::int64_t campaign_id, const ProcessIdentity& me) {
  Statement s = db_.prepare(
      "DELETE FROM campaign_locks WHERE campaign_id = ? AND pid = ? AND host = ? AND process_start = ?");
  s.bind(1, campaign_id).bind(2, std::int64_t(me.pid)).bind(3, me.host).bind(4, me.start).run();
}

std::optional<ProcessIdentity> Library::campaign_lock_owner(std::int64_t campaign_id) {
  Statement s = db_.prepare("SELECT pid, host, process_start FROM campaign_locks WHERE campaign_id = ?");
  s.bind(1, campaign_id);
  if (!s.step()) return std::nullopt;
  return ProcessIdentity{s.integer(0), s.text(1), s.text(2)};
}

void Library::set_campaign_status(std::int64_t id, const std::string& status) {
  Statement s = db_.prepare("UPDATE campaigns SET status = ? WHERE id = ?");
  s.bind(1, status).bind(2, id).run();
}

std::vector<CampaignRecord> Library::campaigns() {
  std::vector<CampaignRecord> out;
  Statement s = db_.prepare("SELECT id, name, target_hash, target_json, status, created_at FROM campaigns ORDER BY id");
  while (s.step()) out.push_back({s.integer(0), s.text(1), s.text(2), json::parse(s.text(3)), s.text(4), s.text(5)});
  return out;
}

std::optional<EvaluationRecord> Library::find_evaluation(std::int64_t campaign_id, const std::string& stage,
                                                         const std::string& params_key) {
  Statement s = db_.prepare(std::string("SELECT ") + kEvaluationColumns +
                            " FROM evaluations WHERE campaign_id = ? AND stage = ? AND params_key = ?");
  s.bind(1, campaign_id).bind(2, stage).bind(3, params_key);
  if (!s.step()) return std::nullopt;
  return read_evaluation(s);
}

std::int64_t Library::store_evaluation(const EvaluationRecord& e) {
  Transaction t(db_);
  Statement s = db_.prepare(
      "INSERT INTO evaluations (campaign_id, stage, params_key, params_json, results_json, objective, status, "
      "particles, steps, wall_s, threads, created_at) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
  s.bind(1, e.campaign_id).bind(2, e.stage).bind(3, e.params_key).bind(4, canonical(e.params));
  s.bind(5, canonical(e.results)).bind(6, e.objective).bind(7, e.status).bind(8, e.particles).bind(9, e.steps);
  s.bind(10, e.wall_s).bind(11, e.threads).bind(12, now_utc()).run();
  const std::int64_t id = db_.last_insert_id();
  fault_point("evaluation-transaction");
  t.commit();
  return id;
}

std::vector<EvaluationRecord> Library::evaluations(std::int64_t campaign_id) {
  std::vector<EvaluationRecord> out;
  Statement s = db_.prepare(std::string("SELECT ") + kEvaluationColumns + " FROM evaluations WHERE campaign_id = ? ORDER BY id");
  s.bind(1, campaign_id);
  while (s.step()) out.push_back(read_evaluation(s));
  return out;
}

std::int64_t Library::store_soil_unit(const SoilUnitRecord& u, const std::vector<CurveRecord>& curves) {
  Transaction t(db_);
  const std::int64_t id = insert_soil_unit(u, curves);
  t.commit();
  return id;
}

std::int64_t Library::store_campaign_soil_unit(const SoilUnitRecord& u, const std::vector<CurveRecord>& curves) {
  if (!u.campaign_id) db_.fail("store_campaign_soil_unit: the unit names no campaign");
  Transaction t(db_);
  // Under the write lock: a unit already stored for the campaign is the
  // campaign's unit; a second is never added.
  Statement existing = db_.prepare("SELECT id FROM soil_units WHERE campaign_id = ? ORDER BY id LIMIT 1");
  existing.bind(1, *u.campaign_id);
  const std::int64_t id = existing.step() ? existing.integer(0) : insert_soil_unit(u, curves);
  Statement status = db_.prepare("UPDATE campaigns SET status = 'done' WHERE id = ?");
  status.bind(1, *u.campaign_id).run();
  fault_point("unit-transaction");
  t.commit();
  return id;
}

std::int64_t Library::insert_soil_unit(const SoilUnitRecord& u, const std::vector<CurveRecord>& curves) {
  Statement s = db_.prepare(
      "INSERT INTO soil_units (campaign_id, source, density_state, psd, relative_density_pct, void_ratio, "
      "phi_peak_deg, phi_cv_deg, row_json, created_at) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
  if (u.campaign_id) s.bind(1, *u.campaign_id);
  else s.bind_null(1);
  s.bind(2, u.source).bind(3, u.row.value("density_state", std::string())).bind(4, u.row.value("psd", std::string()));
  s.bind(5, number_field(u.row, "relative_density_pct")).bind(6, number_field(u.row, "void_ratio"));
  s.bind(7, number_field(u.row, "phi_peak_deg")).bind(8, number_field(u.row, "phi_cv_deg"));
  s.bind(9, canonical(u.row)).bind(10, now_utc()).run();
  const std::int64_t id = db_.last_insert_id();
  for (const CurveRecord& c : curves) {
    Statement cs = db_.prepare("INSERT INTO curves (soil_unit_id, confining_Pa, series_json) VALUES (?, ?, ?)");
    cs.bind(1, id).bind(2, c.confining_Pa).bind(3, canonical(c.series)).run();
  }
  return id;
}

std::vector<SoilUnitRecord> Library::soil_units(const SoilUnitFilter& f) {
  std::string sql = "SELECT id, campaign_id, source, row_json, created_at FROM soil_units WHERE 1 = 1";
  if (f.density_state) sql += " AND density_state = :state";
  if (f.psd) sql += " AND psd = :psd";
  if (f.source) sql += " AND source = :source";
  if (f.phi_min_deg) sql += " AND phi_peak_deg >= :phi_min";
  if (f.phi_max_deg) sql += " AND phi_peak_deg <= :phi_max";
  if (f.d_rel_min_pct) sql += " AND relative_density_pct >= :drel_min";
  if (f.d_rel_max_pct) sql += " AND relative_density_pct <= :drel_max";
  if (f.verified_engine) sql += " AND id IN (SELECT soil_unit_id FROM crosschecks WHERE engine = :engine)";
  sql += " ORDER BY id";
  Statement s = db_.prepare(sql);
  int k = 1;
  if (f.density_state) s.bind(k++, *f.density_state);
  if (f.psd) s.bind(k++, *f.psd);
  if (f.source) s.bind(k++, *f.source);
  if (f.phi_min_deg) s.bind(k++, *f.phi_min_deg);
  if (f.phi_max_deg) s.bind(k++, *f.phi_max_deg);
  if (f.d_rel_min_pct) s.bind(k++, *f.d_rel_min_pct);
  if (f.d_rel_max_pct) s.bind(k++, *f.d_rel_max_pct);
  if (f.verified_engine) s.bind(k++, *f.verified_engine);
  std::vector<SoilUnitRecord> out;
  while (s.step()) out.push_back(read_unit(s));
  return out;
}

std::optional<SoilUnitRecord> Library::soil_unit(std::int64_t id) {
  Statement s = db_.prepare("SELECT id, campaign_id, source, row_json, created_at FROM soil_units WHERE id = ?");
  s.bind(1, id);
  if (!s.step()) return std::nullopt;
  return read_unit(s);
}

std::vector<CurveRecord> Library::curves(std::int64_t soil_unit_id) {
  Statement s = db_.prepare("SELECT confining_Pa, series_json FROM curves WHERE soil_unit_id = ? ORDER BY confining_Pa");
  s.bind(1, soil_unit_id);
  std::vector<CurveRecord> out;
  while (s.step()) out.push_back({s.real(0), json::parse(s.text(1))});
  return out;
}

std::optional<SoilUnitRecord> Library::soil_unit_of_campaign(std::int64_t campaign_id) {
  Statement s = db_.prepare(
      "SELECT id, campaign_id, source, row_json, created_at FROM soil_units WHERE campaign_id = ? ORDER BY id DESC LIMIT 1");
  s.bind(1, campaign_id);
  if (!s.step()) return std::nullopt;
  return read_unit(s);
}

std::int64_t Library::store_crosscheck(const CrosscheckRecord& c) {
  Transaction t(db_);
  Statement s = db_.prepare(
      "INSERT INTO crosschecks (soil_unit_id, engine, engine_version, deck_hash, delta_phi_peak_deg, "
      "delta_phi_cv_deg, delta_e0, wall_s, result_json, soilunit_version, git_commit, created_at) "
      "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
  s.bind(1, c.soil_unit_id).bind(2, c.engine).bind(3, c.engine_version).bind(4, c.deck_hash);
  s.bind(5, c.delta_phi_peak_deg).bind(6, c.delta_phi_cv_deg).bind(7, c.delta_e0).bind(8, c.wall_s);
  s.bind(9, canonical(c.result)).bind(10, std::string(version())).bind(11, std::string(git_commit()));
  s.bind(12, now_utc()).run();
  const std::int64_t id = db_.last_insert_id();
  t.commit();
  return id;
}

std::int64_t Library::store_full_size_check(const FullSizeCheckRecord& c) {
  Transaction t(db_);
  Statement s = db_.prepare(
      "INSERT INTO full_size_checks (soil_unit_id, particles, phi_peak_deg, delta_phi_peak_deg, wall_s, result_json, "
      "soilunit_version, git_commit, created_at) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?)");
  s.bind(1, c.soil_unit_id).bind(2, c.particles).bind(3, c.phi_peak_deg).bind(4, c.delta_phi_peak_deg);
  s.bind(5, c.wall_s).bind(6, canonical(c.result)).bind(7, std::string(version())).bind(8, std::string(git_commit()));
  s.bind(9, now_utc()).run();
  const std::int64_t id = db_.last_insert_id();
  t.commit();
  return id;
}

std::vector<FullSizeCheckRecord> Library::full_size_checks(std::int64_t soil_unit_id) {
  Statement s = db_.prepare(
      "SELECT id, soil_unit_id, particles, phi_peak_deg, delta_phi_peak_deg, wall_s, result_json, created_at "
      "FROM full_size_checks WHERE soil_unit_id = ? ORDER BY id");
  s.bind(1, soil_unit_id);
  std::vector<FullSizeCheckRecord> out;
  while (s.step()) {
    FullSizeCheckRecord c;
    c.id = s.integer(0), c.soil_unit_id = s.integer(1), c.particles = s.integer(2), c.phi_peak_deg = s.real(3);
    c.delta_phi_peak_deg = s.real(4), c.wall_s = s.real(5), c.result = json::parse(s.text(6)), c.created_at = s.text(7);
    out.push_back(std::move(c));
  }
  return out;
}

std::vector<CrosscheckRecord> Library::crosschecks(std::int64_t soil_unit_id) {
  Statement s = db_.prepare(
      "SELECT id, soil_unit_id, engine, engine_version, deck_hash, delta_phi_peak_deg, delta_phi_cv_deg, delta_e0, "
      "wall_s, result_json, created_at FROM crosschecks WHERE soil_unit_id = ? ORDER BY id");
  s.bind(1, soil_unit_id);
  std::vector<CrosscheckRecord> out;
  while (s.step()) {
    CrosscheckRecord c;
    c.id = s.integer(0), c.soil_unit_id = s.integer(1), c.engine = s.text(2), c.engine_version = s.text(3);
    c.deck_hash = s.text(4), c.delta_phi_peak_deg = s.real(5), c.delta_phi_cv_deg = s.real(6);
    c.delta_e0 = s.real(7), c.wall_s = s.real(8), c.result = json::parse(s.text(9)), c.created_at = s.text(10);
    out.push_back(std::move(c));
  }
  return out;
}

std::size_t Library::count_source(const std::string& source) {
  Statement s = db_.prepare("SELECT COUNT(*) FROM soil_units WHERE source = ?");
  s.bind(1, source);
  s.step();
  return std::size_t(s.integer(0));
}

}  // namespace soilunit::library
