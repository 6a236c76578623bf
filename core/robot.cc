#include "core/robot.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <utility>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <Eigen/LU>

namespace vsplan {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTwoPi = 2.0 * kPi;

// Inverse kinematics settings (docs/robots.md).
constexpr int kIkMaxIterations = 200;
constexpr double kIkTolerance = 1e-10;  // on |translation error| (m) and |rotation error| (rad)
constexpr double kIkMaxStepRad = 0.5;   // largest joint change per step (rad, or m for a prismatic joint)
constexpr double kIkLambdaInit = 1e-4;  // initial Levenberg-Marquardt damping lambda
constexpr double kIkLambdaMin = 1e-14;
constexpr double kIkLambdaMax = 1e8;

// Standard Denavit-Hartenberg link transform
//   A_i = Rot_z(theta) Trans_z(d) Trans_x(a) Rot_x(alpha)
//       = [ c_th  -s_th c_al   s_th s_al   a c_th ]
//         [ s_th   c_th c_al  -c_th s_al   a s_th ]
//         [  0       s_al        c_al        d    ]
// with theta = q + theta_offset (revolute) or d = q + d_offset (prismatic).
// ca, sa: cos and sin of j.alpha_rad.
Pose DhTransform(const DhJoint& j, double q, double ca, double sa) {
  const bool revolute = j.type == JointType::kRevolute;
  const double theta = revolute ? q + j.theta_rad : j.theta_rad;
  const double d = revolute ? j.d_m : q + j.d_m;
  const double ct = std::cos(theta), st = std::sin(theta);
  Pose A;
  A.R << ct, -st * ca, st * sa,  //
      st, ct * ca, -ct * sa,     //
      0.0, sa, ca;
  A.t << j.a_m * ct, j.a_m * st, d;
  return A;
}

bool AllFinite(const DhJoint& j) {
  return std::isfinite(j.a_m) && std::isfinite(j.alpha_rad) && std::isfinite(j.d_m) && std::isfinite(j.theta_rad) &&
         std::isfinite(j.q_min) && std::isfinite(j.q_max);
}

// Pose error of `current` w.r.t. `goal` as the twist xi, in the current camera frame, with
// current * exp(xi) = goal: w = theta-u(R^T R_goal), v = V(w)^{-1} R^T (t_goal - t), where
// V(w) = Jl(w) = Jr(-w) is the translation block of exp on SE(3) (see ExpTwist in core/geometry.cc).
Vector6d PoseError(const Pose& current, const Pose& goal) {
  const Eigen::Vector3d w = RotationToThetaU(current.R.transpose() * goal.R);
  const Eigen::Vector3d p = current.R.transpose() * (goal.t - current.t);
  Vector6d xi;
  xi << RightJacobianSO3Inverse(-w) * p, w;
  return xi;
}

bool Converged(const Vector6d& e) { return e.head<3>().norm() <= kIkTolerance && e.tail<3>().norm() <= kIkTolerance; }

std::string Num(double x) {
  std::ostringstream os;
  os.precision(10);
  os << x;
  return os.str();
}

}  // namespace

