// soilunit suggest --phi-peak DEG --drel PCT [--psd mono|binary] [--dialect D]
//                  [--phi-tolerance DEG] [--drel-tolerance PCT] [--db FILE] [--json]
//                  [--verify [--seeds S,...] [--threads N]]
//
// The parameter set the library's surrogate predicts for a state it has not
// calibrated (calibrator/suggest.hpp), with the predicted phi_peak and D_rel
// and their uncertainty; refused, with the nearest rows, where the library
// cannot answer. --verify runs the lab tests on fresh seeds and stores a row
// only if it meets the request.
#include <omp.h>

#include <algorithm>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "campaign.hpp"
#include "commands.hpp"
#include "core/text_format.hpp"
#include "existing_library.hpp"
#include "option_checks.hpp"
#include "suggest.hpp"

namespace soilunit {
namespace {

using nlohmann::json;

struct SuggestArgs {
  double phi_peak = 0, d_rel = 0, phi_tolerance = 1, d_rel_tolerance = 3;
  std::string psd, dialect, db = "soilunit.db";
  bool json_out = false, verify = false;
  std::vector<std::uint64_t> seeds;
  int threads = 0;
};

std::string nearest_text(const std::vector<calibrator::RankedUnit>& nearest) {
  if (nearest.empty()) return "\n  the library holds no row to offer instead";
  std::string out = "\n  nearest rows (distance in tolerance units):";
  for (const calibrator::RankedUnit& r : nearest)
    out += "\n    soil unit " + std::to_string(r.unit.id) + " (" + r.unit.row.value("density_state", "?") + ", " +
           r.unit.row.value("psd", "?") + ", " + r.unit.source + "): phi_peak " +
           brief(r.unit.row["phi_peak_deg"].get<double>(), "%.1f") + " deg, D_rel " +
           brief(r.unit.row["relative_density_pct"].get<double>(), "%.1f") + "%, distance " +
           brief(r.distance, "%.2f");
  return out;
}

/// Seeds no campaign of the suggestion's group used: a verification on them is fresh.
std::vector<std::uint64_t> fresh_seeds(library::Library& lib, const calibrator::Suggestion& s) {
  std::uint64_t highest = 0;
  for (const library::CampaignRecord& c : lib.campaigns()) {
    if (std::find(s.campaign_ids.begin(), s.campaign_ids.end(), c.id) == s.campaign_ids.end()) continue;
    const json& seeds = c.target.contains("seeds") ? c.target["seeds"] : json::object();
    for (const char* kind : {"calibration", "verification"})
      if (seeds.contains(kind))
        for (const json& v : seeds[kind]) highest = std::max(highest, v.get<std::uint64_t>());
    highest = std::max<std::uint64_t>(highest, 4);  // the targets' default seeds are 1-4
  }
  return {highest + 1, highest + 2, highest + 3};
}

void run_suggest(const SuggestArgs& a) {
  if (a.threads > 0) omp_set_num_threads(a.threads);
  library::Library lib = existing_library(a.db);
  calibrator::SuggestRequest request;
  request.phi_peak_deg = a.phi_peak, request.d_rel_pct = a.d_rel;
  request.phi_tolerance_deg = a.phi_tolerance, request.d_rel_tolerance_pct = a.d_rel_tolerance;
  if (!a.psd.empty()) request.psd = a.psd;
  if (!a.dialect.empty()) request.dialect = a.dialect;
  calibrator::Suggestion s;
  try {
    s = calibrator::suggest(lib, request);
  } catch (const calibrator::CannotSuggest& e) {
    throw calibrator::CannotSuggest(std::string(e.what()) + nearest_text(e.nearest), e.nearest);
  }
  if (a.json_out && !a.verify) {
    std::cout << calibrator::suggestion_json(s).dump(2) << '\n';
    return;
  }
  std::cout << "suggestion from " << s.strength_samples << " triaxial evaluations and " << s.density_samples
            << " packings of campaign" << (s.campaign_ids.size() > 1 ? "s" : "");
  for (std::int64_t id : s.campaign_ids) std::cout << " " << id;
  std::cout << " (" << s.psd << ", " << s.particles << " spheres, " << s.dialect << " law):\n";
  for (const auto& [name, v] : s.parameters) {
    const auto [lo, hi] = s.confidence_box.at(name);
    std::cout << "  " << name << " = " << brief(v, "%.4g") << "   (confidence box " << brief(lo, "%.4g") << " - "
              << brief(hi, "%.4g") << ")\n";
  }
  std::string fixed;
  for (const auto& [name, v] : s.fixed) fixed += (fixed.empty() ? "" : ", ") + name + " " + brief(v, "%.4g");
  std::cout << "  fixed (never varied by these campaigns): " << fixed << '\n';
  std::cout << "predicted: " << calibrator::prediction_summary(s) << '\n';
  if (!a.verify) {
    std::cout << "not yet verified: --verify runs the lab tests on fresh seeds and stores a row if it meets the request\n";
    return;
  }
  const std::vector<std::uint64_t> seeds = a.seeds.empty() ? fresh_seeds(lib, s) : a.seeds;
  const std::string name = "suggest-phi" + brief(a.phi_peak, "%g") + "-drel" + brief(a.d_rel, "%g");
  const json target_json = calibrator::target_from_suggestion(s, request, s.sampled_box, seeds, name);
  const calibrator::Target target = calibrator::parse_target(target_json.dump(), "the suggestion's target (" + name + ")");
  calibrator::CampaignOptions options;
  options.search = false, options.require_goals_met = true;
  std::cout << "\nverifying on seeds";
  for (std::uint64_t seed : seeds) std::cout << " " << seed;
  std::cout << ":\n";
  const calibrator::CampaignResult r = calibrator::run_campaign(target, lib, std::cout, options);
  std::cout << "met the request: stored soil unit " << r.soil_unit_id << " (campaign " << r.campaign_id << ") in "
            << a.db << "; ./build/soilunit show " << r.soil_unit_id << " --db " << a.db << '\n';
}

}  // namespace

void register_suggest_command(CLI::App& app) {
  auto a = std::make_shared<SuggestArgs>();
  CLI::App* c = app.add_subcommand("suggest", "Predict the parameters of an uncalibrated state from the library's "
                                              "evaluations (Gaussian-process surrogate); --verify runs and stores it");
  c->add_option("--phi-peak", a->phi_peak, "requested peak friction angle [deg]")->required()->check(kFinite);
  c->add_option("--drel", a->d_rel, "requested relative density [%]")->required()->check(kFinite);
  c->add_option("--phi-tolerance", a->phi_tolerance, "tolerance on phi_peak [deg]")
      ->capture_default_str()->check(kFinite)->check(CLI::PositiveNumber);
  c->add_option("--drel-tolerance", a->d_rel_tolerance, "tolerance on D_rel [%]")
      ->capture_default_str()->check(kFinite)->check(CLI::PositiveNumber);
  c->add_option("--psd", a->psd, "mono or binary (default: any)")->check(CLI::IsMember({"mono", "binary"}));
  c->add_option("--dialect", a->dialect, "contact law: lsdyna (the report's), lammps or liggghts (default: any)")
      ->check(CLI::IsMember({"lsdyna", "lammps", "liggghts"}));
  c->add_option("--db", a->db, "library database")->capture_default_str();
  c->add_flag("--json", a->json_out, "print the suggestion as JSON");
  c->add_flag("--verify", a->verify, "run the lab tests on fresh seeds; store a row only if it meets the request");
  c->add_option("--seeds", a->seeds, "--verify: the verification seeds (default: three no campaign of the group used)")
      ->delimiter(',');
  c->add_option("--threads", a->threads, "OpenMP threads")->check(CLI::Range(1, 1024));
  c->callback([a]() { run_suggest(*a); });
}

}  // namespace soilunit
