#include "planners/common/image_model.h"

#include <algorithm>
#include <cmath>

namespace vsplan {

bool ImageModel::Init(const PlanningProblem& p, std::string* error) {
  p_ = &p;
  known_ = p.target_known;
  n_ = p.n_points();
  if (known_) {
    scale_ = 1.0;
    start_ = PoseToY(p.desired_T_initial);
    points_desired_.resize(3, n_);
    for (int j = 0; j < n_; ++j) points_desired_.col(j) = p.desired_T_target.Apply(p.points_target.col(j));
    return true;
  }
  scale_ = p.d_hat_m;
  start_ = PoseToY(p.initial_scaled);
  std::string why;
  const EstimateStatus st = MakeScaledScene(p.camera, p.n_star, p.desired_image_px, p.plane_ratios, &scene_, &why);
  if (st != EstimateStatus::kOk) {
    if (error) *error = "unknown target: " + std::string(ToString(st)) + (why.empty() ? "" : ": " + why);
    return false;
  }
  return true;
}

bool ImageModel::Image(const Vector6d& Y, ImageVec* s_px, PointVec* Z_m, double min_depth_m,
                       double clamp_depth_m) const {
  s_px->resize(2 * n_);
  Z_m->resize(n_);
  if (!known_) {
    PointVec rho;
    const bool ok = PredictImage(scene_, ThetaUToRotation(Y.tail<3>()), Y.head<3>(), s_px, &rho) == EstimateStatus::kOk;
    *Z_m = rho * scale_;
    bool deep = true;
    for (int j = 0; j < n_; ++j) deep = deep && (*Z_m)(j) > min_depth_m;
    return ok && deep;
  }
  const Pose P = YToPose(Y);
  const Camera& cam = p_->camera;
  bool ok = true;
  for (int j = 0; j < n_; ++j) {
    // X_k = R^T (X* - t), X* = *T_o X_o.
    const Eigen::Vector3d Xc = P.R.transpose() * (points_desired_.col(j) - P.t);
    const double Zc = clamp_depth_m > 0.0 ? std::max(Xc.z(), clamp_depth_m)
                                         : (std::abs(Xc.z()) > 1e-12 ? Xc.z() : 1e-12);
    s_px->segment<2>(2 * j) = cam.Project(Eigen::Vector3d(Xc.x(), Xc.y(), Zc));
    (*Z_m)(j) = Xc.z();
    ok = ok && Xc.z() > min_depth_m;
  }
  return ok;
}

}  // namespace vsplan
