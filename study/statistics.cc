#include "study/statistics.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/input_error.h"

namespace cogrec::study {
namespace {

// The continued fraction of I_x(a, b) by the modified Lentz method; it converges fast for
// x < (a + 1) / (a + b + 2), which the caller ensures.
double BetaContinuedFraction(double a, double b, double x) {
  constexpr double kTiny = 1e-300;
  constexpr double kEpsilon = 1e-15;
  auto guard = [](double v) { return std::abs(v) < kTiny ? kTiny : v; };
  double c = 1.0;
  double d = 1.0 / guard(1.0 - (a + b) * x / (a + 1.0));
  double h = d;
  for (int m = 1; m <= 1000; ++m) {
    const double even = m * (b - m) * x / ((a + 2.0 * m - 1.0) * (a + 2.0 * m));
    d = 1.0 / guard(1.0 + even * d);
    c = guard(1.0 + even / c);
    h *= d * c;
    const double odd = -(a + m) * (a + b + m) * x / ((a + 2.0 * m) * (a + 2.0 * m + 1.0));
    d = 1.0 / guard(1.0 + odd * d);
    c = guard(1.0 + odd / c);
    const double step = d * c;
    h *= step;
    if (std::abs(step - 1.0) < kEpsilon) break;
  }
  return h;
}

}  // namespace

std::optional<Interval> WilsonInterval95(int successes, int trials) {
  COGREC_CHECK(successes >= 0 && successes <= trials, "WilsonInterval95: need 0 <= k <= n");
  if (trials == 0) return std::nullopt;
  const double n = trials, k = successes, z2 = kZ95 * kZ95;
  const double centre = (k + z2 / 2.0) / (n + z2);
  const double half = kZ95 / (n + z2) * std::sqrt(k * (n - k) / n + z2 / 4.0);
  return Interval{std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

double RegularizedIncompleteBeta(double a, double b, double x) {
  COGREC_CHECK(a > 0.0 && b > 0.0 && x >= 0.0 && x <= 1.0,
               "RegularizedIncompleteBeta: need a, b > 0 and 0 <= x <= 1");
  if (x == 0.0 || x == 1.0) return x;
  const double log_front = std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) +
                           a * std::log(x) + b * std::log1p(-x);
  const double front = std::exp(log_front);
  // I_x(a, b) = 1 - I_(1-x)(b, a): take the side where the fraction converges.
  if (x < (a + 1.0) / (a + b + 2.0)) return front * BetaContinuedFraction(a, b, x) / a;
  return 1.0 - front * BetaContinuedFraction(b, a, 1.0 - x) / b;
}

double StudentTCdf(double t, double degrees_of_freedom) {
  COGREC_CHECK(degrees_of_freedom > 0.0, "StudentTCdf: degrees of freedom must be positive");
  const double nu = degrees_of_freedom;
  const double tail = 0.5 * RegularizedIncompleteBeta(nu / 2.0, 0.5, nu / (nu + t * t));
  return t >= 0.0 ? 1.0 - tail : tail;
}

double StudentTQuantile(double p, double degrees_of_freedom) {
  COGREC_CHECK(p > 0.0 && p < 1.0 && degrees_of_freedom > 0.0,
               "StudentTQuantile: need 0 < p < 1 and positive degrees of freedom");
  if (p < 0.5) return -StudentTQuantile(1.0 - p, degrees_of_freedom);
  // The CDF rises monotonically: bracket the quantile in [0, high], then bisect.
  double low = 0.0, high = 1.0;
  while (StudentTCdf(high, degrees_of_freedom) < p) low = high, high *= 2.0;
  while (high - low > 1e-12 * high) {
    const double middle = 0.5 * (low + high);
    (StudentTCdf(middle, degrees_of_freedom) < p ? low : high) = middle;
  }
  return 0.5 * (low + high);
}

std::optional<double> Mean(const std::vector<double>& values) {
  if (values.empty()) return std::nullopt;
  return std::accumulate(values.begin(), values.end(), 0.0) / values.size();
}

std::optional<double> Median(std::vector<double> values) {
  if (values.empty()) return std::nullopt;
  std::sort(values.begin(), values.end());
  const std::size_t half = values.size() / 2;
  return values.size() % 2 == 1 ? values[half] : 0.5 * (values[half - 1] + values[half]);
}

MeanEstimate EstimateMean(const std::vector<double>& values) {
  MeanEstimate estimate;
  estimate.n = static_cast<int>(values.size());
  estimate.mean = Mean(values);
  if (estimate.n < 2) return estimate;
  double squares = 0.0;
  for (double v : values) squares += (v - *estimate.mean) * (v - *estimate.mean);
  const double standard_error = std::sqrt(squares / (estimate.n - 1) / estimate.n);
  const double half = StudentTQuantile(0.975, estimate.n - 1) * standard_error;
  estimate.interval95 = Interval{*estimate.mean - half, *estimate.mean + half};
  return estimate;
}

}  // namespace cogrec::study
