// The joint path of eq. (10), shared by every planner family: q_{k+1} - q_k = J^{-1}(q_k) M(Y_k) (Y_{k+1} - Y_k),
// with the arm's singularity measured by Hadamard's ratio |det J| / prod_i ||J_i|| (1 for orthogonal columns,
// 0 at a singularity). A path through a singularity is not one an arm can follow.
#pragma once

#include <Eigen/Core>

#include "core/geometry.h"
#include "core/robot.h"
#include "core/types.h"

namespace vsplan {

// LU with partial pivoting of a 6 x 6 robot Jacobian (Eigen::PartialPivLU's pivoting, unrolled for the fixed
// size, the same operations in the same order: bit-identical), factored once and used for the singularity
// test, J^{-1} b and J^{-T} b.
class JacobianLu {
 public:
  JacobianLu() = default;  // the identity
  explicit JacobianLu(const Matrix6d& J) { Factor(J); }
  // Factors J in place (the planner's step keeps one factor in its force buffer: no 330-byte copy).
  void Factor(const Matrix6d& J);
  // The same for J = robot.CameraJacobian(q, &J, &wrist_to_camera) of an arm with a block structure (core/robot.h):
  // J^{-1} from two 3 x 3 inverses (adjugate over determinant) instead of the 6 x 6 LU, for the same
  // Ratio(), WellConditioned(), Solve() and SolveTransposed() within rounding (tests/potential_field_test.cc,
  // JacobianLu.*). wrist_to_camera is read for kSphericalWrist only; kGeneral is Factor(J).
  void Factor(const Matrix6d& J, JacobianStructure structure, const Eigen::Vector3d& wrist_to_camera);
  // Hadamard's ratio |det J| / prod_i ||J_i|| (0 when a column is zero or the ratio is not finite).
  double Ratio() const;
  // Ratio() >= min_ratio, tested on squares (no square roots): false also for a non-finite J.
  bool WellConditioned(double min_ratio) const;
  Vector6d Solve(const Vector6d& b) const;            // J^{-1} b
  Vector6d SolveTransposed(const Vector6d& b) const;  // J^{-T} b

 private:
  Vector6d SolveBlocks(const Vector6d& b) const;
  Vector6d SolveTransposedBlocks(const Vector6d& b) const;
  double lu_[6][6] = {{1, 0, 0, 0, 0, 0}, {0, 1, 0, 0, 0, 0}, {0, 0, 1, 0, 0, 0},
                      {0, 0, 0, 1, 0, 0}, {0, 0, 0, 0, 1, 0}, {0, 0, 0, 0, 0, 1}};
  int perm_[5] = {0, 1, 2, 3, 4};  // step K swapped rows K and perm_[K]
  double det_ = 1.0;
  double col_norms2_ = 1.0;  // prod_i ||J_i||^2
  // The block form, with T = [[I, [r]x], [0, I]] (r = wrist_to_camera; T = I for kPrismaticBase) and
  // T J = [[A, X], [B, W]] where X = 0 (kSphericalWrist) or B = 0 (kPrismaticBase), kept in lu_: A^{-1} in
  // rows 0-2, columns 0-2, W^{-1} in rows 3-5, columns 3-5, the off-diagonal block (B or X) in rows 3-5,
  // columns 0-2, r in rows 0-2 of column 3 (no larger object to build for the LU's users).
  JacobianStructure structure_ = JacobianStructure::kGeneral;
};

// M(Y) dY of eq. (10)/(20) applied as its two 3 x 3 blocks, s R^T dY_t and Jr(theta-u) dY_w, from the pose's
// trigonometry (no 6 x 6 matrix).
Vector6d ApplyM(const ThetaUTrig& trig, const Eigen::Matrix3d& R, const Vector6d& dY, double translation_scale);
inline Vector6d ApplyM(const Vector6d& Y, const Vector6d& dY, double translation_scale = 1.0) {
  const ThetaUTrig trig(Y.tail<3>());
  return ApplyM(trig, trig.Rotation(), dY, translation_scale);
}

// One step of the joint path (10) from q with the Jacobian J = CameraJacobian(q): *dq = J^{-1} M(Y) dY.
// False (and *dq unchanged) when J is near-singular (ratio below min_ratio) or the step is not finite; *ratio
// (if given) receives Hadamard's ratio.
bool JointPathStep(const Matrix6d& J, const Vector6d& Y, const Vector6d& dY, double min_ratio,
                   double translation_scale, Joints* dq, double* ratio = nullptr);
// The same with J already factored.
bool JointPathStep(const JacobianLu& lu, const Vector6d& Y, const Vector6d& dY, double min_ratio,
                   double translation_scale, Joints* dq, double* ratio = nullptr);

}  // namespace vsplan
