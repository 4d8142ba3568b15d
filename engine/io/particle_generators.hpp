// The "particles" array of a scene file: lattice, random, file and list
// generators, each checked against the domain as it places its particles
// (docs/physics.md §4). Ids follow generation order. Random draws come from
// a platform-independent sampler, so a seed gives the same scene anywhere.
#pragma once

#include <filesystem>

#include "io/json_reader.hpp"
#include "model/state.hpp"

namespace soilunit::config {

/// Appends the particles of root["particles"] to state.particles; the
/// domain (state.domain) must already be read.
void read_particles(const Obj& root, const SpeciesTable& table, const std::filesystem::path& base_dir,
                    SimState& state);

}  // namespace soilunit::config
