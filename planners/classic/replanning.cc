#include "planners/classic/replanning.h"

#include <algorithm>
#include <cmath>

#include "core/interaction.h"

namespace vsplan {

bool ReplanOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (!(gain > 0.0) || !std::isfinite(gain)) return fail("control.gain: must be a finite number > 0");
  if (!(error_px > 0.0) || !std::isfinite(error_px)) return fail("control.replan_error_px: must be a finite number > 0");
  if (!(min_interval_s >= 0.0) || !std::isfinite(min_interval_s)) {
    return fail("control.replan_interval_s: must be a finite number >= 0");
  }
  if (max_replans < 0) return fail("control.replan_max: must be >= 0");
  if (!(min_duration_s > 0.0) || !std::isfinite(min_duration_s)) return fail("replan min_duration_s: must be > 0");
  return true;
}

ReplanningTracker::ReplanningTracker(const Camera& camera, ReferenceTrajectory* reference, ReplanFunction replan,
                                     const ReplanOptions& options, ReferenceTracker* inner,
                                     std::function<Camera()> camera_now)
    : camera_(camera),
      reference_(reference),
      replan_(std::move(replan)),
      options_(options),
      inner_(inner),
      camera_now_(std::move(camera_now)),
      end_s_(reference->duration_s()) {}

void ReplanningTracker::MaybeReplan(double t_s, const ImageVec& s_measured, const ImageVec& s_ref) {
  if (replans_ + failed_ >= options_.max_replans || t_s >= end_s_ || t_s - last_try_s_ < options_.min_interval_s) {
    return;
  }
  double largest_px = 0.0;
  for (int j = 0; j < s_measured.size() / 2; ++j) {
    largest_px = std::max(largest_px, (s_measured.segment<2>(2 * j) - s_ref.segment<2>(2 * j)).norm());
  }
  if (!(largest_px > options_.error_px)) return;
  last_try_s_ = t_s;
  const Camera cam = camera_now_ ? camera_now_() : camera_;
  const double duration = std::max(end_s_ - t_s, options_.min_duration_s);
  std::string why;
  // The law's camera first; when its reconstruction or plan fails, the estimated camera of the scenario.
  const bool other = camera_now_ && !SameIntrinsics(cam, camera_);
  if (replan_(t_s, s_measured, cam, duration, reference_, &why) ||
      (other && replan_(t_s, s_measured, camera_, duration, reference_, &why))) {
    ++replans_;
  } else {
    ++failed_;
    last_failure_ = why;
  }
}

bool ReplanningTracker::Compute(double t_s, const ImageVec& s_measured, Vector6d* twist) {
  ImageVec s_ref, ds_ref;
  PointVec Z_ref;
  reference_->Evaluate(t_s, &s_ref, &ds_ref, &Z_ref);
  if (s_ref.size() == s_measured.size()) {
    MaybeReplan(t_s, s_measured, s_ref);
    if (replans_ > 0) reference_->Evaluate(t_s, &s_ref, &ds_ref, &Z_ref);
  }
  if (inner_ != nullptr) return inner_->Compute(t_s, s_measured, twist);
  if (options_.depth_scale != 1.0 || options_.depth_bias_m != 0.0) {
    Z_ref = (options_.depth_scale * Z_ref.array() + options_.depth_bias_m).matrix();
  }
  InteractionMat L;
  StackedInteraction(camera_, s_ref, Z_ref, &L);
  ImageVec b = -options_.gain * (s_measured - s_ref);
  if (options_.feed_forward) b += ds_ref;
  return PseudoInverseSolve(L, b, twist);
}

}  // namespace vsplan
