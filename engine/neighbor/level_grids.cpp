#include "neighbor/level_grids.hpp"

#include <omp.h>

#include <sstream>
#include <utility>

#include "core/error.hpp"

namespace soilunit::neighbor_detail {

/// The Z-order rank of every bin of a grid of the given dimensions. It
/// depends on the dimensions alone and a sort of every bin is costly (a
/// settling bed rebuilds every few steps), so each thread keeps the last
/// table per level and recomputes it only when the dimensions change.
const std::vector<std::uint32_t>& z_order_rank(int level, const std::array<int, 3>& bins) {
  struct Table {
    std::array<int, 3> bins{0, 0, 0};
    std::vector<std::uint32_t> rank;
  };
  thread_local std::array<Table, kMaxLevels> tables;
  Table& t = tables[level];
  if (t.bins == bins && !t.rank.empty()) return t.rank;
  auto spread = [](std::uint64_t v) {  // bit k of v to bit 3k (v < 2^21)
    v &= 0x1fffff;
    v = (v | v << 32) & 0x1f00000000ffffULL;
    v = (v | v << 16) & 0x1f0000ff0000ffULL;
    v = (v | v << 8) & 0x100f00f00f00f00fULL;
    v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
    v = (v | v << 2) & 0x1249249249249249ULL;
    return v;
  };
  const std::size_t count = std::size_t(bins[0]) * bins[1] * bins[2];
  std::vector<std::pair<std::uint64_t, std::uint32_t>> code(count);
  for (int z = 0; z < bins[2]; ++z)
    for (int y = 0; y < bins[1]; ++y)
      for (int x = 0; x < bins[0]; ++x) {
        const std::uint32_t row_major = static_cast<std::uint32_t>((std::size_t(z) * bins[1] + y) * bins[0] + x);
        code[row_major] = {spread(x) | spread(y) << 1 | spread(z) << 2, row_major};
      }
  std::sort(code.begin(), code.end());
  t.rank.resize(count);
  for (std::size_t r = 0; r < count; ++r) t.rank[code[r].second] = static_cast<std::uint32_t>(r);
  t.bins = bins;
  return t.rank;
}

LevelGrids make_level_grids(const ParticleArrays& p, const Domain& d, double skin, double margin) {
  const std::size_t n = p.size();
  double r_min = 1e300, r_max = 0;
  for (double r : p.radius_m) r_min = std::min(r_min, r), r_max = std::max(r_max, r);
  if (n == 0) r_min = r_max = 1;
  const int levels = std::min(kMaxLevels, 1 + static_cast<int>(std::floor(std::log2(r_max / r_min))));
  std::vector<std::uint8_t> level(n, 0);
  std::array<double, kMaxLevels> level_radius{};
  if (levels == 1) {
    level_radius[0] = r_max;  // (a logarithm per sphere would say the same)
  } else {
    for (std::size_t i = 0; i < n; ++i) {
      const int l = std::min(levels - 1, static_cast<int>(std::floor(std::log2(r_max / p.radius_m[i]))));
      level[i] = static_cast<std::uint8_t>(l);
      level_radius[l] = std::max(level_radius[l], p.radius_m[i]);
    }
  }
  const double largest_cutoff = 2 * r_max + margin + skin;
  for (int k = 0; k < 3; ++k) {
    if (d.periodic[k] && d.width(k) < 2 * largest_cutoff) {
      std::ostringstream msg;
      msg << "periodic cell width " << d.width(k) << " m along axis " << "xyz"[k]
          << " is less than twice the largest interaction range " << largest_cutoff
          << " m; enlarge the cell or shrink the spheres";
      throw SimulationError(msg.str());
    }
  }
  std::array<Grid, kMaxLevels> grids;
  std::size_t total_bins = 0;
  for (int l = 0; l < levels; ++l) {
    Grid& g = grids[l];
    g.cell_size_m = level_radius[l] > 0 ? 2 * level_radius[l] + margin + skin : largest_cutoff;
    // Keep the bin count linear in N even for a huge, sparse domain.
    double size = g.cell_size_m;
    const double cap = 8.0 * double(n) + 64.0;
    for (;;) {
      double count = 1;
      for (int k = 0; k < 3; ++k) {
        g.bins[k] = std::max(1, static_cast<int>(std::floor(d.width(k) / size)));
        count *= g.bins[k];
      }
      if (count <= cap) break;
      size *= 1.26;  // ~cube root of 2
    }
    g.first_bin = total_bins;
    total_bins += g.bin_count();
    g.rank = &z_order_rank(l, g.bins);
  }
  return {std::move(level), grids, total_bins, largest_cutoff};
}

BinnedParticles sort_into_bins(ParticleArrays& p, const Domain& d, LevelGrids& levels) {
  const std::size_t n = p.size();
  const Mat3 h_inv = d.cell_m.inverse();
  const std::array<Grid, kMaxLevels>& grids = levels.grids;
  std::vector<std::uint8_t>& level = levels.level;
  const std::size_t total_bins = levels.total_bins;
  std::vector<double> frac(3 * n);
  std::vector<std::uint32_t> bin_of(n);
  const bool parallel_particles = std::ptrdiff_t(n) >= kMinParallelItems;
#pragma omp parallel for schedule(static) if (parallel_particles)
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 f = h_inv * (Vec3(p.x[i], p.y[i], p.z[i]) - d.origin_m);
    const Grid& g = grids[level[i]];
    const int bx = g.coordinate(f.x(), 0), by = g.coordinate(f.y(), 1), bz = g.coordinate(f.z(), 2);
    bin_of[i] = static_cast<std::uint32_t>(g.bin(bx, by, bz));
  }
  std::vector<std::uint32_t> bin_start(total_bins + 1, 0);
  for (std::size_t i = 0; i < n; ++i) ++bin_start[bin_of[i] + 1];
  for (std::size_t b = 0; b < total_bins; ++b) bin_start[b + 1] += bin_start[b];
  std::vector<Index> order(n);
  {
    std::vector<std::uint32_t> fill(bin_start.begin(), bin_start.end() - 1);
    for (std::size_t i = 0; i < n; ++i) order[fill[bin_of[i]]++] = static_cast<Index>(i);
  }
  p.permute(order);
  {
    std::vector<std::uint8_t> sorted_level(n);
    for (std::size_t k = 0; k < n; ++k) sorted_level[k] = level[order[k]];
    level.swap(sorted_level);
  }
#pragma omp parallel for schedule(static) if (parallel_particles)
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 f = h_inv * (Vec3(p.x[i], p.y[i], p.z[i]) - d.origin_m);
    frac[3 * i] = f.x(), frac[3 * i + 1] = f.y(), frac[3 * i + 2] = f.z();
  }
  return {std::move(frac), std::move(bin_start), std::move(order)};
}

}  // namespace soilunit::neighbor_detail
