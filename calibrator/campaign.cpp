#include "campaign.hpp"
#include "core/version.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <functional>
#include <limits>
#include <cmath>
#include <cstdio>
#include <exception>
#include <map>
#include <optional>
#include <ostream>

#include "campaign_lock.hpp"
#include "core/coefficients.hpp"
#include "core/error.hpp"
#include "core/stopwatch.hpp"
#include "core/text_format.hpp"
#include "evaluation_farm.hpp"
#include "evaluation_results.hpp"
#include "fault_points.hpp"
#include "lockstep_searches.hpp"
#include "lab/lab_program.hpp"
#include "suggest.hpp"

namespace soilunit::calibrator {
namespace {

using nlohmann::json;
using clock = std::chrono::steady_clock;

std::string duration_text(double s) {
  const int total = int(std::lround(std::max(0.0, s)));
  char b[32];
  std::snprintf(b, sizeof b, "%d:%02d", total / 60, total % 60);
  return b;
}

class Campaign {
 public:
  Campaign(const Target& t, library::Library& lib, std::ostream& log, const CampaignOptions& options)
      : t_(t), options_(options), lib_(lib), log_(log), start_(clock::now()), record_(open_campaign_of(t, lib)),
        lock_(lib, record_.id), farm_(options.farm ? options.farm : &local_farm_) {
    if (const auto& stale = lock_.taken_over())
      log_ << "  took over the lock of process " << stale->pid << " on " << stale->host << " (no longer running)\n";
  }

  CampaignResult run() {
    log_ << "campaign " << record_.id << " \"" << t_.name << "\" in " << lib_.path() << " (target " << t_.source
         << ", optimizer " << t_.optimizer << ", " << omp_get_max_threads() << " threads)" << std::endl;
    // A stored unit is the campaign's result, whatever its status says (a
    // library written before the unit and its status shared a transaction
    // may hold a unit under "running").
    if (std::optional<library::SoilUnitRecord> unit = lib_.soil_unit_of_campaign(record_.id)) {
      // Finished before: report it instead of storing the same row again.
      if (record_.status != "done") lib_.set_campaign_status(record_.id, "done");
      log_ << "  already finished: soil unit " << unit->id << " (run a changed target for a new campaign)\n";
      CampaignResult r;
      r.campaign_id = record_.id, r.soil_unit_id = unit->id, r.row = unit->row;
      r.served_from_library = lib_.evaluations(record_.id).size();
      r.wall_s = seconds_since(start_);
      return r;
    }
    if (t_.start_from_library) warm_start();
    density_values_ = start_values(Stage::kPacking);
    if (options_.search && !t_.free_in(Stage::kPacking).empty()) density_values_ = optimise(Stage::kPacking);
    strength_values_ = start_values(Stage::kTest);
    if (options_.search && !t_.free_in(Stage::kTest).empty()) strength_values_ = optimise(Stage::kTest);
    CampaignResult r = verify();
    r.campaign_id = record_.id;
    r.computed = computed_, r.served_from_library = served_;
    r.wall_s = seconds_since(start_);
    return r;
  }

 private:
  using Values = std::map<std::string, double>;

