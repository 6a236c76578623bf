// Pose of a known target from >= 4 model points and their image (section III of the paper).
//
// Linear/closed-form start by OpenCV (full intrinsic matrix with the skew a_uv, no distortion): both solutions
// of SOLVEPNP_IPPE for a coplanar target, SOLVEPNP_SQPNP otherwise (plus SOLVEPNP_EPNP for n < 6; SQPnP or EPnP
// as fallbacks when no candidate has every point in front); the start is the candidate of smallest reprojection
// error with every point in front. Then Ceres (Levenberg-Marquardt,
// AutoDiff, angle-axis + translation) on the reprojection error of the pinhole model (9), from that start and
// from the other candidates in front (the twofold planar ambiguity); the smallest refined error is kept.
// Convention (docs/conventions.md): cTo maps X_c = R X_o + t.
#pragma once

#include <string>

#include "core/camera.h"
#include "core/geometry.h"
#include "core/types.h"
#include "core/estimate_status.h"

namespace vsplan {

struct PoseOptions {
  bool refine = true;        // run the Ceres refinement after the linear step
  double huber_px = 0.0;     // > 0: Huber loss of that scale (px) on each point's reprojection error
  int max_iterations = 200;  // Ceres (Levenberg-Marquardt) iterations
  // Degeneracy thresholds (relative to the point spread): singular-value ratios of the centred points.
  double collinear_tol = 1e-8;  // second / first below this: collinear
  double coplanar_tol = 1e-8;   // third / first below this: coplanar target, IPPE
};

struct PoseEstimate {
  EstimateStatus status = EstimateStatus::kInvalidInput;
  std::string message;          // empty on kOk
  Pose cTo;                     // X_c = R X_o + t (identity on failure; the best pose on kNotConverged)
  bool planar = false;          // the target was found coplanar (IPPE tried)
  double rms_px_linear = 0.0;   // sqrt(mean_j ||p_j - proj_j||^2), px, after the OpenCV step
  double rms_px_refined = 0.0;  // the same after the refinement (= linear when refine is false)
  int iterations = 0;           // Ceres iterations (summed over the refined candidates)
};

// Linear (OpenCV) estimate then, when opt.refine, Ceres refinement. X_o: 3 x n model points (F_o, m);
// s_px = [u1 v1 ... un vn]. Checks: n >= 4, finite input, model not collinear, image not collinear, >= 4
// distinct model points, every point in front of the camera (Z > 0) in the estimate. Returns status == kOk.
bool EstimatePose(const Camera& cam, const Points3& X_o, const ImageVec& s_px, const PoseOptions& opt,
                  PoseEstimate* out);

// The Ceres refinement alone, from cTo_init (same checks, rms_px_linear is that of cTo_init).
bool RefinePose(const Camera& cam, const Points3& X_o, const ImageVec& s_px, const PoseOptions& opt,
                const Pose& cTo_init, PoseEstimate* out);

// sqrt(mean_j ||s_j - proj(cTo X_j)||^2), px (no depth check).
double ReprojectionRmsPx(const Camera& cam, const Points3& X_o, const ImageVec& s_px, const Pose& cTo);

}  // namespace vsplan
