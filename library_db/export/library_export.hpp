// Export of soil units: tables for people (csv, json, markdown in the layout
// of report Table 3.4.4.1) and inputs for other DEM codes (LS-DYNA cards with
// the report's parameter names, LIGGGHTS and LAMMPS snippets). What does not
// map exactly onto another code is written as a comment in its output.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "library.hpp"

namespace soilunit {

/// [{"id", "source", "created_at", ...row fields}] (round-trips through JSON).
nlohmann::json export_json(const std::vector<library::SoilUnitRecord>& units);
/// Cross-checks of soil units in other engines, by soil unit id.
using CrosscheckIndex = std::map<std::int64_t, std::vector<library::CrosscheckRecord>>;

/// Full-size checks of soil units, by soil unit id.
using FullSizeIndex = std::map<std::int64_t, std::vector<library::FullSizeCheckRecord>>;

/// format: csv, json, markdown, lsdyna, liggghts, lammps. The markdown table
/// ends with each unit's latest full-size check and latest cross-check per
/// engine, from `full_size` and `crosschecks`.
std::string export_units(const std::vector<library::SoilUnitRecord>& units, const std::string& format,
                         const CrosscheckIndex& crosschecks = {}, const FullSizeIndex& full_size = {});
/// The csv columns, in order (the reader of a round trip needs them).
std::vector<std::string> csv_columns();

}  // namespace soilunit
