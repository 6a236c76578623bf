#include "core/sim.h"

#include <chrono>
#include <cmath>
#include <random>

#include "core/interaction.h"
#include "core/limits.h"

namespace vsplan {

namespace {

// Limits a 6-vector of two 3-D halves (linear, angular) to the norms / per-axis bounds a and b (0: no limit):
// scale keeps the direction of the whole vector, clip bounds each axis.
Vector6d LimitTwist(const Vector6d& x, double a, double b, bool clip) {
  if (a <= 0.0 && b <= 0.0) return x;
  Vector6d y = x;
  if (clip) {
    for (int i = 0; i < 3; ++i) {
      if (a > 0.0) y(i) = std::max(-a, std::min(a, y(i)));
      if (b > 0.0) y(3 + i) = std::max(-b, std::min(b, y(3 + i)));
    }
    return y;
  }
  double f = 1.0;
  const double nv = x.head<3>().norm(), nw = x.tail<3>().norm();
  if (a > 0.0 && nv > a) f = std::min(f, a / nv);
  if (b > 0.0 && nw > b) f = std::min(f, b / nw);
  return f * x;
}

// The same for joint vectors with one bound for every joint.
Joints LimitJoints(const Joints& x, double a, bool clip) {
  if (a <= 0.0) return x;
  if (clip) return x.cwiseMax(-a).cwiseMin(a);
  const double m = x.cwiseAbs().maxCoeff();
  return m > a ? Joints(x * (a / m)) : x;
}

}  // namespace

void RunRecord::Clear() {
  status = Status::kNotConverged;
  message.clear();
  t_s.clear();
  s_px.clear();
  s_ref_px.clear();
  desired_T_camera.clear();
  twist.clear();
  twist_realised.clear();
  max_twist_error = 0.0;
  q.clear();
  sim_time_ms = 0.0;
}

double NoiseAllowancePx(double noise_sigma_px, bool quantise) {
  return 5.0 * std::max(0.0, noise_sigma_px) + (quantise ? 0.5 * std::sqrt(2.0) : 0.0);
}

double SuccessTolerancePx(const SimSetup& setup) {
  return setup.stop.convergence_px + NoiseAllowancePx(setup.noise.sigma_px, setup.noise.quantise);
}

namespace {

// The largest distance (px) of a point of image a from the same point of image b.
double MaxPointDistancePx(const ImageVec& a, const ImageVec& b) {
  double m = 0.0;
  for (int j = 0; j < a.size() / 2; ++j) m = std::max(m, (a.segment<2>(2 * j) - b.segment<2>(2 * j)).norm());
  return m;
}

// One run of the closed loop. Run() reads as the stages of one control period, each a method named after
// what it does (the way Ceres' trust-region minimiser reads): Observe the true image; end the run if the
// target is lost; MeasureErrors; end it if it has settled or run out of time; Capture an image; Command a
// twist from the newest image that has arrived; Move the camera (or the arm). A stage that ends the run
// calls Stop, which closes the record with a zero-twist sample and returns true.
class Loop {
 public:
  Loop(const SimSetup& sim, Controller* controller, RunRecord* record)
      : rec_(*record),
        sim_(sim),
        d_(sim.disturbances),
        controller_(controller),
        robot_true_(sim.robot_true != nullptr ? sim.robot_true : sim.robot),
        start_(std::chrono::steady_clock::now()),
        rng_(sim.noise.seed),
        goal_(controller->GoalImage()),
        q_(sim.q_initial),
        desired_T_camera_(sim.desired_T_initial) {
    rec_.Clear();
  }

  void Run() {
    if (!WorkIsBounded()) return;
    for (long long k = 0;; ++k) {
      const double t = static_cast<double>(k) * sim_.control.period_s;
      const bool in_front = Observe(t);
      if (LostTheTarget(t, in_front)) break;
      MeasureErrors();
      if (Settled(t) || OutOfTime(k) || OutOfWallClock(k, t)) break;
      Capture(k);
      if (!Command(k, t) || !Move(t)) break;
    }
  }