RobotModel::RobotModel(std::string name, std::array<DhJoint, 6> joints, Pose flange_T_camera)
    : name_(std::move(name)), joints_(joints), flange_T_camera_(flange_T_camera) {
  for (size_t i = 0; i < 6; ++i) {
    cos_alpha_[i] = std::cos(joints_[i].alpha_rad);
    sin_alpha_[i] = std::sin(joints_[i].alpha_rad);
    const double al = joints_[i].alpha_rad;
    alpha_kind_[i] = al == 0.0 ? 0 : std::abs(al - kPi / 2.0) < 1e-12 ? 1 : std::abs(al + kPi / 2.0) < 1e-12 ? -1 : 2;
    cos_theta_[i] = std::cos(joints_[i].theta_rad);
    sin_theta_[i] = std::sin(joints_[i].theta_rad);
    q_min_(int(i)) = joints_[i].q_min;
    q_max_(int(i)) = joints_[i].q_max;
  }
  normalise_scale_ = (2.0 * Vector6d::Ones()).cwiseQuotient(q_max_ - q_min_);
  auto prismatic = [this](int i) { return joints_[static_cast<size_t>(i)].type == JointType::kPrismatic; };
  if (prismatic(0) && prismatic(1) && prismatic(2)) {
    structure_ = JacobianStructure::kPrismaticBase;
  } else if (!prismatic(3) && !prismatic(4) && !prismatic(5) && joints_[3].a_m == 0.0 && joints_[4].a_m == 0.0 &&
             joints_[4].d_m == 0.0) {
    // Axis 4 passes through o_4 = o_3 + d_4 z_3 (a_4 = 0), axes 5 and 6 through o_4 = o_5 (a_5 = d_5 = 0).
    structure_ = JacobianStructure::kSphericalWrist;
  }
}

Joints RobotModel::q_min() const { return q_min_; }

Joints RobotModel::q_max() const { return q_max_; }

// bTc(q) = A_1(q_1) ... A_6(q_6) eMc.
Pose RobotModel::CameraPose(const Joints& q) const {
  Pose T;
  for (size_t i = 0; i < 6; ++i) T = T * DhTransform(joints_[i], q(int(i)), cos_alpha_[i], sin_alpha_[i]);
  return T * flange_T_camera_;
}

// Geometric Jacobian (e.g. Siciliano et al., Robotics, sec. 3.1.3): for joint i, with z_{i-1} and o_{i-1} the
// axis and origin of DH frame i-1 and p the camera origin,
//   revolute:  J_v = z_{i-1} x (p - o_{i-1}),  J_w = z_{i-1}
//   prismatic: J_v = z_{i-1},                  J_w = 0,
// which gives (dt/dt, w) in the frame the vectors are expressed in. The camera-frame twist (v = R^T dt/dt,
// dR/dt = R [w]x) needs them in the camera frame, built directly: with (R_k, t_k) the camera pose in DH frame
// k, (R_5, t_5) = A_6 eMc, (R_{k-1}, t_{k-1}) = A_k (R_k, t_k), the axis z_{k-1} in the camera frame is
// R_{k-1}^T e_z (row 2 of R_{k-1}) and p - o_{k-1} is R_{k-1}^T t_{k-1}. One sin/cos per joint, and A_k applied
// as Rot_x(alpha), Trans(a, 0, d), Rot_z(theta) (no 4 x 4 or 3 x 3 product; a quarter-turn alpha, the usual DH
// twist, as a swap of two rows: exact, where cos(pi/2) = 6e-17 in doubles).
void RobotModel::CameraJacobian(const Joints& q, Matrix6d* J_out, Eigen::Vector3d* wrist_to_camera) const {
  JacobianRecursion(q, J_out, wrist_to_camera, nullptr);
}

void RobotModel::CameraPoseAndJacobian(const Joints& q, Pose* base_T_camera, Matrix6d* J_out) const {
  JacobianRecursion(q, J_out, nullptr, base_T_camera);
}