  /// "start": "library": the free parameters start from the library's
  /// suggestion for the goals, within its confidence box. The suggestion is
  /// stored as the campaign's first record (stage "warm-start"), so a resumed
  /// campaign starts from the same point whatever the library has learnt since.
  void warm_start() {
    library::EvaluationRecord record;
    if (auto stored = lib_.find_evaluation(record_.id, "warm-start", "{}")) {
      record = *stored;
    } else {
      record.campaign_id = record_.id, record.stage = "warm-start", record.params_key = "{}", record.params = json::object();
      record.threads = omp_get_max_threads();
      if (options_.wait_for_earlier_targets) options_.wait_for_earlier_targets();
      const auto t0 = clock::now();
      SuggestRequest request;
      for (const Goal& g : t_.goals) {
        if (g.property == "phi_peak_deg") request.phi_peak_deg = g.value, request.phi_tolerance_deg = g.tolerance;
        if (g.property == "D_rel_pct") request.d_rel_pct = g.value, request.d_rel_tolerance_pct = g.tolerance;
      }
      request.psd = t_.psd;
      request.group_key = compatibility_key(t_);
      // The coefficients this target fixes stay fixed: the surrogate searches only its free ones.
      request.pinned = full_parameter_point(t_, {});
      for (const FreeParameter& p : t_.free) request.pinned.erase(p.name);
      request.excluded_campaigns = options_.later_targets;
      try {
        record.results = suggestion_json(suggest(lib_, request));
        record.status = "ok";
      } catch (const CannotSuggest& e) {
        record.results = {{"cold_start", e.what()}};
        record.status = "cold";
      }
      record.wall_s = seconds_since(t0);
      record.id = lib_.store_evaluation(record);
    }
    if (record.status != "ok") {
      log_ << "  warm start: the library cannot suggest (" << record.results.value("cold_start", std::string()) <<
              "); starting from the given values\n";
      return;
    }
    const json& r = record.results;
    log_ << "  warm start from the library (campaigns";
    for (const json& id : r["campaign_ids"]) log_ << " " << id.get<std::int64_t>();
    log_ << ", " << r["strength_samples"].get<std::size_t>() << " triaxial evaluations): predicted phi_peak "
         << brief(r["predicted"]["phi_peak_deg"]["mean"].get<double>(), "%.2f") << " +- "
         << brief(r["predicted"]["phi_peak_deg"]["sd"].get<double>(), "%.2f") << " deg, D_rel "
         << brief(r["predicted"]["D_rel_pct"]["mean"].get<double>(), "%.1f") << " +- "
         << brief(r["predicted"]["D_rel_pct"]["sd"].get<double>(), "%.1f") << "%\n";
    for (FreeParameter& p : t_.free) {
      if (!r["parameters"].contains(p.name)) continue;
      // The group's samples may reach past this target's bounds: the start
      // and the box stay inside what the target declared.
      const double start = std::clamp(r["parameters"][p.name].get<double>(), p.lower, p.upper);
      double lo = std::clamp(r["confidence_box"][p.name][0].get<double>(), p.lower, start);
      double hi = std::clamp(r["confidence_box"][p.name][1].get<double>(), start, p.upper);
      // At least a twentieth of the given range around the start: room for
      // the simplex's first steps where the surrogate is sharp.
      const double min_half_width = 0.025 * (p.upper - p.lower);
      lo = std::max(p.lower, std::min(lo, start - min_half_width));
      hi = std::min(p.upper, std::max(hi, start + min_half_width));
      log_ << "    " << p.name << ": start " << brief(start, "%.4g") << " in [" << brief(lo, "%.4g") << ", "
           << brief(hi, "%.4g") << "] (given [" << brief(p.lower, "%g") << ", " << brief(p.upper, "%g") << "])\n";
      p.lower = lo, p.upper = hi, p.start = start;
    }
  }

  Values start_values(Stage stage) const {
    Values v;
    for (const FreeParameter* p : t_.free_in(stage)) v[p->name] = p->start;
    return v;
  }

  /// An evaluation to look up or compute: its stage, its point (the
  /// library's key) and the job that computes it.
  struct Pending {
    std::string stage;
    json point;
    EvaluationJob job;
  };
  struct Evaluated {
    library::EvaluationRecord record;
    json curves;  ///< the job's curves, if it asked for them
  };

  /// A packing with `values` at `seed`.
  Pending density_pending(const Values& values, std::uint64_t seed, const std::string& stage) const {
    EvaluationJob job;
    job.target_text = t_.canonical_text, job.packing = values, job.seed = seed;
    return {stage, json{{"seed", seed}, {"packing", values}}, job};
  }

