// Calibration and library commands:
//   soilunit calibrate TARGET.json... [--db FILE] [--threads N] [--dry-run]
//   soilunit query [--db FILE] [--state S] [--psd mono|binary] [--source soilunit|report]
//                  [--phi-min D] [--phi-max D] [--drel-min P] [--drel-max P] [--json]
//   soilunit show ID [--db FILE]
//   soilunit export --format csv|json|markdown|lsdyna|liggghts|lammps [--db FILE] [--out FILE] [filters]
//   soilunit import-reference [--db FILE] [--file TABLE.json]
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <condition_variable>
#include <exception>
#include <functional>
#include <fstream>
#include <iostream>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "full_size_check.hpp"
#include "suggest.hpp"

#include "calibrate_dry_run.hpp"
#include "campaign.hpp"
#include "campaign_lock.hpp"
#include "mpi_campaign.hpp"
#include "prefixed_lines.hpp"
#include "commands.hpp"
#include "option_checks.hpp"
#include "core/error.hpp"
#include "existing_library.hpp"
#include "core/text_format.hpp"
#include "crosscheck.hpp"
#include "decks/engine_triaxial.hpp"
#include "decks/lammps_deck.hpp"
#include "lab/lab_program.hpp"
#include "export/library_export.hpp"
#include "io/output.hpp"
#include "library.hpp"

namespace soilunit {
namespace {

using nlohmann::json;

constexpr const char* kDefaultDb = "soilunit.db";

std::string cell(const json& row, const char* key, const char* format) {
  if (!row.contains(key) || !row[key].is_number()) return "-";
  return brief(row[key].get<double>(), format);
}

/// A dialect row's parameter `key` over its species' self pairs ("0.5/0.3").
std::string self_pairs(const json& row, const char* key) {
  const json& pairs = row["dialect_pairs"];
  const std::size_t n = std::size_t(std::llround(std::sqrt(double(pairs.size()))));
  std::string out;
  for (std::size_t s = 0; s < n; ++s) {
    const json& v = pairs[s * n + s];
    out += (out.empty() ? "" : "/") + (v.contains(key) ? brief(v[key].get<double>(), "%g") : std::string("-"));
  }
  return out.empty() ? "-" : out;
}

/// The query table's friction columns: the report's, or a dialect's own
/// (mu_s and mu_roll of LAMMPS's sub-models; no jamming term there).
std::string first(const json& row, const char* key) {
  if (row.contains("dialect_pairs") && row["dialect_pairs"].is_array()) {
    const std::string k = key;
    return k == "sliding_friction" ? self_pairs(row, "mu_s") : k == "rolling_friction" ? self_pairs(row, "mu_roll") : "-";
  }
  if (!row.contains(key) || !row[key].is_array() || row[key].empty()) return "-";
  std::string out;
  for (const json& v : row[key]) out += (out.empty() ? "" : "/") + brief(v.get<double>(), "%g");
  return out;
}

struct FilterArgs {
  std::string state, psd, source;
  std::optional<double> phi_min, phi_max, drel_min, drel_max;
  std::string verified;