void RobotModel::JacobianRecursion(const Joints& q, Matrix6d* J_out, Eigen::Vector3d* wrist_to_camera,
                                   Pose* base_T_camera) const {
  // (R, t) in scalars, so that they stay in registers across joints (as Eigen objects they went through the
  // stack, with partial stores followed by wide loads that stalled); the arithmetic is the same, operation for
  // operation, as the Eigen form it replaced (R^T t summed as (r0 t0 + r1 t1) + r2 t2), so J is bit-identical.
  const Eigen::Matrix3d& R0 = flange_T_camera_.R;  // camera pose in DH frame k, from k = 6 down to 0
  double r00 = R0(0, 0), r01 = R0(0, 1), r02 = R0(0, 2);
  double r10 = R0(1, 0), r11 = R0(1, 1), r12 = R0(1, 2);
  double r20 = R0(2, 0), r21 = R0(2, 1), r22 = R0(2, 2);
  double tx = flange_T_camera_.t.x(), ty = flange_T_camera_.t.y(), tz = flange_T_camera_.t.z();
  // Every joint's sin and cos first: six independent libm calls, not one per link of the serial recursion.
  double ct[6], st[6];
  for (int k = 0; k < 6; ++k) {
    const DhJoint& j = joints_[static_cast<size_t>(k)];
    const double theta = j.type == JointType::kRevolute ? q(k) + j.theta_rad : j.theta_rad;
    ct[k] = std::cos(theta);
    st[k] = std::sin(theta);
  }
  Matrix6d& J = *J_out;
  for (int k = 5; k >= 0; --k) {
    const DhJoint& j = joints_[static_cast<size_t>(k)];
    const bool revolute = j.type == JointType::kRevolute;
    const double d = revolute ? j.d_m : q(k) + j.d_m;
    const double ca = cos_alpha_[static_cast<size_t>(k)], sa = sin_alpha_[static_cast<size_t>(k)];
    const double c = ct[k], s = st[k];
    // Rot_x(alpha): rows 1 and 2 (a swap with a sign for the usual quarter turns, nothing for alpha = 0).
    double t1, t2;
    switch (alpha_kind_[static_cast<size_t>(k)]) {
      case 0:
        t1 = ty;
        t2 = tz;
        break;
      case 1: {  // (y, z) -> (-z, y)
        const double a0 = r10, a1 = r11, a2 = r12;
        r10 = -r20;
        r11 = -r21;
        r12 = -r22;
        r20 = a0;
        r21 = a1;
        r22 = a2;
        t1 = -tz;
        t2 = ty;
        break;
      }
      case -1: {  // (y, z) -> (z, -y)
        const double a0 = r10, a1 = r11, a2 = r12;
        r10 = r20;
        r11 = r21;
        r12 = r22;
        r20 = -a0;
        r21 = -a1;
        r22 = -a2;
        t1 = tz;
        t2 = -ty;
        break;
      }
      default: {
        const double a0 = r10, a1 = r11, a2 = r12;
        r10 = ca * a0 - sa * r20;
        r11 = ca * a1 - sa * r21;
        r12 = ca * a2 - sa * r22;
        r20 = sa * a0 + ca * r20;
        r21 = sa * a1 + ca * r21;
        r22 = sa * a2 + ca * r22;
        t1 = ca * ty - sa * tz;
        t2 = sa * ty + ca * tz;
      }
    }
    // Trans_z(d) Trans_x(a), then Rot_z(theta): rows 0 and 1.
    const double t0 = tx + j.a_m;
    t2 += d;
    {
      const double b0 = r00, b1 = r01, b2 = r02;
      r00 = c * b0 - s * r10;
      r01 = c * b1 - s * r11;
      r02 = c * b2 - s * r12;
      r10 = s * b0 + c * r10;
      r11 = s * b1 + c * r11;
      r12 = s * b2 + c * r12;
    }
    tx = c * t0 - s * t1;
    ty = s * t0 + c * t1;
    tz = t2;
    // Column k: joint k turns about (or slides along) z of DH frame k, in which (R, t) is now the camera pose:
    // z = row 2 of R, and for a revolute joint v = z x (R^T t).
    if (revolute) {
      const double p0 = (r00 * tx + r10 * ty) + r20 * tz;
      const double p1 = (r01 * tx + r11 * ty) + r21 * tz;
      const double p2 = (r02 * tx + r12 * ty) + r22 * tz;
      if (k == 4 && wrist_to_camera != nullptr) *wrist_to_camera = Eigen::Vector3d(p0, p1, p2);  // camera - o_4
      J(0, k) = r21 * p2 - r22 * p1;
      J(1, k) = r22 * p0 - r20 * p2;
      J(2, k) = r20 * p1 - r21 * p0;
      J(3, k) = r20;
      J(4, k) = r21;
      J(5, k) = r22;
    } else {
      J(0, k) = r20;
      J(1, k) = r21;
      J(2, k) = r22;
      J(3, k) = 0.0;
      J(4, k) = 0.0;
      J(5, k) = 0.0;
    }
  }
  if (base_T_camera != nullptr) {  // after joint 1, (R, t) is the camera pose in the base frame
    base_T_camera->R << r00, r01, r02, r10, r11, r12, r20, r21, r22;
    base_T_camera->t = Eigen::Vector3d(tx, ty, tz);
  }
}