  /// On the specimen packed with the density stage's values.
  Pending strength_pending(const Values& values, std::uint64_t seed, const std::string& stage,
                           bool curves = false) const {
    EvaluationJob job;
    job.target_text = t_.canonical_text, job.kind = JobKind::kTriaxial, job.packing = density_values_, job.test = values;
    job.seed = seed, job.curves = curves;
    return {stage, json{{"seed", seed}, {"packing", density_values_}, {"test", values}}, job};
  }

  /// Every evaluation of `batch`, in its order: those stored served from the
  /// library, the rest computed on the farm (independent, so in any process)
  /// and stored in the batch's order, each as soon as all before it are.
  /// A job that asks for curves is computed even when its numbers are
  /// stored, since curves are not kept per evaluation (they come out the
  /// same: the objective is deterministic); an unstable one has none.
  /// A point given twice (a seed listed twice) is computed once and served
  /// the second time, as the library would serve it.
  /// `per_seed` (verification: a seed's packing and triaxial): nothing is
  /// stored past the seed of the first unstable run, where a one-process
  /// run, seed by seed, stops; 0: every outcome is stored.
  std::vector<Evaluated> evaluate_all(const std::vector<Pending>& batch, std::size_t per_seed = 0) {
    std::vector<Evaluated> out(batch.size());
    std::vector<std::size_t> to_compute;
    std::vector<bool> store;
    std::vector<EvaluationJob> jobs;
    std::map<std::string, std::size_t> first_of;  // stage and key -> the batch's first place
    std::vector<std::pair<std::size_t, std::size_t>> repeats;  // (place, first place)
    std::size_t store_before = batch.size();
    for (std::size_t k = 0; k < store_before; ++k) {
      const Pending& p = batch[k];
      const std::string key = library::canonical(p.point);
      if (auto [it, fresh] = first_of.emplace(p.stage + "\n" + key, k); !fresh && !p.job.curves) {
        repeats.emplace_back(k, it->second);
        continue;
      }
      if (auto hit = lib_.find_evaluation(record_.id, p.stage, key)) {
        ++served_;
        out[k].record = *hit;
        if (per_seed && hit->status != "ok") store_before = std::min(store_before, (k / per_seed + 1) * per_seed);
        if (!p.job.curves || hit->status != "ok") continue;
        to_compute.push_back(k), store.push_back(false), jobs.push_back(p.job);
        continue;
      }
      to_compute.push_back(k), store.push_back(true), jobs.push_back(p.job);
    }
    farm_->run(jobs, [&](std::size_t j, const EvaluationOutcome& o) {
      const std::size_t k = to_compute[j];
      if (k >= store_before) return;
      out[k].curves = o.curves;
      if (store[j]) out[k].record = store_outcome(batch[k].stage, batch[k].point, o);
      if (per_seed && out[k].record.status != "ok") store_before = std::min(store_before, (k / per_seed + 1) * per_seed);
    });
    for (const auto& [k, first] : repeats) {
      ++served_;
      out[k].record = out[first].record;
    }
    return out;
  }

  library::EvaluationRecord store_outcome(const std::string& stage, const json& point, const EvaluationOutcome& o) {
    library::EvaluationRecord e;
    e.campaign_id = record_.id, e.stage = stage, e.params_key = library::canonical(point), e.params = point;
    e.results = o.results, e.status = o.status, e.particles = o.particles, e.steps = o.steps;
    e.wall_s = o.wall_s, e.threads = o.threads;
    e.objective = evaluation_objective(t_, e);
    library::fault_point("evaluation-computed");
    e.id = lib_.store_evaluation(e);
    library::fault_point("evaluation-stored");
    ++computed_;
    compute_wall_ += e.wall_s;
    return e;
  }

