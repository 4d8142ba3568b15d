// Reading back what another engine's triaxial run wrote (docs/decks.md):
// the curve file of a deck run, into the same TriaxialRun that soilunit's own
// test produces, so both go through lab::test_properties alike.
#pragma once

#include <filesystem>

#include "lab/periodic_tests.hpp"

namespace soilunit::decks {

struct EngineTriaxialCurve {
  lab::TriaxialRun run;     ///< axial and volumetric strain, stresses, void ratio per row
  double void_ratio0 = 0;   ///< at the first row: the consolidated state
  std::uint64_t consolidation_steps = 0;  ///< from the "# consolidation_steps N" line
};

/// Rows "step lx ly lz sxx syy szz" [m, Pa]; '#' starts a comment. The first
/// row is the consolidated state (strains 0). `solid_volume_m3` turns the
/// cell volume into a void ratio, `rate_1_s` and the grain scale give each
/// point's inertial number. std::runtime_error naming the file and line on
/// a malformed row, fewer than two rows, or a non-finite value.
EngineTriaxialCurve read_engine_triaxial_curve(const std::filesystem::path& file, double solid_volume_m3,
                                               double rate_1_s, const lab::GrainScale& grains);

}  // namespace soilunit::decks
