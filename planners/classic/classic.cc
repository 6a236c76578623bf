#include "planners/classic/classic.h"

#include <memory>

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
    r.status = Status::kSuccess;
    return r;
  }

 private:
  std::string name_;
  ControlLaw law_;
  InteractionAt at_;
};

}  // namespace

void RegisterClassic(Registry* registry) {
  registry->Add(PlannerSpec{
      "ibvs_classic",
      "Classical IBVS, constant reference: Tc = -lambda Lhat^+ (s - s*); option interaction = current|desired|mean",
      {"interaction"},
      [](const Options& o, std::string* error) -> std::unique_ptr<Planner> {
        std::string at;
        o.GetString("interaction", "current", &at);
        InteractionAt a;
        if (at == "current") a = InteractionAt::kCurrent;
        else if (at == "desired") a = InteractionAt::kDesired;
        else if (at == "mean") a = InteractionAt::kMean;
        else {
          *error = "option 'interaction': expected current, desired or mean, got '" + at + "'";
          return nullptr;
        }
        return std::make_unique<UnplannedController>("ibvs_classic", ControlLaw::kIbvsConstant, a);
      }});
  registry->Add(PlannerSpec{
      "pbvs", "Classical PBVS: v = -lambda R^T t, w = -lambda theta u, pose estimated from the current image", {},
      [](const Options&, std::string*) -> std::unique_ptr<Planner> {
        return std::make_unique<UnplannedController>("pbvs", ControlLaw::kPbvs, InteractionAt::kCurrent);
      }});
}

}  // namespace vsplan