  /// One stage's search: `starts` NLopt searches in lockstep
  /// (lockstep_searches.hpp), each round's points x the calibration seeds
  /// one batch for the farm; one start is the plain NLopt search.
  Values optimise(Stage stage) {
    const std::vector<const FreeParameter*> free = t_.free_in(stage);
    const std::vector<const Goal*> goals = t_.goals_in(stage);
    const bool density = stage == Stage::kPacking;
    const std::size_t budget = density ? t_.density_evaluations : t_.strength_evaluations;
    const char* name = density ? "density" : "strength";
    const std::size_t n = free.size();

    LockstepSettings settings;
    settings.algorithm = t_.optimizer;
    settings.searches = t_.starts;
    settings.evaluations_each = budget;
    settings.good_enough = 0.25;  // every goal within half its tolerance
    for (const FreeParameter* p : free) settings.start.push_back((p->start - p->lower) / (p->upper - p->lower));

    std::vector<std::size_t> rounds_of(t_.starts, 0);
    double best = std::numeric_limits<double>::infinity();
    Values best_values = start_values(stage);
    const std::size_t seeds = t_.calibration_seeds.size();
    RoundScorer score = [&](const std::vector<std::vector<double>>& points, const std::vector<std::size_t>& searches,
                            bool& stop) {
      std::vector<Values> values(points.size());
      std::vector<Pending> batch;
      for (std::size_t p = 0; p < points.size(); ++p) {
        for (std::size_t k = 0; k < n; ++k) {
          // Rounded to 12 digits so a resumed optimizer hits the same cache key.
          const double v = free[k]->lower + std::clamp(points[p][k], 0.0, 1.0) * (free[k]->upper - free[k]->lower);
          values[p][free[k]->name] = std::stod(brief(v, "%.12g"));
        }
        // The seeds are independent, and so are the points: one batch, spread over the farm.
        for (std::size_t k = 0; k < seeds; ++k) {
          const std::uint64_t seed = t_.calibration_seeds[k];
          batch.push_back(density ? density_pending(values[p], seed, "density")
                                  : strength_pending(values[p], seed, "strength"));
        }
      }
      const std::vector<Evaluated> evaluated = evaluate_all(batch);
      std::vector<double> scores;
      for (std::size_t p = 0; p < points.size(); ++p) {
        // Mean of every measured property over the calibration seeds.
        library::EvaluationRecord e;
        Properties mean;
        std::map<std::string, std::size_t> measured_by;
        double wall = 0;
        bool stable = true;
        for (std::size_t k = 0; k < seeds; ++k) {
          e = evaluated[p * seeds + k].record;
          wall += e.wall_s;
          stable = stable && e.status == "ok";
          for (const auto& [key, v] : properties_of(e.results)) {
            mean[key] += v / double(seeds);
            ++measured_by[key];
          }
        }
        // A property some seed could not measure (E50 of a curve without a
        // loading branch) has no mean: its goal then scores the penalty.
        std::erase_if(mean, [&](const auto& kv) { return measured_by[kv.first] != seeds; });
        for (const auto& [key, v] : mean) e.results[key] = v;
        e.wall_s = wall;
        e.status = stable ? "ok" : "unstable";
        const double obj = stable ? objective_of(goals, mean) : kUnstablePenalty;
        if (obj < best) best = obj, best_values = values[p];
        const std::size_t j = searches[p];
        progress(name, ++rounds_of[j], budget, t_.starts > 1 ? j + 1 : 0, goals, e, obj, best);
        scores.push_back(obj);
      }
      if (seconds_since(start_) > t_.wall_s) {
        log_ << "  " << name << ": wall-time budget of " << t_.wall_s << " s reached\n";
        stop = true;
      }
      return scores;
    };
    run_lockstep(settings, score);
    std::size_t evaluations = 0;
    for (std::size_t r : rounds_of) evaluations += r;
    log_ << "  " << name << " stage: best objective " << brief(best, "%.3g") << " after " << evaluations
         << " evaluations" << (t_.starts > 1 ? " (" + std::to_string(t_.starts) + " starts)" : std::string()) << "\n";
    return best_values;
  }

