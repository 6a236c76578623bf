// Receding-horizon tracking (issue 26, `control.replan: on`, docs/simulation.md "Replanning from the current
// image"): the paper's tracking law, and a new plan from the current measured image whenever the loop has left
// the reference.
//
// Under large calibration errors a reference planned with the estimated camera is not an image sequence the
// true camera can produce (its images are the estimated camera's predictions along a pose path in the
// estimated Euclidean frame), so the tracking error grows along the way and the image is lost although the plan
// was inside (measured: with the true camera in the law, 127 of 200 cases; the reference is the limit, not the
// law). A new plan from the current image starts exactly at what the camera sees (an unknown target's
// predicted initial image is exact for a planar target) and ends at the measured s* as before, so the error
// made on one stretch does not carry over to the next. A replan happens when some point is farther than
// error_px from s*(t), at most once per min_interval_s and max_replans times, and only before the first
// reference's end; the new reference starts at the current time and lasts what the first one had left (at
// least min_duration_s). The camera of each new plan is the law's: the estimated camera, or with
// control.jacobian: adaptive the camera the adaptive tracker has estimated so far.
#pragma once

#include <functional>
#include <string>

#include "core/camera.h"
#include "core/control.h"
#include "core/tracker.h"

namespace vsplan {

struct ReplanOptions {
  double gain = 1.0;             // lambda, 1/s (the feed-forward law when there is no inner tracker)
  bool feed_forward = true;
  double ramp_s = 0.0;
  double depth_scale = 1.0;      // depths in Lhat: depth_scale * Z*(t) + depth_bias_m (disturbances)
  double depth_bias_m = 0.0;
  double error_px = 10.0;        // control.replan_error_px
  double min_interval_s = 1.0;   // control.replan_interval_s
  int max_replans = 100;         // control.replan_max
  double min_duration_s = 10.0;  // a new reference lasts at least this
  bool IsValid(std::string* error) const;
};

// Plans again from the measured image s at loop time t with `camera`, into *ref (the new reference, already
// started at t and of the right duration); false (ref unchanged) when the new plan failed.
using ReplanFunction = std::function<bool(double t_s, const ImageVec& s_measured, const Camera& camera,
                                          double duration_s, ReferenceTrajectory* ref, std::string* why)>;

class ReplanningTracker final : public ReferenceTracker {
 public:
  // `reference` is the run's reference, rebuilt in place by each replan (the controller reads the same object);
  // `inner` (not owned, may be null) computes the twist from it, else the feed-forward law with `camera`;
  // `camera_now` (may be empty) gives the camera a new plan uses, else `camera`.
  ReplanningTracker(const Camera& camera, ReferenceTrajectory* reference, ReplanFunction replan,
                    const ReplanOptions& options, ReferenceTracker* inner, std::function<Camera()> camera_now);

  bool Compute(double t_s, const ImageVec& s_measured, Vector6d* twist) override;

  int replans() const { return replans_; }
  int failed_replans() const { return failed_; }
  const std::string& last_failure() const { return last_failure_; }

 private:
  void MaybeReplan(double t_s, const ImageVec& s_measured, const ImageVec& s_ref);

  Camera camera_;
  ReferenceTrajectory* reference_;
  ReplanFunction replan_;
  ReplanOptions options_;
  ReferenceTracker* inner_;
  std::function<Camera()> camera_now_;
  double end_s_;                 // the first reference's end
  double last_try_s_ = -1e300;
  int replans_ = 0, failed_ = 0;
  std::string last_failure_;
};

}  // namespace vsplan
