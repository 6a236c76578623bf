#include "core/spline.h"

#include <algorithm>
#include <cmath>

namespace vsplan {

bool NaturalCubicSpline::CheckKnots(double dt_s, int N, std::string* error) {
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) {
    if (error) *error = "spline: the knot spacing must be > 0";
    return false;
  }
  if (N < 2) {
    if (error) *error = "spline: needs at least 2 samples, got " + std::to_string(N);
    return false;
  }
  return true;
}

// The tables only grow (their first N x D entries are the spline's), so that a refit of the same size or smaller
// neither allocates nor zero-fills them.
void NaturalCubicSpline::Resize(int N, int D) {
  N_ = N;
  D_ = D;
  const size_t size = static_cast<size_t>(N) * static_cast<size_t>(D);
  if (y_.size() < size) {
    y_.resize(size);
    m2_.resize(size);
  }
}

bool NaturalCubicSpline::Fit(double dt_s, const Eigen::MatrixXd& samples, std::string* error) {
  const int N = static_cast<int>(samples.rows()), D = static_cast<int>(samples.cols());
  return FitRows(
      dt_s, N, D,
      [&](int k, double* row) {
        for (int j = 0; j < D; ++j) row[j] = samples(k, j);
      },
      error);
}

// Uniform knots: M_{k-1} + 4 M_k + M_{k+1} = 6 / h^2 (y_{k+1} - 2 y_k + y_{k-1}), k = 1..N-2, M_0 = M_{N-1} = 0.
// Thomas algorithm; the matrix is the same for every column. The sweep's right-hand sides d_i are kept in
// rows i + 1 of m2_, where the back substitution turns them into M_{i+1} (the same operations, in the same
// order, as with a separate table).
bool NaturalCubicSpline::Solve(double dt_s, std::string* error) {
  const int N = N_, D = D_;
  const size_t size = static_cast<size_t>(N) * static_cast<size_t>(D);
  for (size_t i = 0; i < size; ++i) {
    if (!std::isfinite(y_[i])) {
      Resize(0, 0);
      if (error) *error = "spline: non-finite sample";
      return false;
    }
  }
  dt_ = dt_s;
  // M_0 = M_{N-1} = 0 (natural); the rows between are all written below.
  std::fill(m2_.begin(), m2_.begin() + D, 0.0);
  std::fill(m2_.begin() + static_cast<std::ptrdiff_t>(size - D), m2_.begin() + static_cast<std::ptrdiff_t>(size), 0.0);
  if (N == 2) return true;
  const int n = N - 2;
  c_.resize(static_cast<size_t>(n));
  auto d = [&](int i) { return &m2_[static_cast<size_t>(i + 1) * D]; };  // d_i, in row i + 1
  const double s = 6.0 / (dt_s * dt_s);
  for (int i = 0; i < n; ++i) {
    const double *y0 = &y_[static_cast<size_t>(i) * D], *y1 = y0 + D, *y2 = y1 + D;
    double* di = d(i);
    for (int j = 0; j < D; ++j) di[j] = s * (y2[j] - 2.0 * y1[j] + y0[j]);
  }
  c_[0] = 1.0 / 4.0;
  for (int j = 0; j < D; ++j) d(0)[j] /= 4.0;
  for (int i = 1; i < n; ++i) {
    const double denom = 4.0 - c_[i - 1];
    c_[i] = 1.0 / denom;
    double* di = d(i);
    const double* dp = d(i - 1);
    for (int j = 0; j < D; ++j) di[j] = (di[j] - dp[j]) / denom;
  }
  // M_n = d_{n-1} is already in place; M_{i+1} = d_i - c_i M_{i+2}.
  for (int i = n - 2; i >= 0; --i) {
    double* mi = &m2_[static_cast<size_t>(i + 1) * D];
    const double* mn = mi + D;
    for (int j = 0; j < D; ++j) mi[j] = mi[j] - c_[i] * mn[j];
  }
  return true;
}

void NaturalCubicSpline::Evaluate(double t_s, double* value, double* derivative) const {
  const int D = dim();
  const int N = n_samples();
  if (!(t_s > 0.0) || t_s >= duration()) {  // NaN: the first sample, never an int conversion of NaN
    const int k = !(t_s > 0.0) ? 0 : N - 1;
    for (int j = 0; j < D; ++j) {
      value[j] = y(k, j);
      if (derivative) derivative[j] = 0.0;
    }
    return;
  }
  const double h = dt_;
  int k = static_cast<int>(std::floor(t_s / h));
  if (k > N - 2) k = N - 2;
  const double tau = t_s - k * h;
  for (int j = 0; j < D; ++j) {
    const double Mk = m2(k, j), Mk1 = m2(k + 1, j);
    const double a = (Mk1 - Mk) / (6.0 * h);
    const double b = 0.5 * Mk;
    const double c = (y(k + 1, j) - y(k, j)) / h - h * (2.0 * Mk + Mk1) / 6.0;
    value[j] = ((a * tau + b) * tau + c) * tau + y(k, j);
    if (derivative) derivative[j] = (3.0 * a * tau + 2.0 * b) * tau + c;
  }
}

}  // namespace vsplan