  /// `start`: the search's number among several (0: the only one).
  void progress(const char* stage, std::size_t k, std::size_t n, std::size_t start, const std::vector<const Goal*>& goals,
                const library::EvaluationRecord& e, double obj, double best) {
    std::string measured;
    for (const Goal* g : goals) {
      const auto it = e.results.find(g->property);
      measured += "  " + g->property + " " + (it != e.results.end() && it->is_number() ? brief(it->get<double>(), "%.2f") : "-") +
                  " (goal " + brief(g->value, "%g") + " +- " + brief(g->tolerance, "%g") + ")";
    }
    const double per_eval = computed_ ? compute_wall_ / double(computed_) : 0;
    log_ << "  " << stage << " " << k << "/" << n << (start ? " start " + std::to_string(start) : std::string()) << measured << "  objective " << brief(obj, "%.3g") << "  best "
         << brief(best, "%.3g") << (e.status == "unstable" ? "  [unstable: penalty]" : "")
         << "  " << brief(e.wall_s, "%.1f") << " s  ETA " << duration_text(per_eval * double(n - std::min(n, k))) << "\n";
    log_.flush();
  }

  CampaignResult verify() {
    std::vector<json> runs;
    // The seeds' packings and triaxial programmes in batches of as many
    // seeds as the farm has workers (one process: seed by seed, stopping at
    // the first unstable run); the first seed's curves go with the unit.
    const std::size_t seeds = t_.verification_seeds.size();
    const std::size_t per_batch = std::size_t(std::max(1, farm_->workers()));
    std::vector<Evaluated> evaluated;
    json first_curves;
    for (std::size_t k = 0; k < seeds; ++k) {
      if (k % per_batch == 0) {
        std::vector<Pending> batch;
        for (std::size_t j = k; j < std::min(seeds, k + per_batch); ++j) {
          batch.push_back(density_pending(density_values_, t_.verification_seeds[j], "verify"));
          batch.push_back(strength_pending(strength_values_, t_.verification_seeds[j], "verify", j == 0));
        }
        evaluated = evaluate_all(batch, 2);
        if (k == 0) first_curves = evaluated[1].curves;
      }
      const std::uint64_t seed = t_.verification_seeds[k];
      const library::EvaluationRecord& d = evaluated[2 * (k % per_batch)].record;
      const library::EvaluationRecord& s = evaluated[2 * (k % per_batch) + 1].record;
      if (d.status != "ok") fail_verification(seed, "packing", d);
      if (s.status != "ok") fail_verification(seed, "triaxial", s);
      json merged = d.results;
      for (const auto& [key, v] : s.results.items()) merged[key] = v;
      runs.push_back(merged);
      log_ << "  verify seed " << seed << ": D_rel " << brief(merged.value("D_rel_pct", 0.0), "%.1f") << "%, phi_peak "
           << brief(merged.value("phi_peak_deg", 0.0), "%.2f") << " deg, phi_cv " << brief(merged.value("phi_cv_deg", 0.0), "%.2f")
           << " deg\n";
    }
    CampaignResult r;
    r.row = soil_unit_row(runs);
    std::vector<library::CurveRecord> curves;
    for (const json& c : first_curves) curves.push_back({c["confining_Pa"].get<double>(), c["series"]});
    if (options_.require_goals_met) {
      std::string missed;
      for (const auto& [name, g] : r.row["goals"].items())
        if (!g["met"].get<bool>())
          missed += (missed.empty() ? "" : "; ") + name + " " + brief(g["measured"].get<double>(), "%.2f") + " (goal " +
                    brief(g["value"].get<double>(), "%g") + " +- " + brief(g["tolerance"].get<double>(), "%g") + ")";
      if (!missed.empty()) {
        lib_.set_campaign_status(record_.id, "rejected");
        throw GoalsNotMet("campaign " + std::to_string(record_.id) + " \"" + t_.name + "\": the verification seeds missed " +
                          missed + "; no soil unit stored (campaign status \"rejected\", its evaluations kept)");
      }
    }
    library::SoilUnitRecord unit;
    unit.campaign_id = record_.id;
    unit.source = "soilunit";
    unit.row = r.row;
    if (options_.wait_for_earlier_targets) options_.wait_for_earlier_targets();
    library::fault_point("unit-computed");
    r.soil_unit_id = lib_.store_campaign_soil_unit(unit, curves);  // with the status "done"
    library::fault_point("unit-stored");
    return r;
  }

