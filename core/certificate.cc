#include "core/certificate.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace vsplan {

namespace {

double Cubic(const double c[4], double tau) { return ((c[3] * tau + c[2]) * tau + c[1]) * tau + c[0]; }

// The real roots of a tau^2 + b tau + c = 0 (a, b not both zero), in the numerically stable form; returns
// their number (0, 1 or 2).
int QuadraticRoots(double a, double b, double c, double r[2]) {
  const double scale = std::max({std::abs(a), std::abs(b), std::abs(c)});
  if (!(scale > 0.0)) return 0;
  if (std::abs(a) <= 1e-14 * scale) {
    if (b == 0.0) return 0;
    r[0] = -c / b;
    return 1;
  }
  const double disc = b * b - 4.0 * a * c;
  if (disc < 0.0) return 0;
  const double q = -0.5 * (b + std::copysign(std::sqrt(disc), b));
  if (q == 0.0) {  // b = 0 and c = 0: a double root at 0
    r[0] = 0.0;
    return 1;
  }
  r[0] = q / a;
  r[1] = c / q;
  return 2;
}

// QuadraticRoots' roots that lie in (0, h): the same values, in the same order, without the divisions whose
// quotient cannot be there. A quotient of operands of opposite signs is <= 0 (or NaN), and one whose numerator
// exceeds 4 fl(h |den|) (a normal number, so within half an ulp of h |den|) is above 2 h; either way the
// caller's test r > 0 && r < h would have refused it.
int QuadraticRootsInside(double a, double b, double c, double h, double r[2]) {
  const double scale = std::max({std::abs(a), std::abs(b), std::abs(c)});
  if (!(scale > 0.0)) return 0;
  int n = 0;
  auto quotient = [&](double num, double den) {
    if (std::signbit(num) != std::signbit(den)) return;
    const double h_den = h * std::abs(den);
    if (h_den >= std::numeric_limits<double>::min() && std::abs(num) > 4.0 * h_den) return;
    const double v = num / den;
    if (v > 0.0 && v < h) r[n++] = v;
  };
  if (std::abs(a) <= 1e-14 * scale) {
    if (b == 0.0) return 0;
    quotient(-c, b);
    return n;
  }
  // q = -0.5 (b + copysign(sqrt(disc), b)) has the sign opposite to b's whenever it is not zero: when neither
  // q / a nor c / q can be positive, there is nothing to find (and no square root to take).
  if (std::signbit(a) == std::signbit(b) && std::signbit(c) == std::signbit(b)) return 0;
  const double disc = b * b - 4.0 * a * c;
  if (disc < 0.0) return 0;
  const double q = -0.5 * (b + std::copysign(std::sqrt(disc), b));
  if (q == 0.0) return 0;  // a double root at 0: not inside
  quotient(q, a);
  quotient(c, q);
  return n;
}

// Extreme values of one component over the whole spline, and where they are.
struct Extremes {
  double lo, hi, t_lo, t_hi;
};

Extremes ComponentExtremes(const NaturalCubicSpline& sp, int j) {
  Extremes e{std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(), 0.0, 0.0};
  const double h = sp.dt();
  double c[4];
  auto visit = [&](double v, double t) {
    if (v < e.lo) { e.lo = v; e.t_lo = t; }
    if (v > e.hi) { e.hi = v; e.t_hi = t; }
  };
  for (int k = 0; k + 1 < sp.n_samples(); ++k) {
    sp.SegmentCoefficients(k, j, c);
    const double t0 = k * h;
    visit(Cubic(c, 0.0), t0);
    visit(Cubic(c, h), t0 + h);
    double r[2];
    const int nr = QuadraticRootsInside(3.0 * c[3], 2.0 * c[2], c[1], h, r);
    for (int i = 0; i < nr; ++i) visit(Cubic(c, r[i]), t0 + r[i]);
  }
  return e;
}

}  // namespace

