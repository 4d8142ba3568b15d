// A lab config or calibration target in the report's law, rewritten in the
// lammps dialect (`soilunit convert`, docs/decks.md): every species pair of
// the packing and triaxial stages converted at the species' radii by
// contact::lammps_equivalent_of_report, the free parameters renamed to
// LAMMPS's keys. The result calibrates in LAMMPS's own law.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace soilunit::calibrator {

/// `doc` is a lab config, or a target (with "lab"); `source` names it in
/// messages. InputError for what has no lammps form: another dialect
/// already, a direct shear section, capillary bridges or Hertz–Mindlin, TDAMP
/// with NDAMP 0, and free parameters other than mu_sliding and mu_rolling
/// (LAMMPS has one friction coefficient, mu_s = mu_sliding + mu_jamming, and
/// no NDAMP, TDAMP or ShearK of its own).
nlohmann::json lammps_dialect_of(const nlohmann::json& doc, const std::string& source);

}  // namespace soilunit::calibrator
