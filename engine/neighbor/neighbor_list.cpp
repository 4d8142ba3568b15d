#include "neighbor/neighbor_list.hpp"

#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <utility>
#include <vector>

#include "core/error.hpp"
#include "neighbor/contact_history.hpp"
#include "neighbor/level_grids.hpp"

namespace soilunit {
namespace {

using namespace neighbor_detail;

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

void rebuild_neighbor_lists(const CompiledModel& model, SimState& s) {
  s.packed.current = false;  // positions wrap and the particles are re-sorted
  s.servo_sums_current = false;  // so are the force stage's per-owner sums
  ParticleArrays& p = s.particles;
  const std::size_t n = p.size();

  // 1. History, before indices change: the old list itself where the
  //    particles are those of the last rebuild, else keyed by stable ids.
  PairContacts& pc = s.pairs;
  const bool same_particles = pc.ids_at_build.size() == n && pc.owner_offsets.size() == n + 1 &&
                              std::equal(pc.ids_at_build.begin(), pc.ids_at_build.end(), p.id.begin());
  const std::vector<SavedHistory> saved_pairs = same_particles ? std::vector<SavedHistory>() : save_pair_history(s, model.features);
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
