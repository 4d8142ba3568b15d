#include "neighbor/neighbor_list.hpp"

#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <utility>
#include <vector>

#include "contact/kernels.hpp"
#include "core/error.hpp"

namespace soilunit {
namespace {

constexpr int kMaxLevels = 8;

std::uint64_t pair_key(ParticleId a, ParticleId b) {
  return (std::uint64_t(std::min(a, b)) << 32) | std::max(a, b);
}

/// History of one contact, stored in the orientation (smaller id -> larger id).
struct SavedHistory {
  std::uint64_t key;
  std::array<double, 6> values;  // shear xyz, roll xyz
  std::uint8_t bridge;
};

bool by_key(const SavedHistory& a, const SavedHistory& b) { return a.key < b.key; }

std::vector<SavedHistory> save_pair_history(const SimState& s) {
  const PairContacts& p = s.pairs;
  const bool rolling = !p.roll_x.empty();
  const bool bridges = !p.bridge.empty();
  std::vector<SavedHistory> saved;
  for (std::size_t k = 0; k < p.size(); ++k) {
    std::array<double, 6> v{p.shear_x[k], p.shear_y[k], p.shear_z[k], 0, 0, 0};
    if (rolling) v[3] = p.roll_x[k], v[4] = p.roll_y[k], v[5] = p.roll_z[k];
    const std::uint8_t bridge = bridges ? p.bridge[k] : 0;
    if (!bridge && v == std::array<double, 6>{}) continue;
    const ParticleId a = s.particles.id[p.i[k]];
    const ParticleId b = s.particles.id[p.j[k]];
    if (a > b)
      for (double& x : v) x = -x;
    saved.push_back({pair_key(a, b), v, bridge});
  }
  std::sort(saved.begin(), saved.end(), by_key);
  return saved;
}

std::vector<SavedHistory> save_wall_history(const SimState& s) {
  const WallContacts& w = s.wall_contacts;
  const bool rolling = !w.roll_x.empty();
  std::vector<SavedHistory> saved;
  for (std::size_t k = 0; k < w.size(); ++k) {
    std::array<double, 6> v{w.shear_x[k], w.shear_y[k], w.shear_z[k], 0, 0, 0};
    if (rolling) v[3] = w.roll_x[k], v[4] = w.roll_y[k], v[5] = w.roll_z[k];
    if (v == std::array<double, 6>{}) continue;
    saved.push_back({(std::uint64_t(w.wall[k]) << 32) | s.particles.id[w.particle[k]], v, 0});
  }
  std::sort(saved.begin(), saved.end(), by_key);
  return saved;
}

const SavedHistory* find_saved(const std::vector<SavedHistory>& saved, std::uint64_t key) {
  auto it = std::lower_bound(saved.begin(), saved.end(), SavedHistory{key, {}, 0}, by_key);
  return (it != saved.end() && it->key == key) ? &*it : nullptr;
}

/// The last list's pairs and history, moved aside by a rebuild whose
/// particles are the ones of the last rebuild (PairContacts::ids_at_build).
struct OldPairs {
  std::vector<Index> j;
  std::vector<std::uint32_t> owner_offsets;
  std::vector<double> shear_x, shear_y, shear_z, roll_x, roll_y, roll_z;
  std::vector<std::uint8_t> bridge;

  explicit OldPairs(PairContacts& pc)
      : j(std::move(pc.j)), owner_offsets(std::move(pc.owner_offsets)), shear_x(std::move(pc.shear_x)),
        shear_y(std::move(pc.shear_y)), shear_z(std::move(pc.shear_z)), roll_x(std::move(pc.roll_x)),
        roll_y(std::move(pc.roll_y)), roll_z(std::move(pc.roll_z)), bridge(std::move(pc.bridge)) {
    pc.j.clear(), pc.owner_offsets.clear(), pc.bridge.clear();
    for (auto* column : {&pc.shear_x, &pc.shear_y, &pc.shear_z, &pc.roll_x, &pc.roll_y, &pc.roll_z}) column->clear();
  }