 private:
  // Step counts are 64-bit and range-checked in doubles before any conversion (core/limits.h): a time limit
  // or a frame period of more than kMaxSimSteps control periods is invalid input, not run.
  bool WorkIsBounded() {
    const double period_s = sim_.control.period_s;
    const double steps = std::ceil(sim_.time_limit_s / period_s);
    const double frames = d_.frame_period_s > 0.0 ? std::round(d_.frame_period_s / period_s) : 1.0;
    if (!(steps >= 0.0 && steps <= static_cast<double>(kMaxSimSteps)) ||
        !(frames <= static_cast<double>(kMaxSimSteps))) {
      rec_.status = Status::kInvalidInput;
      rec_.message = "the time limit " + std::to_string(sim_.time_limit_s) + " s or the frame period " +
                     std::to_string(d_.frame_period_s) + " s is more than " + std::to_string(kMaxSimSteps) +
                     " control periods of " + std::to_string(period_s) + " s";
      return false;
    }
    n_steps_ = static_cast<long long>(steps);
    frame_every_ = std::max(1LL, static_cast<long long>(frames));
    Reserve();
    // How far the controller's goal is from the true desired image: beyond the success tolerance, the run
    // cannot succeed by converging (a reference planned with a wrong camera model ends there).
    if (sim_.desired_image_px.size() == goal_.size()) {
      goal_offset_px_ = MaxPointDistancePx(goal_, sim_.desired_image_px);
    }
    return true;
  }

  // Room in the record for the run as it is expected to go (settled a little after the end of the reference:
  // a quarter more, and 64 periods), never more than the time limit allows; a longer run grows the vectors
  // geometrically. Without it every vector grew by doubling, copying its samples (the images are 520-byte
  // objects) and handing the old blocks back, which the next run faulted in again.
  void Reserve() {
    const double expected = std::ceil(sim_.settle_after_s / sim_.control.period_s);
    const long long n = std::min(n_steps_, static_cast<long long>(expected + 0.25 * expected) + 64) + 2;
    rec_.t_s.reserve(static_cast<size_t>(n));
    const int dim = 2 * static_cast<int>(sim_.points_target.cols());
    rec_.s_px.reserve(static_cast<size_t>(n), dim);
    rec_.s_ref_px.reserve(static_cast<size_t>(n), dim);
    rec_.desired_T_camera.reserve(static_cast<size_t>(n));
    rec_.twist.reserve(static_cast<size_t>(n));
    rec_.twist_realised.reserve(static_cast<size_t>(n));
    if (sim_.robot != nullptr) rec_.q.reserve(static_cast<size_t>(n));
    captures_.reserve(static_cast<size_t>(std::min(n, d_.latency_periods / frame_every_ + 2)));
  }

  // The camera pose from the arm's joints (or the free-flying state), its true image, one sample of the
  // record. Returns whether every point is in front of the camera.
  bool Observe(double t) {
    if (sim_.robot != nullptr) {
      const Pose bTc = robot_true_->CameraPose(q_);
      cTo_ = bTc.Inverse() * sim_.base_T_target;
      desired_T_camera_ = sim_.desired_T_target * cTo_.Inverse();
    } else {
      cTo_ = desired_T_camera_.Inverse() * sim_.desired_T_target;
    }
    const bool in_front = ProjectPoints(sim_.camera_true, cTo_, sim_.points_target, &s_, &Z_);
    rec_.t_s.push_back(t);
    rec_.s_px.push_back(s_);
    rec_.s_ref_px.push_back(controller_->ReferenceAt(t));
    rec_.desired_T_camera.push_back(desired_T_camera_);
    if (sim_.robot != nullptr) rec_.q.push_back(q_);
    return in_front;
  }

  // A pose that overflowed (an absurd gain) must end the run: a NaN error would pass every comparison below.
  // Then a point behind the camera or out of the image.
  bool LostTheTarget(double t, bool in_front) {
    if (!cTo_.R.allFinite() || !cTo_.t.allFinite() || !s_.allFinite()) {
      return Stop(Status::kPlanningFailed,
                  "the camera pose is not finite at t = " + std::to_string(t) + " s (the applied twist overflowed)");
    }
    if (!in_front) return Stop(Status::kFeatureLost, "a point went behind the camera at t = " + std::to_string(t) + " s");
    if (sim_.camera_true.MinMarginPx(s_) < 0.0) {
      return Stop(Status::kFeatureLost, "a point left the image at t = " + std::to_string(t) + " s");
    }
    return false;
  }

  // The error to the controller's goal image and to the true desired image (the goal's without one).
  void MeasureErrors() {
    err_px_ = MaxPointDistancePx(s_, goal_);
    err_desired_px_ = sim_.desired_image_px.size() == s_.size() ? MaxPointDistancePx(s_, sim_.desired_image_px)
                                                                 : err_px_;
  }

