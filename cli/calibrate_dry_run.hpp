// `soilunit calibrate TARGET... --dry-run`: what the targets will cost,
// printed, with nothing run and nothing written (campaign_estimate.hpp).
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "target.hpp"

namespace soilunit {

/// One paragraph per target and a total; `db` need not exist (a new
/// library: no campaign stored, no past cost), and is not created.
void print_dry_run(const std::vector<calibrator::Target>& targets, const std::string& db, int threads,
                   std::ostream& out);

}  // namespace soilunit
