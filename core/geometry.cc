#include "core/geometry.h"

#include <cmath>

#include <Eigen/Geometry>

namespace vsplan {

Eigen::Matrix3d Skew(const Eigen::Vector3d& w) {
  Eigen::Matrix3d S;
  S << 0.0, -w.z(), w.y(),  //
      w.z(), 0.0, -w.x(),   //
      -w.y(), w.x(), 0.0;
  return S;
}

Eigen::Matrix3d ThetaUToRotation(const Eigen::Vector3d& theta_u) {
  const double th2 = theta_u.squaredNorm();
  const double th = std::sqrt(th2);
  double a, b;  // R = I + a [w]x + b [w]x^2 with w = theta_u
  if (th < 1e-4) {
    a = 1.0 - th2 / 6.0 + th2 * th2 / 120.0;
    b = 0.5 - th2 / 24.0 + th2 * th2 / 720.0;
  } else {
    a = std::sin(th) / th;
    b = (1.0 - std::cos(th)) / th2;
  }
  const Eigen::Matrix3d W = Skew(theta_u);
  return Eigen::Matrix3d::Identity() + a * W + b * W * W;
}

Eigen::Vector3d RotationToThetaU(const Eigen::Matrix3d& R) {
  const double c = std::max(-1.0, std::min(1.0, 0.5 * (R.trace() - 1.0)));
  const Eigen::Vector3d s(R(2, 1) - R(1, 2), R(0, 2) - R(2, 0), R(1, 0) - R(0, 1));  // 2 sin(th) u
  const double sin_th = 0.5 * s.norm();
  const double th = std::atan2(sin_th, c);
  if (th < 1e-6) {
    // theta / sin(theta) -> 1 + theta^2/6
    return 0.5 * (1.0 + th * th / 6.0) * s;
  }
  if (c > -0.9) {
    return (th / (2.0 * std::sin(th))) * s;
  }
  // Near pi: sin(theta) is small and the antisymmetric part carries little information. Use the symmetric
  // part, R + R^T = 2 cos(th) I + 2 (1 - cos(th)) u u^T, take the column of largest diagonal, and fix the
  // sign of u from the antisymmetric part.
  const Eigen::Matrix3d B = (R + R.transpose() - 2.0 * c * Eigen::Matrix3d::Identity()) / (2.0 * (1.0 - c));
  int k = 0;
  B.diagonal().maxCoeff(&k);
  Eigen::Vector3d u = B.col(k) / std::sqrt(std::max(B(k, k), 1e-300));
  u.normalize();
  if (u.dot(s) < 0.0) u = -u;
  return th * u;
}

Eigen::Matrix3d RightJacobianSO3(const Eigen::Vector3d& theta_u) {
  const double th2 = theta_u.squaredNorm();
  const double th = std::sqrt(th2);
  double a, b;  // Jr = I - a [w]x + b [w]x^2 with w = theta_u
  if (th < 1e-4) {
    a = 0.5 - th2 / 24.0;
    b = 1.0 / 6.0 - th2 / 120.0;
  } else {
    a = (1.0 - std::cos(th)) / th2;
    b = (th - std::sin(th)) / (th2 * th);
  }
  const Eigen::Matrix3d W = Skew(theta_u);
  return Eigen::Matrix3d::Identity() - a * W + b * W * W;
}

Eigen::Matrix3d RightJacobianSO3Inverse(const Eigen::Vector3d& theta_u) {
  const double th2 = theta_u.squaredNorm();
  const double th = std::sqrt(th2);
  double b;  // Jr^{-1} = I + 1/2 [w]x + b [w]x^2
  if (th < 1e-4) {
    b = 1.0 / 12.0 + th2 / 720.0;
  } else {
    b = (1.0 - 0.5 * th / std::tan(0.5 * th)) / th2;
  }
  const Eigen::Matrix3d W = Skew(theta_u);
  return Eigen::Matrix3d::Identity() + 0.5 * W + b * W * W;
}

Eigen::Matrix4d Pose::Matrix() const {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.topLeftCorner<3, 3>() = R;
  T.topRightCorner<3, 1>() = t;
  return T;
}

Vector6d PoseToY(const Pose& p) {
  Vector6d Y;
  Y << p.t, RotationToThetaU(p.R);
  return Y;
}

Pose YToPose(const Vector6d& Y) { return Pose::FromThetaU(Y.head<3>(), Y.tail<3>()); }

Matrix6d MMatrix(const Vector6d& Y, double translation_scale) {
  Matrix6d M = Matrix6d::Zero();
  M.topLeftCorner<3, 3>() = translation_scale * ThetaUToRotation(Y.tail<3>()).transpose();
  M.bottomRightCorner<3, 3>() = RightJacobianSO3(Y.tail<3>());
  return M;
}

Matrix6d MMatrixInverse(const Vector6d& Y, double translation_scale) {
  Matrix6d Mi = Matrix6d::Zero();
  Mi.topLeftCorner<3, 3>() = ThetaUToRotation(Y.tail<3>()) / translation_scale;
  Mi.bottomRightCorner<3, 3>() = RightJacobianSO3Inverse(Y.tail<3>());
  return Mi;
}

Pose ExpTwist(const Vector6d& twist, double dt_s) {
  const Eigen::Vector3d v = twist.head<3>() * dt_s;
  const Eigen::Vector3d w = twist.tail<3>() * dt_s;
  // exp([v; w]) = (exp(w), V(w) v), V = Jl(w) = Jr(-w).
  return Pose{ThetaUToRotation(w), RightJacobianSO3(-w) * v};
}

}  // namespace vsplan
