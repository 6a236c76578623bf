// Natural cubic splines on uniform knots t_k = k T (section V of the paper): a C2 curve through every sample,
// with the derivative in closed form.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

namespace vsplan {

class NaturalCubicSpline {
 public:
  // samples: N x D, row k is the value at t_k = k * dt_s. Needs N >= 2 and dt_s > 0; false with *error otherwise
  // (the spline is then empty).
  bool Fit(double dt_s, const Eigen::MatrixXd& samples, std::string* error);
  // The same with the samples written in place: row(k, values) writes the D values of row k (k = 0..N-1) into
  // the spline's own storage, which a refit reuses (no allocation once the spline has held N x D samples).
  template <typename RowFn>
  bool FitRows(double dt_s, int N, int D, RowFn&& row, std::string* error) {
    if (!CheckKnots(dt_s, N, error)) {
      Resize(0, 0);
      return false;
    }
    Resize(N, D);
    for (int k = 0; k < N; ++k) row(k, &y_[static_cast<size_t>(k) * static_cast<size_t>(D)]);
    return Solve(dt_s, error);
  }
  // Back to an empty spline (dim() 0, no sample), keeping the storage.
  void Clear() { Resize(0, 0); }

  int dim() const { return D_; }
  int n_samples() const { return N_; }
  double dt() const { return dt_; }
  double duration() const { return dt_ * (n_samples() - 1); }

  // Value and first derivative at t (seconds); before 0 and after duration() the curve is held constant
  // (derivative 0). value and derivative point to dim() doubles each; derivative may be null. No heap.
  void Evaluate(double t_s, double* value, double* derivative) const;
  // Segment k (0 <= k < n_samples() - 1) of component j as a cubic in tau = t - k dt() in [0, dt()]:
  // value = c[0] + c[1] tau + c[2] tau^2 + c[3] tau^3 (what Evaluate computes, core/certificate.h uses it).
  // Inline: the certificate calls it for every segment of every component.
  void SegmentCoefficients(int k, int j, double c[4]) const {
    const double h = dt_;
    const double Mk = m2(k, j), Mk1 = m2(k + 1, j);
    c[0] = y(k, j);
    c[1] = (y(k + 1, j) - y(k, j)) / h - h * (2.0 * Mk + Mk1) / 6.0;
    c[2] = 0.5 * Mk;
    c[3] = (Mk1 - Mk) / (6.0 * h);
  }

 private:
  static bool CheckKnots(double dt_s, int N, std::string* error);
  void Resize(int N, int D);
  bool Solve(double dt_s, std::string* error);  // the second derivatives, once y_ holds the samples
  double y(int k, int j) const { return y_[static_cast<size_t>(k) * D_ + j]; }
  double m2(int k, int j) const { return m2_[static_cast<size_t>(k) * D_ + j]; }

  double dt_ = 1.0;
  int N_ = 0, D_ = 0;
  // Row-major N x D tables (Evaluate reads one row, a knot, of each): the first N x D entries of vectors that
  // a refit of another size reuses.
  std::vector<double> y_;    // samples
  std::vector<double> m2_;   // second derivatives at the knots (0 at both ends: natural)
  std::vector<double> c_;    // the Thomas sweep's factors (scratch of Solve)
};

}  // namespace vsplan
