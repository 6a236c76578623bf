// Certificate of the continuous reference (issue 15, part 1): the planned samples are joined by natural cubic
// splines (core/spline.h), and a spline can leave the image (or a joint its range) between two samples that are
// inside. Every segment of every component is a cubic in t, so its range over the segment is exact: the values
// at the two ends and at the real roots of the derivative inside the segment. From those ranges, the exact
// minimum image margin of s*(t) and the exact minimum joint margin of the splined joint path.
#pragma once

#include <string>

#include "core/camera.h"
#include "core/metrics.h"
#include "core/robot.h"
#include "core/spline.h"

namespace vsplan {

// Exact min and max of c[0] + c[1] tau + c[2] tau^2 + c[3] tau^3 over tau in [0, h], h >= 0. No heap.
void CubicRange(const double c[4], double h, double* lo, double* hi);

// Exact min and max of component j of the spline over [0, duration()].
void SplineRange(const NaturalCubicSpline& spline, int j, double* lo, double* hi);

// The smallest value over the whole curve, and where: t_s (seconds on the spline's clock) and the component.
struct CurveMinimum {
  double value = 0.0;
  double t_s = 0.0;
  int index = -1;  // the point (image) or the joint (joints); -1 for an empty curve
};

// min over t in [0, duration()] and over points of MarginPx(s*(t)) with the camera's image rectangle; `image`
// has 2n components [u1 v1 ... un vn]. Exact: MarginPx is the min of u, W - u, v, H - v, so its minimum over t
// is the min of the four extreme values of the coordinates.
CurveMinimum ReferenceMinMarginPx(const NaturalCubicSpline& image, const Camera& camera);

// min over t and joints of min(q_i - q_min,i, q_max,i - q_i) / (q_max,i - q_min,i) on a spline of the 6 joints
// (RobotModel::MinJointMargin along the continuous path).
CurveMinimum ReferenceMinJointMargin(const NaturalCubicSpline& joints, const RobotModel& robot);

// The certificate of one run's reference: fills reference_min_margin_px, reference_min_joint_margin (joints of
// the plan splined on the same knots as `image`; NaN without a robot or planned joints) and reference_check of
// *out. Returns "" when the check is ok, else one sentence for the run's message (where the spline leaves).
std::string CertifyReference(const NaturalCubicSpline& image, const std::vector<Joints>& planned_joints,
                             const Camera& planner_camera, const RobotModel* robot, RunSummary* out);

}  // namespace vsplan