// StepJacobian: with p = R^T t the camera origin minus the DH origin o_k in the camera frame, A_k's Rot_x(alpha) and
// Rot_z(theta), applied to both R and t, leave p unchanged; only Trans(a, 0, d) moves it, by a (row 0 of R) +
// d (row 2 of R, after Rot_x). Column k needs row 2 and p after Rot_x and the translation: not theta_k, which
// only the columns below k see.
namespace {

struct StepChain {
  double r0[3], r1[3], r2[3];  // rows of R, the camera orientation in the current DH frame
  double p[3];                 // camera origin minus the frame's origin, in the camera frame
};

template <int K>
inline void StepJoint(const std::array<DhJoint, 6>& joints, const std::array<int, 6>& alpha_kind,
                      const std::array<double, 6>& cos_alpha, const std::array<double, 6>& sin_alpha,
                      const double (&ct)[6], const double (&st)[6], const Joints& q, StepChain* ch, Matrix6d* J,
                      Eigen::Vector3d* wrist_to_camera) {
  const DhJoint& j = joints[K];
  double* r1 = ch->r1;
  double* r2 = ch->r2;
  switch (alpha_kind[K]) {
    case 0:
      break;
    case 1:  // (y, z) -> (-z, y)
      for (int i = 0; i < 3; ++i) {
        const double a = r1[i];
        r1[i] = -r2[i];
        r2[i] = a;
      }
      break;
    case -1:  // (y, z) -> (z, -y)
      for (int i = 0; i < 3; ++i) {
        const double a = r1[i];
        r1[i] = r2[i];
        r2[i] = -a;
      }
      break;
    default: {
      const double ca = cos_alpha[K], sa = sin_alpha[K];
      for (int i = 0; i < 3; ++i) {
        const double a = r1[i];
        r1[i] = ca * a - sa * r2[i];
        r2[i] = sa * a + ca * r2[i];
      }
    }
  }
  const bool revolute = j.type == JointType::kRevolute;
  const double a = j.a_m, d = revolute ? j.d_m : q(K) + j.d_m;
  double* p = ch->p;
  for (int i = 0; i < 3; ++i) p[i] += a * ch->r0[i] + d * r2[i];
  if (K == 4 && wrist_to_camera != nullptr) *wrist_to_camera = Eigen::Vector3d(p[0], p[1], p[2]);  // camera - o_4
  Matrix6d& Jr = *J;
  if (revolute) {
    Jr(0, K) = r2[1] * p[2] - r2[2] * p[1];
    Jr(1, K) = r2[2] * p[0] - r2[0] * p[2];
    Jr(2, K) = r2[0] * p[1] - r2[1] * p[0];
    Jr(3, K) = r2[0];
    Jr(4, K) = r2[1];
    Jr(5, K) = r2[2];
  } else {
    Jr(0, K) = r2[0];
    Jr(1, K) = r2[1];
    Jr(2, K) = r2[2];
    Jr(3, K) = 0.0;
    Jr(4, K) = 0.0;
    Jr(5, K) = 0.0;
  }
  if constexpr (K > 0) {
    const double c = ct[K], s = st[K];  // Rot_z(theta_K): rows 0 and 1
    for (int i = 0; i < 3; ++i) {
      const double b = ch->r0[i];
      ch->r0[i] = c * b - s * r1[i];
      r1[i] = s * b + c * r1[i];
    }
    StepJoint<K - 1>(joints, alpha_kind, cos_alpha, sin_alpha, ct, st, q, ch, J, wrist_to_camera);
  }
}

}  // namespace