  // The loop has settled once it is on either image: the goal the law drives to (the end of the planned
  // reference, or the measured s*) or the true desired image. Only the true one is a success; settled on a
  // goal away from it (a reference planned with a wrong camera model, ...) is goal_missed.
  bool Settled(double t) {
    if (!(t >= sim_.settle_after_s && std::min(err_px_, err_desired_px_) < sim_.stop.convergence_px)) return false;
    const double tol = SuccessTolerancePx(sim_);
    if (err_desired_px_ <= tol) return Stop(Status::kSuccess, "");
    return Stop(Status::kGoalMissed, "settled on the controller's goal image at t = " + std::to_string(t) + " s, " +
                                         std::to_string(err_desired_px_) +
                                         " px from the true desired image (success needs <= " + std::to_string(tol) +
                                         " px: convergence_px + noise allowance)");
  }

  bool OutOfTime(long long k) {
    if (k < n_steps_) return false;
    const double tol = SuccessTolerancePx(sim_);
    if (goal_offset_px_ > tol) {
      return Stop(Status::kGoalMissed, "time limit " + std::to_string(sim_.time_limit_s) +
                                           " s reached; the controller's goal image is " +
                                           std::to_string(goal_offset_px_) +
                                           " px from the true desired image (success needs <= " +
                                           std::to_string(tol) + " px)");
    }
    return Stop(Status::kNotConverged,
                "time limit " + std::to_string(sim_.time_limit_s) + " s reached, error " + std::to_string(err_px_) + " px");
  }

  // The wall-clock limit, read every 64 steps.
  bool OutOfWallClock(long long k, double t) {
    if (!(sim_.stop.max_wall_s > 0.0 && k % 64 == 63 && ElapsedS() > sim_.stop.max_wall_s)) return false;
    return Stop(Status::kTimeout, "wall-clock limit stop.max_wall_s = " + std::to_string(sim_.stop.max_wall_s) +
                                      " s reached at t = " + std::to_string(t) + " s, error " +
                                      std::to_string(err_px_) + " px");
  }

  // The camera takes an image every frame_every periods; noise, then quantisation.
  void Capture(long long k) {
    if (k % frame_every_ != 0) return;
    CaptureRecord c{k, s_, Z_};
    if (sim_.noise.sigma_px > 0.0) {
      for (int i = 0; i < c.s.size(); ++i) c.s(i) += sim_.noise.sigma_px * noise_(rng_);
    }
    if (sim_.noise.quantise) c.s = c.s.array().round().matrix();
    captures_.push_back(c);
  }

  // The controller's twist from the newest image that has arrived (taken at a step <= k - latency); none yet:
  // the camera stays still. The soft start (control.ramp_s) scales it. Returns false if the law failed.
  bool Command(long long k, double t) {
    const CaptureRecord* seen = nullptr;
    for (auto it = captures_.rbegin(); it != captures_.rend(); ++it) {
      if (it->step <= k - d_.latency_periods) {
        seen = &*it;
        break;
      }
    }
    if (seen == nullptr) {
      Tc_.setZero();
    } else if (!controller_->Compute(t, seen->s, seen->Z, &Tc_) || !Tc_.allFinite()) {
      Stop(Status::kPlanningFailed, "the control law is undefined at t = " + std::to_string(t) + " s");
      return false;
    }
    if (seen != nullptr) captures_.erase(captures_.begin(), captures_.begin() + (seen - captures_.data()));
    if (sim_.control.ramp_s > 0.0) Tc_ *= std::min(1.0, t / sim_.control.ramp_s);
    rec_.twist.push_back(Tc_);
    return true;
  }

  // The commanded twist under the camera's velocity and acceleration limits, held over the period; on an arm
  // (MoveArm) or a free-flying camera (exact integration of the constant twist). Returns false if the run
  // ended (a joint at its limit).
  bool Move(double t) {
    Vector6d applied = LimitTwist(Tc_, d_.max_linear_mps, d_.max_angular_radps, d_.limit_clip);
    if (d_.max_linear_mps2 > 0.0 || d_.max_angular_radps2 > 0.0) {
      applied = applied_prev_ + LimitTwist(applied - applied_prev_, d_.max_linear_mps2 * sim_.control.period_s,
                                           d_.max_angular_radps2 * sim_.control.period_s, d_.limit_clip);
    }
    applied_prev_ = applied;
    if (sim_.robot != nullptr) return MoveArm(t, applied);
    rec_.twist_realised.push_back(applied);
    rec_.max_twist_error = std::max(rec_.max_twist_error, (applied - Tc_).norm());
    desired_T_camera_ = desired_T_camera_ * ExpTwist(applied, sim_.control.period_s);
    return true;
  }

