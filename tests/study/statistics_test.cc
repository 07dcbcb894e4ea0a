// The report's statistics against closed forms and published table values.
#include "study/statistics.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "tests/study/t975_table.h"

namespace cogrec::study {
namespace {

using testing::kT975;

TEST(StatisticsTest, TQuantileMatchesTheKnownValues) {
  EXPECT_NEAR(StudentTQuantile(0.975, 1), 12.706, 5e-4);
  EXPECT_NEAR(StudentTQuantile(0.975, 10), 2.228, 5e-4);
  EXPECT_NEAR(StudentTQuantile(0.975, 30), 2.042, 5e-4);
  for (int df = 1; df <= 30; ++df) {
    EXPECT_NEAR(StudentTQuantile(0.975, df), kT975[df - 1], 5e-4) << df;
  }
}

TEST(StatisticsTest, TQuantileMatchesTheClosedFormsForOneAndTwoDegrees) {
  for (double p : {0.6, 0.9, 0.975, 0.995, 0.9999}) {
    const double cauchy = std::tan(std::numbers::pi * (p - 0.5));
    EXPECT_NEAR(StudentTQuantile(p, 1), cauchy, 1e-9 * (1 + cauchy)) << p;
    EXPECT_NEAR(StudentTQuantile(p, 2), (2 * p - 1) / std::sqrt(2 * p * (1 - p)), 1e-9) << p;
    EXPECT_NEAR(StudentTQuantile(1 - p, 7), -StudentTQuantile(p, 7), 1e-9) << p;
  }
  EXPECT_NEAR(StudentTQuantile(0.5, 4), 0.0, 1e-12);
}

TEST(StatisticsTest, TQuantileApproachesTheNormalOne) {
  EXPECT_NEAR(StudentTQuantile(0.975, 1e6), kZ95, 1e-5);
  EXPECT_GT(StudentTQuantile(0.975, 1000), kZ95);
}

TEST(StatisticsTest, TCdfInvertsTheQuantile) {
  for (double df : {1.0, 2.5, 9.0, 40.0}) {
    for (double p : {0.01, 0.3, 0.8, 0.975}) {
      EXPECT_NEAR(StudentTCdf(StudentTQuantile(p, df), df), p, 1e-10) << df << " " << p;
    }
  }
}

TEST(StatisticsTest, IncompleteBetaMatchesClosedForms) {
  for (double x : {0.0, 0.05, 0.3, 0.5, 0.77, 1.0}) {
    EXPECT_NEAR(RegularizedIncompleteBeta(3.5, 1.0, x), std::pow(x, 3.5), 1e-12) << x;
    EXPECT_NEAR(RegularizedIncompleteBeta(1.0, 2.5, x), 1 - std::pow(1 - x, 2.5), 1e-12) << x;
  }
  EXPECT_NEAR(RegularizedIncompleteBeta(6.0, 6.0, 0.5), 0.5, 1e-12);
  // I_x(2, 2) = 3x^2 - 2x^3.
  EXPECT_NEAR(RegularizedIncompleteBeta(2.0, 2.0, 0.2), 3 * 0.04 - 2 * 0.008, 1e-12);
}

// The Wilson interval in its textbook form:
// (p + z^2/2n +- z sqrt(p(1-p)/n + z^2/4n^2)) / (1 + z^2/n).
Interval TextbookWilson(int k, int n) {
  const double p = static_cast<double>(k) / n, z = 1.959963984540054;
  const double denominator = 1 + z * z / n;
  const double centre = p + z * z / (2 * n);
  const double half = z * std::sqrt(p * (1 - p) / n + z * z / (4.0 * n * n));
  return {(centre - half) / denominator, (centre + half) / denominator};
}

TEST(StatisticsTest, WilsonIntervalMatchesTheTextbookForm) {
  for (int n : {1, 2, 7, 30, 333}) {
    for (int k = 0; k <= n; k += std::max(1, n / 5)) {
      const std::optional<Interval> interval = WilsonInterval95(k, n);
      ASSERT_TRUE(interval.has_value());
      EXPECT_NEAR(interval->lower, TextbookWilson(k, n).lower, 1e-12) << k << "/" << n;
      EXPECT_NEAR(interval->upper, TextbookWilson(k, n).upper, 1e-12) << k << "/" << n;
    }
  }
  EXPECT_NEAR(WilsonInterval95(0, 10)->upper, 0.2775, 1e-4);
  EXPECT_EQ(WilsonInterval95(0, 10)->lower, 0.0);
  EXPECT_EQ(WilsonInterval95(10, 10)->upper, 1.0);
  EXPECT_FALSE(WilsonInterval95(0, 0).has_value());
}

TEST(StatisticsTest, MeanIntervalUsesTheTQuantileOfNMinusOne) {
  const MeanEstimate estimate = EstimateMean({1.0, 2.0, 3.0, 4.0});
  EXPECT_EQ(estimate.n, 4);
  EXPECT_DOUBLE_EQ(*estimate.mean, 2.5);
  // Sample standard deviation sqrt(5/3), standard error sqrt(5/3)/2, t(0.975, 3) = 3.182.
  const double half = 3.182 * std::sqrt(5.0 / 3.0) / 2.0;
  EXPECT_NEAR(estimate.interval95->lower, 2.5 - half, 1e-3);
  EXPECT_NEAR(estimate.interval95->upper, 2.5 + half, 1e-3);
  EXPECT_FALSE(EstimateMean({7.0}).interval95.has_value());
  EXPECT_DOUBLE_EQ(*EstimateMean({7.0}).mean, 7.0);
  EXPECT_FALSE(EstimateMean({}).mean.has_value());
}

TEST(StatisticsTest, MedianOfOddAndEvenSamples) {
  EXPECT_DOUBLE_EQ(*Median({5.0, 1.0, 3.0}), 3.0);
  EXPECT_DOUBLE_EQ(*Median({4.0, 1.0, 3.0, 2.0}), 2.5);
  EXPECT_FALSE(Median({}).has_value());
}

}  // namespace
}  // namespace cogrec::study
