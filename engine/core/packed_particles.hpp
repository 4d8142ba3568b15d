// The pair kernel's per-particle inputs, packed per particle: position and
// radius in one 32-byte record, velocities, inverse mass and bulk radius
// K R (Eqn 2.4.1.1) in one 64-byte record, so a contact loads its partner
// from two cache lines instead of twelve. The particle arrays stay
// structure-of-arrays for every other stage.
//
// The records are a copy, valid only while `current` is set: the step's fused
// kick-drift pass writes them (integrate/integration.cpp), so the force stage need not
// read the columns again; a neighbor rebuild (which re-sorts the particles)
// and the end of every force stage clear it, and the force stage packs them
// itself when they are not current. Both start on a cache line, so a record
// never straddles two (cache_aligned.hpp).
#pragma once

#include "core/cache_aligned.hpp"

namespace soilunit {

inline constexpr int kPosStride = 4;  ///< x, y, z [m], radius [m]
inline constexpr int kVelStride = 8;  ///< vx, vy, vz [m/s], wx, wy, wz [rad/s], 1/m [1/kg], K R [N/m]

struct PackedParticles {
  CacheAlignedVector<double> pos;  ///< kPosStride per particle
  CacheAlignedVector<double> vel;  ///< kVelStride per particle
  bool current = false;
};

}  // namespace soilunit
