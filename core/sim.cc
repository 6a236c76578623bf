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

struct Capture {
  long long step = 0;
  ImageVec s;  // measured image
  PointVec Z;  // true depths at the capture
};

}  // namespace

double NoiseAllowancePx(double noise_sigma_px, bool quantise) {
  return 5.0 * std::max(0.0, noise_sigma_px) + (quantise ? 0.5 * std::sqrt(2.0) : 0.0);
}

double SuccessTolerancePx(const SimSetup& setup) {
  return setup.stop.convergence_px + NoiseAllowancePx(setup.noise.sigma_px, setup.noise.quantise);
}

RunRecord Simulate(const SimSetup& sim, Controller* controller) {
  const auto start = std::chrono::steady_clock::now();
  const Disturbances& d = sim.disturbances;
  RunRecord rec;
  std::mt19937_64 rng(sim.noise.seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  const ImageVec goal = controller->GoalImage();
  // How far the controller's goal is from the true desired image: beyond the success tolerance, the run cannot
  // succeed by converging (a reference planned with a wrong camera model ends there).
  double goal_offset_px = 0.0;
  if (sim.desired_image_px.size() == goal.size()) {
    for (int j = 0; j < goal.size() / 2; ++j) {
      goal_offset_px = std::max(goal_offset_px, (goal.segment<2>(2 * j) - sim.desired_image_px.segment<2>(2 * j)).norm());
    }
  }
  const RobotModel* robot_true = sim.robot_true != nullptr ? sim.robot_true : sim.robot;
  // Step counts are 64-bit and range-checked in doubles before any conversion (core/limits.h).
  const double steps = std::ceil(sim.time_limit_s / sim.control.period_s);
  const double frames = d.frame_period_s > 0.0 ? std::round(d.frame_period_s / sim.control.period_s) : 1.0;
  if (!(steps >= 0.0 && steps <= static_cast<double>(kMaxSimSteps)) || !(frames <= static_cast<double>(kMaxSimSteps))) {
    rec.status = Status::kInvalidInput;
    rec.message = "the time limit " + std::to_string(sim.time_limit_s) + " s or the frame period " +
                  std::to_string(d.frame_period_s) + " s is more than " + std::to_string(kMaxSimSteps) +
                  " control periods of " + std::to_string(sim.control.period_s) + " s";
    return rec;
  }
  const long long frame_every = std::max(1LL, static_cast<long long>(frames));

  Joints q = sim.q_initial;
  Joints qdot_prev = Joints::Zero();
  Pose cam_in_desired = sim.initial_in_desired;  // free-flying camera state
  const long long n_steps = static_cast<long long>(steps);
  ImageVec s;
  PointVec Z;
  Vector6d Tc = Vector6d::Zero(), applied_prev = Vector6d::Zero();
  std::vector<Capture> captures;  // in capture order; the controller sees the newest at step <= k - latency
  auto finish = [&](Status st, std::string msg) {
    rec.status = st;
    rec.message = std::move(msg);
    rec.sim_time_ms = 1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return rec;
  };
  auto stop_sample = [&]() {
    rec.twist.push_back(Vector6d::Zero());
    rec.twist_realised.push_back(Vector6d::Zero());
  };

  for (long long k = 0;; ++k) {
    const double t = static_cast<double>(k) * sim.control.period_s;
    Pose cTo;
    if (sim.robot != nullptr) {
      const Pose bTc = robot_true->CameraPose(q);
      cTo = bTc.Inverse() * sim.base_T_target;
      cam_in_desired = sim.desired_T_target * cTo.Inverse();
    } else {
      cTo = cam_in_desired.Inverse() * sim.desired_T_target;
    }
    const bool in_front = ProjectPoints(sim.camera_true, cTo, sim.points_target, &s, &Z);
    rec.t_s.push_back(t);
    rec.s_px.push_back(s);
    rec.s_ref_px.push_back(controller->ReferenceAt(t));
    rec.camera_in_desired.push_back(cam_in_desired);
    if (sim.robot != nullptr) rec.q.push_back(q);
    // A pose that overflowed (an absurd gain) must end the run: a NaN error would pass every comparison below.
    if (!cTo.R.allFinite() || !cTo.t.allFinite() || !s.allFinite()) {
      stop_sample();
      return finish(Status::kPlanningFailed, "the camera pose is not finite at t = " + std::to_string(t) +
                                                 " s (the applied twist overflowed)");
    }
    if (!in_front) {
      stop_sample();
      return finish(Status::kFeatureLost, "a point went behind the camera at t = " + std::to_string(t) + " s");
    }
    if (sim.camera_true.MinMarginPx(s) < 0.0) {
      stop_sample();
      return finish(Status::kFeatureLost, "a point left the image at t = " + std::to_string(t) + " s");
    }
    double err = 0.0, err_desired = 0.0;
    for (int j = 0; j < s.size() / 2; ++j) err = std::max(err, (s.segment<2>(2 * j) - goal.segment<2>(2 * j)).norm());
    if (sim.desired_image_px.size() == s.size()) {
      for (int j = 0; j < s.size() / 2; ++j) {
        err_desired = std::max(err_desired, (s.segment<2>(2 * j) - sim.desired_image_px.segment<2>(2 * j)).norm());
      }
    } else {
      err_desired = err;
    }
    // The loop has settled once it is on either image: the goal the law drives to (the end of the planned
    // reference, or the measured s*) or the true desired image. Only the true one is a success; settled on a
    // goal away from it (a reference planned with a wrong camera model, ...) is goal_missed.
    if (t >= sim.settle_after_s && std::min(err, err_desired) < sim.stop.convergence_px) {
      stop_sample();
      const double tol = SuccessTolerancePx(sim);
      if (err_desired <= tol) return finish(Status::kSuccess, "");
      return finish(Status::kGoalMissed, "settled on the controller's goal image at t = " + std::to_string(t) +
                                             " s, " + std::to_string(err_desired) +
                                             " px from the true desired image (success needs <= " +
                                             std::to_string(tol) + " px: convergence_px + noise allowance)");
    }
    if (k >= n_steps) {
      stop_sample();
      if (goal_offset_px > SuccessTolerancePx(sim)) {
        return finish(Status::kGoalMissed, "time limit " + std::to_string(sim.time_limit_s) + " s reached; the controller's goal image is " +
                                               std::to_string(goal_offset_px) + " px from the true desired image (success needs <= " +
                                               std::to_string(SuccessTolerancePx(sim)) + " px)");
      }
      return finish(Status::kNotConverged, "time limit " + std::to_string(sim.time_limit_s) + " s reached, error " +
                                               std::to_string(err) + " px");
    }
    // The wall-clock limit, read every 64 steps.
    if (sim.stop.max_wall_s > 0.0 && k % 64 == 63 &&
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() > sim.stop.max_wall_s) {
      stop_sample();
      return finish(Status::kTimeout, "wall-clock limit stop.max_wall_s = " + std::to_string(sim.stop.max_wall_s) +
                                          " s reached at t = " + std::to_string(t) + " s, error " +
                                          std::to_string(err) + " px");
    }
    // The camera takes an image every frame_every periods; noise, then quantisation.
    if (k % frame_every == 0) {
      Capture c{k, s, Z};
      if (sim.noise.sigma_px > 0.0) {
        for (int i = 0; i < c.s.size(); ++i) c.s(i) += sim.noise.sigma_px * noise(rng);
      }
      if (sim.noise.quantise) c.s = c.s.array().round().matrix();
      captures.push_back(c);
    }
    // The newest image that has arrived (taken at a step <= k - latency); none yet: the camera stays still.
    const Capture* seen = nullptr;
    for (auto it = captures.rbegin(); it != captures.rend(); ++it) {
      if (it->step <= k - d.latency_periods) {
        seen = &*it;
        break;
      }
    }
    if (seen == nullptr) {
      Tc.setZero();
    } else if (!controller->Compute(t, seen->s, seen->Z, &Tc) || !Tc.allFinite()) {
      stop_sample();
      return finish(Status::kPlanningFailed, "the control law is undefined at t = " + std::to_string(t) + " s");
    }
    if (seen != nullptr) captures.erase(captures.begin(), captures.begin() + (seen - captures.data()));
    if (sim.control.ramp_s > 0.0) Tc *= std::min(1.0, t / sim.control.ramp_s);  // soft start (control.ramp_s)
    rec.twist.push_back(Tc);
    // Camera velocity and acceleration limits on the commanded twist.
    Vector6d applied = LimitTwist(Tc, d.max_linear_mps, d.max_angular_radps, d.limit_clip);
    if (d.max_linear_mps2 > 0.0 || d.max_angular_radps2 > 0.0) {
      applied = applied_prev + LimitTwist(applied - applied_prev, d.max_linear_mps2 * sim.control.period_s,
                                          d.max_angular_radps2 * sim.control.period_s, d.limit_clip);
    }
    applied_prev = applied;
    if (sim.robot != nullptr) {
      // qdot = J^+ Tc with the controller's arm model, held over the period (a velocity-controlled arm);
      // joint velocity and acceleration limits; the joint limits are hard stops.
      Joints qdot = PseudoInverse6(sim.robot->CameraJacobian(q)) * applied;
      qdot = LimitJoints(qdot, d.max_joint_velocity, d.limit_clip);
      if (d.max_joint_acceleration > 0.0) {
        qdot = qdot_prev + LimitJoints(qdot - qdot_prev, d.max_joint_acceleration * sim.control.period_s, d.limit_clip);
      }
      qdot_prev = qdot;
      const Vector6d realised = robot_true->CameraJacobian(q) * qdot;
      rec.twist_realised.push_back(realised);
      rec.max_twist_error = std::max(rec.max_twist_error, (realised - Tc).norm());
      Joints qn = q + sim.control.period_s * qdot;
      const Joints lo = sim.robot->q_min(), hi = sim.robot->q_max();
      bool hit = false;
      int joint = 0;
      for (int i = 0; i < 6; ++i) {
        if (qn(i) <= lo(i) || qn(i) >= hi(i)) {
          if (!hit) joint = i;  // the message names the first joint at a limit
          hit = true;
          qn(i) = std::min(std::max(qn(i), lo(i)), hi(i));
        }
      }
      q = qn;
      if (hit) {
        const Pose bTc = robot_true->CameraPose(q);
        const Pose cTo_hit = bTc.Inverse() * sim.base_T_target;
        rec.t_s.push_back(t + sim.control.period_s);
        ProjectPoints(sim.camera_true, cTo_hit, sim.points_target, &s, &Z);
        rec.s_px.push_back(s);
        rec.s_ref_px.push_back(controller->ReferenceAt(t + sim.control.period_s));
        rec.camera_in_desired.push_back(sim.desired_T_target * cTo_hit.Inverse());
        rec.q.push_back(q);
        stop_sample();
        return finish(Status::kJointLimit, "joint " + std::to_string(joint + 1) + " reached its limit at t = " +
                                               std::to_string(t + sim.control.period_s) + " s");
      }
    } else {
      // Exact integration of the constant twist over the period.
      rec.twist_realised.push_back(applied);
      rec.max_twist_error = std::max(rec.max_twist_error, (applied - Tc).norm());
      cam_in_desired = cam_in_desired * ExpTwist(applied, sim.control.period_s);
    }
  }
}

}  // namespace vsplan
