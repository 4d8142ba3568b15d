#include "lockstep_searches.hpp"

#include <cmath>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <nlopt.hpp>
#include <optional>
#include <thread>

#include "nlopt_objective.hpp"

namespace soilunit::calibrator {
namespace {

/// The radical inverse of j in `base`: the Halton sequence's coordinate.
double radical_inverse(std::size_t j, unsigned base) {
  double inverse = 0, scale = 1.0 / base;
  for (; j > 0; j /= base, scale /= base) inverse += double(j % base) * scale;
  return inverse;
}

constexpr unsigned kPrimes[] = {2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37, 41, 43, 47, 53};

/// What the searches and the round loop share.
struct Rounds {
  std::mutex mutex;
  std::condition_variable changed;
  std::vector<std::optional<std::vector<double>>> proposal;  ///< per search, waiting for its score
  std::vector<std::optional<double>> score;                  ///< per search, not yet taken
  std::vector<bool> ended;
  bool stop = false;
};

}  // namespace

std::vector<double> lockstep_start(const std::vector<double>& start, std::size_t j, double xtol) {
  if (j == 0) return start;
  std::vector<double> x(start.size());
  // The j-th Halton point not within xtol of the start (in every
  // coordinate): a search from there would only repeat search 0's.
  for (std::size_t index = 1, found = 0;; ++index) {
    bool near = true;
    for (std::size_t d = 0; d < x.size(); ++d) {
      x[d] = radical_inverse(index, kPrimes[d % std::size(kPrimes)]);
      near = near && std::abs(x[d] - start[d]) <= xtol;
    }
    if (!near && ++found == j) return x;
  }
}

void run_lockstep(const LockstepSettings& settings, const RoundScorer& score) {
  const std::size_t m = settings.searches, n = settings.start.size();
  Rounds rounds;
  rounds.proposal.resize(m), rounds.score.resize(m), rounds.ended.resize(m, false);
  std::vector<std::exception_ptr> failures(m);
  auto search = [&](std::size_t j) {
    try {
      nlopt::opt opt(settings.algorithm.c_str(), unsigned(n));
      opt.set_lower_bounds(std::vector<double>(n, 0.0));
      opt.set_upper_bounds(std::vector<double>(n, 1.0));
      opt.set_maxeval(int(settings.evaluations_each));
      opt.set_stopval(settings.good_enough);
      opt.set_xtol_abs(settings.xtol);
      opt.set_initial_step(settings.step);
      Objective f = [&](const std::vector<double>& x) {
        std::unique_lock lock(rounds.mutex);
        if (rounds.stop) throw nlopt::forced_stop();
        rounds.proposal[j] = x;
        rounds.changed.notify_all();
        rounds.changed.wait(lock, [&] { return rounds.score[j].has_value(); });
        const double s = *rounds.score[j];
        rounds.score[j].reset();
        return s;
      };
      set_min_objective(opt, f);
      std::vector<double> x = lockstep_start(settings.start, j, settings.xtol);
      double value = 0;
      opt.optimize(x, value);
    } catch (const nlopt::forced_stop&) {
    } catch (const nlopt::roundoff_limited&) {
      // No further progress in floating point: the best is already scored.
    } catch (...) {
      failures[j] = std::current_exception();
    }
    std::lock_guard lock(rounds.mutex);
    rounds.ended[j] = true;
    rounds.changed.notify_all();
  };
  std::vector<std::thread> threads;
  try {
    for (std::size_t j = 0; j < m; ++j) threads.emplace_back(search, j);
  } catch (...) {
    {
      std::lock_guard lock(rounds.mutex);
      rounds.stop = true;  // those started end at their first proposal
    }
    rounds.changed.notify_all();
    for (std::thread& t : threads) t.join();
    throw;
  }
  std::exception_ptr failure;
  for (;;) {
    std::vector<std::vector<double>> points;
    std::vector<std::size_t> who;
    {
      // A round is complete when every search has proposed or ended.
      std::unique_lock lock(rounds.mutex);
      rounds.changed.wait(lock, [&] {
        for (std::size_t j = 0; j < m; ++j)
          if (!rounds.ended[j] && !rounds.proposal[j]) return false;
        return true;
      });
      for (std::size_t j = 0; j < m; ++j)
        if (rounds.proposal[j]) points.push_back(*rounds.proposal[j]), who.push_back(j);
    }
    if (who.empty()) break;
    std::vector<double> scores;
    bool stop = false;
    try {
      scores = score(points, who, stop);
    } catch (...) {
      failure = std::current_exception();
    }
    std::lock_guard lock(rounds.mutex);
    for (std::size_t k = 0; k < who.size(); ++k) {
      const double s = failure ? settings.good_enough - 1 : scores[k];  // any number: the stop ends the search
      stop = stop || s <= settings.good_enough;
      rounds.proposal[who[k]].reset();
      rounds.score[who[k]] = s;
    }
    rounds.stop = stop || failure;
    rounds.changed.notify_all();
  }
  for (std::thread& t : threads) t.join();
  if (failure) std::rethrow_exception(failure);
  for (const std::exception_ptr& f : failures)
    if (f) std::rethrow_exception(f);
}

}  // namespace soilunit::calibrator
