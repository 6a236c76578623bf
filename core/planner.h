// The common planning interface: a problem, a termination condition, a result value, and a registry that
// builds planners by name.
#pragma once

#include <chrono>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "core/camera.h"
#include "core/geometry.h"
#include "core/options.h"
#include "core/robot.h"
#include "core/rows.h"
#include "core/status.h"
#include "core/types.h"

namespace vsplan {

// What a planner may know. Everything here is the planner's (estimated) view of the world: the estimated
// camera, the estimated poses, the measured images. The true camera is the simulator's alone.
struct PlanningProblem {
  Camera camera;                 // estimated intrinsics, used for every prediction
  bool target_known = true;      // known target: model points and poses are available
  Points3 points_target;         // model points in F_o, metres (known target)
  Pose desired_T_target;         // *T_o: the target in the desired camera frame (known target)
  Pose desired_T_initial;       // (R_i, t_i): the initial camera in F*, X* = R_i X_i + t_i
  ImageVec initial_image_px;     // measured initial image s_i
  ImageVec desired_image_px;     // measured desired image s*
  const RobotModel* robot = nullptr;  // optional arm (not owned); joint limits and the joint path need it
  Joints q_initial = Joints::Zero();  // joints at the initial pose
  Pose base_T_desired;                // F* in the robot base frame (with a robot): bTc(q) = base_T_desired * pose(Y)

  // Unknown target (section IV), from the two images only (target_known = false): the scaled initial pose
  // (R_i, t_di = t_i / d*), the plane normal n* in F*, the per-point ratios d(M_j, Pi) / Z*_j (eq. 25) and the
  // planner's estimate dhat* of d*, metres. points_target is then empty: the planner never sees the model.
  Pose initial_scaled;
  Eigen::Vector3d n_star = Eigen::Vector3d::UnitZ();
  PointVec plane_ratios;
  double d_hat_m = 0.0;

  // What every planner needs: a valid camera, 4 to kMaxPoints points, finite input; for an unknown target
  // dhat* > 0, or a known target when `known_target_only` (the message then names `planner`).
  bool IsValid(bool known_target_only, const std::string& planner, std::string* error) const;

  int n_points() const {
    return target_known ? static_cast<int>(points_target.cols()) : static_cast<int>(desired_image_px.size() / 2);
  }
};

// Composable termination: wall time, iteration count, and an optional callback; whichever fires first.
struct Termination {
  double max_time_s = std::numeric_limits<double>::infinity();
  long max_iterations = std::numeric_limits<long>::max();
  std::function<bool()> cancel;  // returns true to stop

  // Starts the clock: a planner calls Start() on its copy once, then TimeUp() in its loop (wall time or the
  // cancel callback), and stops by itself at max_iterations of its own iteration count.
  void Start() { start_ = std::chrono::steady_clock::now(); }
  double ElapsedS() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
  bool TimeUp() const { return ElapsedS() > max_time_s || (cancel && cancel()); }

 private:
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

// How the closed loop uses a plan.
enum class ControlLaw {
  kTracking,       // the paper's law: e = Lhat^+ (s - s*(t)), Tc = -lambda e + Lhat^+ ds*/dt, Lhat on the plan
  kIbvsConstant,   // classical IBVS, constant reference s*, Tc = -lambda Lhat^+ (s - s*)
  kPbvs,           // classical PBVS: v = -lambda R^T t, w = -lambda theta u from the estimated pose
};
// Where classical IBVS evaluates Lhat.
enum class InteractionAt { kCurrent, kDesired, kMean };

const char* ToString(ControlLaw c);
const char* ToString(InteractionAt c);

struct PlanResult {
  Status status = Status::kPlanningFailed;
  std::string message;
  ControlLaw control = ControlLaw::kTracking;
  InteractionAt interaction = InteractionAt::kCurrent;  // classical IBVS only
  bool feed_forward = true;                             // tracking law: use the Lhat^+ ds*/dt term

  // The discrete path, one entry per pose k = 0..N-1 (empty for the unplanned controllers).
  std::vector<Vector6d> poses_Y;     // Y_k = [t_k ; theta-u_k], camera in F*
  Rows image_px;                     // planned s_k (estimated camera), one row [u1 v1 ... un vn] per pose
  Rows depths;                       // Z_k (known target) or rho_k (unknown target), one row of n per pose
  std::vector<Joints> joints;        // q_k by eq. (10), empty without a robot
  std::vector<Vector6d> force_attractive;  // per step: F_Y, F_s, F_q (before gamma, chi)
  std::vector<Vector6d> force_visibility;
  std::vector<Vector6d> force_joints;

  long iterations = 0;
  int escapes = 0;            // local-minimum escapes tried
  double plan_time_ms = 0.0;
  double final_distance = 0.0;  // ||Y_N|| at the end (0 when the goal was reached)

