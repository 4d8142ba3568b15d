// Tests for forces/thread_shares.hpp: the rule that moves the force stage's
// split towards the threads' measured speeds. Expected values are the rule's
// arithmetic on round numbers; 1e-12 allows for the divisions' rounding.
#include "forces/thread_shares.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace soilunit {
namespace {

std::vector<OwnerLoopTiming> timings(const std::vector<std::uint64_t>& cost, const std::vector<double>& busy_s) {
  std::vector<OwnerLoopTiming> out(cost.size());
  for (std::size_t t = 0; t < cost.size(); ++t) out[t].cost = cost[t], out[t].busy_s = busy_s[t];
  return out;
}

TEST(ThreadShares, EqualTimesKeepTheShares) {
  // The second core does 7/3 the cost in the same time: the split is right.
  const auto shares = learned_shares({0.3, 0.7}, timings({300, 700}, {0.05, 0.05}));
  EXPECT_NEAR(shares[0], 0.3, 1e-12);
  EXPECT_NEAR(shares[1], 0.7, 1e-12);
}

TEST(ThreadShares, EqualSpeedsMoveTowardsEqualShares) {
  // Same cost per second on both cores, so 0.3 : 0.7 left the second one
  // waited for: halfway to 1/2 each.
  const auto shares = learned_shares({0.3, 0.7}, timings({300, 700}, {0.03, 0.07}));
  EXPECT_NEAR(shares[0], 0.4, 1e-12);
  EXPECT_NEAR(shares[1], 0.6, 1e-12);
}

TEST(ThreadShares, HalfwayTowardsTheMeasuredSpeeds) {
  // Equal costs, the first thread twice as slow: speeds 1:2, so the measured
  // shares are 1/3 and 2/3, and the learnt ones halfway from 1/2 to them.
  const auto shares = learned_shares({0.5, 0.5}, timings({100, 100}, {0.002, 0.001}));
  EXPECT_NEAR(shares[0], 0.5 * 0.5 + 0.5 / 3, 1e-12);
  EXPECT_NEAR(shares[1], 0.5 * 0.5 + 0.5 * 2 / 3.0, 1e-12);
}

TEST(ThreadShares, ConvergesToEqualTimesForFixedCoreSpeeds) {
  // Three cores that deliver 1, 2 and 3 cost units per microsecond: the
  // shares that equalise their times are 1/6, 2/6 and 3/6. Each round halves
  // the error, so 30 rounds leave ~1e-9 of it.
  const std::vector<double> speed_per_s = {1e6, 2e6, 3e6};
  std::vector<double> shares = {1 / 3.0, 1 / 3.0, 1 / 3.0};
  for (int round = 0; round < 30; ++round) {
    std::vector<std::uint64_t> cost(3);
    std::vector<double> busy(3);
    for (int t = 0; t < 3; ++t) cost[t] = std::uint64_t(shares[t] * 1e9), busy[t] = double(cost[t]) / speed_per_s[t];
    shares = learned_shares(shares, timings(cost, busy));
  }
  EXPECT_NEAR(shares[0], 1 / 6.0, 1e-6);
  EXPECT_NEAR(shares[1], 2 / 6.0, 1e-6);
  EXPECT_NEAR(shares[2], 3 / 6.0, 1e-6);
}

TEST(ThreadShares, NoShareBelowAQuarterOfAnEqualOne) {
  // A thread that looks a thousand times slower (a neighbour took its core)
  // keeps an eighth of the work on two threads, whatever the rounds.
  std::vector<double> shares = {0.5, 0.5};
  for (int round = 0; round < 20; ++round) shares = learned_shares(shares, timings({100, 100}, {1.0, 0.001}));
  EXPECT_GE(shares[0], 0.125 / (1 + 0.125) - 1e-12);  // the floor, then renormalised
  EXPECT_NEAR(shares[0] + shares[1], 1.0, 1e-12);
}

TEST(ThreadShares, TooShortOrEmptyTimingsTeachNothing) {
  const std::vector<double> start = {0.4, 0.6};
  EXPECT_EQ(learned_shares(start, timings({100, 100}, {kMinLearnedBusySeconds / 2, 0.01})), start);
  EXPECT_EQ(learned_shares(start, timings({0, 100}, {0.01, 0.01})), start);
  EXPECT_EQ(learned_shares(start, timings({100}, {0.01})), start);  // a plan for another thread count
  EXPECT_EQ(learned_shares({1.0}, timings({100}, {0.01})), std::vector<double>{1.0});
}

}  // namespace
}  // namespace soilunit
