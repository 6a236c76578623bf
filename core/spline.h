// Natural cubic splines on uniform knots t_k = k T (section V of the paper): a C2 curve through every sample,
// with the derivative in closed form.
#pragma once

#include <string>

#include <Eigen/Core>

namespace vsplan {

class NaturalCubicSpline {
 public:
  // samples: N x D, row k is the value at t_k = k * dt_s. Needs N >= 2 and dt_s > 0; false with *error otherwise.
  bool Fit(double dt_s, const Eigen::MatrixXd& samples, std::string* error);

  int dim() const { return static_cast<int>(y_.cols()); }
  int n_samples() const { return static_cast<int>(y_.rows()); }
  double dt() const { return dt_; }
  double duration() const { return dt_ * (n_samples() - 1); }

  // Value and first derivative at t (seconds); before 0 and after duration() the curve is held constant
  // (derivative 0). value and derivative point to dim() doubles each; derivative may be null. No heap.
  void Evaluate(double t_s, double* value, double* derivative) const;
  // Segment k (0 <= k < n_samples() - 1) of component j as a cubic in tau = t - k dt() in [0, dt()]:
  // value = c[0] + c[1] tau + c[2] tau^2 + c[3] tau^3 (what Evaluate computes, core/certificate.h uses it).
  void SegmentCoefficients(int k, int j, double c[4]) const;

 private:
  double dt_ = 1.0;
  // Row-major: Evaluate reads one row (a knot, every component) of each; column-major put the D components of
  // a knot N doubles apart, one cache line (and often one page) each.
  using Rows = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  Rows y_;    // samples, N x D
  Rows m2_;   // second derivatives at the knots, N x D (0 at both ends: natural)
};

}  // namespace vsplan
