// The neighbor search's grids: spheres in levels of radius within a factor
// of two, each level with its own grid in the cell's fractional coordinates,
// bins numbered along a Z-order curve; the particles sorted by (level, bin).
// Internal to the neighbor search (neighbor_list.cpp).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/domain.hpp"
#include "core/particles.hpp"

namespace soilunit::neighbor_detail {

inline constexpr int kMaxLevels = 8;

/// The Z-order rank of every bin of a grid of the given dimensions (cached per thread and level).
const std::vector<std::uint32_t>& z_order_rank(int level, const std::array<int, 3>& bins);

/// One level's grid in fractional coordinates.
struct Grid {
  std::array<int, 3> bins{1, 1, 1};
  double cell_size_m = 0;  // the pair cutoff this grid serves (largest radius of the level)
  std::size_t first_bin = 0;  // offset of this grid's bins in the global bin numbering
  const std::vector<std::uint32_t>* rank = nullptr;  // row-major bin -> its place on the Z-order curve
  std::size_t bin_count() const { return std::size_t(bins[0]) * bins[1] * bins[2]; }
  /// Global number of bin (bx, by, bz): bins are numbered along a Z-order
  /// (Morton) curve, so the particles, sorted by bin, keep their neighbours
  /// close in memory at any domain size. Row-major numbering put the bins of
  /// the layer below a whole layer away, which stops fitting the cache as the
  /// domain widens (cost per particle-step fell with N; BENCHMARKS.md).
  std::size_t bin(int bx, int by, int bz) const {
    return first_bin + (*rank)[(std::size_t(bz) * bins[1] + by) * bins[0] + bx];
  }
  int coordinate(double s, int axis) const {
    int c = static_cast<int>(std::floor(s * bins[axis]));
    return std::clamp(c, 0, bins[axis] - 1);
  }
};

/// The size levels (radii within a factor of two), each with its grid.
struct LevelGrids {
  std::vector<std::uint8_t> level;  ///< per particle
  std::array<Grid, kMaxLevels> grids;
  std::size_t total_bins = 0;
  double largest_cutoff_m = 0;  ///< the widest pair cutoff with skin and bridge margin [m]
};

/// Levels and grids for the particles: bins at least one pair cutoff (with
/// skin and bridge margin) wide, their count linear in N; throws
/// SimulationError where a periodic cell is narrower than two cutoffs.
LevelGrids make_level_grids(const ParticleArrays& p, const Domain& d, double skin, double margin);

/// The particles sorted by (level, bin), each bin's range, and their
/// fractional coordinates.
struct BinnedParticles {
  std::vector<double> frac;              ///< 3 per particle, in the sorted order
  std::vector<std::uint32_t> bin_start;  ///< bin b holds particles [bin_start[b], bin_start[b+1])
  std::vector<Index> order;              ///< order[new index] = old index
};

/// Counting sort of the particles by (level, bin): permutes them and the levels.
BinnedParticles sort_into_bins(ParticleArrays& p, const Domain& d, LevelGrids& levels);

}  // namespace soilunit::neighbor_detail
