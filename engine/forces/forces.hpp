// The force stage: every candidate pair, then every wall candidate.
//
// Determinism: each contact is evaluated once into its own slot; each
// particle's force is the sum of its contacts in ascending contact order,
// starting from zero. On one thread the sums are accumulated directly in that
// order; on several threads the per-contact results are stored and each
// particle gathers its own (no atomics, no write conflicts). Both paths add
// the same numbers in the same order, so results are bit-identical whatever
// OMP_NUM_THREADS is. Wall contacts are added after the pairs, serially.
#pragma once

#include "core/simulation.hpp"

namespace soilunit {

/// Computes contact forces and torques into state.particles.{f,t}* and the
/// walls' force readouts; updates contact history by one step of dt_s.
void compute_forces(const SimModel& model, SimState& state, double dt_s);

}  // namespace soilunit