  /// The old entry of the pair of old particles (a, b) and +1, or (b, a)
  /// and -1; {size, 0} if the pair was no candidate.
  std::pair<std::size_t, double> find(Index a, Index b) const {
    for (std::uint32_t e = owner_offsets[a]; e < owner_offsets[a + 1]; ++e)
      if (j[e] == b) return {e, 1.0};
    for (std::uint32_t e = owner_offsets[b]; e < owner_offsets[b + 1]; ++e)
      if (j[e] == a) return {e, -1.0};
    return {j.size(), 0.0};
  }
};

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

std::string describe(const Vec3& v) {
  std::ostringstream out;
  out << "(" << v.x() << ", " << v.y() << ", " << v.z() << ") m";
  return out.str();
}

/// Step 2: wraps every sphere into the periodic cell; refuses one outside a
/// non-periodic box.
void wrap_into_cell(SimState& s) {
  ParticleArrays& p = s.particles;
  const std::size_t n = p.size();
  const Domain& d = s.domain;
  const Mat3 h = d.cell_m;
  const Mat3 h_inv = h.inverse();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 x(p.x[i], p.y[i], p.z[i]);
    const Vec3 frac = h_inv * (x - d.origin_m);
    Vec3 shift = Vec3::Zero();
    for (int k = 0; k < 3; ++k) {
      if (d.periodic[k]) {
        shift[k] = -std::floor(frac[k]);
      } else if (frac[k] < 0.0 || frac[k] > 1.0) {
        std::ostringstream msg;
        msg << "particle " << p.id[i] << " left the domain along axis " << "xyz"[k] << " at step " << s.step
            << " (t = " << s.time_s << " s, position " << describe(x)
            << "); a wall is missing, the domain is too small, or the run became unstable";
        throw SimulationError(msg.str());
      }
    }
    if (shift != Vec3::Zero()) {
      const Vec3 wrapped = x + h * shift;
      p.x[i] = wrapped.x(), p.y[i] = wrapped.y(), p.z[i] = wrapped.z();
    }
  }
}

/// Step 3: the size levels (radii within a factor of two), each with its grid.
struct LevelGrids {
  std::vector<std::uint8_t> level;  ///< per particle
  std::array<Grid, kMaxLevels> grids;
  std::size_t total_bins = 0;
  double largest_cutoff_m = 0;  ///< the widest pair cutoff with skin and bridge margin [m]
};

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

/// Step 4: the particles sorted by (level, bin), each bin's range, and their
/// fractional coordinates.
struct BinnedParticles {
  std::vector<double> frac;              ///< 3 per particle, in the sorted order
  std::vector<std::uint32_t> bin_start;  ///< bin b holds particles [bin_start[b], bin_start[b+1])
  std::vector<Index> order;              ///< order[new index] = old index
};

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

/// Step 5: the candidate pairs into pc.i, pc.j, pc.image.
void find_candidate_pairs(PairContacts& pc, const ParticleArrays& p, const Domain& d, const LevelGrids& levels,
                          const BinnedParticles& binned, double skin, double margin) {
  const std::size_t n = p.size();
  const Mat3 h = d.cell_m;
  const std::array<Grid, kMaxLevels>& grids = levels.grids;
  const std::vector<std::uint8_t>& level = levels.level;
  const std::vector<double>& frac = binned.frac;
  const std::vector<std::uint32_t>& bin_start = binned.bin_start;
  struct Found {
    Index j;
    std::uint8_t image;
  };
  const int threads = std::ptrdiff_t(n) >= kMinParallelItems ? omp_get_max_threads() : 1;
  std::vector<std::vector<Index>> part_i(threads);
  std::vector<std::vector<Found>> part_found(threads);
#pragma omp parallel num_threads(threads)
  {
    const int t = omp_get_thread_num();
    std::vector<Found> local;
    std::vector<std::size_t> bins_seen;
#pragma omp for schedule(static)
    for (std::ptrdiff_t ii = 0; ii < std::ptrdiff_t(n); ++ii) {
      const std::size_t i = std::size_t(ii);
      local.clear();
      const double si[3] = {frac[3 * i], frac[3 * i + 1], frac[3 * i + 2]};
      const double ri = p.radius_m[i];
      // Search the own level and the levels of larger spheres (lower numbers),
      // whose cells are big enough for a +-1 stencil around this sphere.
      for (int b = level[i]; b >= 0; --b) {
        const Grid& g = grids[b];
        if (g.bin_count() == 0) continue;
        int c[3];
        for (int k = 0; k < 3; ++k) c[k] = g.coordinate(si[k], k);
        bins_seen.clear();
        for (int oz = -1; oz <= 1; ++oz)
          for (int oy = -1; oy <= 1; ++oy)
            for (int ox = -1; ox <= 1; ++ox) {
              int q[3] = {c[0] + ox, c[1] + oy, c[2] + oz};
              bool inside = true;
              for (int k = 0; k < 3; ++k) {
                if (q[k] < 0 || q[k] >= g.bins[k]) {
                  if (!d.periodic[k]) inside = false;
                  else q[k] = (q[k] + g.bins[k]) % g.bins[k];
                }
              }
              if (!inside) continue;
              bins_seen.push_back(g.bin(q[0], q[1], q[2]));
            }
        std::sort(bins_seen.begin(), bins_seen.end());
        bins_seen.erase(std::unique(bins_seen.begin(), bins_seen.end()), bins_seen.end());
        for (std::size_t bin : bins_seen) {
          for (std::uint32_t j = bin_start[bin]; j < bin_start[bin + 1]; ++j) {
            if (b == level[i] && j <= i) continue;
            double ds[3];
            int img[3];
            for (int k = 0; k < 3; ++k) {
              ds[k] = frac[3 * j + k] - si[k];
              img[k] = d.periodic[k] ? -static_cast<int>(std::nearbyint(ds[k])) : 0;
              ds[k] += img[k];
            }
            const Vec3 dx = h * Vec3(ds[0], ds[1], ds[2]);
            const double cut = ri + p.radius_m[j] + margin + skin;
            if (dx.squaredNorm() < cut * cut) {
              const auto code = static_cast<std::uint8_t>((img[0] + 1) * 9 + (img[1] + 1) * 3 + (img[2] + 1));
              local.push_back({j, code});
            }
          }
        }
      }
      std::sort(local.begin(), local.end(), [](const Found& a, const Found& b) { return a.j < b.j; });
      for (const Found& f : local) {
        part_i[t].push_back(static_cast<Index>(i));
        part_found[t].push_back(f);
      }
    }
  }

  // Concatenated in thread order: the serial order.
  std::size_t total = 0;
  for (int t = 0; t < threads; ++t) total += part_i[t].size();
  pc.i.clear(), pc.j.clear(), pc.image.clear();
  pc.i.reserve(total), pc.j.reserve(total), pc.image.reserve(total);
  for (int t = 0; t < threads; ++t) {
    pc.i.insert(pc.i.end(), part_i[t].begin(), part_i[t].end());
    for (const Found& f : part_found[t]) pc.j.push_back(f.j), pc.image.push_back(f.image);
  }
}

/// Step 6: history columns for the new list, the old history carried over.
void carry_pair_history(PairContacts& pc, const OldPairs& old_pairs, bool same_particles,
                        const std::vector<SavedHistory>& saved_pairs, const std::vector<Index>& order,
                        const ParticleArrays& p, const Features& features) {
  const std::size_t total = pc.size();
  const bool rolling = features.rolling;
  const bool capillary = features.capillary;
  for (auto* column : {&pc.shear_x, &pc.shear_y, &pc.shear_z}) column->assign(total, 0.0);
  // Only grown, never refilled: the force stage writes every touching pair's
  // load before anything reads it, and a refill cost 64 bytes per pair per
  // rebuild (8% of a settling bed's run, most of it page faults).
  if (pc.load.size() < total) pc.load.resize(total);
  for (auto* column : {&pc.roll_x, &pc.roll_y, &pc.roll_z}) column->assign(rolling ? total : 0, 0.0);
  pc.bridge.assign(capillary ? total : 0, 0);
  pc.touching.assign(total, 0);
  // Old history into new pair k, times sign (-1: the pair's orientation flipped).
  auto carry = [&](std::size_t k, double sign, const std::array<double, 6>& v, std::uint8_t bridge) {
    pc.touching[k] = 1;  // "history may be non-zero": the force kernel clears it on separation
    pc.shear_x[k] = sign * v[0], pc.shear_y[k] = sign * v[1], pc.shear_z[k] = sign * v[2];
    if (rolling) pc.roll_x[k] = sign * v[3], pc.roll_y[k] = sign * v[4], pc.roll_z[k] = sign * v[5];
    if (capillary) pc.bridge[k] = bridge;
  };
  if (same_particles && !old_pairs.j.empty()) {
    // order[new index] = old index. What the id path below carries, and
    // nothing else: an old entry whose history is all zero (either sign) and
    // has no bridge is left out.
    const bool old_rolling = !old_pairs.roll_x.empty(), old_bridges = !old_pairs.bridge.empty();
#pragma omp parallel for schedule(static) if (std::ptrdiff_t(total) >= kMinParallelItems)
    for (std::ptrdiff_t kk = 0; kk < std::ptrdiff_t(total); ++kk) {
      const std::size_t k = std::size_t(kk);
      const auto [e, sign] = old_pairs.find(order[pc.i[k]], order[pc.j[k]]);
      if (sign == 0.0) continue;
      std::array<double, 6> v{old_pairs.shear_x[e], old_pairs.shear_y[e], old_pairs.shear_z[e], 0, 0, 0};
      if (old_rolling) v[3] = old_pairs.roll_x[e], v[4] = old_pairs.roll_y[e], v[5] = old_pairs.roll_z[e];
      const std::uint8_t bridge = old_bridges ? old_pairs.bridge[e] : 0;
      if (!bridge && v == std::array<double, 6>{}) continue;
      carry(k, sign, v, bridge);
    }
  }
  if (!saved_pairs.empty()) {
#pragma omp parallel for schedule(static) if (std::ptrdiff_t(total) >= kMinParallelItems)
    for (std::ptrdiff_t kk = 0; kk < std::ptrdiff_t(total); ++kk) {
      const std::size_t k = std::size_t(kk);
      const ParticleId a = p.id[pc.i[k]], b = p.id[pc.j[k]];
      const SavedHistory* h_old = find_saved(saved_pairs, pair_key(a, b));
      if (!h_old) continue;
      carry(k, a < b ? 1.0 : -1.0, h_old->values, h_old->bridge);
    }
  }
}

/// Step 6: owner ranges and the j-side index of the new list.
void index_pairs(PairContacts& pc, std::size_t n) {
  const std::size_t total = pc.size();
  pc.owner_offsets.assign(n + 1, 0);
  pc.j_offsets.assign(n + 1, 0);
  for (std::size_t k = 0; k < total; ++k) ++pc.owner_offsets[pc.i[k] + 1], ++pc.j_offsets[pc.j[k] + 1];
  for (std::size_t i = 0; i < n; ++i) {
    pc.owner_offsets[i + 1] += pc.owner_offsets[i];
    pc.j_offsets[i + 1] += pc.j_offsets[i];
  }
  pc.plan.threads = 0;  // the force stage plans its split for this list
  pc.j_pairs.resize(total);
  {
    std::vector<std::uint32_t> fill(pc.j_offsets.begin(), pc.j_offsets.end() - 1);
    for (std::size_t k = 0; k < total; ++k) pc.j_pairs[fill[pc.j[k]]++] = static_cast<std::uint32_t>(k);
  }
}

/// Step 7: wall candidates, ordered by (wall, particle), their history carried over.
void find_wall_candidates(const CompiledModel& model, SimState& s, const std::vector<SavedHistory>& saved_walls) {
  const ParticleArrays& p = s.particles;
  const std::size_t n = p.size();
  const double skin = model.skin_m;
  const bool rolling = model.features.rolling;
  WallContacts& wc = s.wall_contacts;
  wc.wall.clear(), wc.particle.clear();
  for (std::size_t w = 0; w < model.spec.walls.size(); ++w) {
    for (std::size_t i = 0; i < n; ++i) {
      if (p.species[i] < 64 && (model.spec.walls[w].transparent_to_species >> p.species[i] & 1u)) continue;
      const WallGap g = wall_gap(model.spec.walls[w], s.walls[w], Vec3(p.x[i], p.y[i], p.z[i]), p.radius_m[i]);
      if (g.gap_m < skin) wc.wall.push_back(static_cast<std::uint32_t>(w)), wc.particle.push_back(Index(i));
    }
  }
  const std::size_t nw = wc.size();
  for (auto* column : {&wc.shear_x, &wc.shear_y, &wc.shear_z, &wc.force_x, &wc.force_y, &wc.force_z, &wc.torque_x,
                       &wc.torque_y, &wc.torque_z, &wc.contact_x, &wc.contact_y, &wc.contact_z})
    column->assign(nw, 0.0);
  for (auto* column : {&wc.roll_x, &wc.roll_y, &wc.roll_z}) column->assign(rolling ? nw : 0, 0.0);
  wc.touching.assign(nw, 0);
  for (std::size_t k = 0; k < nw; ++k) {
    const SavedHistory* h_old = find_saved(saved_walls, (std::uint64_t(wc.wall[k]) << 32) | p.id[wc.particle[k]]);
    if (!h_old) continue;
    wc.shear_x[k] = h_old->values[0], wc.shear_y[k] = h_old->values[1], wc.shear_z[k] = h_old->values[2];
    if (rolling) wc.roll_x[k] = h_old->values[3], wc.roll_y[k] = h_old->values[4], wc.roll_z[k] = h_old->values[5];
  }
}

}  // namespace

