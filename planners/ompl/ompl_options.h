// The OMPL family without OMPL (issue 13): its options, planner names, descriptions and capabilities. The
// host's registry declares the four planners from these (planners/register_all.cc) and loads their code, the
// module vsplan_ompl (ompl_planners.cc, which alone includes OMPL), on the first Create() of one of them.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "core/options.h"
#include "core/planner.h"

namespace vsplan::ompl_family {

enum class Algorithm { kRRTConnect, kRRTstar, kPRMstar, kBITstar };
enum class Objective { kLength, kLengthClearance };

const char* AlgorithmName(Algorithm a);

// The keys, bounds and help of every field: Table() in ompl_options.cc (and docs/planner_options.md).
struct OmplOptions {
  Algorithm algorithm = Algorithm::kRRTConnect;  // not an option: one registered planner per algorithm
  double time_s = 1.0;               // s, wall clock (a safety cap when iterations > 0)
  int iterations = 0;                // evaluations of the termination condition (0: none, time_s alone)
  int seed = 1;                      // >= 1
  double range = 0.0;                // state units (0: OMPL's default)
  Objective objective = Objective::kLength;
  double clearance_weight = 0.1;     // length_clearance only
  bool simplify = true;
  int n_poses = 500;                 // the plan has n_poses + 1 poses
  double min_margin_px = 20.0;            // px, hard margin of every point to the image border
  double joint_margin = 0.02;        // fraction of each joint's range
  double box_margin = 0.5;           // m (translation) or rad (theta-u)
  double min_jacobian_ratio = 5e-3;  // |det J| / prod ||J_i||

  bool IsValid(std::string* error) const;
  // The keys that algorithm a does not have (range belongs to the two RRTs only).
  static std::vector<std::string> Without(Algorithm a) {
    if (a == Algorithm::kRRTConnect || a == Algorithm::kRRTstar) return {};
    return {"range"};
  }
  static const OptionTable<OmplOptions>& Table();
  static bool FromOptions(Algorithm a, const Options& o, OmplOptions* out, std::string* error) {
    OmplOptions p;
    p.algorithm = a;
    if (!Table().Read(o, &p, error)) return false;
    *out = p;
    return true;
  }
};

// Adds the four planners' specs to `registry`, the factory of each made by `factory(algorithm)`: the code
// itself in the module, a loader of the module in the host.
void AddSpecs(Registry* registry, const std::function<PlannerFactory(Algorithm)>& factory);

}  // namespace vsplan::ompl_family
