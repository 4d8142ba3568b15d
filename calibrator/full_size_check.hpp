// A soil unit's calibrated parameters rerun on the full-size REV: does the
// row still give its friction angle on the report's 100 mm x 200 mm
// specimen, or only on the small cell it was calibrated in?
//
// The full-size specimen holds the solids of that cylinder at the row's void
// ratio (report_rev_particles: 12,800-14,100 spheres for the mono rows,
// about 26,000 for the binary ones, as the report's 13,350-13,760 and
// 26,110), packed by the row's own packing recipe and tested at its
// confinements with its test-stage parameters, like a verification seed.
// The record stores phi_peak, phi_cv, psi_max, e0, D_rel and q_peak per
// confinement beside the row's calibration-size values.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <vector>

#include "evaluation_farm.hpp"
#include "lab/specimen.hpp"
#include "library.hpp"

namespace soilunit::calibrator {

/// The report's REV: 100 mm across, 200 mm high.
inline constexpr double kReportRevDiameter_m = 0.1;
inline constexpr double kReportRevHeight_m = 0.2;

/// Spheres in the report's REV at void ratio e: its solids volume over the
/// number-mean grain volume of the specimen's classes (by their volume fractions).
std::uint64_t report_rev_particles(const lab::SpecimenSpec& specimen, double void_ratio);

struct FullSizeOptions {
  std::uint64_t particles = 0;       ///< 0: report_rev_particles at the row's void ratio
  std::vector<std::uint64_t> seeds;  ///< default: the row's first verification seed
  /// Where the seeds' runs are computed (independent: one batch); null: in
  /// this process, one after another. The record is the same either way.
  EvaluationFarm* farm = nullptr;
};

/// Runs the check and stores it with the row (one transaction).
/// std::invalid_argument for a row without a campaign (soil_unit_lab).
library::FullSizeCheckRecord full_size_check(library::Library& library, std::int64_t soil_unit_id,
                                             const FullSizeOptions& options, std::ostream& log);

/// One line for people: "14,104 spheres (seed 3): phi_peak 33.41 deg (row 32.95, +0.46), ...".
std::string full_size_summary(const library::FullSizeCheckRecord& c);

}  // namespace soilunit::calibrator