void CubicRange(const double c[4], double h, double* lo, double* hi) {
  double a = Cubic(c, 0.0), b = Cubic(c, h);
  *lo = std::min(a, b);
  *hi = std::max(a, b);
  double r[2];
  const int nr = QuadraticRoots(3.0 * c[3], 2.0 * c[2], c[1], r);
  for (int i = 0; i < nr; ++i) {
    if (r[i] > 0.0 && r[i] < h) {
      const double v = Cubic(c, r[i]);
      *lo = std::min(*lo, v);
      *hi = std::max(*hi, v);
    }
  }
}

void SplineRange(const NaturalCubicSpline& spline, int j, double* lo, double* hi) {
  const Extremes e = ComponentExtremes(spline, j);
  *lo = e.lo;
  *hi = e.hi;
}

CurveMinimum ReferenceMinMarginPx(const NaturalCubicSpline& image, const Camera& camera) {
  CurveMinimum m;
  m.value = std::numeric_limits<double>::infinity();
  auto take = [&](double v, double t, int point) {
    if (v < m.value) m = CurveMinimum{v, t, point};
  };
  for (int j = 0; j < image.dim(); ++j) {
    const Extremes e = ComponentExtremes(image, j);
    const double size = (j % 2 == 0) ? camera.width_px : camera.height_px;
    take(e.lo, e.t_lo, j / 2);
    take(size - e.hi, e.t_hi, j / 2);
  }
  return m;
}

CurveMinimum ReferenceMinJointMargin(const NaturalCubicSpline& joints, const RobotModel& robot) {
  CurveMinimum m;
  m.value = std::numeric_limits<double>::infinity();
  const Joints qmin = robot.q_min(), qmax = robot.q_max();
  auto take = [&](double v, double t, int joint) {
    if (v < m.value) m = CurveMinimum{v, t, joint};
  };
  for (int i = 0; i < std::min(joints.dim(), 6); ++i) {
    const Extremes e = ComponentExtremes(joints, i);
    const double range = qmax(i) - qmin(i);
    take((e.lo - qmin(i)) / range, e.t_lo, i);
    take((qmax(i) - e.hi) / range, e.t_hi, i);
  }
  return m;
}

std::string CertifyReference(const NaturalCubicSpline& image, const std::vector<Joints>& planned_joints,
                             const Camera& planner_camera, const RobotModel* robot, RunSummary* out) {
  const CurveMinimum im = ReferenceMinMarginPx(image, planner_camera);
  out->reference_min_margin_px = im.value;
  CurveMinimum jm;
  jm.value = std::numeric_limits<double>::quiet_NaN();
  if (robot != nullptr && planned_joints.size() >= 1) {
    const int N = std::max<int>(2, static_cast<int>(planned_joints.size()));
    Eigen::MatrixXd Q(N, 6);
    for (int k = 0; k < N; ++k) Q.row(k) = planned_joints[std::min<size_t>(k, planned_joints.size() - 1)].transpose();
    NaturalCubicSpline q;
    if (q.Fit(image.dt(), Q, nullptr)) jm = ReferenceMinJointMargin(q, *robot);
  }
  out->reference_min_joint_margin = jm.value;
  std::ostringstream note;
  // Between which planned poses (the knots of the splines): k = floor(t / T).
  auto where = [&](double t_s) {
    const int k = std::min(image.n_samples() - 2, std::max(0, static_cast<int>(std::floor(t_s / image.dt()))));
    note << " between planned poses " << k << " and " << k + 1;
  };
  if (!(im.value >= -kPlanMarginTolerancePx)) {
    out->reference_check = ReferenceCheck::kLeavesImage;
    note << "reference: s*(t) leaves the image between samples (point " << im.index + 1 << " at "
         << im.value << " px,";
    where(im.t_s);
    note << ")";
  } else if (!(jm.value >= -kPlanJointMarginTolerance)) {  // NaN (no joints) is not a violation
    out->reference_check = std::isnan(jm.value) ? ReferenceCheck::kOk : ReferenceCheck::kJointLimit;
    if (!std::isnan(jm.value)) {
      note << "reference: the joint spline passes a limit (joint " << jm.index + 1 << " at margin " << jm.value
           << ",";
      where(jm.t_s);
      note << ")";
    }
  } else {
    out->reference_check = ReferenceCheck::kOk;
  }
  return note.str();
}

}  // namespace vsplan
