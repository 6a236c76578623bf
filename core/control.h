// Control laws (section VI): the paper's tracking law with feed-forward, classical IBVS with a constant
// reference, and PBVS. All of them see only the estimated camera and the measured image.
#pragma once

#include <string>

#include "core/camera.h"
#include "core/planner.h"
#include "core/spline.h"
#include "core/timing.h"
#include "core/tracker.h"
#include "core/types.h"

namespace vsplan {

// s*(t) and Z*(t) as C2 curves through the planned samples at t_k = k T.
struct ReferenceTrajectory {
  NaturalCubicSpline image;   // 2n components, pixels
  NaturalCubicSpline depth;   // n components, metres
  // The timing law (core/timing.h): inactive (uniform, the paper's) plays the splines on their own clock;
  // active (topp) plays them at p(t): s*(p(t)), ds*/dp pdot, Z*(p(t)).
  TimeLaw time_law;
  // The loop's time at which the splines' clock starts (0; a reference replanned at t_r starts at t_r:
  // control.replan, planners/classic/replanning.h). Before it the reference holds its first sample.
  double t0_s = 0.0;
  // The loop's time at which the reference ends.
  double duration_s() const { return t0_s + (time_law.active() ? time_law.duration_s() : image.duration()); }
  // s*(t), ds*/dt and Z*(t).
  void Evaluate(double t_s, ImageVec* s, ImageVec* ds, PointVec* Z) const;
};

bool BuildReference(const PlanResult& plan, double period_s, ReferenceTrajectory* ref, std::string* error);

// Pose of the camera from the image of known model points by Gauss-Newton on the reprojection error
// (estimated camera), starting from *cTo; used by PBVS. Returns false if it does not converge.
bool RefinePoseGaussNewton(const Camera& cam, const Points3& X_o, const ImageVec& s_px, Pose* cTo,
                           int max_iterations = 20);

struct ControllerSetup {
  Camera camera;               // estimated camera
  double gain = 1.0;           // lambda, 1/s
  ControlLaw law = ControlLaw::kTracking;
  InteractionAt interaction = InteractionAt::kCurrent;
  bool feed_forward = true;
  const ReferenceTrajectory* reference = nullptr;  // tracking law (not owned; not changed while in use)
  ImageVec desired_image_px;   // constant reference s* (classical laws)
  PointVec desired_depth_m;    // Z* at the desired pose (Lhat at the desired features)
  Points3 points_target;       // known model (PBVS)
  Pose desired_T_target;       // *T_o (PBVS)
  double depth_scale = 1.0;    // depth error: every depth in Lhat is depth_scale * Z + depth_bias_m
  double depth_bias_m = 0.0;
  // Unknown target: no depth is measured along the way; classical IBVS at the current features uses the
  // reconstructed desired depths rho*_j dhat* (desired_depth_m) instead of Z_current.
  bool depth_from_desired = false;
  // control.tracker: predictive (issue 15): the tracking law's twist comes from this tracker (not owned).
  ReferenceTracker* tracker = nullptr;
};

class Controller {
 public:
  explicit Controller(ControllerSetup setup) : setup_(std::move(setup)) {}
  // Initial pose estimate for PBVS (the planner's knowledge of the initial pose).
  void SetInitialPose(const Pose& cTo) { cTo_estimate_ = cTo; }
  // The camera twist for the measured image s at time t. Z_current is the depth of each point used by
  // classical IBVS with Lhat at the current features (the simulator passes the true depths). Returns false if
  // the law is undefined (rank-deficient Lhat, failed pose estimate).
  bool Compute(double t_s, const ImageVec& s_measured, const PointVec& Z_current, Vector6d* twist);
  // The image the law drives to: the end of the reference (tracking) or s*.
  ImageVec GoalImage() const;
  // The reference at t (the constant s* for the classical laws).
  ImageVec ReferenceAt(double t_s) const;

 private:
  // The tracking law's s*(t), ds*/dt and Z*(t) at the last t asked for: the closed loop asks for the reference
  // of a period (ReferenceAt, for its record) and then the twist at the same t (Compute), which evaluates the
  // splines once for both.
  struct ReferenceSample {
    bool valid = false;
    double t_s = 0.0;
    ImageVec s, ds;
    PointVec Z;
  };
  const ReferenceSample& TrackingReferenceAt(double t_s) const;

  ControllerSetup setup_;
  Pose cTo_estimate_;
  mutable ReferenceSample reference_;
};

}  // namespace vsplan
