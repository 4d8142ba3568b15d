// Velocity Verlet (docs/physics.md §3), as the step's two per-particle
// passes: the first half kick fused with the drift (and the affine flow of a
// deforming cell), and the second half kick after the forces. Cundall local
// damping, where the model asks for it, acts inside the kicks.
#pragma once

#include "model/model.hpp"
#include "model/state.hpp"

namespace soilunit {

/// v += dt/2 (f/m + g), w += dt/2 T/I, then x += v dt (+ the cell's affine
/// flow), for every free particle; writes the pair kernel's packed records
/// (core/packed_particles.hpp) from the same values, and moves the cell.
void kick_drift_pack(const CompiledModel& model, SimState& state);

/// The second half kick of every free particle. Returns true if any velocity
/// became non-finite.
bool half_kick(const CompiledModel& model, SimState& state);

}  // namespace soilunit
