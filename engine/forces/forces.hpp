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

#include "model/model.hpp"
#include "model/state.hpp"

namespace soilunit {

/// Computes contact forces and torques into state.particles.{f,t}* and the
/// walls' force readouts; updates contact history by one step of model.dt_s.
void compute_forces(const CompiledModel& model, const KernelOptions& kernel, SimState& state);

/// How many pairs per vector the widest batched kernel of this build runs on
/// this processor (pair_batch_simd.hpp): 8 (AVX-512), 4 (AVX2) or 1 (none,
/// scalar only). The linear law without capillary bridges uses it, capped by
/// KernelOptions::max_lanes. Same bits as the scalar kernel at any width.
int simd_pair_kernel_lanes();

}  // namespace soilunit