  // qdot = J^+ Tc with the controller's arm model, held over the period (a velocity-controlled arm); joint
  // velocity and acceleration limits; the joint limits are hard stops, which end the run.
  bool MoveArm(double t, const Vector6d& applied) {
    const double period_s = sim_.control.period_s;
    Joints qdot = PseudoInverse6(sim_.robot->CameraJacobian(q_)) * applied;
    qdot = LimitJoints(qdot, d_.max_joint_velocity, d_.limit_clip);
    if (d_.max_joint_acceleration > 0.0) {
      qdot = qdot_prev_ + LimitJoints(qdot - qdot_prev_, d_.max_joint_acceleration * period_s, d_.limit_clip);
    }
    qdot_prev_ = qdot;
    const Vector6d realised = robot_true_->CameraJacobian(q_) * qdot;
    rec_.twist_realised.push_back(realised);
    rec_.max_twist_error = std::max(rec_.max_twist_error, (realised - Tc_).norm());
    Joints qn = q_ + period_s * qdot;
    const Joints lo = sim_.robot->q_min(), hi = sim_.robot->q_max();
    int joint = -1;  // the message names the first joint at a limit
    for (int i = 0; i < 6; ++i) {
      if (qn(i) <= lo(i) || qn(i) >= hi(i)) {
        if (joint < 0) joint = i;
        qn(i) = std::min(std::max(qn(i), lo(i)), hi(i));
      }
    }
    q_ = qn;
    if (joint < 0) return true;
    // The sample at the limit, then the stop.
    const Pose cTo_hit = robot_true_->CameraPose(q_).Inverse() * sim_.base_T_target;
    rec_.t_s.push_back(t + period_s);
    ProjectPoints(sim_.camera_true, cTo_hit, sim_.points_target, &s_, &Z_);
    rec_.s_px.push_back(s_);
    rec_.s_ref_px.push_back(controller_->ReferenceAt(t + period_s));
    rec_.desired_T_camera.push_back(sim_.desired_T_target * cTo_hit.Inverse());
    rec_.q.push_back(q_);
    Stop(Status::kJointLimit, "joint " + std::to_string(joint + 1) + " reached its limit at t = " +
                                  std::to_string(t + period_s) + " s");
    return false;
  }

  double ElapsedS() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count(); }

  // Ends the run: a zero-twist last sample, the status, the message and the loop's wall time.
  bool Stop(Status status, std::string message) {
    rec_.twist.push_back(Vector6d::Zero());
    rec_.twist_realised.push_back(Vector6d::Zero());
    rec_.status = status;
    rec_.message = std::move(message);
    rec_.sim_time_ms = 1e3 * ElapsedS();
    return true;
  }

  struct CaptureRecord {
    long long step = 0;
    ImageVec s;  // measured image
    PointVec Z;  // true depths at the capture
  };

  RunRecord& rec_;
  const SimSetup& sim_;
  const Disturbances& d_;
  Controller* controller_;
  const RobotModel* robot_true_;  // the arm as it is (the model when no hand-eye error is given)
  const std::chrono::steady_clock::time_point start_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> noise_{0.0, 1.0};
  const ImageVec goal_;
  long long n_steps_ = 0, frame_every_ = 1;
  double goal_offset_px_ = 0.0;
  // The state: joints (arm) or the camera pose in F* (free-flying), the last joint velocities and applied
  // twist (acceleration limits), the images taken and not yet superseded (in capture order).
  Joints q_;
  Joints qdot_prev_ = Joints::Zero();
  Pose desired_T_camera_;
  Vector6d applied_prev_ = Vector6d::Zero();
  std::vector<CaptureRecord> captures_;
  // This period's: the camera pose cTo, true image and depths, errors (px) and commanded twist.
  Pose cTo_;
  ImageVec s_;
  PointVec Z_;
  double err_px_ = 0.0, err_desired_px_ = 0.0;
  Vector6d Tc_ = Vector6d::Zero();
};

}  // namespace

void Simulate(const SimSetup& sim, Controller* controller, RunRecord* record) { Loop(sim, controller, record).Run(); }

RunRecord Simulate(const SimSetup& sim, Controller* controller) {
  RunRecord record;
  Simulate(sim, controller, &record);
  return record;
}

}  // namespace vsplan
