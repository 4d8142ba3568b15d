// Laboratory curves a target calibrates to (its "measured_curves"): a CSV of
// drained triaxial curves, one per confinement, and the misfit of a
// simulated test against them (the goal "curve_misfit").
//
// CSV: a header naming the columns with their units, one row per point:
//   confining_Pa | confining_kPa        the cell pressure of the curve
//   axial_strain | axial_strain_pct     from the start of shearing, compression positive
//   q_Pa | q_kPa | q_MPa                deviator stress sigma_1 - sigma_3
//   volumetric_strain | volumetric_strain_pct   (optional) compression positive
// Each confinement of the target's lab.triaxial.confining_Pa needs a curve,
// with strictly increasing axial strain, at least three points, none past the
// test's max_axial_strain.
//
// The misfit of one confinement: the root mean square over its points of
//   r_q = (q_sim - q_lab) / max q_lab   and, where given,
//   r_v = (eps_v_sim - eps_v_lab) / max(range of eps_v_lab, 1e-3),
// the simulated values interpolated linearly at the lab's strains; over all
// confinements, the RMS of every residual (q and eps_v weighted alike). 0.05
// reads "5% of the peak deviator, or of the volumetric range, on average".
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "lab/periodic_tests.hpp"

namespace soilunit::calibrator {

struct MeasuredCurve {
  double confining_Pa = 0;
  std::vector<double> axial_strain;       ///< fraction, compression positive
  std::vector<double> q_Pa;
  std::vector<double> volumetric_strain;  ///< fraction, compression positive; empty if not measured
};

/// Reads and checks a curve file against the confinements and the largest
/// strain the target's test reaches; InputError names the file, the line or
/// column, the value and what is allowed.
std::vector<MeasuredCurve> read_measured_curves(const std::filesystem::path& path,
                                                const std::vector<double>& confining_Pa, double max_axial_strain);

/// The curves as the target's canonical JSON stores them (the campaign's
/// identity follows the data, and a stored target needs no file), and back
/// (checked as the CSV is; `source` names it in messages).
nlohmann::json measured_curves_json(const std::string& file, const std::vector<MeasuredCurve>& curves);
std::vector<MeasuredCurve> measured_curves_from_json(const nlohmann::json& value, const std::string& source,
                                                     const std::string& path, const std::vector<double>& confining_Pa,
                                                     double max_axial_strain);

/// Sum of squared residuals and their count (the misfit's parts, so
/// confinements combine into one RMS).
struct MisfitSum {
  double squared = 0;
  std::size_t count = 0;
  double rms() const;
};

/// One confinement's residuals of a simulated curve against the lab's.
MisfitSum curve_misfit(const MeasuredCurve& lab, const std::vector<lab::TriaxialPoint>& simulated);

}  // namespace soilunit::calibrator