  /// A soil unit is stored only from stable verification runs: an unstable
  /// one ends the campaign ("failed") with the engine's message, the
  /// evaluations stored as they are, no soil unit.
  [[noreturn]] void fail_verification(std::uint64_t seed, const char* test, const library::EvaluationRecord& e) {
    lib_.set_campaign_status(record_.id, "failed");
    const std::string why = e.results.value("error", std::string("no error recorded"));
    log_ << "  verify seed " << seed << ": " << test << " unstable (" << why << ")\n";
    throw SimulationError("campaign " + std::to_string(record_.id) + " \"" + t_.name + "\" (target " + t_.source +
                          "): the " + test + " run of verification seed " + std::to_string(seed) +
                          " with the calibrated parameters became unstable: " + why +
                          "; no soil unit stored (campaign status \"failed\")");
  }

  /// Mean and sample standard deviation of a numeric field over the runs.
  static std::pair<double, double> stats(const std::vector<json>& runs, const std::function<double(const json&)>& get) {
    double sum = 0, sq = 0;
    for (const json& r : runs) sum += get(r);
    const double mean = sum / double(runs.size());
    for (const json& r : runs) sq += (get(r) - mean) * (get(r) - mean);
    return {mean, runs.size() > 1 ? std::sqrt(sq / double(runs.size() - 1)) : 0.0};
  }

  /// Every per-confinement property (kPerConfinementProperties) as
  /// {"70000": {"E50_Pa": mean, ...}, ...}, its spread in uncertainty as
  /// "E50_Pa@70000". Null where a seed could not measure it (or an older
  /// library's evaluation did not record it).
  static json by_confinement(const std::vector<json>& runs, const std::vector<double>& confining_Pa, json& uncertainty) {
    json out = json::object();
    for (double sigma3 : confining_Pa) {
      const std::string key = brief(sigma3, "%.0f");
      for (const std::string& property : kPerConfinementProperties) {
        bool measured = true;
        for (const json& r : runs) {
          const json* v = r.contains("tests") && r["tests"].contains(key) && r["tests"][key].contains(property)
                              ? &r["tests"][key][property] : nullptr;
          measured = measured && v && v->is_number();
        }
        if (!measured) {
          out[key][property] = nullptr, uncertainty[confinement_goal_name(property, sigma3)] = nullptr;
          continue;
        }
        const auto [mean, sd] = stats(runs, [&](const json& r) { return r["tests"][key][property].get<double>(); });
        out[key][property] = mean;
        uncertainty[confinement_goal_name(property, sigma3)] = sd;
      }
    }
    return out;
  }

