// Tests for app/paired_ratios.hpp, the spread that `bench bed --versus-*`
// reports beside its ratio of totals. Exact values: the quartiles are order
// statistics and interpolations of ratios that are exact in binary.
#include "paired_ratios.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

namespace soilunit {
namespace {

TEST(PairedRatios, QuartilesOfOddCountAreOrderStatistics) {
  // Ratios 3, 1, 5, 2, 4 in block order: sorted 1..5.
  const auto q = paired_ratio_quartiles({6, 2, 10, 4, 8}, {2, 2, 2, 2, 2});
  EXPECT_EQ(q.pairs, 5u);
  EXPECT_DOUBLE_EQ(q.q25, 2.0);
  EXPECT_DOUBLE_EQ(q.median, 3.0);
  EXPECT_DOUBLE_EQ(q.q75, 4.0);
}

TEST(PairedRatios, QuartilesOfEvenCountInterpolate) {
  // Ratios 1, 2, 3, 4: positions 0.75, 1.5, 2.25 between order statistics.
  const auto q = paired_ratio_quartiles({4, 1, 3, 2}, {1, 1, 1, 1});
  EXPECT_DOUBLE_EQ(q.q25, 1.75);
  EXPECT_DOUBLE_EQ(q.median, 2.5);
  EXPECT_DOUBLE_EQ(q.q75, 3.25);
}

TEST(PairedRatios, MedianIgnoresAFewDisturbedPairs) {
  // 90 pairs where A runs twice as fast as B, 10 where a neighbour halved
  // A's block: the ratio of totals drops, the median stays at 2.
  std::vector<double> a(100, 2.0), b(100, 1.0);
  for (int k = 0; k < 10; ++k) a[std::size_t(7 * k)] = 1.0;
  const auto q = paired_ratio_quartiles(a, b);
  EXPECT_DOUBLE_EQ(q.median, 2.0);
  EXPECT_DOUBLE_EQ(q.q25, 2.0);
  EXPECT_DOUBLE_EQ(q.q75, 2.0);
}

TEST(PairedRatios, EmptyGivesNoPairs) { EXPECT_EQ(paired_ratio_quartiles({}, {}).pairs, 0u); }

TEST(PairedRatios, RejectsUnpairedOrNonPositiveRates) {
  EXPECT_THROW(paired_ratio_quartiles({1, 2}, {1}), std::invalid_argument);
  EXPECT_THROW(paired_ratio_quartiles({1, 0}, {1, 1}), std::invalid_argument);
  EXPECT_THROW(paired_ratio_quartiles({1, 1}, {1, -1}), std::invalid_argument);
}

}  // namespace
}  // namespace soilunit
