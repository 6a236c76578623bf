// The closed loop: a camera on an arm (or free-flying) looks at the target through the TRUE camera; the
// controller works with the ESTIMATED camera; measurements carry seeded Gaussian pixel noise.
#pragma once

#include <algorithm>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/control.h"
#include "core/robot.h"
#include "core/rows.h"
#include "core/scenario.h"
#include "core/status.h"

namespace vsplan {

struct SimSetup {
  Camera camera_true;
  Points3 points_target;
  Pose desired_T_target;         // *T_o (true): defines F*, in which camera poses are reported
  Pose desired_T_initial;        // the initial camera in F* (free-flying camera)
  const RobotModel* robot = nullptr;       // with an arm: the model the controller uses (J^+ of the twist)
  const RobotModel* robot_true = nullptr;  // the arm as it is (hand-eye error); null: the same as robot
  Pose base_T_target;            // the target in the robot base frame
  Joints q_initial = Joints::Zero();
  ImageVec desired_image_px;     // the true desired image (optional; without it, the controller's goal is)
  // The scenario's sections as they are. From `control`: period_s and ramp_s (gain and feed_forward are the
  // controller's); from `stop`: convergence_px (the loop stops once every point is within it of the
  // controller's goal image or of desired_image_px, at a time t >= settle_after_s; success if then every point
  // is within SuccessTolerancePx of desired_image_px, else goal_missed) and max_wall_s (wall-clock limit, s,
  // 0: none: timeout after it); stop.max_time_s and extra_time_s are resolved by the caller into time_limit_s.
  ControlSettings control;
  NoiseSettings noise;
  StopSettings stop;
  Disturbances disturbances;     // depth errors are applied by the controller, the rest here
  double settle_after_s = 0.0;   // the end of the reference
  double time_limit_s = 60.0;    // not_converged after this
};

struct RunRecord {
  Status status = Status::kNotConverged;
  std::string message;
  std::vector<double> t_s;
  Rows s_px;                        // noiseless true image of each point, one row [u1 v1 ... un vn] per sample
  Rows s_ref_px;                    // reference s*(t) (constant s* for the classical laws)
  std::vector<Pose> desired_T_camera;
  std::vector<Vector6d> twist;      // commanded camera twist (v m/s, w rad/s), camera frame
  std::vector<Vector6d> twist_realised;  // the twist the camera really had over the period (limits, arm)
  double max_twist_error = 0.0;     // max over time of ||commanded - realised|| (m/s and rad/s mixed)
  std::vector<Joints> q;            // joints (empty for a free-flying camera)
  double sim_time_ms = 0.0;

  // Back to a fresh record, keeping the vectors' storage (the next run into it allocates nothing for them).
  void Clear();
};

// The allowance for pixel noise in the success test (px): 5 noise.sigma_px (a point's offset between the measured
// and the true desired image, 2-D Gaussian, exceeds 5 sigma with probability exp(-12.5) = 4e-6), plus
// sqrt(2)/2 px (the largest rounding error of a point) when the images are quantised.
double NoiseAllowancePx(double noise_sigma_px, bool quantise);
// Success: every point of the final image within convergence_px + NoiseAllowancePx of the TRUE desired image.
double SuccessTolerancePx(const SimSetup& setup);

// Runs the loop until it settles (success, or goal_missed when it settles on the controller's goal away from
// the true desired image), a lost point (feature_lost), a joint at its limit (joint_limit), a failed control
// law (planning_failed), the time limit (not_converged; goal_missed when the controller's goal image is itself
// beyond the success tolerance from the true desired image) or the wall-clock limit (timeout). A setup whose
// time limit is more than kMaxSimSteps control periods (core/limits.h) is invalid_input, not run.
RunRecord Simulate(const SimSetup& setup, Controller* controller);
// The same into *record, cleared first: a caller that runs many loops (one record per worker) reuses its
// storage, so that a loop no longer than the longest before allocates nothing for its record and touches no
// new page.
void Simulate(const SimSetup& setup, Controller* controller, RunRecord* record);

}  // namespace vsplan