  json soil_unit_row(const std::vector<json>& runs) const {
    Values all = density_values_;
    all.insert(strength_values_.begin(), strength_values_.end());
    const lab::LabConfig lab = apply_parameters(t_, all);
    const std::size_t ns = lab.specimen.grains.size();
    const std::vector<std::size_t> counts = lab::particles_per_class(lab.specimen);
    json row;
    row["density_state"] = t_.density_state;
    row["psd"] = t_.psd;
    row["radius_1_m"] = lab.specimen.grains[0].radius_m;
    row["radius_2_m"] = ns > 1 ? json(lab.specimen.grains[1].radius_m) : json(nullptr);
    row["n_spheres"] = lab.specimen.particles;
    row["n_1"] = ns > 1 ? json(counts[0]) : json(nullptr);
    row["n_2"] = ns > 1 ? json(counts[1]) : json(nullptr);
    json uncertainty = json::object();
    auto put = [&](const char* name, const std::function<double(const json&)>& get) {
      const auto [mean, sd] = stats(runs, get);
      row[name] = mean;
      uncertainty[name] = sd;
      return mean;
    };
    const double e = put("void_ratio", [](const json& r) { return r.at("void_ratio").get<double>(); });
    put("relative_density_pct", [](const json& r) { return r.at("D_rel_pct").get<double>(); });
    double solid_density = 0, fraction_sum = 0;
    for (const lab::GrainClass& g : lab.specimen.grains)
      solid_density += g.volume_fraction * g.material.density_kg_m3, fraction_sum += g.volume_fraction;
    solid_density /= fraction_sum;
    row["numerical_mass_density_kg_m3"] = solid_density / (1 + e);
    row["particle_density_kg_m3"] = lab.specimen.grains[0].material.density_kg_m3;
    row["young_1_Pa"] = lab.specimen.grains[0].material.youngs_modulus_Pa;
    row["young_2_Pa"] = ns > 1 ? json(lab.specimen.grains[1].material.youngs_modulus_Pa) : json(nullptr);
    row["poisson_1"] = lab.specimen.grains[0].material.poisson_ratio;
    row["poisson_2"] = ns > 1 ? json(lab.specimen.grains[1].material.poisson_ratio) : json(nullptr);
    // The test stage's coefficients, each in the column and form the table
    // gives; under an engine's dialect, its own parameters per species pair
    // (the report's columns do not apply).
    row["contact_law"] = lab::contact_law_json(lab);
    if (lab.law.dialect != Dialect::kLsDyna) {
      row["dialect_pairs"] = lab::coefficients_json(lab, lab.test);
    } else {
      const PairCoefficients& c0 = lab.test.pair_coefficients[0];
      for (const PairCoefficientInfo& info : pair_coefficient_table()) {
        if (info.row_form == RowForm::kFirstPair) {
          row[info.row_key] = c0.*info.member;
          continue;
        }
        json per_species = json::array();
        for (std::size_t s = 0; s < ns; ++s) per_species.push_back(lab.test.pair_coefficients[s * ns + s].*info.member);
        row[info.row_key] = per_species;
      }
    }
    json q_peak = json::object(), q_ult = json::object();
    for (double sigma3 : lab.confining_Pa) {
      const std::string key = brief(sigma3, "%.0f");
      const auto [qp, qp_sd] = stats(runs, [&](const json& r) { return r.at("tests").at(key).at("q_peak_Pa").get<double>(); });
      const auto [qu, qu_sd] = stats(runs, [&](const json& r) { return r.at("tests").at(key).at("q_ultimate_Pa").get<double>(); });
      q_peak[key] = qp, q_ult[key] = qu;
      uncertainty["q_peak_Pa_" + key] = qp_sd, uncertainty["q_ultimate_Pa_" + key] = qu_sd;
    }
    row["q_peak_Pa"] = q_peak;
    row["q_ultimate_Pa"] = q_ult;
    row["by_confinement"] = by_confinement(runs, lab.confining_Pa, uncertainty);
    put("phi_peak_deg", [](const json& r) { return r.at("phi_peak_deg").get<double>(); });
    put("phi_secant_deg", [](const json& r) { return r.at("phi_secant_deg").get<double>(); });
    put("phi_cv_deg", [](const json& r) { return r.at("phi_cv_deg").get<double>(); });
    put("psi_max_deg", [](const json& r) { return r.at("psi_max_deg").get<double>(); });
    if (!t_.measured_curves.empty())
      put("curve_misfit", [](const json& r) {
        return r.contains("curve_misfit") && r["curve_misfit"].is_number() ? r["curve_misfit"].get<double>() : std::nan("");
      });
    row["uncertainty_std"] = uncertainty;
    json packing = json::object();
    for (const auto& [k, v] : density_values_) packing[k] = v;
    json goals = json::object();
    for (const Goal& g : t_.goals) {
      double measured = std::nan("");
      if (g.property == "D_rel_pct") {
        measured = row["relative_density_pct"].get<double>();
      } else if (std::string property; const auto at = confinement_of_goal(g.property, &property)) {
        const json& v = row["by_confinement"][*at][property];
        measured = v.is_number() ? v.get<double>() : std::nan("");
      } else {
        measured = row.value(g.property, std::nan(""));
      }
      goals[g.property] = {{"value", g.value}, {"tolerance", g.tolerance}, {"measured", measured},
                           {"error", measured - g.value}, {"met", std::abs(measured - g.value) <= g.tolerance}};
    }
    row["goals"] = goals;
    row["packing_parameters"] = packing;
    row["confining_Pa"] = lab.confining_Pa;
    row["provenance"] = {{"soilunit_version", soilunit::version()},
                         {"git_commit", soilunit::git_commit()},
                         {"target", t_.source},
                         {"target_hash", record_.target_hash},
                         {"campaign_id", record_.id},
                         {"calibration_seeds", t_.calibration_seeds},
                         {"verification_seeds", t_.verification_seeds},
                         {"test", lab::triaxial_test_name(lab.apparatus)},  // as the strength stage ran it
                         {"optimizer", t_.optimizer},
                         {"local_damping", lab.test.local_damping}};
    return row;
  }

