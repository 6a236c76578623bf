// Pinhole camera with the full intrinsic matrix (skew kept) and the image rectangle.
#pragma once

#include <Eigen/Core>

#include <string>

#include "core/geometry.h"
#include "core/types.h"

namespace vsplan {

struct Camera {
  double au = 800.0;   // a_u = f p_u, pixels
  double av = 800.0;   // a_v = f p_v / sin(theta), pixels
  double auv = 0.0;    // skew term a_uv = -f p_u cot(theta), pixels
  double u0 = 320.0;   // principal point, pixels
  double v0 = 240.0;
  int width_px = 640;  // image is [0, width] x [0, height] in pixels
  int height_px = 480;

  Eigen::Matrix3d K() const;
  // Pixel coordinates of a point given in the camera frame (Z > 0 expected; no check here).
  Eigen::Vector2d Project(const Eigen::Vector3d& X_c) const {
    const double x = X_c.x() / X_c.z(), y = X_c.y() / X_c.z();
    return {au * x + auv * y + u0, av * y + v0};
  }
  Eigen::Vector2d NormalisedToPixel(const Eigen::Vector2d& m) const {
    return {au * m.x() + auv * m.y() + u0, av * m.y() + v0};
  }
  Eigen::Vector2d PixelToNormalised(const Eigen::Vector2d& p) const {
    const double y = (p.y() - v0) / av;
    return {(p.x() - u0 - auv * y) / au, y};
  }
  // Signed distance, pixels, from p to the nearest image border (negative outside the image).
  double MarginPx(const Eigen::Vector2d& p) const;
  // The same, minimised over the points of s = [u1 v1 ... un vn] (an ImageVec, or a row of Rows, without a copy).
  double MinMarginPx(const Eigen::Ref<const Eigen::VectorXd>& s) const;
  // This camera with every intrinsic parameter (a_u, a_v, a_uv, u0, v0) scaled by (1 + percent/100):
  // the paper's "error of x% on the intrinsic parameters".
  Camera WithError(double percent) const;
  // The same with one percentage per parameter.
  Camera WithErrors(double au_pc, double av_pc, double auv_pc, double u0_pc, double v0_pc) const;
  bool IsValid(std::string* error) const;
};

// True when the two cameras have the same five intrinsics (the image size aside).
inline bool SameIntrinsics(const Camera& a, const Camera& b) {
  return a.au == b.au && a.av == b.av && a.auv == b.auv && a.u0 == b.u0 && a.v0 == b.v0;
}

// Image s = [u1 v1 ... un vn] of the points X_o (target frame) seen by a camera with X_c = cTo X_o, and
// their depths Z_j in the camera. Returns false when a point is at Z <= min_depth_m (behind the camera).
bool ProjectPoints(const Camera& cam, const Pose& cTo, const Points3& X_o, ImageVec* s, PointVec* Z,
                   double min_depth_m = 1e-6);

}  // namespace vsplan
