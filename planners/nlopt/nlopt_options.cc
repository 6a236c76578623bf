// The NLopt family's options and specs (nlopt_planners.h) without NLopt: compiled into the host, which
// declares the planners from them and loads their code, the module vsplan_nlopt, on first use (issue 13).
#include <string>
#include <vector>

#include "planners/nlopt/nlopt_planners.h"

namespace vsplan {

// The image margin was called alpha_px, like potential_field's band; a swap carried one into the other.
constexpr const char* kAlphaPxRenamed =
    "renamed min_margin_px (a hard margin here; alpha_px is potential_field's repulsion band, docs/planner_options.md)";

const OptionTable<NloptPlannerOptions>& NloptPlannerOptions::Table() {
  using P = NloptPlannerOptions;
  static const OptionTable<P> table =
      OptionTable<P>()
          .Integer("max_eval", &P::max_eval, Bound::AtLeast(1), "evaluations",
                   "NLopt objective evaluations over all rounds (also bounded by planner.max_iterations)")
          .Real("time_s", &P::time_s, Bound::Above(0), "s", "search time (also bounded by planner.max_time_s)")
          .Real("xtol_rel", &P::xtol_rel, Bound::In(0, 1, false, true), "", "NLopt relative tolerance on the variables")
          .Real("ftol_rel", &P::ftol_rel, Bound::In(0, 1, false, true), "",
                "NLopt relative tolerance on the cost (0: off): stop once a step improves it by less")
          .Integer("n_ctrl", &P::n_ctrl, Bound::In(2, 40, false, false), "control points",
                   "K, free B-spline control points per component of Y (6 K variables)")
          .Integer("n_samples", &P::n_samples, Bound::In(2, 2000, false, false), "samples",
                   "m, constraint samples along the path")
          .Choice("cost", &P::cost, {{"length", std::string("length")}, {"energy", std::string("energy")}},
                  "integral of ||dY/ds|| (length) or of ||dY/ds||^2 (energy)")
          .Real("min_margin_px", &P::min_margin_px, Bound::AtLeast(0), "px", "image margin, px")
          .Real("joint_margin", &P::joint_margin, Bound::In(0, 0.5, false, true), "fraction of range",
                "kept from each joint limit (arm only)")
          .Integer("n_poses", &P::n_poses, Bound::AtLeast(2), "poses", "the plan has n_poses + 1 poses")
          .Real("min_jacobian_ratio", &P::min_jacobian_ratio, Bound::In(0, 1, false, true), "",
                "singularity threshold on |det J| / prod ||J_i|| (arm only, as potential_field)")
          .Retired("alpha_px", kAlphaPxRenamed);
  return table;
}

bool NloptPlannerOptions::IsValid(std::string* error) const { return Table().Check(*this, error); }

std::vector<std::string> NloptPlannerOptions::Keys() { return Table().Keys(); }

bool NloptPlannerOptions::FromOptions(const Options& o, NloptPlannerOptions* out, std::string* error) {
  NloptPlannerOptions p;
  if (!Table().Read(o, &p, error)) return false;
  *out = p;
  return true;
}

const char* NloptAlgorithmName(NloptAlgorithm a) {
  switch (a) {
    case NloptAlgorithm::kSlsqp: return "nlopt_slsqp";
    case NloptAlgorithm::kCobyla: return "nlopt_cobyla";
  }
  return "nlopt";
}

void AddNloptSpecs(Registry* registry, const std::function<PlannerFactory(NloptAlgorithm)>& factory) {
  struct Entry {
    NloptAlgorithm a;
    const char* description;
  };
  const Entry entries[] = {
      {NloptAlgorithm::kSlsqp,
       "NLopt SLSQP trajectory optimisation: B-spline correction to the straight Y path, sampled image/joint "
       "constraints, finite-difference gradients"},
      {NloptAlgorithm::kCobyla,
       "NLopt COBYLA trajectory optimisation (derivative-free), same path model and constraints as nlopt_slsqp"},
  };
  for (const Entry& e : entries) {
    registry->Add(PlannerSpec::WithOptions(NloptAlgorithmName(e.a), e.description, NloptPlannerOptions::Table().Info(),
                                           factory(e.a), PlannerCapabilities{}, NloptPlannerOptions::Table().retired()));
  }
}

}  // namespace vsplan
