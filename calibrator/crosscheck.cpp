#include "crosscheck.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <ostream>
#include <stdexcept>

#include "core/text_format.hpp"
#include "decks/engine_triaxial.hpp"
#include "lab/lab_program.hpp"

namespace soilunit::calibrator {
namespace {

using nlohmann::json;

/// One engine's measurements of one specimen, in the summary's terms.
json measured(const lab::CombinedProperties& c, const std::vector<lab::TestProperties>& tests,
              const std::vector<double>& e0, double wall_s, double particle_steps) {
  json q = json::array(), e = json::array();
  for (const lab::TestProperties& t : tests) q.push_back(t.q_peak_Pa);
  for (double x : e0) e.push_back(x);
  double e_mean = 0;
  for (double x : e0) e_mean += x / double(e0.size());
  return {{"phi_peak_deg", c.phi_peak_deg}, {"phi_cv_deg", c.phi_cv_deg}, {"psi_max_deg", c.psi_max_deg},
          {"q_peak_Pa", q},  {"e0", e},  {"e0_mean", e_mean}, {"wall_s", wall_s},
          {"particle_steps", particle_steps},
          {"s_per_particle_step", particle_steps > 0 ? wall_s / particle_steps : 0.0}};
}

}  // namespace

CrosscheckOutcome crosscheck_lab(const lab::LabConfig& config, const CrosscheckOptions& options, std::ostream& log) {
  const std::vector<std::uint64_t> seeds =
      options.seeds.empty() ? std::vector<std::uint64_t>{config.specimen.seed} : options.seeds;
  const decks::EngineProgram program = decks::engine_program(options.engine, options.ranks);
  // Before any run: a missing engine or a test without a deck ends here, not after soilunit's tests.
  decks::require_engine(program);
  decks::require_triaxial_deck(options.engine, config);
  CrosscheckOutcome out;
  json per_seed = json::array();
  std::string all_decks;
  double sums[2][4] = {};  // [soilunit, engine][phi_peak, phi_cv, psi_max, e0]
  double costs[2][2] = {};  // [soilunit, engine][wall_s, particle_steps]
  for (std::uint64_t seed : seeds) {
    lab::LabConfig c = config;
    c.specimen.seed = seed;
    const lab::PackResult packed = lab::pack_specimen(c);
    const double n = double(packed.specimen.state.particles.size());
    // soilunit's test.
    std::vector<lab::TestProperties> own;
    std::vector<double> own_e0;
    double own_wall = 0, own_steps = 0;
    for (double sigma3 : c.confining_Pa) {
      const lab::TriaxialTest t = lab::run_triaxial(c, packed.specimen, sigma3);
      own.push_back(t.properties);
      own_e0.push_back(t.void_ratio0);
      own_wall += t.consolidation.wall_s + t.run.wall_s;
      own_steps += n * double(t.consolidation.steps + t.run.steps);
    }
    const lab::CombinedProperties own_c = lab::combine(own);
    // The engine's.
    const std::filesystem::path dir = options.work_dir / ("seed_" + std::to_string(seed));
    const decks::EngineTriaxialResult e = decks::run_engine_triaxial(program, c, packed.specimen, dir);
    all_decks += e.deck_text;
    double engine_steps = 0;
    for (const decks::EngineTriaxialCurve& curve : e.curves)
      engine_steps += n * double(curve.consolidation_steps + curve.run.steps);
    out.engine_version = e.version;
    const json a = measured(own_c, own, own_e0, own_wall, own_steps);
    const json b = measured(e.combined, e.tests, e.void_ratio0, e.wall_s, engine_steps);
    per_seed.push_back({{"seed", seed}, {"soilunit", a}, {"engine", b}, {"deck", dir.string()}});
    const char* keys[4] = {"phi_peak_deg", "phi_cv_deg", "psi_max_deg", "e0_mean"};
    for (int k = 0; k < 4; ++k) {
      sums[0][k] += a[keys[k]].get<double>();
      sums[1][k] += b[keys[k]].get<double>();
    }
    costs[0][0] += own_wall, costs[0][1] += own_steps, costs[1][0] += e.wall_s, costs[1][1] += engine_steps;
    log << "  seed " << seed << ": phi_peak " << brief(a["phi_peak_deg"].get<double>(), "%.2f") << " (soilunit) "
        << brief(b["phi_peak_deg"].get<double>(), "%.2f") << " (" << options.engine << "), e0 "
        << brief(a["e0_mean"].get<double>(), "%.4f") << " / " << brief(b["e0_mean"].get<double>(), "%.4f") << ", "
        << brief(e.wall_s, "%.1f") << " s in " << options.engine << "\n";
    log.flush();
  }
  // Means as the campaign's row takes them (sum, then divide): the same seeds give the row's own bits.
  for (auto& engine : sums)
    for (double& x : engine) x /= double(seeds.size());
  out.delta_phi_peak_deg = sums[1][0] - sums[0][0];
  out.delta_phi_cv_deg = sums[1][1] - sums[0][1];
  out.delta_psi_max_deg = sums[1][2] - sums[0][2];
  out.delta_e0 = sums[1][3] - sums[0][3];
  out.soilunit_wall_s = costs[0][0];
  out.engine_wall_s = costs[1][0];
  out.deck_hash = library::hash_text(all_decks);
  out.result = {{"engine", options.engine},
                {"engine_version", out.engine_version},
                {"ranks", program.ranks},
                {"seeds", seeds},
                {"confining_Pa", config.confining_Pa},
                {"per_seed", per_seed},
                {"mean", {{"soilunit", {{"phi_peak_deg", sums[0][0]}, {"phi_cv_deg", sums[0][1]},
                                        {"psi_max_deg", sums[0][2]}, {"e0", sums[0][3]}}},
                          {"engine", {{"phi_peak_deg", sums[1][0]}, {"phi_cv_deg", sums[1][1]},
                                      {"psi_max_deg", sums[1][2]}, {"e0", sums[1][3]}}}}},
                {"delta_phi_peak_deg", out.delta_phi_peak_deg},
                {"delta_phi_cv_deg", out.delta_phi_cv_deg},
                {"delta_psi_max_deg", out.delta_psi_max_deg},
                {"delta_e0", out.delta_e0},
                {"deck_hash", out.deck_hash},
                {"soilunit_s_per_particle_step", costs[0][1] > 0 ? costs[0][0] / costs[0][1] : 0.0},
                {"engine_s_per_particle_step", costs[1][1] > 0 ? costs[1][0] / costs[1][1] : 0.0},
                {"soilunit_wall_s", out.soilunit_wall_s},
                {"wall_s", out.engine_wall_s}};
  return out;
}

SoilUnitLab soil_unit_lab(library::Library& library, std::int64_t id) {
  const std::string where = library.path() + ": soil unit " + std::to_string(id);
  const std::optional<library::SoilUnitRecord> unit = library.soil_unit(id);
  if (!unit) throw std::invalid_argument(where + " does not exist (see `soilunit query`)");
  if (!unit->campaign_id)
    throw std::invalid_argument(where + " has no campaign (source \"" + unit->source +
                                "\"): only a calibrated row records the target and seeds its specimens are made from");
  std::optional<library::CampaignRecord> campaign;
  for (const library::CampaignRecord& c : library.campaigns())
    if (c.id == *unit->campaign_id) campaign = c;
  if (!campaign) throw std::invalid_argument(where + ": its campaign " + std::to_string(*unit->campaign_id) + " is gone");
  Target target = parse_target(campaign->target.dump(), "campaign " + std::to_string(campaign->id) + "'s target");
  // The calibrated values: the verification runs' parameter points.
  std::map<std::string, double> values;
  for (const library::EvaluationRecord& e : library.evaluations(campaign->id)) {
    if (e.stage != "verify") continue;
    for (const char* stage : {"packing", "test"})
      if (e.params.contains(stage))
        for (const auto& [name, v] : e.params[stage].items()) values[name] = v.get<double>();
  }
  if (values.empty()) throw std::invalid_argument(where + ": its campaign stored no verification runs");
  lab::LabConfig config = apply_parameters(target, values);
  return {*unit, std::move(target), std::move(values), std::move(config)};
}

CrosscheckOutcome crosscheck_soil_unit(library::Library& library, std::int64_t id, const CrosscheckOptions& options,
                                       std::ostream& log) {
  const SoilUnitLab made = soil_unit_lab(library, id);
  const library::SoilUnitRecord* unit = &made.unit;
  const Target& target = made.target;
  const lab::LabConfig& config = made.config;
  const std::map<std::string, double>& values = made.parameters;
  CrosscheckOptions o = options;
  if (o.seeds.empty()) o.seeds = target.verification_seeds;
  log << "soilunit crosscheck: soil unit " << id << " (" << unit->row.value("density_state", "?") << ", "
      << unit->row.value("psd", "?") << ", " << config.specimen.particles << " spheres) in " << o.engine << ", "
      << o.seeds.size() << " seed(s)\n";
  CrosscheckOutcome out = crosscheck_lab(config, o, log);
  out.result["soil_unit_id"] = id;
  out.result["parameters"] = values;
  // The row's own means, when the seeds are its verification seeds: soilunit
  // must reproduce them (same inputs, same bits).
  if (o.seeds == target.verification_seeds)
    out.result["row_phi_peak_deg"] = unit->row.value("phi_peak_deg", std::nan(""));
  library::CrosscheckRecord r;
  r.soil_unit_id = id;
  r.engine = o.engine;
  r.engine_version = out.engine_version;
  r.deck_hash = out.deck_hash;
  r.delta_phi_peak_deg = out.delta_phi_peak_deg;
  r.delta_phi_cv_deg = out.delta_phi_cv_deg;
  r.delta_e0 = out.delta_e0;
  r.wall_s = out.engine_wall_s;
  r.result = out.result;
  out.result["crosscheck_id"] = library.store_crosscheck(r);
  return out;
}

}  // namespace soilunit::calibrator