void RobotModel::StepJacobian(const Joints& q, Matrix6d* J_out, Eigen::Vector3d* wrist_to_camera) const {
  double ct[6] = {1.0, 1.0, 1.0, 1.0, 1.0, 1.0}, st[6] = {};  // theta_0 is not needed
  for (int k = 1; k < 6; ++k) {
    const DhJoint& j = joints_[static_cast<size_t>(k)];
    if (j.type == JointType::kRevolute) {
      FastSinCos(q(k) + j.theta_rad, &st[k], &ct[k]);
    } else {
      ct[k] = cos_theta_[static_cast<size_t>(k)];
      st[k] = sin_theta_[static_cast<size_t>(k)];
    }
  }
  const Eigen::Matrix3d& R = flange_T_camera_.R;
  const Eigen::Vector3d& t = flange_T_camera_.t;
  StepChain ch;
  for (int i = 0; i < 3; ++i) {
    ch.r0[i] = R(0, i);
    ch.r1[i] = R(1, i);
    ch.r2[i] = R(2, i);
    ch.p[i] = (R(0, i) * t(0) + R(1, i) * t(1)) + R(2, i) * t(2);
  }
  StepJoint<5>(joints_, alpha_kind_, cos_alpha_, sin_alpha_, ct, st, q, &ch, J_out, wrist_to_camera);
}

Joints RobotModel::Normalise(const Joints& q) const {
  const Joints& lo = q_min_;
  const Joints& hi = q_max_;
  return (2.0 * q - hi - lo).cwiseQuotient(hi - lo);
}

Vector6d RobotModel::NormaliseScale() const { return normalise_scale_; }

double RobotModel::MinJointMargin(const Joints& q) const {
  double m = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 6; ++i) {
    const DhJoint& j = joints_[static_cast<size_t>(i)];
    const double margin = std::min(q(i) - j.q_min, j.q_max - q(i)) / (j.q_max - j.q_min);
    m = std::min(m, margin);
  }
  return m;
}

bool RobotModel::WithinLimits(const Joints& q) const {
  for (int i = 0; i < 6; ++i) {
    const DhJoint& j = joints_[static_cast<size_t>(i)];
    if (!(q(i) >= j.q_min && q(i) <= j.q_max)) return false;  // also rejects NaN
  }
  return true;
}