  bool IsSolutionUsable() const { return status == Status::kSuccess; }
  std::string BriefReport() const;
};

// Why the path of `plan` cannot drive a run of `problem`, or "" when it can: one row per pose in image_px (2n
// numbers each) and depths (n), and in poses_Y and joints (6 each) unless they are empty (image_line plans in the
// image only; a plan without a robot has no joints), all finite; a success for the tracking law has at least one
// pose. A run takes a planner's path only with this shape (pipeline/run.cc, DropMalformedPath): a
// plugin that returns rows of the wrong length or a NaN gets `planning_failed` (a failure keeps its status) with
// this message and no path, not a closed loop or metrics on garbage.
std::string MalformedPlan(const PlanningProblem& problem, const PlanResult& plan);

class Planner {
 public:
  virtual ~Planner() = default;
  virtual std::string name() const = 0;
  // Never throws; bad input comes back as kInvalidInput with a message.
  virtual PlanResult Solve(const PlanningProblem& problem, const Termination& termination) = 0;
};

using PlannerFactory = std::function<std::unique_ptr<Planner>(const Options&, std::string* error)>;

// What a planner promises, as data (the conformance suite checks each promise on every planner).
struct PlannerCapabilities {
  bool plans_path = true;          // returns a discrete path (false: an unplanned controller)
  bool keeps_visibility = true;    // a success keeps every planned point inside the image
  bool keeps_joint_limits = true;  // with an arm, a success keeps the planned joints within their limits
  bool deterministic = true;       // same input and options, same path (false for anytime planners that use
                                   // their whole time budget)
  bool unknown_target = true;      // accepts target_known = false (plans from the two images); false: such a
                                   // problem is refused with invalid_input
};

struct PlannerSpec {
  PlannerSpec(std::string name_in, std::string description_in, std::vector<std::string> option_keys_in,
              PlannerFactory factory_in, PlannerCapabilities capabilities_in = {})
      : name(std::move(name_in)), description(std::move(description_in)), option_keys(std::move(option_keys_in)),
        factory(std::move(factory_in)), capabilities(capabilities_in) {}
  // From the planner's option table (OptionTable::Info): the keys, and what `list planners --verbose` shows.
  // `retired`: keys no longer accepted, with what to use instead (OptionTable::retired()).
  static PlannerSpec WithOptions(std::string name_in, std::string description_in, std::vector<OptionInfo> options_in,
                                 PlannerFactory factory_in, PlannerCapabilities capabilities_in = {},
                                 std::vector<std::pair<std::string, std::string>> retired = {}) {
    std::vector<std::string> keys;
    for (const auto& o : options_in) keys.push_back(o.key);
    PlannerSpec s(std::move(name_in), std::move(description_in), std::move(keys), std::move(factory_in),
                  capabilities_in);
    s.options = std::move(options_in);
    s.retired_options = std::move(retired);
    return s;
  }
  // Why `key` is refused, one line: "planner 'N' has no option 'K' (accepted: ...)", or for a retired key
  // "planner 'N': option 'K': renamed ...".
  std::string NoOption(const std::string& key) const;
  std::string name;
  std::string description;               // one line, shown by `vsplan list planners --verbose`
  std::vector<std::string> option_keys;  // the options it accepts; others are rejected by name
  std::vector<OptionInfo> options;       // default, unit, bound and help of each (empty for a spec given keys only)
  std::vector<std::pair<std::string, std::string>> retired_options;  // old key -> what to use instead
  PlannerFactory factory;
  PlannerCapabilities capabilities;
};

class Registry {
 public:
  // False if the name is taken or empty.
  bool Add(PlannerSpec spec);
  const PlannerSpec* Find(const std::string& name) const;
  // nullptr with *error set for an unknown name, an unknown option or an invalid value.
  std::unique_ptr<Planner> Create(const std::string& name, const Options& options, std::string* error) const;
  std::vector<std::string> Names() const;  // sorted
  // The subset of `options` that planner `name` accepts (all of them for an unknown name): used when a run
  // swaps the scenario's planner for another one, so that shared keys (n_poses; alpha_px from potential_field to straight_line) carry over.
  Options AcceptedOptions(const std::string& name, const Options& options) const;

 private:
  std::vector<PlannerSpec> specs_;
};

// A registry value with every built-in planner (planners/register_all.cc), each with the capabilities its
// family declares where it registers it. The CLI builds one, adds the plugins' planners to it (LoadPlugin) and
// passes it down; nothing in the library holds a mutable registry.
Registry MakeBuiltinRegistry();
// One MakeBuiltinRegistry() built on first use and never changed: for code that loads no plugin (tests, the
// microbenchmarks).
const Registry& BuiltinRegistry();

}  // namespace vsplan
