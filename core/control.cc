#include "core/control.h"

#include <algorithm>

#include "core/interaction.h"

namespace vsplan {

void ReferenceTrajectory::Evaluate(double t_s, ImageVec* s, ImageVec* ds, PointVec* Z) const {
  s->resize(image.dim());
  if (ds) ds->resize(image.dim());
  const double t = t_s - t0_s;
  double p = t, pdot = 1.0;
  if (time_law.active()) time_law.Map(t, &p, &pdot);
  image.Evaluate(p, s->data(), ds ? ds->data() : nullptr);
  if (ds && time_law.active()) *ds *= pdot;
  if (Z) {
    Z->resize(depth.dim());
    depth.Evaluate(p, Z->data(), nullptr);
  }
}

bool BuildReference(const PlanResult& plan, double period_s, ReferenceTrajectory* ref, std::string* error) {
  const int M = static_cast<int>(plan.image_px.size());
  if (M < 1 || static_cast<int>(plan.depths.size()) != M) {
    if (error) *error = "reference: the plan has no pose";
    return false;
  }
  // A plan of one pose (the start is the goal) is a constant reference: the sample twice.
  const int N = std::max(M, 2);
  const int d = static_cast<int>(plan.image_px[0].size());
  // Written straight into the splines' storage (reused when *ref is refitted).
  auto image_row = [&](int k, double* row) {
    const Rows::Row s = plan.image_px[std::min(k, M - 1)];
    for (int j = 0; j < d; ++j) row[j] = s(j);
  };
  auto depth_row = [&](int k, double* row) {
    const Rows::Row Z = plan.depths[std::min(k, M - 1)];
    for (int j = 0; j < d / 2; ++j) row[j] = Z(j);
  };
  return ref->image.FitRows(period_s, N, d, image_row, error) && ref->depth.FitRows(period_s, N, d / 2, depth_row, error);
}

bool RefinePoseGaussNewton(const Camera& cam, const Points3& X_o, const ImageVec& s_px, Pose* cTo,
                           int max_iterations) {
  ImageVec s;
  PointVec Z;
  InteractionMat L;
  for (int it = 0; it < max_iterations; ++it) {
    if (!ProjectPoints(cam, *cTo, X_o, &s, &Z)) return false;
    const ImageVec r = s - s_px;
    StackedInteraction(cam, s, Z, &L);
    // The image moves by L * delta when the camera moves by the twist delta; choose delta to cancel r.
    Vector6d delta;
    if (!PseudoInverseSolve(L, r, &delta)) return false;
    delta = -delta;
    *cTo = ExpTwist(delta, 1.0).Inverse() * *cTo;
    if (delta.norm() < 1e-12) return true;
  }
  return ProjectPoints(cam, *cTo, X_o, &s, &Z);
}

bool Controller::Compute(double t_s, const ImageVec& s_measured, const PointVec& Z_current_in, Vector6d* twist) {
  const ControllerSetup& c = setup_;
  InteractionMat L;
  const bool depth_error = c.depth_scale != 1.0 || c.depth_bias_m != 0.0;
  auto disturb = [&](const PointVec& Z) -> PointVec {
    return depth_error ? PointVec((c.depth_scale * Z.array() + c.depth_bias_m).matrix()) : Z;
  };
  const PointVec Z_current = disturb(c.depth_from_desired ? c.desired_depth_m : Z_current_in);
  switch (c.law) {
    case ControlLaw::kTracking: {
      if (c.tracker != nullptr) return c.tracker->Compute(t_s, s_measured, twist);  // control.tracker
      // e = Lhat^+ (s - s*(t)), Tc = -lambda e + Lhat^+ ds*/dt, Lhat = L(s*(t), Z*(t)) (section VI).
      const ReferenceSample& ref = TrackingReferenceAt(t_s);
      StackedInteraction(c.camera, ref.s, disturb(ref.Z), &L);
      ImageVec b = -c.gain * (s_measured - ref.s);
      if (c.feed_forward) b += ref.ds;
      return PseudoInverseSolve(L, b, twist);
    }
    case ControlLaw::kIbvsConstant: {
      // Tc = -lambda Lhat^+ (s - s*), Lhat at the current, desired or mean features.
      if (c.interaction == InteractionAt::kCurrent) {
        StackedInteraction(c.camera, s_measured, Z_current, &L);
      } else if (c.interaction == InteractionAt::kDesired) {
        StackedInteraction(c.camera, c.desired_image_px, disturb(c.desired_depth_m), &L);
      } else {
        InteractionMat L2;
        StackedInteraction(c.camera, s_measured, Z_current, &L);
        StackedInteraction(c.camera, c.desired_image_px, disturb(c.desired_depth_m), &L2);
        L = 0.5 * (L + L2);
      }
      const ImageVec b = -c.gain * (s_measured - c.desired_image_px);
      return PseudoInverseSolve(L, b, twist);
    }
    case ControlLaw::kPbvs: {
      if (!RefinePoseGaussNewton(c.camera, c.points_target, s_measured, &cTo_estimate_)) return false;
      // Current camera in F*: *T_o * (cT_o)^{-1}; v = -lambda R^T t, w = -lambda theta u.
      const Pose P = c.desired_T_target * cTo_estimate_.Inverse();
      twist->head<3>() = -c.gain * P.R.transpose() * P.t;
      twist->tail<3>() = -c.gain * RotationToThetaU(P.R);
      return true;
    }
  }
  return false;
}

ImageVec Controller::GoalImage() const {
  if (setup_.law == ControlLaw::kTracking) return ReferenceAt(setup_.reference->duration_s());
  return setup_.desired_image_px;
}

ImageVec Controller::ReferenceAt(double t_s) const {
  if (setup_.law != ControlLaw::kTracking) return setup_.desired_image_px;
  if (setup_.tracker != nullptr) {  // the tracker's law reads the reference itself: s*(t) alone
    ImageVec s;
    setup_.reference->Evaluate(t_s, &s, nullptr, nullptr);
    return s;
  }
  return TrackingReferenceAt(t_s).s;
}

// The same values as separate evaluations (a spline's value does not depend on whether its derivative is asked
// for). A NaN t never equals the cached one: it is evaluated every time.
const Controller::ReferenceSample& Controller::TrackingReferenceAt(double t_s) const {
  if (!(reference_.valid && reference_.t_s == t_s)) {
    setup_.reference->Evaluate(t_s, &reference_.s, &reference_.ds, &reference_.Z);
    reference_.t_s = t_s;
    reference_.valid = true;
  }
  return reference_;
}

}  // namespace vsplan
