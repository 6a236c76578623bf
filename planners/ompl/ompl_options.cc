// The OMPL family's options and specs (ompl_options.h): no OMPL header here.
#include "planners/ompl/ompl_options.h"

namespace vsplan::ompl_family {

const char* AlgorithmName(Algorithm a) {
  switch (a) {
    case Algorithm::kRRTConnect: return "ompl_rrtconnect";
    case Algorithm::kRRTstar: return "ompl_rrtstar";
    case Algorithm::kPRMstar: return "ompl_prmstar";
    case Algorithm::kBITstar: return "ompl_bitstar";
  }
  return "ompl";
}

// The image margin was called alpha_px, like potential_field's band; a swap carried one into the other.
constexpr const char* kAlphaPxRenamed =
    "renamed min_margin_px (a hard margin here; alpha_px is potential_field's repulsion band, docs/planner_options.md)";

const OptionTable<OmplOptions>& OmplOptions::Table() {
  using P = OmplOptions;
  static const OptionTable<P> table =
      OptionTable<P>()
          .Real("time_s", &P::time_s, Bound::Above(0), "s",
                "OMPL solve time (also cut by planner.max_time_s); RRTConnect stops at its first solution")
          .Integer("seed", &P::seed, Bound::AtLeast(1), "",
                   "ompl::RNG::setSeed before the space is built (OMPL ignores 0)")
          .Integer("iterations", &P::iterations, Bound::AtLeast(0), "evaluations",
                "deterministic search budget: evaluations of the termination condition (RRTConnect: one per "
                "iteration), also cut by planner.max_iterations; 0: none, time_s alone")
          .Real("range", &P::range, Bound::AtLeast(0), "state units",
                "RRT step (0: OMPL's default, 0.2 * maximum extent); the two RRTs only")
          .Choice("objective", &P::objective,
                  {{"length", Objective::kLength}, {"length_clearance", Objective::kLengthClearance}},
                  "path length, or length + clearance_weight * integral of 1 / (c + 0.05)")
          .Real("clearance_weight", &P::clearance_weight, Bound::AtLeast(0), "",
                "weight of the clearance term (length_clearance only)")
          .Flag("simplify", &P::simplify, "simplify the path before resampling")
          .Integer("n_poses", &P::n_poses, Bound::AtLeast(2), "poses", "the plan has n_poses + 1 poses")
          .Real("min_margin_px", &P::min_margin_px, Bound::Above(0), "px",
                "minimum distance of every point to the image border")
          .Real("joint_margin", &P::joint_margin, Bound::In(0, 0.5, false, true), "fraction of range",
                "removed from each joint's range at both ends (arm only)")
          .Real("box_margin", &P::box_margin, Bound::Above(0), "m or rad",
                "enlargement of the Y box on every axis (free flyer, unknown target)")
          .Real("min_jacobian_ratio", &P::min_jacobian_ratio, Bound::In(0, 1, false, true), "",
                "singularity threshold on |det J| / prod ||J_i|| (arm only)")
          .Retired("alpha_px", kAlphaPxRenamed);
  return table;
}

bool OmplOptions::IsValid(std::string* error) const { return Table().Check(*this, error); }

namespace {

// RRT*, PRM* and BIT* are anytime planners that use their whole time budget: the path depends on how many
// iterations fit in it, so they are not deterministic. RRTConnect stops at its first solution.
PlannerCapabilities Capabilities(Algorithm a) {
  PlannerCapabilities c;
  c.deterministic = a == Algorithm::kRRTConnect;
  return c;
}

void Add(Registry* registry, Algorithm a, const char* description, const std::function<PlannerFactory(Algorithm)>& factory) {
  registry->Add(PlannerSpec::WithOptions(AlgorithmName(a), description, OmplOptions::Table().Info(OmplOptions::Without(a)),
                                         factory(a), Capabilities(a), OmplOptions::Table().retired()));
}

}  // namespace

void AddSpecs(Registry* registry, const std::function<PlannerFactory(Algorithm)>& factory) {
  Add(registry, Algorithm::kRRTConnect,
      "OMPL RRTConnect in joint space (arm) or in Y (free camera); points kept min_margin_px inside the image", factory);
  Add(registry, Algorithm::kRRTstar, "OMPL RRT* (anytime, uses all of time_s), same spaces and constraints", factory);
  Add(registry, Algorithm::kPRMstar, "OMPL PRM* (anytime, uses all of time_s), same spaces and constraints", factory);
  Add(registry, Algorithm::kBITstar, "OMPL BIT* (anytime, uses all of time_s), same spaces and constraints", factory);
}

}  // namespace vsplan::ompl_family