// Levenberg-Marquardt (damped least squares) on the camera-frame pose error xi of PoseError:
//   dq = J^T (J J^T + lambda I)^{-1} xi,
// J = CameraJacobian(q) (to first order xi(q + dq) = xi(q) - J dq). A step is kept only if it lowers |xi|^2;
// lambda is divided by 10 after a kept step and multiplied by 10 after a rejected one.
bool RobotModel::InverseKinematics(const Pose& bTc_goal, const Joints& q_start, Joints* q_out) const {
  if (q_out == nullptr || !q_start.allFinite() || !bTc_goal.R.allFinite() || !bTc_goal.t.allFinite()) return false;
  Joints q = q_start;
  Vector6d e = PoseError(CameraPose(q), bTc_goal);
  double cost = e.squaredNorm();
  double lambda = kIkLambdaInit;
  bool converged = Converged(e);
  for (int it = 0; it < kIkMaxIterations && !converged; ++it) {
    const Matrix6d J = CameraJacobian(q);
    const Matrix6d A = J * J.transpose() + lambda * Matrix6d::Identity();
    Joints dq = J.transpose() * A.ldlt().solve(e);
    const double step = dq.cwiseAbs().maxCoeff();
    if (!std::isfinite(step)) return false;
    if (step > kIkMaxStepRad) dq *= kIkMaxStepRad / step;
    const Joints q_new = q + dq;
    const Vector6d e_new = PoseError(CameraPose(q_new), bTc_goal);
    const double cost_new = e_new.squaredNorm();
    if (cost_new < cost) {
      q = q_new;
      e = e_new;
      cost = cost_new;
      lambda = std::max(lambda * 0.1, kIkLambdaMin);
      converged = Converged(e);
    } else {
      lambda *= 10.0;
      if (lambda > kIkLambdaMax) break;
    }
  }
  if (!converged) return false;
  // A revolute joint may have converged one turn away from its range: the same pose is reached at q +- 2 pi k.
  for (int i = 0; i < 6; ++i) {
    const DhJoint& j = joints_[static_cast<size_t>(i)];
    if (j.type != JointType::kRevolute || (q(i) >= j.q_min && q(i) <= j.q_max)) continue;
    bool found = false;
    double best = q(i);
    for (int k = -3; k <= 3; ++k) {  // the in-range equivalent nearest to the start
      const double c = q(i) + kTwoPi * k;
      if (c < j.q_min || c > j.q_max) continue;
      if (!found || std::abs(c - q_start(i)) < std::abs(best - q_start(i))) best = c;
      found = true;
    }
    q(i) = best;
  }
  if (!WithinLimits(q)) return false;
  *q_out = q;
  return true;
}

bool RobotModel::IsValid(std::string* error) const {
  auto fail = [error](const std::string& msg) {
    if (error != nullptr) *error = msg;
    return false;
  };
  if (name_.empty()) return fail("robot name must not be empty");
  for (int i = 0; i < 6; ++i) {
    const DhJoint& j = joints_[static_cast<size_t>(i)];
    const std::string who = "joint " + std::to_string(i + 1) + ": ";
    if (!AllFinite(j)) return fail(who + "DH parameters and limits must be finite");
    if (!(j.q_max > j.q_min)) {
      return fail(who + "q_max must be > q_min, got q_min = " + Num(j.q_min) + ", q_max = " + Num(j.q_max));
    }
  }
  const Eigen::Matrix3d& R = flange_T_camera_.R;
  if (!R.allFinite() || !flange_T_camera_.t.allFinite()) return fail("hand-eye eMc must be finite");
  const double ortho = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (ortho > 1e-9 || R.determinant() <= 0.0) {
    return fail("hand-eye eMc rotation must be orthonormal with det +1 (|R^T R - I|_max = " + Num(ortho) +
                ", det = " + Num(R.determinant()) + ")");
  }
  return true;
}

