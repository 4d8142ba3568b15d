// How the force stage divides the owners between threads (ForcePlan::shares):
// each thread's share of the cost model's total, learnt from how long each
// thread's owner loop took. The cost model (a touching candidate counts
// kTouchingCost apart ones, forces.cpp) cannot see what one core pays and
// the other does not: the misses on the partners across the split, which
// the lower thread reads from the other core's cache, interrupts, or a
// neighbour on the host. A thread that waits at the barrier after the owner
// loop wastes its core, so the shares follow the measured speeds. No result
// depends on the split (ForcePlan), only the time.
#pragma once

#include <algorithm>
#include <cstddef>
#include <vector>

#include "model/force_plan.hpp"

namespace soilunit {

/// Shortest owner-loop time per thread worth learning from [s]: a plan that
/// lived a step or two says more about the timer than about the cores.
inline constexpr double kMinLearnedBusySeconds = 1e-3;

/// The shares after a plan that gave thread t timing[t].cost and took it
/// timing[t].busy_s: each thread's speed (cost per second) sets its share,
/// averaged with the old share so that one noisy spell moves the split only
/// halfway, and no share falls below a quarter of an equal one. Unchanged
/// where a thread has no cost or too short a time to tell.
inline std::vector<double> learned_shares(std::vector<double> shares, const std::vector<OwnerLoopTiming>& timing) {
  const std::size_t threads = shares.size();
  if (threads < 2 || timing.size() != threads) return shares;
  std::vector<double> speed(threads);
  double speed_sum = 0;
  for (std::size_t t = 0; t < threads; ++t) {
    if (timing[t].cost == 0 || timing[t].busy_s < kMinLearnedBusySeconds) return shares;
    speed[t] = double(timing[t].cost) / timing[t].busy_s;
    speed_sum += speed[t];
  }
  const double floor = 0.25 / double(threads);
  double sum = 0;
  for (std::size_t t = 0; t < threads; ++t)
    sum += shares[t] = std::max(floor, 0.5 * shares[t] + 0.5 * speed[t] / speed_sum);
  for (double& share : shares) share /= sum;
  return shares;
}

}  // namespace soilunit
