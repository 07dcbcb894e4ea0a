#pragma once

#include <optional>
#include <vector>

namespace cogrec::study {

// The standard normal's 0.975 quantile: every interval of the report is two-sided at 95 %.
inline constexpr double kZ95 = 1.959963984540054;

struct Interval {
  double lower = 0.0;
  double upper = 0.0;
};

// Wilson score interval at 95 % for `successes` of `trials` (0 <= successes <= trials); none when
// trials = 0. Unlike the normal approximation it stays inside [0, 1] and is not empty at 0 or n.
std::optional<Interval> WilsonInterval95(int successes, int trials);

// I_x(a, b), the regularized incomplete beta function, for a, b > 0 and 0 <= x <= 1.
double RegularizedIncompleteBeta(double a, double b, double x);

// The cumulative distribution of Student's t with `degrees_of_freedom` > 0.
double StudentTCdf(double t, double degrees_of_freedom);

// The p quantile of Student's t (0 < p < 1, degrees_of_freedom > 0), to 1e-12 relative.
double StudentTQuantile(double p, double degrees_of_freedom);

// The mean of a sample with its 95 % Student t interval.
struct MeanEstimate {
  int n = 0;
  std::optional<double> mean;          // none when n = 0
  std::optional<Interval> interval95;  // none when n < 2
};

MeanEstimate EstimateMean(const std::vector<double>& values);

// None for an empty sample.
std::optional<double> Mean(const std::vector<double>& values);
std::optional<double> Median(std::vector<double> values);

}  // namespace cogrec::study
