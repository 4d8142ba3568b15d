// Searches in lockstep (calibrator/lockstep_searches.hpp) against NLopt run
// alone: each search proposes exactly the points it would alone (its
// proposals depend on its own scores only), whatever the other searches do;
// a good-enough score anywhere ends every search; a failure ends them all
// and comes back as it was thrown.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <nlopt.hpp>
#include <stdexcept>
#include <vector>

#include "lockstep_searches.hpp"
#include "nlopt_objective.hpp"

namespace soilunit::calibrator {
namespace {

// A smooth bowl in the unit square, its minimum 0 at (0.3, 0.7).
double bowl(const std::vector<double>& x) { return 40 * ((x[0] - 0.3) * (x[0] - 0.3) + (x[1] - 0.7) * (x[1] - 0.7)); }

/// The points NLopt proposes alone from `start` with the same settings, on `f`.
std::vector<std::vector<double>> alone(const LockstepSettings& s, const std::vector<double>& start,
                                       const std::function<double(const std::vector<double>&)>& score = bowl) {
  nlopt::opt opt(s.algorithm.c_str(), 2);
  opt.set_lower_bounds({0, 0}), opt.set_upper_bounds({1, 1});
  opt.set_maxeval(int(s.evaluations_each)), opt.set_stopval(s.good_enough);
  opt.set_xtol_abs(s.xtol), opt.set_initial_step(s.step);
  std::vector<std::vector<double>> points;
  Objective f = [&](const std::vector<double>& x) {
    points.push_back(x);
    return score(x);
  };
  set_min_objective(opt, f);
  std::vector<double> x = start;
  double value = 0;
  try {
    opt.optimize(x, value);
  } catch (const nlopt::roundoff_limited&) {
  }
  return points;
}

LockstepSettings settings(std::size_t searches) {
  LockstepSettings s;
  s.algorithm = "LN_SBPLX", s.start = {0.9, 0.1}, s.searches = searches, s.evaluations_each = 15;
  s.good_enough = -1;  // never: each search spends its budget
  return s;
}

TEST(LockstepSearches, EachSearchProposesWhatItWouldAloneRoundByRound) {
  const LockstepSettings s = settings(3);
  std::vector<std::vector<std::vector<double>>> proposed(3);
  std::size_t rounds = 0;
  run_lockstep(s, [&](const std::vector<std::vector<double>>& points, const std::vector<std::size_t>& who, bool&) {
    ++rounds;
    std::vector<double> scores;
    for (std::size_t k = 0; k < points.size(); ++k) {
      EXPECT_TRUE(k == 0 || who[k] > who[k - 1]) << "the searches in their order";
      proposed[who[k]].push_back(points[k]);
      scores.push_back(bowl(points[k]));
    }
    return scores;
  });
  for (std::size_t j = 0; j < 3; ++j) {
    const std::vector<double> start = lockstep_start(s.start, j, s.xtol);
    EXPECT_EQ(proposed[j], alone(s, start)) << "search " << j;  // the same doubles, not merely close
    EXPECT_EQ(proposed[j].front(), start) << "search " << j << " begins at its start";
  }
  EXPECT_EQ(rounds, 15u) << "each spent its 15 evaluations, one a round";
  // The Halton starts: (1/2, 1/3) and (1/4, 2/3).
  EXPECT_EQ(lockstep_start(s.start, 1, s.xtol), (std::vector<double>{0.5, 1.0 / 3}));
  EXPECT_EQ(lockstep_start(s.start, 2, s.xtol), (std::vector<double>{0.25, 2.0 / 3}));
  EXPECT_EQ(lockstep_start(s.start, 0, s.xtol), s.start);
  // A Halton point on search 0's start is skipped: one parameter started at
  // the middle of its bounds would otherwise be searched twice.
  EXPECT_EQ(lockstep_start({0.5}, 1, 1e-3), (std::vector<double>{0.25}));
  EXPECT_EQ(lockstep_start({0.5}, 2, 1e-3), (std::vector<double>{0.75}));
}

// One search ends by itself (its simplex shrinks onto a sharp minimum at
// its start) while the other goes on: the rounds go on with the one left,
// and each still proposes exactly its lone run's points.
TEST(LockstepSearches, ASearchThatEndsEarlyLeavesTheOthersRunning) {
  LockstepSettings s = settings(2);
  s.evaluations_each = 40;
  s.xtol = 0.02;
  auto sharp = [&](const std::vector<double>& x) { return std::abs(x[0] - 0.9) + std::abs(x[1] - 0.1); };
  // Search 1's landscape keeps its simplex moving: a bowl with ripples.
  auto rippled = [&](const std::vector<double>& x) { return bowl(x) + 0.5 * std::sin(30 * x[0]) * std::sin(30 * x[1]); };
  std::vector<std::vector<std::vector<double>>> proposed(2);
  run_lockstep(s, [&](const std::vector<std::vector<double>>& points, const std::vector<std::size_t>& who, bool&) {
    std::vector<double> scores;
    for (std::size_t k = 0; k < points.size(); ++k) {
      proposed[who[k]].push_back(points[k]);
      scores.push_back(who[k] == 0 ? sharp(points[k]) : rippled(points[k]));
    }
    return scores;
  });
  // Search 0 ends on its tolerance well before search 1 does.
  ASSERT_LT(proposed[0].size() + 10, proposed[1].size()) << proposed[0].size() << " and " << proposed[1].size();
  EXPECT_EQ(proposed[1], alone(s, lockstep_start(s.start, 1, s.xtol), rippled));
  EXPECT_EQ(proposed[0], alone(s, s.start, sharp));
}

TEST(LockstepSearches, AGoodEnoughScoreEndsEverySearchAfterItsRound) {
  LockstepSettings s = settings(2);
  s.good_enough = 0.5;
  std::size_t rounds = 0;
  bool good_seen = false;
  run_lockstep(s, [&](const std::vector<std::vector<double>>& points, const std::vector<std::size_t>&, bool&) {
    EXPECT_FALSE(good_seen) << "no round after a good-enough score";
    ++rounds;
    std::vector<double> scores;
    for (const std::vector<double>& p : points) scores.push_back(bowl(p)), good_seen = good_seen || scores.back() <= 0.5;
    return scores;
  });
  EXPECT_TRUE(good_seen);
  EXPECT_LT(rounds, 15u);
}

TEST(LockstepSearches, StopEndsThemAndAFailureComesBackAsThrown) {
  std::size_t rounds = 0;
  run_lockstep(settings(2), [&](const std::vector<std::vector<double>>& points, const std::vector<std::size_t>&, bool& stop) {
    stop = ++rounds == 3;
    return std::vector<double>(points.size(), 10.0);
  });
  EXPECT_EQ(rounds, 3u);
  rounds = 0;
  EXPECT_THROW(run_lockstep(settings(4),
                            [&](const std::vector<std::vector<double>>& points, const std::vector<std::size_t>&, bool&) {
                              if (++rounds == 2) throw std::domain_error("lab test failed");
                              return std::vector<double>(points.size(), 10.0);
                            }),
               std::domain_error);
  EXPECT_EQ(rounds, 2u) << "nothing scored after the failure";
}

}  // namespace
}  // namespace soilunit::calibrator
