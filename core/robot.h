// Eye-in-hand serial arms with joint limits: forward kinematics to the camera and the camera Jacobian.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/geometry.h"
#include "core/types.h"

namespace vsplan {

enum class JointType { kRevolute, kPrismatic };

// One joint in standard Denavit-Hartenberg form: the transform from link i-1 to link i is
// Rot_z(theta) Trans_z(d) Trans_x(a) Rot_x(alpha), with theta = q + theta_offset (revolute) or
// d = q + d_offset (prismatic).
struct DhJoint {
  JointType type = JointType::kRevolute;
  double a_m = 0.0;
  double alpha_rad = 0.0;
  double d_m = 0.0;          // constant d for a revolute joint, offset added to q for a prismatic one
  double theta_rad = 0.0;    // offset added to q for a revolute joint, constant theta for a prismatic one
  double q_min = 0.0;        // joint limits: rad (revolute) or m (prismatic)
  double q_max = 0.0;
};

using Joints = Vector6d;

// Block structure of an arm's camera-frame Jacobian that lets J^{-1} be two 3 x 3 inverses (core/joint_path.h):
// kPrismaticBase: joints 1-3 prismatic, so their angular rows are exactly zero, J = [[P, X], [0, W]];
// kSphericalWrist: joints 4-6 revolute about axes through one point c (DH a_4 = a_5 = d_5 = 0), so with the
// reference point moved from the camera to c the wrist columns' linear part vanishes, [[A, 0], [B, W]].
enum class JacobianStructure { kGeneral, kPrismaticBase, kSphericalWrist };

// A 6-DOF eye-in-hand arm. The camera frame is reached as base -> (6 DH joints) -> flange -> hand-eye eMc.
class RobotModel {
 public:
  RobotModel() = default;
  RobotModel(std::string name, std::array<DhJoint, 6> joints, Pose flange_T_camera);

  const std::string& name() const { return name_; }
  const std::array<DhJoint, 6>& joints() const { return joints_; }
  const Pose& hand_eye() const { return flange_T_camera_; }
  void set_hand_eye(const Pose& flange_T_camera) { flange_T_camera_ = flange_T_camera; }

  Joints q_min() const;
  Joints q_max() const;

  // Pose of the camera in the robot base frame: X_base = bTc X_c.
  Pose CameraPose(const Joints& q) const;
  // 6 x 6 Jacobian J with Tc = J qdot, the camera twist (v, w) expressed in the camera frame.
  Matrix6d CameraJacobian(const Joints& q) const {
    Matrix6d J;
    CameraJacobian(q, &J);
    return J;
  }
  // The same, written into *J (the planner's step fills its force buffer without a 288-byte copy).
  // wrist_to_camera (if given, for kSphericalWrist): the camera origin minus the wrist centre, in the camera frame.
  void CameraJacobian(const Joints& q, Matrix6d* J_out, Eigen::Vector3d* wrist_to_camera = nullptr) const;
  // The same, and the camera pose in the base (bTc) that its backward recursion ends on, for a caller needing
  // both: one pass instead of CameraPose's forward products. Equal to CameraPose(q) up to rounding (test
  // Robot.JacobianRecursionEndsOnTheCameraPose: 1e-12).
  void CameraPoseAndJacobian(const Joints& q, Pose* base_T_camera, Matrix6d* J_out) const;
  // The same J (and wrist_to_camera) for the potential-field step, equal to CameraJacobian's up to rounding
  // (test Robot.StepJacobianMatchesCameraJacobian: 1e-12) in about half the operations: the camera's offset from
  // each DH origin updated by a_k and d_k alone (a rotation about z_k or x_k leaves it unchanged), no sin/cos of
  // joint 1 (J in the camera frame does not depend on it) nor of a prismatic joint's constant theta, and the other
  // sin/cos by an inline polynomial (FastSinCos, core/geometry.h). Only the potential field's forces use it, so
  // that OMPL, NLopt, the inverse kinematics and the simulation keep CameraJacobian's bits.
  void StepJacobian(const Joints& q, Matrix6d* J_out, Eigen::Vector3d* wrist_to_camera = nullptr) const;
  JacobianStructure jacobian_structure() const { return structure_; }

  // q' = (2 q - q_max - q_min) / (q_max - q_min), in [-1, 1] inside the limits.
  Joints Normalise(const Joints& q) const;
  // d q' / d q (diagonal).
  Vector6d NormaliseScale() const;
  // min over joints of min(q - q_min, q_max - q) / (q_max - q_min): the joint-margin metric.
  double MinJointMargin(const Joints& q) const;
  bool WithinLimits(const Joints& q) const;

  // Damped Newton inverse kinematics: joints whose camera pose is bTc_goal, starting from q_start.
  // Returns false if it does not converge to 1e-10 (m, rad) or leaves the limits.
  bool InverseKinematics(const Pose& bTc_goal, const Joints& q_start, Joints* q_out) const;

  bool IsValid(std::string* error) const;

 private:
  void JacobianRecursion(const Joints& q, Matrix6d* J_out, Eigen::Vector3d* wrist_to_camera, Pose* base_T_camera) const;
  std::string name_;
  std::array<DhJoint, 6> joints_{};
  Pose flange_T_camera_;
  // Computed once from joints_ (the planner evaluates the DH transforms and the normalisation every step):
  // cos and sin of each joint's constant alpha, the limits, NormaliseScale().
  std::array<double, 6> cos_alpha_{{1.0, 1.0, 1.0, 1.0, 1.0, 1.0}};
  std::array<double, 6> sin_alpha_{};
  // alpha of each joint as the Jacobian applies Rot_x(alpha): 0 none (alpha = 0), +1 / -1 a quarter turn
  // (alpha = +-pi/2 to 1e-12 rad, taken as exact), 2 any other angle.
  std::array<int, 6> alpha_kind_{{2, 2, 2, 2, 2, 2}};
  // cos and sin of a prismatic joint's constant theta (unused for a revolute joint).
  std::array<double, 6> cos_theta_{{1.0, 1.0, 1.0, 1.0, 1.0, 1.0}};
  std::array<double, 6> sin_theta_{};
  Joints q_min_ = Joints::Zero(), q_max_ = Joints::Zero();
  JacobianStructure structure_ = JacobianStructure::kGeneral;
  Vector6d normalise_scale_ = (2.0 * Vector6d::Ones()).cwiseQuotient(Joints::Zero());
};

// Shipped models, documented in docs/robots.md: "viper850" (6R anthropomorphic) and "afma6" (gantry:
// 3 prismatic + 3 revolute). Returns false for an unknown name.
bool MakeRobot(const std::string& name, RobotModel* robot);
std::vector<std::string> RobotNames();

}  // namespace vsplan
