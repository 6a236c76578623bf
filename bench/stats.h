// The statistics of the benchmark tables (docs/bench.md, "Tables"): quantiles, the Wilson interval of a
// success rate, and performance profiles (Dolan and More, Math. Programming 91, 2002).
#pragma once

#include <limits>
#include <string>
#include <vector>

namespace vsplan {

// Linear interpolation between order statistics (R's type 7) of sorted values; NaN for none.
double Quantile(const std::vector<double>& sorted, double p);

// The Wilson score interval of a proportion k/n at the normal quantile z (1.96: 95 %). n = 0: [0, 1].
struct Interval {
  double lo = 0.0, hi = 1.0;
};
Interval WilsonInterval(long k, long n, double z = 1.959963984540054);

// A performance profile. cost[p][s] is planner s's cost on problem p (smaller is better; +infinity: s failed
// on p). The ratio r_ps = cost[p][s] / min_s cost[p][s] (+infinity when s failed, or when every planner failed);
// rho_s(tau) = |{p : r_ps <= tau}| / P. The profile of s is a step function, returned as its steps: the sorted
// finite ratios of s with rho just after each (tau = 1 first, rho_s(1) = the fraction where s is the best).
struct ProfileStep {
  double tau;
  double rho;
};
std::vector<std::vector<ProfileStep>> PerformanceProfiles(const std::vector<std::vector<double>>& cost);
constexpr double kFailed = std::numeric_limits<double>::infinity();

}  // namespace vsplan
