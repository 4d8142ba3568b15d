// Contact history across a neighbor rebuild (neighbor_list.cpp): saved
// under the pairs' stable particle ids where the particles changed, or
// looked up in the old list through the rebuild's permutation where they did
// not (model/contact_lists.hpp says why both give the same history).
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <utility>
#include <vector>

#include "model/model.hpp"
#include "model/state.hpp"

namespace soilunit::neighbor_detail {

/// The key of the pair (a, b) in either order.
inline std::uint64_t pair_key(ParticleId a, ParticleId b) {
  return (std::uint64_t(std::min(a, b)) << 32) | std::max(a, b);
}

/// History of one contact, stored in the orientation (smaller id -> larger id).
struct SavedHistory {
  std::uint64_t key;
  std::array<double, 6> values;  // shear xyz, roll xyz
  std::uint8_t bridge;
};

/// The contacts' non-zero history, keyed by id pair, sorted.
std::vector<SavedHistory> save_pair_history(const SimState& s, const Features& features);
/// The wall contacts' non-zero history, keyed by (wall, id), sorted.
std::vector<SavedHistory> save_wall_history(const SimState& s);
/// The saved history of `key`, or nullptr.
const SavedHistory* find_saved(const std::vector<SavedHistory>& saved, std::uint64_t key);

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

/// History columns for the new list (rebuild step 6), the old history carried
/// over: through the permutation `order` (new index -> old) where the particles
/// are the same, else by id from `saved_pairs`.
void carry_pair_history(PairContacts& pc, const OldPairs& old_pairs, bool same_particles,
                        const std::vector<SavedHistory>& saved_pairs, const std::vector<Index>& order,
                        const ParticleArrays& p, const Features& features);

}  // namespace soilunit::neighbor_detail
