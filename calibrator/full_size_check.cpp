#include "full_size_check.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ostream>
#include <stdexcept>

#include "core/error.hpp"
#include "core/memory_budget.hpp"
#include "core/stopwatch.hpp"
#include "core/text_format.hpp"
#include "core/types.hpp"
#include "crosscheck.hpp"
#include "evaluation_results.hpp"
#include "lab/lab_program.hpp"

namespace soilunit::calibrator {
namespace {

using nlohmann::json;

double number_or_nan(const json& row, const char* key) {
  return row.contains(key) && row[key].is_number() ? row[key].get<double>() : std::nan("");
}

/// Mean of field `key` over the per-seed results.
double mean_of(const std::vector<json>& runs, const char* key) {
  double sum = 0;
  for (const json& r : runs) sum += r[key].get<double>();
  return sum / double(runs.size());
}

}  // namespace

std::uint64_t report_rev_particles(const lab::SpecimenSpec& specimen, double void_ratio) {
  const double volume_m3 = kPi * 0.25 * kReportRevDiameter_m * kReportRevDiameter_m * kReportRevHeight_m;
  const double solids_m3 = volume_m3 / (1 + void_ratio);
  // Spheres per solid volume: sum over classes of fraction / grain volume.
  double fraction_sum = 0, per_m3 = 0;
  for (const lab::GrainClass& g : specimen.grains) fraction_sum += g.volume_fraction;
  for (const lab::GrainClass& g : specimen.grains)
    per_m3 += (g.volume_fraction / fraction_sum) / (4.0 / 3.0 * kPi * g.radius_m * g.radius_m * g.radius_m);
  return std::uint64_t(std::llround(solids_m3 * per_m3));
}

library::FullSizeCheckRecord full_size_check(library::Library& library, std::int64_t soil_unit_id,
                                             const FullSizeOptions& options, std::ostream& log) {
  SoilUnitLab made = soil_unit_lab(library, soil_unit_id);
  const json& row = made.unit.row;
  const double row_e = number_or_nan(row, "void_ratio");
  for (const char* key : {"void_ratio", "phi_peak_deg"})
    if (!std::isfinite(number_or_nan(row, key)))
      throw std::invalid_argument("soil unit " + std::to_string(soil_unit_id) + " has no " + key +
                                  ": nothing to compare the full-size REV with");
  lab::LabConfig config = made.config;
  config.specimen.particles = options.particles ? options.particles : report_rev_particles(config.specimen, row_e);
  const std::vector<std::uint64_t> seeds =
      options.seeds.empty() ? std::vector<std::uint64_t>{made.target.verification_seeds.front()} : options.seeds;
  // Refused before anything is allocated, as a lab config's count is; over
  // a farm as many specimens as run at once, as if all on this machine.
  const std::uint64_t at_once = std::min<std::uint64_t>(seeds.size(), options.farm ? options.farm->workers() : 1);
  if (const std::string why = particles_beyond_memory(saturating_product(config.specimen.particles, at_once)); !why.empty())
    throw std::invalid_argument("the full-size check of soil unit " + std::to_string(soil_unit_id) +
                                (at_once > 1 ? " (" + std::to_string(at_once) + " specimens at once)" : std::string()) +
                                ": " + why);
  log << "full-size check of soil unit " << soil_unit_id << " (" << row.value("density_state", "?") << ", "
      << row.value("psd", "?") << "): " << config.specimen.particles << " spheres (calibrated on "
      << made.target.lab.specimen.particles << "), " << seeds.size() << " seed(s), " << omp_get_max_threads()
      << " threads\n";
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<EvaluationJob> jobs;
  for (std::size_t k = 0; k < seeds.size(); ++k) {
    EvaluationJob job;
    job.target_text = made.target.canonical_text, job.kind = JobKind::kFullSize, job.packing = made.parameters;
    job.particles = config.specimen.particles, job.seed = seeds[k];
    jobs.push_back(std::move(job));
  }
  std::vector<json> runs;
  auto take = [&](std::size_t k, const EvaluationOutcome& o) {
    if (o.status != "ok")
      throw SimulationError("the full-size check of soil unit " + std::to_string(soil_unit_id) + ", seed " +
                            std::to_string(seeds[k]) + ": " + o.results.value("error", std::string("unstable")));
    json run = o.results;
    run["seed"] = seeds[k], run["wall_s"] = o.wall_s;
    log << "  seed " << seeds[k] << ": e0 " << brief(run["e0"].get<double>(), "%.3f") << ", phi_peak "
        << brief(run["phi_peak_deg"].get<double>(), "%.2f") << " deg, phi_cv " << brief(run["phi_cv_deg"].get<double>(), "%.2f")
        << " deg (" << brief(o.wall_s, "%.0f") << " s)\n";
    runs.push_back(std::move(run));
  };
  LocalFarm local;
  (options.farm ? options.farm : static_cast<EvaluationFarm*>(&local))->run(jobs, take);
  json full = {{"e0", mean_of(runs, "e0")},
               {"D_rel_pct", mean_of(runs, "D_rel_pct")},
               {"phi_peak_deg", mean_of(runs, "phi_peak_deg")},
               {"phi_cv_deg", mean_of(runs, "phi_cv_deg")},
               {"psi_max_deg", mean_of(runs, "psi_max_deg")}};
  json calibration = {{"n_spheres", made.target.lab.specimen.particles},
                      {"e0", row_e},
                      {"D_rel_pct", number_or_nan(row, "relative_density_pct")},
                      {"phi_peak_deg", number_or_nan(row, "phi_peak_deg")},
                      {"phi_cv_deg", number_or_nan(row, "phi_cv_deg")},
                      {"psi_max_deg", number_or_nan(row, "psi_max_deg")}};
  json q_full = json::object(), q_row = json::object();
  for (double sigma3 : config.confining_Pa) {
    const std::string key = brief(sigma3, "%.0f");
    double sum = 0;
    for (const json& r : runs) sum += r["tests"][key]["q_peak_Pa"].get<double>();
    q_full[key] = sum / double(runs.size());
    q_row[key] = row.contains("q_peak_Pa") && row["q_peak_Pa"].contains(key) ? row["q_peak_Pa"][key] : json(nullptr);
  }
  full["q_peak_Pa"] = q_full, calibration["q_peak_Pa"] = q_row;
  json delta = json::object();
  for (const char* key : {"e0", "D_rel_pct", "phi_peak_deg", "phi_cv_deg", "psi_max_deg"})
    delta[key] = full[key].get<double>() - calibration[key].get<double>();

  library::FullSizeCheckRecord c;
  c.soil_unit_id = soil_unit_id;
  c.particles = std::int64_t(config.specimen.particles);
  c.phi_peak_deg = full["phi_peak_deg"].get<double>();
  c.delta_phi_peak_deg = delta["phi_peak_deg"].get<double>();
  c.wall_s = seconds_since(t0);
  c.result = {{"particles", config.specimen.particles}, {"seeds", seeds},       {"runs", runs},
              {"full_size", full},                      {"calibration_size", calibration}, {"delta", delta},
              {"parameters", made.parameters},          {"threads", omp_get_max_threads()}};
  c.id = library.store_full_size_check(c);
  return c;
}

std::string full_size_summary(const library::FullSizeCheckRecord& c) {
  const json& f = c.result["full_size"];
  const json& k = c.result["calibration_size"];
  const json& d = c.result["delta"];
  std::string seeds;
  for (const json& s : c.result["seeds"]) seeds += (seeds.empty() ? "" : ", ") + std::to_string(s.get<std::uint64_t>());
  auto one = [&](const char* key, const char* label, const char* format, const char* unit) {
    return std::string(label) + " " + brief(f[key].get<double>(), format) + unit + " (row " +
           (k[key].is_number() ? brief(k[key].get<double>(), format) : std::string("-")) + ", " +
           (d[key].is_number() ? brief(d[key].get<double>(), (std::string("%+") + (format + 1)).c_str()) : std::string("-")) +
           ")";
  };
  return std::to_string(c.particles) + " spheres (seed" + (c.result["seeds"].size() > 1 ? "s " : " ") + seeds + "): " +
         one("phi_peak_deg", "phi_peak", "%.2f", " deg") + ", " + one("phi_cv_deg", "phi_cv", "%.2f", " deg") + ", " +
         one("e0", "e0", "%.3f", "") + ", " + one("D_rel_pct", "D_rel", "%.1f", "%") + "; " +
         brief(c.wall_s, "%.0f") + " s";
}

}  // namespace soilunit::calibrator
