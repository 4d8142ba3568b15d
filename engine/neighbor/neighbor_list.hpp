// Neighbor search: multi-level cell lists in the cell's fractional
// coordinates, a Verlet skin, and contact history carried across rebuilds.
//
// Why multi-level: with one grid sized for the largest sphere, a size ratio of
// 1:10 puts ~1,000 small spheres in each cell and every small sphere scans 27
// such cells. Instead spheres are grouped in levels of radius within a factor
// of two (Ogarko & Luding 2012); each level has its own grid sized for its
// largest sphere, and a pair of different levels is searched only from the
// smaller sphere, in the larger level's grid, over the 27 cells around it.
// The cost stays linear in N for any size ratio.
//
// Rebuilds also re-sort the particle arrays by (level, cell) so that spheres
// near in space are near in memory.
#pragma once

#include <utility>
#include <vector>

#include "model/model.hpp"
#include "model/state.hpp"

namespace soilunit {

/// Wraps periodic positions, checks non-periodic bounds, re-sorts particles,
/// rebuilds the pair and wall candidate lists, carries history over and builds
/// the gather index. Throws SimulationError if a sphere left the domain.
void rebuild_neighbor_lists(const CompiledModel& model, SimState& state);

/// True when some contact might have formed that the current lists miss.
bool neighbor_lists_stale(const CompiledModel& model, const SimState& state);

/// All pairs (id_a < id_b) whose surfaces are closer than `gap_m`, by brute
/// force with minimum image. For tests.
std::vector<std::pair<ParticleId, ParticleId>> brute_force_pairs(const SimState& state, double gap_m);

}  // namespace soilunit