  Target t_;  ///< a copy: a warm start moves its free parameters' starts and bounds
  CampaignOptions options_;
  library::Library& lib_;
  std::ostream& log_;
  clock::time_point start_;
  library::CampaignRecord record_;
  library::CampaignLock lock_;  ///< nested in the command's own, if it holds one
  Values density_values_, strength_values_;
  LocalFarm local_farm_;
  EvaluationFarm* farm_;  ///< options_.farm, or local_farm_
  std::size_t computed_ = 0, served_ = 0;
  double compute_wall_ = 0;
};

}  // namespace

library::CampaignRecord open_campaign_of(const Target& target, library::Library& library) {
  library::CampaignRecord r = library.open_campaign(target.name, library::hash_text(target.canonical_text),
                                                    json::parse(target.canonical_text));
  library::fault_point("campaign-opened");
  return r;
}

CampaignResult run_campaign(const Target& target, library::Library& library, std::ostream& log,
                            const CampaignOptions& options) {
  return Campaign(target, library, log, options).run();
}

double evaluation_objective(const Target& target, const library::EvaluationRecord& e) {
  if (e.status != "ok") return kUnstablePenalty;
  const bool density = e.results.contains("D_rel_pct");
  return objective_of(target.goals_in(density ? Stage::kPacking : Stage::kTest), properties_of(e.results));
}

void print_evaluation_table(const Target& target, const std::vector<library::EvaluationRecord>& evaluations,
                            std::ostream& out) {
  double phi_goal = std::nan(""), d_goal = std::nan("");
  for (const Goal& g : target.goals) {
    if (g.property == "phi_peak_deg") phi_goal = g.value;
    if (g.property == "D_rel_pct") d_goal = g.value;
  }
  out << "  #   stage      wall_s   objective   |dphi_peak|  |dD_rel|\n";
  double total = 0;
  std::size_t k = 0;
  for (const library::EvaluationRecord& e : evaluations) {
    if (e.stage == "warm-start") continue;  // the surrogate's suggestion, not a lab test
    total += e.wall_s;
    const double phi = e.results.value("phi_peak_deg", std::nan(""));
    const double d = e.results.value("D_rel_pct", std::nan(""));
    const double obj = evaluation_objective(target, e);
    char line[160];
    std::snprintf(line, sizeof line, "  %-3zu %-9s %7.1f  %10.3g   %10s  %8s\n", ++k, e.stage.c_str(), e.wall_s, obj,
                  std::isfinite(phi - phi_goal) ? brief(std::abs(phi - phi_goal), "%.2f").c_str() : "-",
                  std::isfinite(d - d_goal) ? brief(std::abs(d - d_goal), "%.1f").c_str() : "-");
    out << line;
  }
  out << "  " << k << " evaluations, " << brief(total, "%.1f") << " s of computing\n";
}

}  // namespace soilunit::calibrator
