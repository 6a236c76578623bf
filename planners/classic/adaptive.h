// The paper's tracking law with the camera's intrinsics and the depth scale estimated on line (issue 26,
// `control.jacobian: adaptive`, docs/simulation.md "Adaptive intrinsics").
//
// Under large calibration errors the feed-forward law Tc = Lhat^+ (-lambda (s - s*(t)) + ds*/dt) loses local
// stability where Lhat^+ L has an eigenvalue of negative real part (L the true interaction matrix), and its
// feed-forward term moves the true camera away from the reference. The Broyden correction (broyden.h) learns a
// free 2n x 6 matrix and so learns the noise too. Here the model keeps its form and only its unknown
// parameters are learned: theta = (a_u, a_v, u_0, v_0, log kappa), the four intrinsics of the estimated camera
// and the factor kappa between the true depths and the planned ones (dhat* / d* for an unknown target), from
// the image motion that the camera's own twists produced (adaptive uncalibrated visual servoing: the camera
// parameters estimated from the image motion, as in Liu, Wang and Chen, IEEE T-RO 2006).
//
// Over a baseline of image motion (at least min_motion_px of predicted motion of some point), the measured
// change ds is predicted by p(theta) = sum_k L(theta; s_k, kappa Z*_k) T Tc_k (s_k the measured images, Z*_k
// the planned depths, Tc_k the twists applied). With J = dp/dtheta (central differences) and the residual
// r = ds - p, theta is updated by the information-form Gauss-Newton step of a recursive least squares
//   Lambda <- Lambda + J^T J / sigma^2,   theta <- theta + Lambda^{-1} J^T r / sigma^2
// (sigma = noise_px), Lambda starting at the prior's information (a 1-sigma of prior_percent % of each
// intrinsic of the model, log(depth_prior_factor) on log kappa). Intrinsics and kappa are constants, so every
// baseline adds information and noise averages out instead of being learned. The law is the paper's with
// Lhat = L(theta; s*(t), kappa Z*(t)). Before the first update it is exactly the feed-forward law.
//
// As for broyden, the update assumes that the commanded twist (times the control.ramp_s factor) is the twist
// the camera had and that every image is current: the scenario reader refuses a latency or a frame period.
#pragma once

#include <Eigen/Core>

#include <string>

#include "core/camera.h"
#include "core/control.h"
#include "core/tracker.h"

namespace vsplan {

struct AdaptiveOptions {
  double gain = 1.0;             // lambda, 1/s
  bool feed_forward = true;      // the Lhat^+ ds*/dt term (control.feed_forward)
  double min_motion_px = 5.0;    // control.adaptive_min_motion_px: predicted motion of a baseline, px (0: a period)
  double noise_px = 1.0;         // control.adaptive_noise_px: 1-sigma of a baseline's residual per coordinate, px
  double prior_percent = 50.0;   // control.adaptive_prior_percent: 1-sigma of the prior on a_u, a_v, u_0, v_0, %
  double depth_prior_factor = 2.0;  // 1-sigma of log kappa is log(depth_prior_factor)
  double ramp_s = 0.0;           // control.ramp_s
  double depth_scale = 1.0;      // depths in Lhat: depth_scale * Z*(t) + depth_bias_m (disturbances)
  double depth_bias_m = 0.0;
  bool IsValid(std::string* error) const;
};

class AdaptiveTracker final : public ReferenceTracker {
 public:
  using Theta = Eigen::Matrix<double, 5, 1>;
  // The reference must outlive the tracker. `camera` is the estimated camera (the prior's mean).
  AdaptiveTracker(const Camera& camera, const ReferenceTrajectory* reference, const AdaptiveOptions& options);

  bool Compute(double t_s, const ImageVec& s_measured, Vector6d* twist) override;

  // The estimate after the last Compute: the camera (a_u, a_v, u_0, v_0 of theta, the model's skew) and kappa.
  Camera camera() const;
  double depth_factor() const;
  long updates() const { return updates_; }

 private:
  // The image motion of `step` from image s with planned depths Z under theta (kappa applied to Z).
  void Motion(const Theta& theta, const ImageVec& s, const PointVec& Z, const Vector6d& step, ImageVec* out) const;
  void Accumulate(const Vector6d& step);   // adds the period since t_last_ to the baseline's p and J
  void Update(const ImageVec& s_measured); // closes the baseline: the recursive least-squares step

  Camera model_;
  const ReferenceTrajectory* reference_;
  AdaptiveOptions options_;
  Theta theta_, prior_sigma_;
  Eigen::Matrix<double, 5, 5> information_;
  bool started_ = false;
  double t_last_ = 0.0;
  Vector6d applied_ = Vector6d::Zero();
  ImageVec s_last_, s_anchor_, predicted_, motion_, plus_, minus_;
  PointVec Z_last_;
  Eigen::Matrix<double, Eigen::Dynamic, 5, 0, 2 * kMaxPoints, 5> J_;  // dp/dtheta of the baseline
  long updates_ = 0;
};

}  // namespace vsplan
