// SE(3) helpers: theta-u, the rotation block of M, poses and their composition.
//
// Convention (docs/conventions.md): the pose (R, t) of a frame F_k expressed in a frame F_* maps coordinates
// X_* = R X_k + t. The planner state is Y = [t ; theta*u] with theta-u taken of R. The camera twist
// Tc = (v, w) is expressed in the current camera frame, so dt/dt = R v and dR/dt = R [w]x.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>

#include <Eigen/Core>

#include "core/types.h"

namespace vsplan {

// sin and cos of x inline, within an ulp or so of libm's (test Geometry.FastSinCosMatchesLibm): x reduced by
// the nearest multiple n of pi/2 (pi/2 in two parts, the first with 33 significant bits so that n times it is
// exact), then fdlibm's minimax polynomials on [-pi/4, pi/4] and the quadrant n mod 4. For |x| <= 1e5; a larger
// or non-finite x goes to std::sin and std::cos. The robot's step Jacobian (RobotModel::StepJacobian) uses it:
// five libm sincos calls were a sixth of the potential-field step with an arm.
inline void FastSinCos(double x, double* s_out, double* c_out) {
  if (!(std::abs(x) <= 1e5)) {
    *s_out = std::sin(x);
    *c_out = std::cos(x);
    return;
  }
  constexpr double kInvPio2 = 6.36619772367581382433e-01;
  constexpr double kPio2Hi = 1.57079632673412561417e+00;   // pi/2, first 33 bits
  constexpr double kPio2Lo = 6.07710050650619224932e-11;   // pi/2 - kPio2Hi
  constexpr double kRound = 6755399441055744.0;            // 1.5 * 2^52: adding it rounds to an integer
  const double t = x * kInvPio2 + kRound;
  const double n = t - kRound;
  std::int64_t bits;
  std::memcpy(&bits, &t, sizeof bits);
  const int quadrant = static_cast<int>(bits & 3);
  const double r = (x - n * kPio2Hi) - n * kPio2Lo;  // |r| <= pi/4 (+ rounding)
  const double z = r * r;
  // fdlibm's __kernel_sin and __kernel_cos (tail 0).
  const double sp = 8.33333333332248946124e-03 +
                    z * (-1.98412698298579493134e-04 +
                         z * (2.75573137070700676789e-06 + z * (-2.50507602534068634195e-08 + z * 1.58969099521155010221e-10)));
  const double s = r + (z * r) * (-1.66666666666666324348e-01 + z * sp);
  const double cp = z * (4.16666666666666019037e-02 +
                         z * (-1.38888888888741095749e-03 +
                              z * (2.48015872894767294178e-05 +
                                   z * (-2.75573143513906633035e-07 +
                                        z * (2.08757232129817482790e-09 + z * -1.13596475577881948265e-11)))));
  const double hz = 0.5 * z, w = 1.0 - hz;
  const double c = w + (((1.0 - w) - hz) + z * cp);
  switch (quadrant) {
    case 0:
      *s_out = s;
      *c_out = c;
      break;
    case 1:
      *s_out = c;
      *c_out = -s;
      break;
    case 2:
      *s_out = -s;
      *c_out = -c;
      break;
    default:
      *s_out = -c;
      *c_out = s;
  }
}

Eigen::Matrix3d Skew(const Eigen::Vector3d& w);

// Rodrigues' formula; accurate near theta = 0 (series) and valid up to theta = pi and beyond.
Eigen::Matrix3d ThetaUToRotation(const Eigen::Vector3d& theta_u);
// Inverse of ThetaUToRotation with theta in [0, pi]; robust near 0 and near pi.
Eigen::Vector3d RotationToThetaU(const Eigen::Matrix3d& R);

// Right Jacobian of SO(3): w = Jr(theta_u) * d(theta_u)/dt when dR/dt = R [w]x.
// This is the rotation block of M, the paper's L_w^{-1} with the sign of the [u]x term fixed by our
// convention: Jr = I - ((1 - cos th)/th) [u]x + (1 - sin(th)/th) [u]x^2.
Eigen::Matrix3d RightJacobianSO3(const Eigen::Vector3d& theta_u);
// Closed-form inverse: Jr^{-1} = I + (th/2) [u]x + (1 - (th/2) cot(th/2)) [u]x^2.
Eigen::Matrix3d RightJacobianSO3Inverse(const Eigen::Vector3d& theta_u);

// The rotation, Jr and Jr^{-1} of one theta-u with a single sin/cos evaluation (ThetaUToRotation and
// RightJacobianSO3 each evaluate their own). Bit-identical to ThetaUToRotation and RightJacobianSO3; Jr^{-1}
// takes tan(th/2) as sin(th) / (1 + cos(th)), so it equals RightJacobianSO3Inverse up to rounding.
class ThetaUTrig {
 public:
  explicit ThetaUTrig(const Eigen::Vector3d& theta_u);
  Eigen::Matrix3d Rotation() const;
  Eigen::Matrix3d RightJacobian() const;
  Eigen::Matrix3d RightJacobianInverse() const;

 private:
  Eigen::Vector3d w_;
  double th2_, th_;
  double sin_, cos_;  // of th (unset when th < 1e-4: the series are used)
  bool small_;        // th < 1e-4
};

struct Pose {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();

  static Pose FromThetaU(const Eigen::Vector3d& t, const Eigen::Vector3d& theta_u) {
    return Pose{ThetaUToRotation(theta_u), t};
  }
  // this * other: (aTb * bTc) = aTc.
  Pose operator*(const Pose& o) const { return Pose{R * o.R, R * o.t + t}; }
  Pose Inverse() const { return Pose{R.transpose(), -R.transpose() * t}; }
  Eigen::Vector3d Apply(const Eigen::Vector3d& x) const { return R * x + t; }
  Eigen::Matrix4d Matrix() const;
};

// Planner state Y = [t ; theta-u] <-> pose of the camera in the desired frame.
Vector6d PoseToY(const Pose& p);
Pose YToPose(const Vector6d& Y);

// M of eq. (10)/(20): Tc = M(Y) dY/dt, M = blockdiag(s * R^T, Jr(theta_u)), s = 1 for the known target
// (eq. 10) and s = d* for the scaled state of an unknown target (eq. 20).
Matrix6d MMatrix(const Vector6d& Y, double translation_scale = 1.0);
// Closed-form inverse of MMatrix.
Matrix6d MMatrixInverse(const Vector6d& Y, double translation_scale = 1.0);

// Exact integration of a constant twist (v, w), in the moving frame, over dt_s: returns the pose increment
// T(dt) = exp(dt [twist]) so that the new pose is old * T(dt).
Pose ExpTwist(const Vector6d& twist, double dt_s);

}  // namespace vsplan
