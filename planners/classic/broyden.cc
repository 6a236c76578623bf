#include "planners/classic/broyden.h"

#include <algorithm>
#include <cmath>

#include "core/interaction.h"

namespace vsplan {

bool BroydenOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (!(gain > 0.0) || !std::isfinite(gain)) return fail("control.gain: must be a finite number > 0");
  if (!(rate > 0.0 && rate <= 1.0)) return fail("control.broyden_rate: must be in (0, 1]");
  if (!(min_motion_px >= 0.0) || !std::isfinite(min_motion_px)) {
    return fail("control.broyden_min_motion_px: must be a finite number >= 0");
  }
  if (!(ramp_s >= 0.0) || !std::isfinite(ramp_s)) return fail("control.ramp_s: must be a finite number >= 0");
  return true;
}

BroydenTracker::BroydenTracker(const Camera& camera, const ReferenceTrajectory* reference,
                               const BroydenOptions& options)
    : camera_(camera), reference_(reference), options_(options) {}

bool BroydenTracker::Compute(double t_s, const ImageVec& s_measured, Vector6d* twist) {
  const int dim = static_cast<int>(s_measured.size());
  if (!started_ || D_.rows() != dim) {
    D_.setZero(dim, 6);
    s_anchor_ = s_measured;
    model_motion_.setZero(dim);
    dq_.setZero();
    started_ = true;
  } else if (t_s > t_last_) {
    // The twist applied since the last period moved the image by L dq; the model predicted Lhat dq.
    const Vector6d step = (t_s - t_last_) * applied_;
    model_motion_ += Lhat_last_ * step;
    dq_ += step;
    const ImageVec predicted = model_motion_ + D_ * dq_;
    double largest_px = 0.0;
    for (int j = 0; j < dim / 2; ++j) largest_px = std::max(largest_px, predicted.segment<2>(2 * j).norm());
    const double n2 = dq_.squaredNorm();
    if (n2 > 0.0 && largest_px >= options_.min_motion_px) {
      D_ += (options_.rate / n2) * (s_measured - s_anchor_ - predicted) * dq_.transpose();
      ++updates_;
      s_anchor_ = s_measured;
      model_motion_.setZero(dim);
      dq_.setZero();
    }
  }
  // Lhat = L(s*(t), Z*(t)) of the feed-forward law (estimated camera, planned depths), then J = Lhat + D.
  ImageVec s_ref, ds_ref;
  PointVec Z_ref;
  reference_->Evaluate(t_s, &s_ref, &ds_ref, &Z_ref);
  if (options_.depth_scale != 1.0 || options_.depth_bias_m != 0.0) {
    Z_ref = (options_.depth_scale * Z_ref.array() + options_.depth_bias_m).matrix();
  }
  StackedInteraction(camera_, s_ref, Z_ref, &Lhat_last_);
  ImageVec b = -options_.gain * (s_measured - s_ref);
  if (options_.feed_forward) b += ds_ref;
  const InteractionMat J = Lhat_last_ + D_;
  const bool ok = PseudoInverseSolve(J, b, twist);
  const double ramp = options_.ramp_s > 0.0 ? std::min(1.0, t_s / options_.ramp_s) : 1.0;
  applied_ = ok ? Vector6d(ramp * *twist) : Vector6d::Zero();
  t_last_ = t_s;
  return ok;
}

}  // namespace vsplan
