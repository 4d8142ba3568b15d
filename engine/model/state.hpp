// The mutable state of a simulation: particles, cell, walls, contact lists
// with their history, the clock. Every stage reads and writes it; the model
// it runs under is apart and read-only (model/model.hpp).
#pragma once

#include <cstdint>
#include <vector>

#include "core/bonds.hpp"
#include "core/cache_aligned.hpp"
#include "core/domain.hpp"
#include "core/packed_particles.hpp"
#include "core/particles.hpp"
#include "core/walls.hpp"
#include "model/contact_lists.hpp"

namespace soilunit {

/// Positions and cell at the last neighbor rebuild (for the rebuild test).
struct NeighborReference {
  std::vector<double> x, y, z;
  Mat3 cell_m = Mat3::Identity();
  double largest_cutoff_m = 0.0;
};

struct SimState {
  ParticleArrays particles;
  Domain domain;
  std::vector<WallState> walls;  ///< one per model wall
  PairContacts pairs;
  WallContacts wall_contacts;
  NeighborReference reference;
  double time_s = 0.0;
  std::uint64_t step = 0;
  std::uint64_t rebuilds = 0;
  /// Keep every pair's force in pairs.force_* after each force stage (on one
  /// thread they are otherwise summed without being stored). Stress
  /// measurements (measure/measure.hpp) need it.
  bool record_pair_forces = false;
  /// Where record_pair_forces is set, the force stage also sums each
  /// owner's servo terms over its touching pairs in ascending pair order:
  /// kServoColumns per particle (model/servo_terms.hpp). They describe that
  /// stage's positions and forces; servo_sums_current says the last force
  /// stage wrote them (measure.hpp's servo_reading falls back to a sweep
  /// otherwise).
  CacheAlignedVector<double> servo_sums;
  bool servo_sums_current = false;
  double face_pressure_Pa = 0.0;  ///< pressure on SimModel::pressure_faces
  IdMap ids;                      ///< for bonds and faces; refreshed after each rebuild
  PackedParticles packed;         ///< the pair kernel's inputs (packed_particles.hpp)
};

/// Every particle id mapped to its array position.
IdMap id_map_of(const ParticleArrays& particles);

/// Maps every particle id to its array position, once per neighbor rebuild.
void refresh_id_map(SimState& state);

}  // namespace soilunit
