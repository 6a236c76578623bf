// A complete out-of-tree planner: `example_slerp` moves the camera centre on a straight line while turning
// it at a constant rate about one axis (a screw-free interpolation of the pose), with the rotation finished
// over the first `rotation_fraction` of the path. It plans no repulsion: a baseline that shows the plugin
// mechanism, registered with the capabilities it can honour.
#include <cmath>
#include <memory>

#include "core/camera.h"
#include "core/geometry.h"
#include "core/planner.h"
#include "core/plugin.h"

namespace {

using namespace vsplan;

class SlerpPlanner final : public Planner {
 public:
  SlerpPlanner(int n_poses, double rotation_fraction) : n_poses_(n_poses), fraction_(rotation_fraction) {}
  std::string name() const override { return "example_slerp"; }

  PlanResult Solve(const PlanningProblem& p, const Termination& termination_in) override {
    Termination termination = termination_in;
    termination.Start();
    PlanResult r;
    r.control = ControlLaw::kTracking;
    if (!p.target_known) {  // it projects the target's 3-D points, which an unknown target does not give
      r.status = Status::kInvalidInput;
      r.message = "needs a known target (its 3-D points)";
      return r;
    }
    if (p.n_points() < 4 || p.n_points() > kMaxPoints) {
      r.status = Status::kInvalidInput;
      r.message = "needs 4 to 32 target points";
      return r;
    }
    const Vector6d Yi = PoseToY(p.desired_T_initial);
    bool in_front = true;
    // Reserved once: a vector growing by doubling copies all it holds at once (16,384 images at the 16,385th
    // pose), a pause the time check cannot interrupt (62 ms against a 50 ms limit under the sanitizers).
    const size_t count = static_cast<size_t>(n_poses_) + 1;
    r.poses_Y.reserve(count);
    r.image_px.reserve(count, 2 * p.n_points());
    r.depths.reserve(count, p.n_points());
    r.force_attractive.reserve(count);
    r.force_visibility.reserve(count);
    r.force_joints.reserve(count);
    for (int k = 0; k <= n_poses_; ++k) {
      if (termination.TimeUp()) {
        r.status = Status::kTimeout;
        r.message = "time limit reached";
        return r;
      }
      const double a = double(k) / n_poses_;
      const double b = std::min(1.0, a / fraction_);  // rotation progress
      Vector6d Y;
      Y << (1.0 - a) * Yi.head<3>(), (1.0 - b) * Yi.tail<3>();
      ImageVec s;
      PointVec Z;
      const Pose kTo = YToPose(Y).Inverse() * p.desired_T_target;
      in_front = ProjectPoints(p.camera, kTo, p.points_target, &s, &Z) && in_front;
      r.poses_Y.push_back(Y);
      r.image_px.push_back(s);
      r.depths.push_back(Z);
      r.force_attractive.push_back(Vector6d::Zero());
      r.force_visibility.push_back(Vector6d::Zero());
      r.force_joints.push_back(Vector6d::Zero());
    }
    r.iterations = n_poses_;
    r.status = in_front ? Status::kSuccess : Status::kPlanningFailed;
    if (!in_front) r.message = "a point goes behind the camera along the path";
    r.plan_time_ms = 1e3 * termination.ElapsedS();
    return r;
  }

 private:
  int n_poses_;
  double fraction_;
};

}  // namespace

VSPLAN_PLUGIN_EXPORT int vsplan_register_planners(vsplan::Registry* registry, int abi_version) {
  if (abi_version != vsplan::kPluginAbiVersion) return 1;
  vsplan::PlannerCapabilities caps;
  caps.keeps_visibility = false;  // it plans no repulsion
  caps.keeps_joint_limits = false;
  caps.unknown_target = false;    // it needs the target's 3-D points
  const bool added = registry->Add(vsplan::PlannerSpec(
      "example_slerp", "Example plugin: straight camera centre, rotation finished early (no repulsion)",
      {"n_poses", "rotation_fraction"},
      [](const vsplan::Options& o, std::string* error) -> std::unique_ptr<vsplan::Planner> {
        int n = 500;
        double f = 0.5;
        if (!o.GetInt("n_poses", 500, &n, error) || !o.GetDouble("rotation_fraction", 0.5, &f, error)) return nullptr;
        if (n < 2 || !(f > 0.0 && f <= 1.0)) {
          *error = "n_poses must be >= 2 and rotation_fraction in (0, 1]";
          return nullptr;
        }
        return std::make_unique<SlerpPlanner>(n, f);
      },
      caps));
  return added ? 0 : 2;
}
