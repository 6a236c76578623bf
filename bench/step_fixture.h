// One potential-field step as the planner does it, shared by the microbenchmarks (bench/microbench.cc) and
// the instruction-count probe (bench/perf_probe.cc), so that both time exactly the same work.
#pragma once

#include <cstdlib>
#include <iostream>
#include <string>

#include "core/interaction.h"
#include "core/joint_path.h"
#include "core/scenario.h"
#include "pipeline/run.h"
#include "planners/potential_field/potential_field.h"

namespace vsplan {
namespace bench_fixture {

inline Scenario Load(const char* name) {
  Scenario sc;
  std::string error;
  const std::string path = std::string(VSPLAN_SOURCE_DIR) + "/bench/scenarios/paper/" + name + ".yaml";
  if (!LoadScenario(path, {}, &sc, &error)) {
    std::cerr << error << '\n';
    std::exit(2);
  }
  return sc;
}

// The joint_limits scenario with the influence distances widened so that both repulsions are non-zero at
// every pose. repulsion: 0 pseudo_inverse (the paper's), 1 gradient, 2 gradient_visibility; with_arm false
// drops the robot (the visibility force alone, no joint step).
struct StepFixture {
  Scenario sc;  // owns the robot that p.robot points to
  PlanningProblem p;
  PotentialFieldOptions opt;
  Vector6d Y0, Y;
  Joints q;
  ForceTerms ft;
  double eps = 0.0;
  StepFixture(int repulsion, bool with_arm) : sc(Load("joint_limits")), p(MakeProblem(sc)) {
    if (!with_arm) p.robot = nullptr;
    opt.repulsion = repulsion == 2   ? Repulsion::kGradientVisibility
                    : repulsion == 1 ? Repulsion::kGradient
                                     : Repulsion::kPseudoInverse;
    opt.alpha_px = 200.0;
    opt.joint_influence = 0.45;
    Y0 = PoseToY(p.desired_T_initial);
    Y = Y0;
    q = p.q_initial;
    eps = Y0.norm() / 500;
  }
  // The forces (projection, L, M, barrier gradients, pseudo-inverses or transposes, robot Jacobian), the
  // transition (1) and, with an arm, the joint path (10). Returns whether both potentials were active.
  bool Step() {
    ComputeForces(p, opt, Y, q, true, p.robot != nullptr, &ft);
    const Vector6d F = ft.attractive + ft.visibility + ft.joints;
    const Vector6d Yn = Y + eps * F / F.norm();
    Joints dq = Joints::Zero();
    if (p.robot != nullptr) {  // as the planner: J factored once (or reused), M(Y) from the forces' trigonometry
      const JacobianLu* lu = &ft.J_lu;
      if (!ft.has_J_lu) {
        lu_.Factor(ft.has_J ? ft.J_q : p.robot->CameraJacobian(q));
        lu = &lu_;
      }
      if (lu->WellConditioned(opt.min_jacobian_ratio)) dq = lu->Solve(ApplyM(ft.trig, ft.R, Yn - Y, 1.0));
    }
    sink_ += dq(0);
    const bool active = ft.V_s > 0.0 && (p.robot == nullptr || ft.V_q > 0.0);
    // Stay near the start so that every iteration does the same work.
    Y = Y0 + 1e-3 * (Yn - Y0);
    q = p.q_initial;
    return active;
  }
  double sink() const { return sink_; }

 private:
  double sink_ = 0.0;
  JacobianLu lu_;
};

}  // namespace bench_fixture
}  // namespace vsplan