double largest_interaction_range_m(const CompiledModel& model, const SimState& state) {
  double r_max = 0;
  for (double r : state.particles.radius_m) r_max = std::max(r_max, r);
  return 2 * r_max + model.capillary_margin_m;
}

void rebuild_neighbor_lists(const CompiledModel& model, SimState& s) {
  s.packed.current = false;  // positions wrap and the particles are re-sorted
  ParticleArrays& p = s.particles;
  const std::size_t n = p.size();

  // 1. History, before indices change: the old list itself where the
  //    particles are those of the last rebuild, else keyed by stable ids.
  PairContacts& pc = s.pairs;
  const bool same_particles = pc.ids_at_build.size() == n && pc.owner_offsets.size() == n + 1 &&
                              std::equal(pc.ids_at_build.begin(), pc.ids_at_build.end(), p.id.begin());
  const std::vector<SavedHistory> saved_pairs = same_particles ? std::vector<SavedHistory>() : save_pair_history(s);
  const std::vector<SavedHistory> saved_walls = save_wall_history(s);

  // 2. Wrap into the periodic cell; refuse spheres outside a non-periodic box.
  wrap_into_cell(s);

  // 3. Levels of radius within a factor of two, each with its own grid.
  LevelGrids levels = make_level_grids(p, s.domain, model.skin_m, model.capillary_margin_m);

  // The old list moves aside past the checks that can throw, so a failed
  // rebuild leaves it whole. (Its memory is freed with it: glibc hands the
  // same pages to the new columns, fewer page faults than keeping two lists.)
  const OldPairs old_pairs(pc);

  // 4. Counting sort by (level, bin): spatial locality and cell ranges at once.
  const BinnedParticles binned = sort_into_bins(p, s.domain, levels);

  // 5. Candidate pairs, per particle in ascending order, threads over
  //    contiguous particle ranges so concatenation keeps the serial order.
  find_candidate_pairs(pc, p, s.domain, levels, binned, model.skin_m, model.capillary_margin_m);

  // 6. Carry history over, build the gather index.
  carry_pair_history(pc, old_pairs, same_particles, saved_pairs, binned.order, p, model.features);
  index_pairs(pc, n);

  // 7. Wall candidates, ordered by (wall, particle).
  find_wall_candidates(model, s, saved_walls);

  pc.ids_at_build = p.id;

  // 8. Reference for the staleness test.
  s.reference.x = p.x, s.reference.y = p.y, s.reference.z = p.z;
  s.reference.cell_m = s.domain.cell_m;
  s.reference.largest_cutoff_m = levels.largest_cutoff_m;
  for (WallState& w : s.walls) w.moved_since_build_m = 0;
  ++s.rebuilds;
}