  void add_to(CLI::App* app) {
    app->add_option("--state", state, "density state (loose, loose-medium, medium-mono, ...)");
    app->add_option("--psd", psd, "mono or binary")->check(CLI::IsMember({"mono", "binary"}));
    app->add_option("--source", source, "soilunit or report")->check(CLI::IsMember({"soilunit", "report"}));
    app->add_option("--phi-min", phi_min, "lowest phi_peak [deg]")->check(kFinite);
    app->add_option("--phi-max", phi_max, "highest phi_peak [deg]")->check(kFinite);
    app->add_option("--drel-min", drel_min, "lowest relative density [%]")->check(kFinite);
    app->add_option("--drel-max", drel_max, "highest relative density [%]")->check(kFinite);
    app->add_option("--verified", verified, "only rows cross-checked in this engine (soilunit crosscheck)")
        ->check(CLI::IsMember({"lammps", "liggghts"}));
  }
  library::SoilUnitFilter filter() const {
    library::SoilUnitFilter f;
    if (!state.empty()) f.density_state = state;
    if (!psd.empty()) f.psd = psd;
    if (!source.empty()) f.source = source;
    if (!verified.empty()) f.verified_engine = verified;
    f.phi_min_deg = phi_min, f.phi_max_deg = phi_max, f.d_rel_min_pct = drel_min, f.d_rel_max_pct = drel_max;
    return f;
  }
};

/// With `ranked` (query --near), a distance column first.
void print_table(const std::vector<library::SoilUnitRecord>& units, std::ostream& out,
                 const std::vector<calibrator::RankedUnit>* ranked = nullptr) {
  char line[256];
  if (ranked) out << "distance ";
  std::snprintf(line, sizeof line, "%-4s %-8s %-14s %-6s %7s %6s %8s %6s %10s %10s %10s\n", "id", "source", "state",
                "psd", "D_rel%", "e", "phi_pk", "phi_cv", "mu", "mu_roll", "jamming");
  out << line;
  for (std::size_t k = 0; k < units.size(); ++k) {
    const library::SoilUnitRecord& u = units[k];
    const json& r = u.row;
    if (ranked) {
      std::snprintf(line, sizeof line, "%8.2f ", (*ranked)[k].distance);
      out << line;
    }
    std::snprintf(line, sizeof line, "%-4lld %-8s %-14s %-6s %7s %6s %8s %6s %10s %10s %10s\n",
                  static_cast<long long>(u.id), u.source.c_str(), r.value("density_state", "").c_str(),
                  r.value("psd", "").c_str(), cell(r, "relative_density_pct", "%.1f").c_str(),
                  cell(r, "void_ratio", "%.3f").c_str(), cell(r, "phi_peak_deg", "%.1f").c_str(),
                  cell(r, "phi_cv_deg", "%.1f").c_str(), first(r, "sliding_friction").c_str(),
                  first(r, "rolling_friction").c_str(), first(r, "shear_jamming").c_str());
    out << line;
  }
  out << units.size() << " soil unit" << (units.size() == 1 ? "" : "s") << '\n';
}

/// One target's campaign and the checks it asks for; `options.farm`: where
/// its evaluations are computed (null: here); its lines go to `out`;
/// `campaign_ended` is called once the campaign has returned, before the checks.
void calibrate(const calibrator::Target& target, const std::string& db, bool break_lock,
               const calibrator::CampaignOptions& options, std::ostream& out,
               const std::function<void()>& campaign_ended = {}) {
  library::Library lib(db);
  // The campaign's lock for the whole command, its cross-checks included: a
  // second `calibrate` of the same target waits for none of this, it stops.
  const library::CampaignLock lock(lib, calibrator::open_campaign_of(target, lib).id, break_lock);
  if (const auto& stale = lock.taken_over())
    out << "took over the lock of process " << stale->pid << " on " << stale->host
              << (break_lock ? " (--break-lock)\n" : " (no longer running)\n");
  const calibrator::CampaignResult r = calibrator::run_campaign(target, lib, out, options);
  if (campaign_ended) campaign_ended();
  out << "\nevaluations of campaign " << r.campaign_id << ":\n";
  calibrator::print_evaluation_table(target, lib.evaluations(r.campaign_id), out);
  std::string goals;
  bool all_met = true;
  for (const auto& [name, g] : r.row["goals"].items()) {
    goals += "  " + name + " " + brief(g["measured"].get<double>(), "%.2f") + " (goal " + brief(g["value"].get<double>(), "%g") +
             " +- " + brief(g["tolerance"].get<double>(), "%g") + (g["met"].get<bool>() ? ", met)" : ", MISSED)");
    all_met = all_met && g["met"].get<bool>();
  }
  out << "summary: " << r.computed << " evaluations computed, " << r.served_from_library
            << " served from the library, " << brief(r.wall_s, "%.1f") << " s;" << goals << '\n'
            << (all_met ? "all goals met" : "some goals missed: widen the bounds or raise the budget") << "\n\n"
            << "stored soil unit " << r.soil_unit_id << " in " << db << ":\n";
  print_table({*lib.soil_unit(r.soil_unit_id)}, out);
  // The target's cross-checks, as its last stage: each engine once per row.
  for (const std::string& engine : target.crosscheck_engines) {
    bool done = false;
    for (const library::CrosscheckRecord& c : lib.crosschecks(r.soil_unit_id)) done = done || c.engine == engine;
    if (done) {
      out << "\nsoil unit " << r.soil_unit_id << " is already cross-checked in " << engine << " (show lists it)\n";
      continue;
    }
    calibrator::CrosscheckOptions o;
    o.engine = engine;
    o.work_dir = "crosscheck_unit_" + std::to_string(r.soil_unit_id) + "_" + engine;
    out << '\n';
    const calibrator::CrosscheckOutcome c = calibrator::crosscheck_soil_unit(lib, r.soil_unit_id, o, out);
    out << "  " << c.engine_version << ": dphi_peak " << brief(c.delta_phi_peak_deg, "%+.2f") << " deg, de0 "
              << brief(c.delta_e0, "%+.4f") << "; stored with soil unit " << r.soil_unit_id << "\n";
  }
  // The full-size check the target asks for: once per row.
  if (target.full_size_check) {
    // A check with the settings the target asks for (particles, seeds), if one is stored.
    const calibrator::SoilUnitLab made = calibrator::soil_unit_lab(lib, r.soil_unit_id);
    const std::vector<std::uint64_t> seeds =
        target.full_size_seeds.empty() ? std::vector<std::uint64_t>{target.verification_seeds.front()} : target.full_size_seeds;
    const std::uint64_t particles =
        target.full_size_particles
            ? target.full_size_particles
            : calibrator::report_rev_particles(made.config.specimen, made.unit.row.value("void_ratio", 0.0));
    std::vector<library::FullSizeCheckRecord> done;
    for (const library::FullSizeCheckRecord& c : lib.full_size_checks(r.soil_unit_id))
      if (std::uint64_t(c.particles) == particles && c.result.value("seeds", json::array()) == json(seeds))
        done.push_back(c);
    if (!done.empty()) {
      out << "\nsoil unit " << r.soil_unit_id << " has its full-size check: " << calibrator::full_size_summary(done.back())
                << '\n';
    } else {
      calibrator::FullSizeOptions o;
      o.particles = target.full_size_particles, o.seeds = target.full_size_seeds, o.farm = options.farm;
      out << '\n';
      const library::FullSizeCheckRecord c = calibrator::full_size_check(lib, r.soil_unit_id, o, out);
      out << "  stored with soil unit " << r.soil_unit_id << ": " << calibrator::full_size_summary(c) << '\n';
    }
  }
  out << "\nnext:\n"
            << "  ./build/soilunit show " << r.soil_unit_id << " --db " << db << '\n'
            << "  ./build/soilunit query --db " << db << '\n'
            << "  ./build/soilunit import-reference --db " << db << "   # the report's Table 3.4.4.1 beside yours\n"
            << "  ./build/soilunit export --format markdown --db " << db << '\n';
}

/// Every target is read and checked before the first campaign starts: a bad
/// file among several stops the command with nothing run. The campaigns
/// then run in the order given; a failure stops there, and the same command
/// resumes it (the finished ones report their stored unit).
void calibrate_targets(const std::vector<std::string>& paths, const std::string& db, int threads, bool break_lock,
                       bool dry_run, CampaignRanks& ranks) {
  std::vector<calibrator::Target> targets;
  for (const std::string& path : paths) {
    calibrator::Target t = calibrator::load_target(path);
    for (const calibrator::Target& earlier : targets)
      if (earlier.canonical_text == t.canonical_text)
        throw InputError(path, "", "is the same target as " + earlier.source + " (one campaign): give it once");
    targets.push_back(std::move(t));
  }
  if (dry_run) return print_dry_run(targets, db, threads, std::cout);
  // A cross-check a target asks for must be possible before any campaign spends its budget.
  for (const calibrator::Target& target : targets)
    for (const std::string& engine : target.crosscheck_engines) {
      // The engine would start inside this MPI job's environment.
      if (ranks.size() > 1)
        throw InputError(target.source, "/crosscheck",
                         "\"" + engine + "\" cannot run inside an MPI campaign; leave it out here and run `soilunit "
                         "crosscheck ID --engine " + engine + "` on the stored row without mpirun");
      decks::require_engine(decks::engine_program(engine, 1));
      decks::require_triaxial_deck(engine, target.lab);
    }
  // Each target's campaign row first, in the order given: the same ids
  // whether the campaigns then run one after another or at once. A warm
  // start learns from what was done before the call and from the call's
  // earlier targets, never from its later ones.
  std::vector<calibrator::CampaignOptions> options(targets.size());
  {
    library::Library lib(db);
    std::vector<library::CampaignRecord> records;
    for (const calibrator::Target& target : targets) records.push_back(calibrator::open_campaign_of(target, lib));
    for (std::size_t k = 0; k < targets.size(); ++k)
      for (std::size_t later = k + 1; later < targets.size(); ++later)
        if (records[later].status != "done") options[k].later_targets.insert(records[later].id);
  }
  if (ranks.size() == 1) {
    for (std::size_t k = 0; k < targets.size(); ++k) {
      if (targets.size() > 1)
        std::cout << (k ? "\n" : "") << "== target " << k + 1 << " of " << targets.size() << ": " << targets[k].source << '\n';
      calibrate(targets[k], db, break_lock, options[k], std::cout);
    }
    return;
  }
  // Over MPI the campaigns run at once and share the ranks; a failed one
  // does not stop the others (the same command resumes it). A campaign
  // waits for the earlier targets only where their order shows in the
  // library (its warm start, its unit's id). Their lines are prefixed with
  // the target's place when there are several.
  std::mutex ended_mutex;
  std::condition_variable ended_changed;
  std::vector<bool> ended(targets.size(), false);
  auto end = [&](std::size_t k) {
    {
      const std::lock_guard lock(ended_mutex);
      ended[k] = true;
    }
    ended_changed.notify_all();
  };
  std::vector<std::function<void(calibrator::EvaluationFarm&)>> campaigns;
  for (std::size_t k = 0; k < targets.size(); ++k)
    campaigns.push_back([&, k](calibrator::EvaluationFarm& farm) {
      calibrator::CampaignOptions o = options[k];
      o.farm = &farm;
      o.wait_for_earlier_targets = [&, k] {
        std::unique_lock lock(ended_mutex);
        ended_changed.wait(lock, [&] { return std::all_of(ended.begin(), ended.begin() + std::ptrdiff_t(k), [](bool e) { return e; }); });
      };
      try {
        if (targets.size() == 1) return calibrate(targets[k], db, break_lock, o, std::cout, [&] { end(k); });
        PrefixedLines lines(std::cout, "[" + std::to_string(k + 1) + "] ");
        std::ostream out(&lines);
        out << "== target " << k + 1 << " of " << targets.size() << ": " << targets[k].source << '\n';
        calibrate(targets[k], db, break_lock, o, out, [&] { end(k); });
      } catch (...) {
        end(k);
        throw;
      }
    });
  const std::vector<std::exception_ptr> failures = ranks.run_concurrently(campaigns);
  // The first failure stops the command with its code; the others are said first.
  std::exception_ptr first;
  for (std::size_t k = 0; k < failures.size(); ++k) {
    if (!failures[k]) continue;
    if (!first) {
      first = failures[k];
      continue;
    }
    std::cerr << "target " << k + 1 << " (" << targets[k].source << ") failed too: ";
    exit_code_of(failures[k], &std::cerr);
  }
  if (first) std::rethrow_exception(first);
}

/// Under mpirun, rank 0 runs the campaigns and the other ranks compute the
/// evaluations it sends them (mpi_campaign.hpp); each rank ends with rank
/// 0's exit code.
void calibrate_all(const std::vector<std::string>& paths, const std::string& db, int threads, bool break_lock,
                   bool dry_run) {
  if (threads > 0) omp_set_num_threads(threads);
  CampaignRanks ranks;
  if (ranks.rank() > 0) {
    ranks.require_one_build();
    if (const int code = ranks.serve(); code != kExitOk) throw RankStopped(code);
    return;
  }
  try {
    ranks.require_one_build();
    if (ranks.size() > 1)
      std::cout << "calibrate on " << ranks.size() << " MPI ranks of " << omp_get_max_threads() << " threads; rank 0 "
                << "alone opens " << db << '\n';
    calibrate_targets(paths, db, threads, break_lock, dry_run, ranks);
    ranks.stop_workers(kExitOk);
  } catch (...) {
    if (ranks.size() == 1) throw;
    // The message first: mpirun ends rank 0 as soon as a stopped worker
    // exits non-zero.
    const int code = exit_code_of(std::current_exception(), &std::cerr);
    std::cerr.flush();
    ranks.stop_workers(code);
    throw RankStopped(code);
  }
}

/// One line per confinement: each property's mean +- its spread over the
/// verification seeds, in the units a modeller reads (kPa, MPa, deg).
void print_by_confinement(const json& row) {
  struct Column {
    const char* key;
    const char* label;
    double scale;
    const char* unit;
    const char* format;
  };
  static const Column columns[] = {{"q_peak_Pa", "q_peak", 1e3, " kPa", "%.1f"},
                                   {"q_ultimate_Pa", "q_ult", 1e3, " kPa", "%.1f"},
                                   {"E50_Pa", "E50", 1e6, " MPa", "%.2f"},
                                   {"poisson_ratio", "nu", 1, "", "%.3f"},
                                   {"psi_max_deg", "psi_max", 1, " deg", "%.2f"},
                                   {"phi_cv_deg", "phi_cv", 1, " deg", "%.2f"}};
  const json spread = row.value("uncertainty_std", json::object());
  // Lowest confinement first (the keys sort as text: "140000" before "70000").
  std::vector<std::pair<double, std::string>> order;
  for (const auto& [confinement, values] : row["by_confinement"].items()) order.push_back({std::stod(confinement), confinement});
  std::sort(order.begin(), order.end());
  for (const auto& [pressure_Pa, confinement] : order) {
    const json& values = row["by_confinement"][confinement];
    std::cout << "  at " << brief(pressure_Pa / 1e3, "%g") << " kPa:";
    for (const Column& c : columns) {
      const json& v = values.contains(c.key) ? values[c.key] : json(nullptr);
      std::cout << (&c == columns ? " " : ", ") << c.label << " ";
      if (!v.is_number()) {
        std::cout << "-";
        continue;
      }
      std::cout << brief(v.get<double>() / c.scale, c.format);
      const std::string sd_key = std::string(c.key) + "@" + confinement;
      if (spread.contains(sd_key) && spread[sd_key].is_number())
        std::cout << " +- " << brief(spread[sd_key].get<double>() / c.scale, c.format);
      std::cout << c.unit;
    }
    std::cout << '\n';
  }
}

void show(std::int64_t id, const std::string& db) {
  library::Library lib = existing_library(db);
  const std::optional<library::SoilUnitRecord> u = lib.soil_unit(id);
  if (!u) throw InputError(db, "", "no soil unit with id " + std::to_string(id) + " (see `soilunit query`)");
  std::cout << "soil unit " << u->id << " (" << u->source << ", created " << u->created_at << ")\n";
  for (const auto& [k, v] : u->row.items()) {
    if (k == "provenance" || k == "uncertainty_std" || k == "goals" || k == "by_confinement") continue;
    std::cout << "  " << k << ": " << v.dump() << '\n';
  }
  if (u->row.contains("by_confinement")) print_by_confinement(u->row);
  if (u->row.contains("uncertainty_std")) std::cout << "  uncertainty (std over seeds): " << u->row["uncertainty_std"].dump() << '\n';
  if (u->row.contains("goals")) std::cout << "  goals: " << u->row["goals"].dump() << '\n';
  if (u->row.contains("provenance")) std::cout << "  provenance: " << u->row["provenance"].dump() << '\n';
  for (const library::FullSizeCheckRecord& c : lib.full_size_checks(id))
    std::cout << "  full-size check " << c.id << " (" << c.created_at << "): " << calibrator::full_size_summary(c) << '\n';
  for (const library::CrosscheckRecord& c : lib.crosschecks(id))
    std::cout << "  cross-check " << c.id << " (" << c.created_at << "): " << library::crosscheck_summary(c) << '\n';
  for (const library::CurveRecord& c : lib.curves(id)) {
    const json& s = c.series;
    const std::vector<double> q = s["q_Pa"].get<std::vector<double>>();
    const std::vector<double> ea = s["axial_strain"].get<std::vector<double>>();
    const std::vector<double> ev = s["volumetric_strain"].get<std::vector<double>>();
    std::size_t peak = 0;
    for (std::size_t k = 0; k < q.size(); ++k)
      if (q[k] > q[peak]) peak = k;
    std::cout << "  curve at " << brief(c.confining_Pa / 1e3, "%g") << " kPa: " << q.size() << " points to "
              << brief(100 * ea.back(), "%.1f") << "% axial strain, q_peak " << brief(q[peak] / 1e3, "%.1f") << " kPa at "
              << brief(100 * ea[peak], "%.1f") << "%, final q " << brief(q.back() / 1e3, "%.1f")
              << " kPa, final volumetric strain " << brief(100 * ev.back(), "%.2f") << "%\n";
  }
}

/// `export ID --deck triaxial|specimen --format lammps|liggghts|lsdyna --out DIR`: the
/// row's specimen (packed by soilunit from its target and seed) and test,
/// written whole into DIR or not at all.
void export_deck(library::Library& lib, std::int64_t id, const std::string& deck, const std::string& format,
                 const std::optional<std::uint64_t>& seed, const std::string& out) {
  if (id < 0) throw InputError("", "export", "--deck needs one soil unit: give its ID (see `soilunit query`)");
  if (format != "lammps" && format != "liggghts" && format != "lsdyna")
    throw InputError("", "--format", "\"" + format + "\": --deck writes LAMMPS, LIGGGHTS and LS-DYNA decks (--format "
                     "lammps, liggghts or lsdyna)");
  if (out.empty()) throw InputError("", "--out", "--deck needs --out DIR, the folder the deck is written to");
  calibrator::SoilUnitLab made = calibrator::soil_unit_lab(lib, id);
  made.config.specimen.seed = seed ? *seed : made.target.verification_seeds.front();
  const lab::Specimen specimen = lab::pack_specimen(made.config).specimen;
  decks::EngineDeck d = deck == "triaxial" ? decks::triaxial_deck(format, made.config, specimen)
                                           : decks::specimen_deck(format, made.config, specimen);
  std::string readme = "soilunit soil unit " + std::to_string(id) + " (" + made.unit.row.value("density_state", "?") +
                       ", " + made.unit.row.value("psd", "?") + "), specimen seed " +
                       std::to_string(made.config.specimen.seed) + ", " + std::to_string(specimen.state.particles.size()) +
                       " spheres, for ";
  if (format == "lsdyna") {
    readme += "LS-DYNA (keyword format, fixed 10-column fields; docs/lsdyna_keywords.md gives every field and where "
              "its layout comes from). soilunit cannot run LS-DYNA: the deck is checked field by field, not by a run. ";
    if (d.runs.empty()) {
      readme += "The spheres were packed in a periodic cell and LS-DYNA has no periodic boundary for them: confine "
                "them (rigid shells and *DEFINE_DE_TO_SURFACE_COUPLING) and set ENDTIM before a run:\n"
                "  ls-dyna i=specimen.k\n";
    } else {
      readme += "LS-DYNA has no periodic boundary for spheres, so this is the membrane apparatus: the specimen carved "
                "into a cylinder between rigid plates in a fabric membrane (docs/decks.md, \"LS-DYNA triaxial deck\"). "
                "One run per confinement:\n";
      for (const decks::DeckRun& r : d.runs) readme += "  ls-dyna i=" + r.input + "\n";
      readme += "sigma_1 is the grains' z force on the top plate (demfor) over V/H, sigma_3 the cell pressure; V and "
                "H come from the membrane's nodes in nodout (node set 6).\n";
    }
  } else {
    const bool lammps = format == "lammps";
    const std::string program = lammps ? "lmp" : "liggghts";
    readme += std::string(lammps ? "LAMMPS (29 Sep 2021 or later, GRANULAR package)" : "LIGGGHTS (LIGGGHTS-PUBLIC 3.8.0)") +
              ". Run from this folder:\n";
    if (d.runs.empty()) readme += "  " + program + " -in in.specimen\n";
    for (const decks::DeckRun& r : d.runs)
      readme += "  " + program + " -in " + r.input + " -log " + r.log + "    # writes " + r.curve + "\n";
    if (!d.runs.empty())
      readme += "Curves: step, cell edges lx ly lz [m], virial stresses sxx syy szz [Pa, compression positive]; the "
                "first row is the consolidated state. `soilunit crosscheck " + std::to_string(id) + " --engine " +
                format + "` runs these and compares them with soilunit's own test (docs/decks.md).\n";
  }
  d.files.push_back({"README.txt", readme});
  decks::write_deck(d, out);
  std::cout << "wrote " << d.files.size() << " files to " << out << " (" << deck << " deck of soil unit " << id
            << ", seed " << made.config.specimen.seed << ")\n";
}

void import_reference(const std::string& db, const std::string& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file, "", "cannot open the reference table");
  json table;
  try {
    table = json::parse(in);
  } catch (const json::exception& e) {
    throw InputError(file, "", std::string("malformed JSON: ") + e.what());
  }
  if (!table.contains("rows") || !table["rows"].is_array())
    throw InputError(file, "/rows", "expected the rows of Table 3.4.4.1");
  // Every row whole before any is stored: what the library's readers and
  // exports take from a row, of the kind they take it as.
  for (std::size_t k = 0; k < table["rows"].size(); ++k) {
    const json& row = table["rows"][k];
    const std::string at = "/rows/" + std::to_string(k);
    if (!row.is_object()) throw InputError(file, at, "expected a row object, got " + row.dump());
    for (const char* key : {"density_state", "psd"})
      if (!row.contains(key) || !row[key].is_string())
        throw InputError(file, at + "/" + key, "a row needs \"" + std::string(key) + "\" as text");
    for (const char* key : {"radius_1_m", "young_1_Pa"})
      if (!row.contains(key) || !row[key].is_number() || !(row[key].get<double>() > 0))
        throw InputError(file, at + "/" + key, "a row needs \"" + std::string(key) + "\" as a positive number" +
                                                   (row.contains(key) ? ", got " + row[key].dump() : ""));
  }
  library::Library lib(db);
  if (lib.count_source("report") > 0) {
    std::cout << "the report's Table 3.4.4.1 is already in " << db << " (" << lib.count_source("report")
              << " rows); nothing to do\n";
    return;
  }
  std::size_t n = 0;
  for (json row : table["rows"]) {
    row["provenance"] = {{"source", table.value("source", "report")}, {"file", file}};
    library::SoilUnitRecord u;
    u.source = "report";
    u.row = row;
    lib.store_soil_unit(u, {});
    ++n;
  }
  std::cout << "stored " << n << " rows of the report's Table 3.4.4.1 in " << db << " (source = report)\n";
}

}  // namespace

