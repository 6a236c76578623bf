#include "core/spline.h"

#include <cmath>

namespace vsplan {

bool NaturalCubicSpline::Fit(double dt_s, const Eigen::MatrixXd& samples, std::string* error) {
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) {
    if (error) *error = "spline: the knot spacing must be > 0";
    return false;
  }
  if (samples.rows() < 2) {
    if (error) *error = "spline: needs at least 2 samples, got " + std::to_string(samples.rows());
    return false;
  }
  if (!samples.allFinite()) {
    if (error) *error = "spline: non-finite sample";
    return false;
  }
  dt_ = dt_s;
  y_ = samples;
  const int N = static_cast<int>(samples.rows());
  m2_ = Rows::Zero(N, samples.cols());
  if (N == 2) return true;
  // Uniform knots: M_{k-1} + 4 M_k + M_{k+1} = 6 / h^2 (y_{k+1} - 2 y_k + y_{k-1}), k = 1..N-2, M_0 = M_{N-1} = 0.
  // Thomas algorithm; the matrix is the same for every column.
  const int n = N - 2;
  Eigen::VectorXd c(n);
  Rows d(n, samples.cols());
  const double s = 6.0 / (dt_s * dt_s);
  for (int i = 0; i < n; ++i) d.row(i) = s * (y_.row(i + 2) - 2.0 * y_.row(i + 1) + y_.row(i));
  c(0) = 1.0 / 4.0;
  d.row(0) /= 4.0;
  for (int i = 1; i < n; ++i) {
    const double denom = 4.0 - c(i - 1);
    c(i) = 1.0 / denom;
    d.row(i) = (d.row(i) - d.row(i - 1)) / denom;
  }
  m2_.row(n) = d.row(n - 1);
  for (int i = n - 2; i >= 0; --i) m2_.row(i + 1) = d.row(i) - c(i) * m2_.row(i + 2);
  return true;
}

void NaturalCubicSpline::Evaluate(double t_s, double* value, double* derivative) const {
  const int D = dim();
  const int N = n_samples();
  if (!(t_s > 0.0) || t_s >= duration()) {  // NaN: the first sample, never an int conversion of NaN
    const int k = !(t_s > 0.0) ? 0 : N - 1;
    for (int j = 0; j < D; ++j) {
      value[j] = y_(k, j);
      if (derivative) derivative[j] = 0.0;
    }
    return;
  }
  const double h = dt_;
  int k = static_cast<int>(std::floor(t_s / h));
  if (k > N - 2) k = N - 2;
  const double tau = t_s - k * h;
  for (int j = 0; j < D; ++j) {
    const double Mk = m2_(k, j), Mk1 = m2_(k + 1, j);
    const double a = (Mk1 - Mk) / (6.0 * h);
    const double b = 0.5 * Mk;
    const double c = (y_(k + 1, j) - y_(k, j)) / h - h * (2.0 * Mk + Mk1) / 6.0;
    value[j] = ((a * tau + b) * tau + c) * tau + y_(k, j);
    if (derivative) derivative[j] = (3.0 * a * tau + 2.0 * b) * tau + c;
  }
}

void NaturalCubicSpline::SegmentCoefficients(int k, int j, double c[4]) const {
  const double h = dt_;
  const double Mk = m2_(k, j), Mk1 = m2_(k + 1, j);
  c[0] = y_(k, j);
  c[1] = (y_(k + 1, j) - y_(k, j)) / h - h * (2.0 * Mk + Mk1) / 6.0;
  c[2] = 0.5 * Mk;
  c[3] = (Mk1 - Mk) / (6.0 * h);
}

}  // namespace vsplan