bool neighbor_lists_stale(const CompiledModel& model, const SimState& s) {
  const ParticleArrays& p = s.particles;
  const NeighborReference& ref = s.reference;
  const std::ptrdiff_t n = std::ptrdiff_t(p.size());
  if (ref.x.size() != p.size()) return true;
  const bool deformed = s.domain.cell_m != ref.cell_m;
  // Displacement net of the cell's affine flow since the rebuild.
  const Mat3 map = s.domain.cell_m * ref.cell_m.inverse();
  const Vec3 o = s.domain.origin_m;
  double max2 = 0;
#pragma omp parallel reduction(max : max2) if (n >= kMinParallelItems)
  {
    const auto [begin, end] = s.pairs.plan.particles_of(omp_get_thread_num(), omp_get_num_threads(), p.size());
    for (std::ptrdiff_t i = std::ptrdiff_t(begin); i < std::ptrdiff_t(end); ++i) {
      double dx, dy, dz;
      if (deformed) {
        const Vec3 mapped = o + map * (Vec3(ref.x[i], ref.y[i], ref.z[i]) - o);
        dx = p.x[i] - mapped.x(), dy = p.y[i] - mapped.y(), dz = p.z[i] - mapped.z();
      } else {
        dx = p.x[i] - ref.x[i], dy = p.y[i] - ref.y[i], dz = p.z[i] - ref.z[i];
      }
      max2 = std::max(max2, dx * dx + dy * dy + dz * dz);
    }
  }
  const double max_disp = std::sqrt(max2);
  // A branch vector of length <= cutoff stretches by at most |F - I| cutoff.
  const double affine = deformed ? (map - Mat3::Identity()).norm() * ref.largest_cutoff_m : 0.0;
  if (2 * max_disp + affine > model.skin_m) return true;
  for (const WallState& w : s.walls)
    if (max_disp + w.moved_since_build_m > model.skin_m) return true;
  return false;
}

std::vector<std::pair<ParticleId, ParticleId>> brute_force_pairs(const SimState& s, double gap_m) {
  const ParticleArrays& p = s.particles;
  const Mat3 h = s.domain.cell_m;
  const Mat3 h_inv = h.inverse();
  std::vector<std::pair<ParticleId, ParticleId>> out;
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      Vec3 ds = h_inv * Vec3(p.x[j] - p.x[i], p.y[j] - p.y[i], p.z[j] - p.z[i]);
      for (int k = 0; k < 3; ++k)
        if (s.domain.periodic[k]) ds[k] -= std::nearbyint(ds[k]);
      const double cut = p.radius_m[i] + p.radius_m[j] + gap_m;
      if ((h * ds).squaredNorm() < cut * cut)
        out.emplace_back(std::min(p.id[i], p.id[j]), std::max(p.id[i], p.id[j]));
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace soilunit
