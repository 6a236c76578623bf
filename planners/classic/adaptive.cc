#include "planners/classic/adaptive.h"

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>

#include "core/interaction.h"

namespace vsplan {

namespace {

using Theta = AdaptiveTracker::Theta;

Camera WithTheta(Camera cam, const Theta& th) {
  cam.au = th[0];
  cam.av = th[1];
  cam.u0 = th[2];
  cam.v0 = th[3];
  return cam;
}

// The range theta is kept in: focal lengths within a factor 4 of the model's, the principal point within an
// image size of the image, kappa within a factor 10 (an estimate outside is not a camera).
Theta Clamped(const Theta& th, const Camera& model) {
  Theta c = th;
  c[0] = std::clamp(c[0], model.au / 4.0, model.au * 4.0);
  c[1] = std::clamp(c[1], model.av / 4.0, model.av * 4.0);
  c[2] = std::clamp(c[2], -1.0 * model.width_px, 2.0 * model.width_px);
  c[3] = std::clamp(c[3], -1.0 * model.height_px, 2.0 * model.height_px);
  c[4] = std::clamp(c[4], -std::log(10.0), std::log(10.0));
  return c;
}

}  // namespace

bool AdaptiveOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (!(gain > 0.0) || !std::isfinite(gain)) return fail("control.gain: must be a finite number > 0");
  if (!(min_motion_px >= 0.0) || !std::isfinite(min_motion_px)) {
    return fail("control.adaptive_min_motion_px: must be a finite number >= 0");
  }
  if (!(noise_px > 0.0) || !std::isfinite(noise_px)) return fail("control.adaptive_noise_px: must be a finite number > 0");
  if (!(prior_percent > 0.0) || !std::isfinite(prior_percent)) {
    return fail("control.adaptive_prior_percent: must be a finite number > 0");
  }
  if (!(depth_prior_factor > 1.0) || !std::isfinite(depth_prior_factor)) {
    return fail("adaptive depth_prior_factor: must be a finite number > 1");
  }
  if (!(ramp_s >= 0.0) || !std::isfinite(ramp_s)) return fail("control.ramp_s: must be a finite number >= 0");
  return true;
}

AdaptiveTracker::AdaptiveTracker(const Camera& camera, const ReferenceTrajectory* reference,
                                 const AdaptiveOptions& options)
    : model_(camera), reference_(reference), options_(options) {
  theta_ << camera.au, camera.av, camera.u0, camera.v0, 0.0;
  const double f = options.prior_percent / 100.0;
  // The principal point's sigma: a share of its value, at least of the half image (a model u0 near 0 is not
  // known better than that).
  prior_sigma_ << f * std::abs(camera.au), f * std::abs(camera.av),
      f * std::max(std::abs(camera.u0), 0.5 * camera.width_px), f * std::max(std::abs(camera.v0), 0.5 * camera.height_px),
      std::log(options.depth_prior_factor);
  information_ = prior_sigma_.cwiseInverse().cwiseAbs2().asDiagonal();
}

Camera AdaptiveTracker::camera() const { return WithTheta(model_, theta_); }
double AdaptiveTracker::depth_factor() const { return std::exp(theta_[4]); }

void AdaptiveTracker::Motion(const Theta& theta, const ImageVec& s, const PointVec& Z, const Vector6d& step,
                             ImageVec* out) const {
  InteractionMat L;
  StackedInteraction(WithTheta(model_, theta), s, (std::exp(theta[4]) * Z.array()).matrix(), &L);
  out->noalias() = L * step;
}

void AdaptiveTracker::Accumulate(const Vector6d& step) {
  Motion(theta_, s_last_, Z_last_, step, &motion_);
  predicted_ += motion_;
  for (int i = 0; i < 5; ++i) {
    const double h = i < 4 ? 1e-6 * prior_sigma_[i] / (options_.prior_percent / 100.0) : 1e-6;
    Theta tp = theta_, tm = theta_;
    tp[i] += h;
    tm[i] -= h;
    Motion(tp, s_last_, Z_last_, step, &plus_);
    Motion(tm, s_last_, Z_last_, step, &minus_);
    J_.col(i) += (plus_ - minus_) / (2.0 * h);
  }
}

void AdaptiveTracker::Update(const ImageVec& s_measured) {
  const double w = 1.0 / (options_.noise_px * options_.noise_px);
  information_.noalias() += w * J_.transpose() * J_;
  const Theta g = w * J_.transpose() * (s_measured - s_anchor_ - predicted_);
  const Theta delta = information_.ldlt().solve(g);
  if (delta.allFinite()) theta_ = Clamped(theta_ + delta, model_);
  ++updates_;
}

bool AdaptiveTracker::Compute(double t_s, const ImageVec& s_measured, Vector6d* twist) {
  const int dim = static_cast<int>(s_measured.size());
  if (!started_ || predicted_.size() != dim) {
    s_anchor_ = s_measured;
    predicted_.setZero(dim);
    J_.setZero(dim, 5);
    started_ = true;
  } else if (t_s > t_last_) {
    Accumulate((t_s - t_last_) * applied_);
    double largest_px = 0.0;
    for (int j = 0; j < dim / 2; ++j) largest_px = std::max(largest_px, predicted_.segment<2>(2 * j).norm());
    if (largest_px > 0.0 && largest_px >= options_.min_motion_px) {
      Update(s_measured);
      s_anchor_ = s_measured;
      predicted_.setZero(dim);
      J_.setZero(dim, 5);
    }
  }
  ImageVec s_ref, ds_ref;
  PointVec Z_ref;
  reference_->Evaluate(t_s, &s_ref, &ds_ref, &Z_ref);
  if (options_.depth_scale != 1.0 || options_.depth_bias_m != 0.0) {
    Z_ref = (options_.depth_scale * Z_ref.array() + options_.depth_bias_m).matrix();
  }
  InteractionMat L;
  StackedInteraction(camera(), s_ref, (depth_factor() * Z_ref.array()).matrix(), &L);
  ImageVec b = -options_.gain * (s_measured - s_ref);
  if (options_.feed_forward) b += ds_ref;
  const bool ok = PseudoInverseSolve(L, b, twist);
  const double ramp = options_.ramp_s > 0.0 ? std::min(1.0, t_s / options_.ramp_s) : 1.0;
  applied_ = ok ? Vector6d(ramp * *twist) : Vector6d::Zero();
  s_last_ = s_measured;
  Z_last_ = Z_ref;
  t_last_ = t_s;
  return ok;
}

}  // namespace vsplan
