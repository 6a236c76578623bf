#include "core/sim.h"

#include <chrono>
#include <random>

#include "core/interaction.h"

namespace vsplan {

RunRecord Simulate(const SimSetup& sim, Controller* controller) {
  const auto start = std::chrono::steady_clock::now();
  RunRecord rec;
  std::mt19937_64 rng(sim.noise_seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  const ImageVec goal = controller->GoalImage();

  Joints q = sim.q_initial;
  Pose cam_in_desired = sim.initial_in_desired;  // free-flying camera state
  const int n_steps = static_cast<int>(std::ceil(sim.max_time_s / sim.period_s));
  ImageVec s, s_meas;
  PointVec Z;
  Vector6d Tc = Vector6d::Zero();
  auto finish = [&](Status st, std::string msg) {
    rec.status = st;
    rec.message = std::move(msg);
    rec.sim_time_ms = 1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return rec;
  };

  for (int k = 0;; ++k) {
    const double t = k * sim.period_s;
    Pose cTo;
    if (sim.robot != nullptr) {
      const Pose bTc = sim.robot->CameraPose(q);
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
    if (!in_front) {
      rec.twist.push_back(Vector6d::Zero());
      return finish(Status::kFeatureLost, "a point went behind the camera at t = " + std::to_string(t) + " s");
    }
    if (sim.camera_true.MinMarginPx(s) < 0.0) {
      rec.twist.push_back(Vector6d::Zero());
      return finish(Status::kFeatureLost, "a point left the image at t = " + std::to_string(t) + " s");
    }
    double err = 0.0;
    for (int j = 0; j < s.size() / 2; ++j) err = std::max(err, (s.segment<2>(2 * j) - goal.segment<2>(2 * j)).norm());
    if (t >= sim.settle_after_s && err < sim.convergence_px) {
      rec.twist.push_back(Vector6d::Zero());
      return finish(Status::kSuccess, "");
    }
    if (k >= n_steps) {
      rec.twist.push_back(Vector6d::Zero());
      return finish(Status::kNotConverged, "time limit " + std::to_string(sim.max_time_s) + " s reached, error " +
                                               std::to_string(err) + " px");
    }
    s_meas = s;
    if (sim.noise_sigma_px > 0.0) {
      for (int i = 0; i < s_meas.size(); ++i) s_meas(i) += sim.noise_sigma_px * noise(rng);
    }
    if (!controller->Compute(t, s_meas, Z, &Tc) || !Tc.allFinite()) {
      rec.twist.push_back(Vector6d::Zero());
      return finish(Status::kPlanningFailed, "the control law is undefined at t = " + std::to_string(t) + " s");
    }
    rec.twist.push_back(Tc);
    if (sim.robot != nullptr) {
      // qdot = J^+ Tc, held over the period (a velocity-controlled arm); the limits are hard stops.
      const Joints qdot = PseudoInverse6(sim.robot->CameraJacobian(q)) * Tc;
      Joints qn = q + sim.period_s * qdot;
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
        const Pose bTc = sim.robot->CameraPose(q);
        rec.t_s.push_back(t + sim.period_s);
        ProjectPoints(sim.camera_true, bTc.Inverse() * sim.base_T_target, sim.points_target, &s, &Z);
        rec.s_px.push_back(s);
        rec.s_ref_px.push_back(controller->ReferenceAt(t + sim.period_s));
        rec.camera_in_desired.push_back(sim.desired_T_target * (bTc.Inverse() * sim.base_T_target).Inverse());
        rec.q.push_back(q);
        rec.twist.push_back(Vector6d::Zero());
        return finish(Status::kJointLimit, "joint " + std::to_string(joint + 1) + " reached its limit at t = " +
                                               std::to_string(t + sim.period_s) + " s");
      }
    } else {
      // Exact integration of the constant twist over the period.
      cam_in_desired = cam_in_desired * ExpTwist(Tc, sim.period_s);
    }
  }
}

}  // namespace vsplan
