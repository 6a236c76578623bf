#include "core/scaled_scene.h"

#include <Eigen/Dense>

namespace vsplan {
namespace {

using Mat3 = Eigen::Matrix3d;
using Vec3 = Eigen::Vector3d;

Vec3 Normalised(const Camera& cam, double u, double v) {
  const Eigen::Vector2d m = cam.PixelToNormalised(Eigen::Vector2d(u, v));
  return Vec3(m.x(), m.y(), 1.0);
}

void SetMessage(std::string* message, const std::string& m) {
  if (message) *message = m;
}

}  // namespace

EstimateStatus MakeScaledScene(const Camera& cam, const Vec3& n_star, const ImageVec& s_des, const PointVec& ratios,
                               ScaledScene* scene, std::string* message) {
  std::string err;
  if (!cam.IsValid(&err)) {
    SetMessage(message, "camera: " + err);
    return EstimateStatus::kInvalidInput;
  }
  const int n = static_cast<int>(s_des.size() / 2);
  if (s_des.size() % 2 != 0 || ratios.size() != n) {
    SetMessage(message, "desired image and ratios sizes disagree");
    return EstimateStatus::kInvalidInput;
  }
  if (!s_des.allFinite() || !ratios.allFinite() || !n_star.allFinite() || !(n_star.norm() > 0.0)) {
    SetMessage(message, "inputs must be finite (and n* nonzero)");
    return EstimateStatus::kInvalidInput;
  }
  scene->cam = cam;
  scene->n_star = n_star.normalized();
  scene->m_desired.resize(3, n);
  scene->ratios = ratios;
  scene->inv_rho_desired.resize(n);
  for (int j = 0; j < n; ++j) {
    scene->m_desired.col(j) = Normalised(cam, s_des(2 * j), s_des(2 * j + 1));
    // d(M,Pi) = n*^T X* - d*  =>  d(M,Pi)/Z* = n*^T m* - d*/Z*  =>  d*/Z* = n*^T m* - ratio.
    scene->inv_rho_desired(j) = scene->n_star.dot(scene->m_desired.col(j)) - ratios(j);
    if (!(scene->inv_rho_desired(j) > 0.0)) {
      SetMessage(message, "point " + std::to_string(j) + " would be behind the desired camera (d*/Z* <= 0)");
      return EstimateStatus::kBehindCamera;
    }
  }
  return EstimateStatus::kOk;
}

EstimateStatus PredictImage(const ScaledScene& scene, const Mat3& R_k, const Vec3& t_dk, ImageVec* s_k,
                            PointVec* rho_k) {
  const int n = static_cast<int>(scene.m_desired.cols());
  s_k->resize(2 * n);
  if (rho_k) rho_k->resize(n);
  const Mat3 Rt = R_k.transpose();
  EstimateStatus st = EstimateStatus::kOk;
  for (int j = 0; j < n; ++j) {
    const double w = scene.inv_rho_desired(j);  // d* / Z*_j
    // A^{-1} (G_k p* + ratio A R_k^T t_dk) = R_k^T (m* - t_dk (n*^T m* - ratio)) = (Z_k / Z*) m_k  (eq. 22-24)
    const Vec3 q = Rt * (scene.m_desired.col(j) - t_dk * w);
    if (!(q.z() > 1e-12)) st = EstimateStatus::kBehindCamera;
    if (q.z() != 0.0 && q.allFinite()) {
      s_k->segment<2>(2 * j) = scene.cam.NormalisedToPixel(Eigen::Vector2d(q.x() / q.z(), q.y() / q.z()));
      if (rho_k) (*rho_k)(j) = q.z() / w;  // Z_k / d* = (Z_k / Z*) (Z* / d*)
    } else {                               // on the focal plane, or non-finite pose: no image (never NaN)
      s_k->segment<2>(2 * j).setZero();
      if (rho_k) (*rho_k)(j) = 0.0;
      st = EstimateStatus::kBehindCamera;
    }
  }
  return st;
}

}  // namespace vsplan
