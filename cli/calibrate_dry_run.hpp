// `soilunit calibrate TARGET... --dry-run`: what the targets will cost,
// printed, with nothing run and nothing stored (campaign_estimate.hpp).
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "target.hpp"

namespace soilunit {

/// One paragraph per target and a total; `db` need not exist (a new
/// library: no campaign stored, no past cost), and is not created; an
/// existing one is opened as every command opens it (an older schema is
/// migrated), and nothing is added to it.
void print_dry_run(const std::vector<calibrator::Target>& targets, const std::string& db, int threads,
                   std::ostream& out);

}  // namespace soilunit
