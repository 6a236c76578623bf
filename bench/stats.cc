#include "bench/stats.h"

#include <algorithm>
#include <cmath>

namespace vsplan {

double Quantile(const std::vector<double>& sorted, double p) {
  if (sorted.empty()) return NAN;
  const double h = (static_cast<double>(sorted.size()) - 1.0) * p;
  const size_t lo = static_cast<size_t>(std::floor(h));
  const size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (h - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
}

Interval WilsonInterval(long k, long n, double z) {
  Interval r;
  if (n <= 0) return r;
  const double nn = static_cast<double>(n), ph = static_cast<double>(k) / nn, z2 = z * z;
  const double centre = (ph + z2 / (2.0 * nn)) / (1.0 + z2 / nn);
  const double half = z / (1.0 + z2 / nn) * std::sqrt(ph * (1.0 - ph) / nn + z2 / (4.0 * nn * nn));
  r.lo = std::max(0.0, centre - half);
  r.hi = std::min(1.0, centre + half);
  // At k = 0 and k = n the bound is exact (the formula gives it up to rounding).
  if (k == 0) r.lo = 0.0;
  if (k == n) r.hi = 1.0;
  return r;
}

std::vector<std::vector<ProfileStep>> PerformanceProfiles(const std::vector<std::vector<double>>& cost) {
  const size_t P = cost.size(), S = P > 0 ? cost[0].size() : 0;
  std::vector<std::vector<double>> ratios(S);
  for (const auto& row : cost) {
    double best = kFailed;
    for (double c : row) best = std::min(best, c);
    for (size_t s = 0; s < S; ++s) {
      const bool ok = std::isfinite(best) && std::isfinite(row[s]);
      ratios[s].push_back(ok ? (best > 0.0 ? row[s] / best : (row[s] > 0.0 ? kFailed : 1.0)) : kFailed);
    }
  }
  std::vector<std::vector<ProfileStep>> out(S);
  for (size_t s = 0; s < S; ++s) {
    std::vector<double> r = ratios[s];
    std::sort(r.begin(), r.end());
    size_t below = 0;
    // tau = 1 always, then every distinct finite ratio above 1.
    out[s].push_back({1.0, 0.0});
    for (size_t i = 0; i < r.size() && std::isfinite(r[i]); ++i) {
      const double tau = std::max(1.0, r[i]);
      below = i + 1;
      if (tau > out[s].back().tau) out[s].push_back({tau, 0.0});
      out[s].back().rho = static_cast<double>(below) / static_cast<double>(P);
    }
  }
  return out;
}

}  // namespace vsplan
