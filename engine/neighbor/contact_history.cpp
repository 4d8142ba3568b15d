#include "neighbor/contact_history.hpp"

#include <algorithm>

namespace soilunit::neighbor_detail {
namespace {

bool by_key(const SavedHistory& a, const SavedHistory& b) { return a.key < b.key; }

}  // namespace

std::vector<SavedHistory> save_pair_history(const SimState& s, const Features& features) {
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
    if (a > b)  // stored as seen from the lower id
      for (std::size_t c = 0; c < (features.rolling_history_even ? 3u : 6u); ++c) v[c] = -v[c];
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
    const double roll_sign = features.rolling_history_even ? 1.0 : sign;
    if (rolling) pc.roll_x[k] = roll_sign * v[3], pc.roll_y[k] = roll_sign * v[4], pc.roll_z[k] = roll_sign * v[5];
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
}  // namespace soilunit::neighbor_detail
