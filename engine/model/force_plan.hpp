// The force stage's split of the work between threads (forces/forces.cpp
// plans it, the per-particle passes of the step follow it). Kept with the
// contact lists it indexes because a neighbor rebuild invalidates it; moves
// no result, only which core does what.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "core/cache_aligned.hpp"

namespace soilunit {

/// How a particle's j side reaches its force (ForcePlan::j_side).
enum JSide : std::uint8_t {
  kJSideInline = 0,    ///< summed as evaluated; complete when the owner loop reaches the particle, finished there
  kJSideLate = 1,      ///< summed as evaluated; complete only after the owner loop (an owner above the particle)
  kJSideGathered = 2,  ///< stored per pair (a pair from another thread), gathered after a barrier
};

/// One thread's owner loop since the last plan: the cost the plan gave it
/// and the seconds it took. A cache line each, so the threads' updates do
/// not share one.
struct alignas(kCacheLineBytes) OwnerLoopTiming {
  std::uint64_t cost = 0;
  double busy_s = 0;
};

/// The threaded force stage's split of the owners. Thread t evaluates the
/// pairs of owners [first_owner[t], first_owner[t+1]) and finishes the
/// particles of that same range. A particle whose j-side pairs all belong to
/// its own thread has them summed as they are evaluated; one that receives a
/// pair from another thread (gathered) has the pairs of the lowest thread
/// that sends it any summed as that thread evaluates them, and the rest
/// stored per pair, added after a barrier by the particle's own thread. The
/// lowest thread's pairs are the first of the particle's j side (pairs are
/// sorted by owner), so either way the j side is summed in ascending pair
/// order, and the split moves no result. Across the split, one line of sums
/// per particle then crosses between cores instead of one stored load per
/// pair (measured in commit e7e31f3). Pairs point up (j > i) except across
/// size levels, so most particles' j sides are complete when the owner loop
/// reaches them, and the loop finishes them there, their lines still in
/// cache, instead of in a second pass over every particle.
struct ForcePlan {
  int threads = 0;
  std::vector<std::uint32_t> first_owner;  ///< threads + 1 entries
  std::vector<std::uint8_t> j_side;        ///< per particle: JSide
  /// Per particle: its j-side pairs k < j_summed_below[q] are summed as they
  /// are evaluated, the others stored per pair (kNoneStored where every
  /// pair is summed: not gathered).
  std::vector<std::uint32_t> j_summed_below;
  static constexpr std::uint32_t kNoneStored = UINT32_MAX;
  /// The particles not finished in the owner loop (late or gathered),
  /// ascending; thread t's are [first_unfinished[t], first_unfinished[t+1]).
  std::vector<std::uint32_t> unfinished, first_unfinished;
  /// shares[T][t]: the fraction of the cost that thread t of T takes, learnt
  /// from the timings of the owner loops (equal until measured), so the split
  /// follows what the cores deliver and not only the cost model: a core that
  /// also takes the boundary's cross-core misses, or a busier core, gets
  /// fewer owners. Kept per thread count across plans; moves no result.
  std::vector<std::vector<double>> shares;
  std::vector<OwnerLoopTiming> timing;  ///< per thread of the current plan

  /// The particles [first, second) that thread t of `threads_now` takes in
  /// the per-particle passes (kick, drift, staleness check): its owners of
  /// the last force stage where this plan is for that many threads and these
  /// n particles, else an equal share. The same particles on the same core in
  /// every pass keep their columns in that core's caches; with an equal
  /// share the particles between the two splits moved between cores twice
  /// a step (measured in commit a74dc3f).
  std::pair<std::size_t, std::size_t> particles_of(int t, int threads_now, std::size_t n) const {
    if (threads_now == threads && first_owner.size() == std::size_t(threads) + 1 && first_owner.back() == n)
      return {first_owner[std::size_t(t)], first_owner[std::size_t(t) + 1]};
    return {n * std::size_t(t) / std::size_t(threads_now), n * std::size_t(t + 1) / std::size_t(threads_now)};
  }
};

}  // namespace soilunit