namespace {

DhJoint Revolute(double a_m, double alpha_rad, double d_m, double theta_offset_rad, double q_min, double q_max) {
  DhJoint j;
  j.type = JointType::kRevolute;
  j.a_m = a_m;
  j.alpha_rad = alpha_rad;
  j.d_m = d_m;
  j.theta_rad = theta_offset_rad;
  j.q_min = q_min;
  j.q_max = q_max;
  return j;
}

DhJoint Prismatic(double a_m, double alpha_rad, double d_offset_m, double theta_rad, double q_min, double q_max) {
  DhJoint j;
  j.type = JointType::kPrismatic;
  j.a_m = a_m;
  j.alpha_rad = alpha_rad;
  j.d_m = d_offset_m;
  j.theta_rad = theta_rad;
  j.q_min = q_min;
  j.q_max = q_max;
  return j;
}

// Rotation about y by angle a.
Eigen::Matrix3d RotY(double a) {
  Eigen::Matrix3d R;
  R << std::cos(a), 0.0, std::sin(a),  //
      0.0, 1.0, 0.0,                   //
      -std::sin(a), 0.0, std::cos(a);
  return R;
}

// docs/robots.md, "viper850". Lengths a1, a2, a3, d1, d4, d6 and the limits are the published values ViSP uses
// for vpViper850; the DH rows reproduce ViSP's closed-form vpViper::get_fMe with all offsets 0 (ViSP's a3
// enters that model with a minus sign, hence a = -0.090 on joint 3).
RobotModel MakeViper850() {
  const double h = kPi / 2.0;
  const std::array<DhJoint, 6> j = {
      Revolute(0.075, -h, 0.335, 0.0, -2.9671, 2.9671),   // q1: base yaw, about the vertical z_0
      Revolute(0.365, 0.0, 0.0, 0.0, -3.3161, 0.7854),    // q2: shoulder
      Revolute(-0.090, h, 0.0, 0.0, -0.5061, 4.4680),     // q3: elbow
      Revolute(0.0, -h, 0.405, 0.0, -3.3161, 3.3161),     // q4: forearm roll
      Revolute(0.0, h, 0.0, 0.0, -2.0944, 2.0944),        // q5: wrist pitch
      Revolute(0.0, 0.0, 0.080, 0.0, -6.2832, 6.2832),    // q6: flange roll
  };
  // Camera looking along the flange z axis, 5 cm out along it and 3 cm off-axis along flange y (our choice).
  Pose flange_T_camera;
  flange_T_camera.t = Eigen::Vector3d(0.0, 0.03, 0.05);
  return RobotModel("viper850", j, flange_T_camera);
}

// docs/robots.md, "afma6". Limits are the published values ViSP uses for vpAfma6. Base = DH frame 0, which is
// the gantry frame G = (X, Y, Z) with the axes renamed cyclically (x_0 = Y, y_0 = Z, z_0 = X) because the
// first DH joint must translate along z_0. After joint 3, frame 3 is parallel to G; the wrist follows
// vpAfma6::get_fMe with the 5-6 coupling set to 0 and our own wrist offset.
RobotModel MakeAfma6() {
  const double h = kPi / 2.0;
  const std::array<DhJoint, 6> j = {
      Prismatic(0.0, -h, 0.0, -h, -0.6501, 0.7001),    // q1: along X_G (= z_0)
      Prismatic(0.0, -h, 0.0, h, -0.6001, 0.5201),     // q2: along Y_G (= x_0)
      Prismatic(0.0, 0.0, 0.0, kPi, -0.5001, 0.4601),  // q3: along Z_G (= y_0), vertical, pointing down
      Revolute(0.0, h, 0.0, h, -2.7301, 2.7301),       // q4: about Z_G
      Revolute(0.0, h, 0.1, h, -0.1001, 2.4801),       // q5: about the horizontal Rz(q4) X_G; 0.1 m wrist offset
      Revolute(0.0, 0.0, 0.0, 0.0, -1.5901, 1.5901),   // q6: flange roll
  };
  // Camera optical axis at 45 deg from the flange z axis, in the flange x-z plane, 0.20 m out along the flange
  // z axis: eRc = Rot_y(pi/4), so that at the home q = (0, 0, 0, 0, pi/4, 0) the camera looks along +Z_G
  // (down) while the wrist stays away from its q5 = pi/2 singularity (our choice).
  Pose flange_T_camera;
  flange_T_camera.R = RotY(h / 2.0);
  flange_T_camera.t = Eigen::Vector3d(0.0, 0.0, 0.20);
  return RobotModel("afma6", j, flange_T_camera);
}

}  // namespace

bool MakeRobot(const std::string& name, RobotModel* robot) {
  if (robot == nullptr) return false;
  if (name == "viper850") {
    *robot = MakeViper850();
    return true;
  }
  if (name == "afma6") {
    *robot = MakeAfma6();
    return true;
  }
  return false;
}

std::vector<std::string> RobotNames() { return {"viper850", "afma6"}; }

}  // namespace vsplan
