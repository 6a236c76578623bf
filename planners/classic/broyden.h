// The paper's tracking law with an interaction matrix corrected on line by Broyden's method (issue 12,
// `control.jacobian: broyden`, docs/simulation.md "Broyden-corrected interaction matrix").
//
// The feed-forward law Tc = Lhat^+ (-lambda (s - s*(t)) + ds*/dt) is locally stable only while Lhat^+ L has
// eigenvalues with positive real parts (L the true interaction matrix). With large intrinsic errors (the
// principal point moves by error_percent of its value) and a wrong dhat*, this fails on some poses, at the goal or
// on the way, and the loop stalls beside the goal or diverges out of the image. The tracker here uses
//   J(t) = Lhat(s*(t), Z*(t)) + D,
// Lhat the model (estimated camera, planned depths, as the feed-forward law), D a correction learned from the
// image motion the camera's own twists produced: after a baseline of image motion (at least min_motion_px of
// predicted motion of some point, one period when 0), with ds the measured image change over it, dq the
// integrated applied twist and p = sum_k Lhat_k dq_k + D dq the motion the current estimate predicted,
//   D <- D + rate (ds - p) dq^T / (dq^T dq)                                  (Broyden's rank-one update)
// (the "good" Broyden update of uncalibrated visual servoing: Jagersand, Fuentes and Nelson, ICRA 1997;
// Piepmeier, McMurray and Lipkin, IEEE T-RA 2004, for a moving reference). D starts at 0, so the first period
// is exactly the feed-forward law. The update assumes the twist the tracker commanded (times the control.ramp_s
// factor) is the twist the camera had over the period, and that each image is new and current (no latency, an
// image every period): the scenario reader refuses control.jacobian: broyden with a latency or a frame period.
//
// No heap allocation per period after the first (buffers sized to the reference's points).
#pragma once

#include <string>

#include "core/camera.h"
#include "core/control.h"
#include "core/tracker.h"

namespace vsplan {

struct BroydenOptions {
  double gain = 1.0;            // lambda, 1/s
  bool feed_forward = true;     // the Lhat^+ ds*/dt term (control.feed_forward)
  double rate = 0.5;            // control.broyden_rate: the step of the rank-one update, in (0, 1]
  double min_motion_px = 5.0;   // control.broyden_min_motion_px: predicted motion of the baseline, px (0: one period)
  double ramp_s = 0.0;          // control.ramp_s: the loop scales the commanded twist by min(1, t / ramp_s)
  double depth_scale = 1.0;     // depths in Lhat: depth_scale * Z*(t) + depth_bias_m (disturbances)
  double depth_bias_m = 0.0;
  bool IsValid(std::string* error) const;
};

class BroydenTracker final : public ReferenceTracker {
 public:
  // The reference must outlive the tracker.
  BroydenTracker(const Camera& camera, const ReferenceTrajectory* reference, const BroydenOptions& options);

  bool Compute(double t_s, const ImageVec& s_measured, Vector6d* twist) override;

  // The correction D (2n x 6, px per unit twist) after the last Compute, and the number of updates so far.
  const InteractionMat& correction() const { return D_; }
  long updates() const { return updates_; }

 private:
  Camera camera_;
  const ReferenceTrajectory* reference_;
  BroydenOptions options_;
  InteractionMat D_;           // the learned correction of Lhat
  bool started_ = false;
  double t_last_ = 0.0;        // time of the last Compute
  Vector6d applied_ = Vector6d::Zero();  // the twist applied since t_last_
  InteractionMat Lhat_last_;   // the model Lhat at t_last_ (predicts the motion of the twist applied since)
  ImageVec s_anchor_;          // the image at the start of the current baseline
  Vector6d dq_ = Vector6d::Zero();      // integrated applied twist over the baseline
  ImageVec model_motion_;      // sum_k Lhat_k dq_k over the baseline
  long updates_ = 0;
};

}  // namespace vsplan
