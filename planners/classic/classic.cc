#include "planners/classic/classic.h"

#include <memory>

#include "core/scaled_scene.h"

namespace vsplan {

namespace {

// Plans nothing: it returns the control law for the closed loop and an empty path.
class UnplannedController final : public Planner {
 public:
  UnplannedController(std::string name, ControlLaw law, InteractionAt at)
      : name_(std::move(name)), law_(law), at_(at) {}
  std::string name() const override { return name_; }
  PlanResult Solve(const PlanningProblem& problem, const Termination&) override {
    PlanResult r;
    r.control = law_;
    r.interaction = at_;
    r.feed_forward = false;
    if (problem.initial_image_px.size() == 0 || problem.initial_image_px.size() != problem.desired_image_px.size()) {
      r.status = Status::kInvalidInput;
      r.message = "initial and desired images must be given and of equal size";
      return r;
    }
    if (law_ == ControlLaw::kPbvs && !problem.target_known) {
      r.status = Status::kInvalidInput;
      r.message = "pbvs needs the target model (target.known: true)";
      return r;
    }
    r.status = Status::kSuccess;
    return r;
  }

 private:
  std::string name_;
  ControlLaw law_;
  InteractionAt at_;
};

// The paper's Fig. 10(c) reference: every point on the straight image segment from its measured initial to
// its measured desired position, depths interpolated linearly between the initial and desired depths (of the
// model for a known target, of the scaled reconstruction, rho dhat*, for an unknown one).
// Not always physically valid (the paper says so); it serves the robustness comparison.
class ImageLinePlanner final : public Planner {
 public:
  explicit ImageLinePlanner(int n_poses) : n_poses_(n_poses) {}
  std::string name() const override { return "image_line"; }
  PlanResult Solve(const PlanningProblem& p, const Termination& termination_in) override {
    Termination termination = termination_in;
    termination.Start();
    PlanResult r;
    r.control = ControlLaw::kTracking;
    const int n = p.n_points();
    if (n < 4 || p.initial_image_px.size() != 2 * n || p.desired_image_px.size() != 2 * n) {
      r.status = Status::kInvalidInput;
      r.message = "needs both images of at least 4 points";
      return r;
    }
    PointVec Zi, Zd;
    bool front = false;
    if (p.target_known) {
      const Pose iTo = p.desired_T_initial.Inverse() * p.desired_T_target;
      front = ProjectPoints(p.camera, iTo, p.points_target, nullptr, &Zi) &&
              ProjectPoints(p.camera, p.desired_T_target, p.points_target, nullptr, &Zd);
    } else {
      // Unknown target: the depths of the scaled reconstruction, rho_j dhat* by (19), at both ends.
      ScaledScene scene;
      ImageVec s;
      PointVec rho_i, rho_d;
      front = MakeScaledScene(p.camera, p.n_star, p.desired_image_px, p.plane_ratios, &scene) == EstimateStatus::kOk &&
              PredictImage(scene, p.initial_scaled.R, p.initial_scaled.t, &s, &rho_i) == EstimateStatus::kOk &&
              PredictImage(scene, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), &s, &rho_d) ==
                  EstimateStatus::kOk;
      Zi = rho_i * p.d_hat_m;
      Zd = rho_d * p.d_hat_m;
    }
    if (!front) {
      r.status = Status::kInvalidInput;
      r.message = "a target point is behind the initial or the desired camera";
      return r;
    }
    r.image_px.reserve(static_cast<size_t>(n_poses_) + 1, 2 * n);
    r.depths.reserve(static_cast<size_t>(n_poses_) + 1, n);
    for (int k = 0; k <= n_poses_; ++k) {
      if (k % 1024 == 0 && termination.TimeUp()) {
        r.iterations = k;
        r.status = Status::kTimeout;
        r.message = "time limit reached after " + std::to_string(k) + " of the " + std::to_string(n_poses_ + 1) + " samples";
        r.plan_time_ms = 1e3 * termination.ElapsedS();
        return r;
      }
      const double a = double(k) / n_poses_;
      r.image_px.push_back((1.0 - a) * p.initial_image_px + a * p.desired_image_px);
      r.depths.push_back((1.0 - a) * Zi + a * Zd);
    }
    r.iterations = n_poses_;
    r.status = Status::kSuccess;
    r.plan_time_ms = 1e3 * termination.ElapsedS();
    return r;
  }

 private:
  int n_poses_;
};

}  // namespace

namespace {

struct IbvsClassicOptions {
  InteractionAt interaction = InteractionAt::kCurrent;
  static const OptionTable<IbvsClassicOptions>& Table() {
    static const OptionTable<IbvsClassicOptions> table = OptionTable<IbvsClassicOptions>().Choice(
        "interaction", &IbvsClassicOptions::interaction,
        {{"current", InteractionAt::kCurrent}, {"desired", InteractionAt::kDesired}, {"mean", InteractionAt::kMean}},
        "where Lhat is evaluated: at the current image, the desired one, or their mean");
    return table;
  }
};

struct ImageLineOptions {
  int n_poses = 500;  // the plan has n_poses + 1 poses
  static const OptionTable<ImageLineOptions>& Table() {
    static const OptionTable<ImageLineOptions> table = OptionTable<ImageLineOptions>().Integer(
        "n_poses", &ImageLineOptions::n_poses, Bound::AtLeast(2), "poses", "the plan has n_poses + 1 poses");
    return table;
  }
};

// What the classical controllers and image_line promise: no path checked against the image or the joint limits;
// the controllers plan no path at all, pbvs needs the target model.
PlannerCapabilities Unconstrained() {
  PlannerCapabilities c;
  c.keeps_visibility = false;
  c.keeps_joint_limits = false;
  return c;
}
PlannerCapabilities Unplanned(bool unknown_target) {
  PlannerCapabilities c = Unconstrained();
  c.plans_path = false;
  c.unknown_target = unknown_target;
  return c;
}

}  // namespace

void RegisterClassic(Registry* registry) {
  registry->Add(PlannerSpec::WithOptions(
      "ibvs_classic",
      "Classical IBVS, constant reference: Tc = -lambda Lhat^+ (s - s*); option interaction = current|desired|mean",
      IbvsClassicOptions::Table().Info(),
      [](const Options& o, std::string* error) -> std::unique_ptr<Planner> {
        IbvsClassicOptions p;
        if (!IbvsClassicOptions::Table().Read(o, &p, error)) return nullptr;
        return std::make_unique<UnplannedController>("ibvs_classic", ControlLaw::kIbvsConstant, p.interaction);
      },
      Unplanned(true)));
  registry->Add(PlannerSpec::WithOptions(
      "image_line", "Straight image lines from the measured initial to the desired image (the paper's Fig. 10c)",
      ImageLineOptions::Table().Info(),
      [](const Options& o, std::string* error) -> std::unique_ptr<Planner> {
        ImageLineOptions p;
        if (!ImageLineOptions::Table().Read(o, &p, error)) return nullptr;
        return std::make_unique<ImageLinePlanner>(p.n_poses);
      },
      Unconstrained()));
  registry->Add(PlannerSpec::WithOptions(
      "pbvs", "Classical PBVS: v = -lambda R^T t, w = -lambda theta u, pose estimated from the current image", {},
      [](const Options&, std::string*) -> std::unique_ptr<Planner> {
        return std::make_unique<UnplannedController>("pbvs", ControlLaw::kPbvs, InteractionAt::kCurrent);
      },
      Unplanned(false)));
}

}  // namespace vsplan
