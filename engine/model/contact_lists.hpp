// Candidate contacts (Verlet list) with their history, as structure-of-arrays.
//
// Design: one entry per candidate pair (i, j) found within cutoff + skin at the
// last rebuild, in a deterministic order (owner i ascending, then j ascending).
// The history columns (tangential spring, rolling angle, capillary bridge) sit
// beside the pair columns and survive rebuilds (neighbor/contact_history.cpp), with the
// sign flipped when the pair's orientation changed. When the particles are
// the ones of the last rebuild, a new pair finds its old entry through the
// rebuild's permutation of the particles, among the few pairs of its old
// owner; otherwise (particles added, removed or reordered in between) the
// history is saved under the pair's stable particle ids and looked up again.
// Both give the same history. A pair that separates keeps zero history.
//
// Rejected alternative: history in a hash map keyed by ids, looked up every
// step: simpler to keep, but a hash probe per contact per step costs more than
// the whole force kernel of the linear law.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "core/cache_aligned.hpp"
#include "core/types.hpp"
#include "model/force_plan.hpp"

namespace soilunit {

/// Image code: (a+1)*9 + (b+1)*3 + (c+1) for the periodic shift a*A + b*B + c*C.
inline constexpr std::uint8_t kNoImage = 13;

/// Force on j and torque on j of one contact, in one cache line so that the
/// j-side gather of the threaded force stage loads one line per contact
/// (six separate columns cost six). The line's last two doubles carry the
/// contact's linear-law constants for the stress report's stiffness
/// estimates (measure.cpp); 0 under Hertz.
struct alignas(64) PairLoad {
  double force_N[3];      ///< force on j [N]
  double torque_j_Nm[3];  ///< torque on j [N m]
  double stiffness_N_m;        ///< k_N [N/m]
  double normal_damping_Ns_m;  ///< c_N [N s/m]

  Vec3 force() const { return Vec3(force_N[0], force_N[1], force_N[2]); }
};

struct PairContacts {
  std::vector<Index> i, j;
  std::vector<std::uint8_t> image;  ///< j is taken at x_j + shift(image)
  // history, orientation i -> j
  std::vector<double> shear_x, shear_y, shear_z;  ///< tangential spring displacement [m]
  std::vector<double> roll_x, roll_y, roll_z;     ///< rolling angle [rad]; empty without rolling
  std::vector<std::uint8_t> bridge;               ///< 1: capillary bridge alive; empty without capillarity
  std::vector<std::uint8_t> touching;             ///< 1: overlapping at the last force evaluation
  // No per-pair constants of the linear law (k_N, c_N, c_T): the kernel
  // computes them for each touching pair from the partners' velocity records
  // (packed_particles.hpp). Three columns streamed for every candidate cost
  // more than the two divisions and two square roots eight lanes at a time
  // (measured in commit 1a2802d).
  /// Per-pair results for the j side; valid where touching != 0 after a force
  /// stage that stores them (SimState::record_pair_forces; otherwise only the
  /// pairs whose j side is gathered, ForcePlan).
  /// At least as long as the pair list (grown by rebuilds, never shrunk).
  std::vector<PairLoad> load;
  /// Pairs are sorted by owner i: owner i's pairs are [owner_offsets[i], owner_offsets[i+1]).
  std::vector<std::uint32_t> owner_offsets;
  /// Pairs in which particle p is the j side, ascending:
  /// j_pairs[j_offsets[p] .. j_offsets[p+1]).
  std::vector<std::uint32_t> j_offsets, j_pairs;
  /// How the force stage splits the owners among `threads` threads, for the
  /// current list (threads == 0: not yet planned; a rebuild resets it).
  ForcePlan plan;
  /// The force stage's j-side sums, per particle: fx, fy, fz, tx, ty, tz and
  /// two unused (one cache line, aligned to one). All zero between force stages.
  CacheAlignedVector<double> j_sums;
  /// Particle ids at the last rebuild, index by index. While the particle
  /// arrays still hold exactly these, the next rebuild carries the history
  /// through its permutation of the particles; otherwise by id.
  std::vector<ParticleId> ids_at_build;

  std::size_t size() const { return i.size(); }
};

struct WallContacts {
  std::vector<std::uint32_t> wall;
  std::vector<Index> particle;
  std::vector<double> shear_x, shear_y, shear_z;
  std::vector<double> roll_x, roll_y, roll_z;
  std::vector<std::uint8_t> touching;
  std::vector<double> force_x, force_y, force_z;     ///< force on the particle [N]
  std::vector<double> torque_x, torque_y, torque_z;  ///< torque on the particle [N m]
  std::vector<double> contact_x, contact_y, contact_z;  ///< contact point, for the wall torque [m]

  std::size_t size() const { return particle.size(); }
};

}  // namespace soilunit
