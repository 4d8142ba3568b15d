#include "calibrate_dry_run.hpp"

#include <filesystem>
#include <optional>
#include <ostream>

#include "campaign_estimate.hpp"
#include "core/text_format.hpp"
#include "library.hpp"

namespace soilunit {
namespace {

std::string cost_text(const char* kind, const calibrator::EvaluationCost& c) {
  if (!c.samples) return std::string("no stored ") + kind + " to take a cost from";
  return std::string(kind) + " " + brief(c.core_s, "%.3g") + " core-s each (mean of " + std::to_string(c.samples) +
         (c.compatible ? " stored on the same specimen, grains, law and test" : " stored, of other specimens, per sphere") + ")";
}

}  // namespace

void print_dry_run(const std::vector<calibrator::Target>& targets, const std::string& db, int threads, std::ostream& out) {
  // Read only: a library that does not exist is not created.
  std::optional<library::Library> lib;
  if (std::filesystem::is_regular_file(db)) lib.emplace(db);
  out << "dry run of " << targets.size() << " target" << (targets.size() == 1 ? "" : "s") << " against " << db
      << (lib ? "" : " (no library there yet)") << ": nothing is run or stored\n";
  std::size_t evaluations = 0;
  double core_hours = 0;
  std::size_t not_costed = 0;
  for (const calibrator::Target& t : targets) {
    const calibrator::CampaignEstimate e = calibrator::estimate_campaign(t, lib ? &*lib : nullptr);
    out << "  " << t.source << " \"" << t.name << "\": ";
    if (e.soil_unit_id) {
      out << "finished (campaign " << *e.campaign_id << ", soil unit " << *e.soil_unit_id << "): nothing to compute\n";
      continue;
    }
    out << (e.campaign_id ? "campaign " + std::to_string(*e.campaign_id) + ", " + std::to_string(e.stored) + " evaluations stored"
                          : std::string("a new campaign"))
        << "; at most " << e.evaluations() << " evaluations to compute (" << e.packings << " packings, " << e.triaxials
        << " triaxial programmes) and " << e.specimens << " specimen packings\n";
    out << "    cost: " << cost_text("packings", e.packing_cost) << "; " << cost_text("triaxials", e.triaxial_cost) << '\n';
    out << "    " << (e.core_hours ? "about " + brief(*e.core_hours, "%.3g") + " core-hours at the mean past costs"
                               : std::string("core-hours unknown: the library holds no cost of a kind it needs"));
    if (e.full_size_check) out << ", then the full-size check";
    if (e.crosschecks) out << ", then " << e.crosschecks << " cross-check" << (e.crosschecks == 1 ? "" : "s");
    if (e.full_size_check || e.crosschecks) out << " (not estimated)";
    out << '\n';
    evaluations += e.evaluations();
    if (e.core_hours) core_hours += *e.core_hours;
    else ++not_costed;
  }
  out << "total: at most " << evaluations << " evaluations";
  if (not_costed < targets.size()) {
    out << ", about " << brief(core_hours, "%.3g") << " core-hours";
    if (threads > 0) out << " (" << brief(core_hours / threads, "%.3g") << " h on " << threads << " threads)";
  }
  if (not_costed) out << "; " << not_costed << " target" << (not_costed == 1 ? "" : "s") << " without a cost, not counted";
  out << "; the optimizer may stop a stage early when its goals are met\n";
}

}  // namespace soilunit
