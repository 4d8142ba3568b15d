// The spread of an interleaved A/B timing (`bench bed --versus-*`). The ratio
// of the two sides' total rates is what this shared machine gave over the
// whole run; the ratios of adjacent block pairs (block 2k of side A against
// block 2k + 1 of side B, a fraction of a second apart) show how much of it
// came from interference: a neighbour that takes a core for a few
// milliseconds spoils the pairs it falls on, not the median.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <vector>

namespace soilunit {

struct PairedRatioQuartiles {
  double q25 = 0, median = 0, q75 = 0;
  std::size_t pairs = 0;
};

/// Quartiles of rate_a[k] / rate_b[k] over the pairs k (linear interpolation
/// between order statistics); both vectors hold one rate per block pair.
inline PairedRatioQuartiles paired_ratio_quartiles(const std::vector<double>& rate_a,
                                                   const std::vector<double>& rate_b) {
  if (rate_a.size() != rate_b.size())
    throw std::invalid_argument("paired_ratio_quartiles: one rate of each side per pair");
  std::vector<double> ratios;
  ratios.reserve(rate_a.size());
  for (std::size_t k = 0; k < rate_a.size(); ++k) {
    if (!(rate_a[k] > 0) || !(rate_b[k] > 0))
      throw std::invalid_argument("paired_ratio_quartiles: rates must be positive");
    ratios.push_back(rate_a[k] / rate_b[k]);
  }
  PairedRatioQuartiles q;
  q.pairs = ratios.size();
  if (ratios.empty()) return q;
  std::sort(ratios.begin(), ratios.end());
  auto at = [&](double p) {
    const double pos = p * double(ratios.size() - 1);
    const std::size_t lo = std::size_t(std::floor(pos));
    const std::size_t hi = std::min(lo + 1, ratios.size() - 1);
    return ratios[lo] + (pos - double(lo)) * (ratios[hi] - ratios[lo]);
  };
  q.q25 = at(0.25), q.median = at(0.5), q.q75 = at(0.75);
  return q;
}

}  // namespace soilunit