void register_library_commands(CLI::App& app) {
  {
    struct Args {
      std::vector<std::string> targets;
      std::string db = kDefaultDb;
      int threads = 0;
      bool break_lock = false, dry_run = false;
    };
    auto a = std::make_shared<Args>();
    CLI::App* c = app.add_subcommand("calibrate", "Run (or resume) calibration campaigns into the library: one target after another, or all at once under mpirun");
    c->add_option("target", a->targets, "target files (JSON; see targets/README.md)")->required();
    c->add_flag("--dry-run", a->dry_run,
                "print how many evaluations the targets need at most and their core-hours at the library's past costs; "
                "run and store nothing");
    c->add_option("--db", a->db, "library database (SQLite)")->capture_default_str();
    c->add_option("--threads", a->threads, "OpenMP threads")->check(CLI::Range(1, 1024));
    c->add_flag("--break-lock", a->break_lock,
                "take the campaign's lock from a process on another host that is known to be gone");
    c->callback([a]() { calibrate_all(a->targets, a->db, a->threads, a->break_lock, a->dry_run); });
  }
  {
    struct Args {
      std::string db = kDefaultDb;
      FilterArgs filter;
      bool json_out = false;
      std::vector<double> near;
      double phi_tolerance = 1, d_rel_tolerance = 3;
    };
    auto a = std::make_shared<Args>();
    CLI::App* c = app.add_subcommand("query", "List soil units of the library");
    c->add_option("--db", a->db, "library database")->capture_default_str();
    a->filter.add_to(c);
    c->add_flag("--json", a->json_out, "print JSON instead of a table");
    c->add_option("--near", a->near, "PHI,DREL: rank rows by distance to phi_peak PHI [deg] and D_rel DREL [%]")
        ->delimiter(',')->expected(2)->check(kFinite);
    c->add_option("--phi-tolerance", a->phi_tolerance, "--near: one distance unit of phi_peak [deg]")
        ->capture_default_str()->check(kFinite)->check(CLI::PositiveNumber);
    c->add_option("--drel-tolerance", a->d_rel_tolerance, "--near: one distance unit of D_rel [%]")
        ->capture_default_str()->check(kFinite)->check(CLI::PositiveNumber);
    c->callback([a]() {
      library::Library lib = existing_library(a->db);
      if (!a->near.empty()) {
        const std::vector<calibrator::RankedUnit> ranked = calibrator::rank_units_near(
            lib, a->near[0], a->near[1], a->phi_tolerance, a->d_rel_tolerance, a->filter.filter());
        std::vector<library::SoilUnitRecord> units;
        for (const calibrator::RankedUnit& r : ranked) units.push_back(r.unit);
        if (a->json_out) {
          json out = export_json(units);
          for (std::size_t k = 0; k < ranked.size(); ++k) out[k]["distance"] = ranked[k].distance;
          std::cout << out.dump(2) << '\n';
          return;
        }
        std::cout << "nearest to phi_peak " << brief(a->near[0], "%g") << " deg, D_rel " << brief(a->near[1], "%g")
                  << "% (distance sqrt(dphi^2 / " << brief(a->phi_tolerance, "%g") << "^2 + dD^2 / "
                  << brief(a->d_rel_tolerance, "%g") << "^2)):\n";
        print_table(units, std::cout, &ranked);
        return;
      }
      const auto units = lib.soil_units(a->filter.filter());
      if (a->json_out) std::cout << export_json(units).dump(2) << '\n';
      else print_table(units, std::cout);
    });
  }
  {
    struct Args {
      std::int64_t id = 0;
      std::string db = kDefaultDb;
    };
    auto a = std::make_shared<Args>();
    CLI::App* c = app.add_subcommand("show", "Show one soil unit: parameters, properties, curves");
    c->add_option("id", a->id, "soil unit id (see `soilunit query`)")->required()->check(kRowId);
    c->add_option("--db", a->db, "library database")->capture_default_str();
    c->callback([a]() { show(a->id, a->db); });
  }
  {
    struct Args {
      std::string db = kDefaultDb, format, out, deck;
      std::int64_t id = -1;
      std::optional<std::uint64_t> seed;
      FilterArgs filter;
    };
    auto a = std::make_shared<Args>();
    CLI::App* c = app.add_subcommand("export", "Export soil units as a table or as input for other DEM codes");
    c->add_option("--format", a->format, "csv, json, markdown, lsdyna, liggghts or lammps")
        ->required()
        ->check(CLI::IsMember({"csv", "json", "markdown", "lsdyna", "liggghts", "lammps"}));
    c->add_option("--db", a->db, "library database")->capture_default_str();
    c->add_option("--out", a->out, "output file (default: standard output); with --deck, the deck's folder");
    c->add_option("id", a->id, "one soil unit (instead of filters); needed by --deck")->check(kRowId);
    c->add_option("--deck", a->deck, "a runnable deck of the row's test: triaxial (periodic cell; LS-DYNA: membrane) or specimen")
        ->check(CLI::IsMember({"triaxial", "specimen"}));
    c->add_option("--seed", a->seed, "--deck: the specimen's seed (default: the row's first verification seed)");
    a->filter.add_to(c);
    c->callback([a]() {
      library::Library lib = existing_library(a->db);
      if (!a->deck.empty()) {
        export_deck(lib, a->id, a->deck, a->format, a->seed, a->out);
        return;
      }
      if (a->id >= 0) {
        const std::optional<library::SoilUnitRecord> u = lib.soil_unit(a->id);
        if (!u) throw InputError(a->db, "", "no soil unit with id " + std::to_string(a->id) + " (see `soilunit query`)");
        const std::string text =
            export_units({*u}, a->format, {{u->id, lib.crosschecks(u->id)}}, {{u->id, lib.full_size_checks(u->id)}});
        if (a->out.empty()) std::cout << text;
        else {
          AtomicFile file(a->out);
          file.stream() << text;
          file.commit();
        }
        return;
      }
      const std::vector<library::SoilUnitRecord> units = lib.soil_units(a->filter.filter());
      CrosscheckIndex checks;
      FullSizeIndex full_size;
      for (const library::SoilUnitRecord& u : units) checks[u.id] = lib.crosschecks(u.id), full_size[u.id] = lib.full_size_checks(u.id);
      const std::string text = export_units(units, a->format, checks, full_size);
      if (a->out.empty()) {
        std::cout << text;
      } else {
        AtomicFile file(a->out);
        file.stream() << text;
        file.commit();
      }
    });
  }
  {
    struct Args {
      std::string db = kDefaultDb;
      std::string file = SOILUNIT_SOURCE_DIR "/library_db/reference/library_table_3_4_4_1.json";
    };
    auto a = std::make_shared<Args>();
    CLI::App* c = app.add_subcommand("import-reference", "Store the report's Table 3.4.4.1 as rows with source = report");
    c->add_option("--db", a->db, "library database")->capture_default_str();
    c->add_option("--file", a->file, "the table as JSON")->capture_default_str();
    c->callback([a]() { import_reference(a->db, a->file); });
  }
}

}  // namespace soilunit
