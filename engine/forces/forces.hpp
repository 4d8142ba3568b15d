// The force stage: every candidate pair, then every wall candidate.
//
// Determinism: each contact is evaluated once. A particle's force is the sum
// of its contacts as owner i (ascending pair order, from zero), plus the sum of
// its contacts as partner j (ascending pair order, from zero), plus its wall
// contacts in list order. Pairs are sorted by owner, so threads that take
// whole owners never write the same particle's i side. A particle whose
// j-side pairs all come from its own thread's owners has them summed as they
// are evaluated; the few near a thread boundary have theirs stored per pair
// and gathered after a barrier, in the same order (ForcePlan). No atomics, no
// write conflicts, and the same additions in the same order on any number of
// threads: results are bit-identical whatever OMP_NUM_THREADS is. Threads
// take runs of whole owners of about equal cost (candidates, touching ones
// weighted more).
#pragma once

#include "core/simulation.hpp"

namespace soilunit {

/// Computes contact forces and torques into state.particles.{f,t}* and the
/// walls' force readouts; updates contact history by one step of dt_s.
void compute_forces(const SimModel& model, SimState& state, double dt_s);

/// Whether this build and processor have the four-pair AVX2 kernel
/// (pair_batch_avx2.hpp), which the linear law without capillary bridges
/// uses unless SimModel::kernel_simd is off. Same bits as the scalar kernel.
bool simd_pair_kernel_available();

}  // namespace soilunit
