// What the laboratory commands (pack, triaxial, shear) print and write about a
// packed specimen, shared so that every command reports a packing the same way.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "io/staged_dir.hpp"
#include "lab/lab_program.hpp"

namespace soilunit {

/// Files a laboratory command may leave in its output folder.
bool is_lab_output(const std::string& name);

nlohmann::json compression_json(const lab::CompressionResult& c);
/// pack_summary.json: the specimen's measurements and how it was made.
nlohmann::json pack_json(const lab::LabConfig& config, const lab::PackResult& r);
/// One line (or a few) on stdout about a packing.
void print_pack(const lab::PackResult& r, const lab::LabConfig& config);

/// The specimen a test command works on: read from `specimen_file` (its
/// species checked against the config's grain classes) or, when that is
/// empty, packed now and saved in `out` as specimen.json. Returns the packing
/// record for summary.json.
nlohmann::json specimen_for_test(const std::string& config_file, const std::string& specimen_file,
                                 const lab::LabConfig& config, StagedOutputDir& out, lab::Specimen& specimen);

}  // namespace soilunit
