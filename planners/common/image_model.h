// The image a planner predicts at a pose Y of its search space, for a known or an unknown target.
// Known target: Y = [t ; theta-u] of the camera in F*, the image is the projection of the model points.
// Unknown target (section IV): Y = [t / d* ; theta-u] (eq. 20), the image by (22)-(24) from the desired image,
// the plane normal and the ratios, and the depths Z = rho dhat* (eq. 21). Shared by the OMPL and NLopt planners.
#pragma once

#include <string>

#include "core/planner.h"
#include "core/scaled_scene.h"

namespace vsplan {

class ImageModel {
 public:
  // False with *error when the problem does not define an image model (unknown target without a scene).
  bool Init(const PlanningProblem& problem, std::string* error);
  // Image (px, estimated camera) and depths (m) at Y; false if a point is behind the camera (Z <= min_depth_m
  // for a known target, rho <= 0 for an unknown one); s_px and Z_m are filled (finite) either way.
  // No heap allocation (bounded Eigen types). clamp_depth_m > 0 (known target only): a point nearer than this
  // is projected as if at that depth, which keeps the image continuous for an optimiser.
  bool Image(const Vector6d& Y, ImageVec* s_px, PointVec* Z_m, double min_depth_m = 1e-6,
             double clamp_depth_m = 0.0) const;
  // Start of the path: PoseToY(desired_T_initial) (known) or PoseToY(initial_scaled) (unknown).
  Vector6d StartY() const { return start_; }
  // The translation scale of M(Y) (eq. 20): 1 (known target) or dhat* (unknown).
  double TranslationScale() const { return scale_; }
  bool known() const { return known_; }
  int n_points() const { return n_; }

 private:
  const PlanningProblem* p_ = nullptr;
  bool known_ = true;
  int n_ = 0;
  double scale_ = 1.0;
  Vector6d start_ = Vector6d::Zero();
  Points3 points_desired_;  // known target: the model points in F*
  ScaledScene scene_;       // unknown target
};

}  // namespace vsplan
