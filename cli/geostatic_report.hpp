// The geostatic report of a settled body (issue 25, item 2): REV stresses on
// the axis and over a grid, beside the overburden and Jaky's K0 of each
// region's unit, porosity per region beside its library value, and the whole
// body's Table 4.3.1.2 columns. Written as CSV, summary JSON and VTK; the
// PNG of the profiles comes from scripts/plot_geostatic.py.
//
// It reads only the particles, their moments and the map from species to
// region, so a body settled elsewhere (a LAMMPS dump) gets the same report.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "assembly_scene.hpp"
#include "io/staged_dir.hpp"
#include "model/state.hpp"

namespace soilunit {

/// Names of the files the report writes (`geostatic`'s own entries of its folder).
bool is_geostatic_output(const std::string& name);
/// `assemble`'s own entries: the report's and the saved body.
bool is_assembly_output(const std::string& name);
/// `assemble --export lammps`'s own entries: the deck, and what an earlier
/// run of it left (a new deck makes them stale).
bool is_lammps_body_deck_output(const std::string& name);

/// Computes the report and writes revs.csv, grid.csv, regions.csv and
/// body.vtk into `out`; returns the summary's "geostatic" object.
/// moments_Nm: each sphere's Love–Weber moment (assembly/geostatic.hpp),
/// compression positive.
nlohmann::json write_geostatic_report(const SimState& state, const std::vector<Mat3>& moments_Nm,
                                      const std::vector<std::uint16_t>& region_of_species,
                                      const calibrator::AssemblyScene& scene, StagedOutputDir& out);

}  // namespace soilunit
