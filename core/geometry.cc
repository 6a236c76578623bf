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

namespace {

// I + a [w]x + b [w]x^2 (or I - a [w]x + b [w]x^2 when minus_a), written out: the same values, bit for bit, as
// the Eigen expression Identity() +- a * W + b * W * W with W = Skew(w) (in (b W) W each off-diagonal entry has
// one non-zero term and each diagonal entry two, so the order of Eigen's sums does not matter), without the
// 3 x 3 product.
Eigen::Matrix3d IdentityPlusSkewTerms(const Eigen::Vector3d& w, double a, double b, bool minus_a) {
  const double x = w.x(), y = w.y(), z = w.z();
  const double bx = b * x, by = b * y, bz = b * z;
  const double ax = minus_a ? -(a * x) : a * x, ay = minus_a ? -(a * y) : a * y, az = minus_a ? -(a * z) : a * z;
  Eigen::Matrix3d M;
  M(0, 0) = 1.0 + ((-bz) * z + by * (-y));
  M(1, 1) = 1.0 + (bz * (-z) + (-bx) * x);
  M(2, 2) = 1.0 + ((-by) * y + bx * (-x));
  M(0, 1) = (0.0 - az) + by * x;
  M(1, 0) = (0.0 + az) + (-bx) * (-y);
  M(0, 2) = (0.0 + ay) + (-bz) * (-x);
  M(2, 0) = (0.0 - ay) + bx * z;
  M(1, 2) = (0.0 - ax) + bz * y;
  M(2, 1) = (0.0 + ax) + (-by) * (-z);
  return M;
}

}  // namespace

ThetaUTrig::ThetaUTrig(const Eigen::Vector3d& theta_u)
    : w_(theta_u), th2_(theta_u.squaredNorm()), th_(std::sqrt(th2_)), sin_(0.0), cos_(1.0), small_(th_ < 1e-4) {
  if (!small_) {
    sin_ = std::sin(th_);
    cos_ = std::cos(th_);
  }
}

Eigen::Matrix3d ThetaUTrig::Rotation() const {
  double a, b;  // R = I + a [w]x + b [w]x^2 with w = theta_u
  if (small_) {
    a = 1.0 - th2_ / 6.0 + th2_ * th2_ / 120.0;
    b = 0.5 - th2_ / 24.0 + th2_ * th2_ / 720.0;
  } else {
    a = sin_ / th_;
    b = (1.0 - cos_) / th2_;
  }
  return IdentityPlusSkewTerms(w_, a, b, false);
}

Eigen::Matrix3d ThetaUTrig::RightJacobian() const {
  double a, b;  // Jr = I - a [w]x + b [w]x^2 with w = theta_u
  if (small_) {
    a = 0.5 - th2_ / 24.0;
    b = 1.0 / 6.0 - th2_ / 120.0;
  } else {
    a = (1.0 - cos_) / th2_;
    b = (th_ - sin_) / (th2_ * th_);
  }
  return IdentityPlusSkewTerms(w_, a, b, true);
}

// tan(th/2) = sin(th) / (1 + cos(th)) from the sin and cos already evaluated (no tan).
Eigen::Matrix3d ThetaUTrig::RightJacobianInverse() const {
  double b;  // Jr^{-1} = I + 1/2 [w]x + b [w]x^2
  if (small_) {
    b = 1.0 / 12.0 + th2_ / 720.0;
  } else {
    b = (1.0 - 0.5 * th_ * (1.0 + cos_) / sin_) / th2_;
  }
  return IdentityPlusSkewTerms(w_, 0.5, b, false);
}

Eigen::Matrix3d ThetaUToRotation(const Eigen::Vector3d& theta_u) { return ThetaUTrig(theta_u).Rotation(); }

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

Eigen::Matrix3d RightJacobianSO3(const Eigen::Vector3d& theta_u) { return ThetaUTrig(theta_u).RightJacobian(); }

Eigen::Matrix3d RightJacobianSO3Inverse(const Eigen::Vector3d& theta_u) {
  const double th2 = theta_u.squaredNorm();
  const double th = std::sqrt(th2);
  double b;  // Jr^{-1} = I + 1/2 [w]x + b [w]x^2
  if (th < 1e-4) {
    b = 1.0 / 12.0 + th2 / 720.0;
  } else {
    b = (1.0 - 0.5 * th / std::tan(0.5 * th)) / th2;
  }
  return IdentityPlusSkewTerms(theta_u, 0.5, b, false);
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

// One sin/cos evaluation for both blocks.
Matrix6d MMatrix(const Vector6d& Y, double translation_scale) {
  const ThetaUTrig trig(Y.tail<3>());
  Matrix6d M = Matrix6d::Zero();
  M.topLeftCorner<3, 3>() = translation_scale * trig.Rotation().transpose();
  M.bottomRightCorner<3, 3>() = trig.RightJacobian();
  return M;
}

Matrix6d MMatrixInverse(const Vector6d& Y, double translation_scale) {
  const ThetaUTrig trig(Y.tail<3>());
  Matrix6d Mi = Matrix6d::Zero();
  Mi.topLeftCorner<3, 3>() = trig.Rotation() / translation_scale;
  Mi.bottomRightCorner<3, 3>() = trig.RightJacobianInverse();
  return Mi;
}

Pose ExpTwist(const Vector6d& twist, double dt_s) {
  const Eigen::Vector3d v = twist.head<3>() * dt_s;
  const Eigen::Vector3d w = twist.tail<3>() * dt_s;
  // exp([v; w]) = (exp(w), V(w) v), V = Jl(w) = Jr(-w).
  return Pose{ThetaUToRotation(w), RightJacobianSO3(-w) * v};
}

}  // namespace vsplan
