#include "planners/potential_field/potential_field.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <optional>
#include <random>
#include <sstream>
#include <utility>

#include <Eigen/LU>

#include "core/interaction.h"
#include "core/joint_path.h"

namespace vsplan {

const char* ToString(Repulsion r) {
  switch (r) {
    case Repulsion::kGradient: return "gradient";
    case Repulsion::kGradientVisibility: return "gradient_visibility";
    case Repulsion::kPseudoInverse: break;
  }
  return "pseudo_inverse";
}

bool FromString(const std::string& name, Repulsion* r) {
  if (name == "pseudo_inverse") {
    *r = Repulsion::kPseudoInverse;
  } else if (name == "gradient") {
    *r = Repulsion::kGradient;
  } else if (name == "gradient_visibility") {
    *r = Repulsion::kGradientVisibility;
  } else {
    return false;
  }
  return true;
}

const char* ToString(Escape e) {
  switch (e) {
    case Escape::kSwitchRepulsion: return "switch_repulsion";
    case Escape::kRandomWalk: return "random_walk";
    case Escape::kVirtualGoal: return "virtual_goal";
    case Escape::kHybridRrtConnect: return "hybrid_rrtconnect";
    case Escape::kRaiseGains: break;
  }
  return "raise_gains";
}

bool FromString(const std::string& name, Escape* e) {
  for (Escape c : {Escape::kRaiseGains, Escape::kSwitchRepulsion, Escape::kRandomWalk, Escape::kVirtualGoal,
                   Escape::kHybridRrtConnect}) {
    if (name == ToString(c)) {
      *e = c;
      return true;
    }
  }
  return false;
}

const char* ToString(Attraction a) {
  switch (a) {
    case Attraction::kPose: return "pose";
    case Attraction::kJoint: return "joint";
    case Attraction::kAuto: break;
  }
  return "auto";
}

bool FromString(const std::string& name, Attraction* a) {
  for (Attraction c : {Attraction::kAuto, Attraction::kPose, Attraction::kJoint}) {
    if (name == ToString(c)) {
      *a = c;
      return true;
    }
  }
  return false;
}

const char* ToString(Barrier b) { return b == Barrier::kProduct ? "product" : "per_feature"; }

bool FromString(const std::string& name, Barrier* b) {
  if (name == "product") {
    *b = Barrier::kProduct;
  } else if (name == "per_feature") {
    *b = Barrier::kPerFeature;
  } else {
    return false;
  }
  return true;
}

const OptionTable<PotentialFieldOptions>& PotentialFieldOptions::Table() {
  using P = PotentialFieldOptions;
  static const OptionTable<P> table =
      OptionTable<P>()
          .Choice("preset", &P::preset, {{"none", Preset::kNone}, {"paper", Preset::kPaper}},
                  "paper: repulsion pseudo_inverse, escape raise_gains, joint_fade_radius 0, attraction pose (the "
                  "paper's exact form), over any other value of these four; the other keys apply")
          .Real("gamma", &P::gamma, Bound::AtLeast(0), "", "weight of F_s in (7); 0 turns visibility off")
          .Real("chi", &P::chi, Bound::AtLeast(0), "", "weight of F_q in (7); 0 (or no robot) turns joints off")
          .Real("alpha_px", &P::alpha_px, Bound::Above(0), "px",
                "influence band of the image border: repulsion inside it, not a guaranteed margin")
          .Real("joint_influence", &P::joint_influence, Bound::In(0, 0.5, true, true), "fraction of range",
                "l_j / (q_max,j - q_min,j), the influence band of each joint limit")
          .Integer("n_poses", &P::n_poses, Bound::AtLeast(2), "poses", "eps = ||Y_0|| / n_poses")
          .Choice("barrier", &P::barrier, {{"product", Barrier::kProduct}, {"per_feature", Barrier::kPerFeature}},
                  "how the repulsive potentials combine their features")
          .Choice("repulsion", &P::repulsion,
                  {{"pseudo_inverse", Repulsion::kPseudoInverse},
                   {"gradient", Repulsion::kGradient},
                   {"gradient_visibility", Repulsion::kGradientVisibility}},
                  "how a repulsive potential becomes a force in Y")
          .Integer("stall_window", &P::stall_window, Bound::AtLeast(2), "steps", "stagnation window")
          .Real("stall_progress", &P::stall_progress, Bound::In(0, 1, true, true), "fraction",
                "minimum gain per window, in units of stall_window * eps")
          .Real("escape_factor", &P::escape_factor, Bound::AtLeast(1), "", "gamma, chi multiplier per escape")
          .Integer("max_escapes", &P::max_escapes, Bound::AtLeast(0), "escapes",
                   "stalls tolerated before local_minimum")
          .Choice("escape", &P::escape,
                  {{"raise_gains", Escape::kRaiseGains},
                   {"switch_repulsion", Escape::kSwitchRepulsion},
                   {"random_walk", Escape::kRandomWalk},
                   {"virtual_goal", Escape::kVirtualGoal},
                   {"hybrid_rrtconnect", Escape::kHybridRrtConnect}},
                  "what follows a stall (docs/potential_field.md, Stagnation and escape, Escapes)")
          .Integer("max_steps_factor", &P::max_steps_factor, Bound::AtLeast(1), "",
                   "step limit = max_steps_factor * n_poses")
          .Real("min_jacobian_ratio", &P::min_jacobian_ratio, Bound::In(0, 1, false, true), "",
                "|det J| / prod ||J_i|| below this ends the plan (a singular joint path)")
          .Integer("max_step_halvings", &P::max_step_halvings, Bound::AtLeast(0), "halvings",
                   "halvings tried per step")
          .Integer("escape_attempts", &P::escape_attempts, Bound::AtLeast(1), "attempts",
                   "random_walk walks / virtual_goal intermediate goals tried")
          .Real("escape_scale", &P::escape_scale, Bound::Above(0), "fraction of ||Y_stall||",
                "walk length, intermediate-goal offset")
          .Integer("seed", &P::seed, Bound::AtLeast(1), "", "seeds the escapes (with the problem) and ompl_rrtconnect")
          .Integer("hybrid_waypoints", &P::hybrid_waypoints, Bound::AtLeast(1), "waypoints",
                   "pieces of the sampled path re-smoothed by hybrid_rrtconnect")
          .Integer("hybrid_iterations", &P::hybrid_iterations, Bound::AtLeast(1), "evaluations",
                   "hybrid_rrtconnect's deterministic search budget (ompl_rrtconnect's option iterations)")
          .Real("hybrid_time_cap_s", &P::hybrid_time_cap_s, Bound::Above(0), "s",
                "wall-clock safety cap of that search (ompl_rrtconnect's time_s); reported when it fires")
          .Integer("hybrid_attempts", &P::hybrid_attempts, Bound::AtLeast(1), "searches",
                   "hybrid_rrtconnect's searches (seeds seed, seed + 7919, ...), each with hybrid_iterations, "
                   "until one gives a valid path")
          .Real("joint_fade_radius", &P::joint_fade_radius, Bound::AtLeast(0), "Y units (m, rad)",
                "joint-band fade radius (JointFade); 0 is off, the paper's")
          .Choice("attraction", &P::attraction,
                  {{"auto", Attraction::kAuto}, {"pose", Attraction::kPose}, {"joint", Attraction::kJoint}},
                  "pose: the paper's V_Y = ||Y||^2 / 2; joint: ||q' - q'*||^2 / 2 in the normalised joints (an arm "
                  "and a known target); auto: joint when the problem has both and chi > 0");
  return table;
}

bool PotentialFieldOptions::IsValid(std::string* error) const { return Table().Check(*this, error); }

std::vector<std::string> PotentialFieldOptions::Keys() { return Table().Keys(); }

PotentialFieldOptions PotentialFieldOptions::WithPreset(Preset preset) {
  PotentialFieldOptions p;
  p.preset = preset;
  if (preset == Preset::kPaper) {
    p.repulsion = Repulsion::kPseudoInverse;
    p.escape = Escape::kRaiseGains;
    p.joint_fade_radius = 0.0;
    p.attraction = Attraction::kPose;
  }
  return p;
}

bool PotentialFieldOptions::FromOptions(const Options& o, PotentialFieldOptions* out, std::string* error) {
  PotentialFieldOptions p;
  if (!Table().Read(o, &p, error)) return false;
  // The preset fixes its three values over whatever else gave them: options arrive merged from layers (a
  // scenario file's repulsion: gradient under a suite's or --set's preset: paper), and the preset is the
  // request of the layer on top. Every other key applies.
  if (p.preset != Preset::kNone) {
    const PotentialFieldOptions preset = WithPreset(p.preset);
    p.repulsion = preset.repulsion;
    p.escape = preset.escape;
    p.joint_fade_radius = preset.joint_fade_radius;
    p.attraction = preset.attraction;
  }
  *out = p;
  return true;
}

// ---------------------------------------------------------------------------------------------------------
// Barriers. Features are normalised so that the admissible box is |f_i| < 1 and the band |f_i| > b_i.
// In these units the paper's log term of (12)/(13), log prod (1 - f/f_max)(1 - f/f_min) with f_min = -1,
// f_max = 1, is sum_i log(1 - f_i^2), and its v is prod_i (f_i - b_i)(f_i + b_i) = prod_i (f_i^2 - b_i^2).
template <typename Vec>
double BarrierPotential(Barrier kind, const Vec& f, const Vec& b, Vec* grad) {
  const int n = static_cast<int>(f.size());
  grad->setZero(n);
  bool any_in_band = false;
  for (int i = 0; i < n; ++i) any_in_band = any_in_band || std::abs(f(i)) > b(i);
  if (!any_in_band) return 0.0;
  if (kind == Barrier::kPerFeature) {
    double V = 0.0;
    for (int i = 0; i < n; ++i) {
      if (std::abs(f(i)) <= b(i)) continue;
      const double w = f(i) * f(i) - b(i) * b(i);  // > 0 in the band
      const double g = 1.0 - f(i) * f(i);          // > 0 inside the image
      const double lg = std::log(g);
      V += -w * w * lg;
      (*grad)(i) = -2.0 * w * (2.0 * f(i)) * lg - w * w * (-2.0 * f(i) / g);
    }
    return V;
  }
  // Product form (the paper's): V = -v^2 log P. dv/df_i uses the product of the other factors (prefix and
  // suffix products, no division), so it stays finite when one factor is exactly zero.
  double logP = 0.0;
  for (int i = 0; i < n; ++i) logP += std::log(1.0 - f(i) * f(i));
  Vec prefix(n), suffix(n);
  double acc = 1.0;
  for (int i = 0; i < n; ++i) {
    prefix(i) = acc;
    acc *= f(i) * f(i) - b(i) * b(i);
  }
  const double v = acc;
  acc = 1.0;
  for (int i = n - 1; i >= 0; --i) {
    suffix(i) = acc;
    acc *= f(i) * f(i) - b(i) * b(i);
  }
  for (int i = 0; i < n; ++i) {
    const double dv = 2.0 * f(i) * prefix(i) * suffix(i);
    const double dlogP = -2.0 * f(i) / (1.0 - f(i) * f(i));
    (*grad)(i) = -2.0 * v * dv * logP - v * v * dlogP;
  }
  return -v * v * logP;
}

template double BarrierPotential<ImageVec>(Barrier, const ImageVec&, const ImageVec&, ImageVec*);
template double BarrierPotential<Vector6d>(Barrier, const Vector6d&, const Vector6d&, Vector6d*);

// ---------------------------------------------------------------------------------------------------------
void ComputeForces(const PlanningProblem& problem, const PotentialFieldOptions& opt, const Vector6d& Y,
                   const Joints& q, bool want_visibility, bool want_joints, ForceTerms* out,
                   const ScaledScene* scene) {
  const Camera& cam = problem.camera;
  const int n = problem.n_points();
  double scale = 1.0;  // translation scale of M: 1 (known target) or dhat* (eq. 20)
  // sin and cos of theta once, for the pose and for M (YToPose and MMatrix each would evaluate them).
  out->trig = ThetaUTrig(Y.tail<3>());
  out->R = out->trig.Rotation();
  const ThetaUTrig& trig = out->trig;
  const Eigen::Matrix3d& R = out->R;
  // Normalised coordinates of each point, kept from the projection (known target) so that L needs no
  // pixel -> normalised round trip.
  double xs[kMaxPoints], ys[kMaxPoints];
  if (scene == nullptr) {
    // ProjectPoints(cam, YToPose(Y)^{-1} * desired_T_target, ...) written out.
    const Pose cam_in_desired{R, Y.head<3>()};
    const Pose kTo = cam_in_desired.Inverse() * problem.desired_T_target;
    out->s_px.resize(2 * n);
    out->Z_m.resize(n);
    bool in_front = true;
    for (int j = 0; j < n; ++j) {
      const Eigen::Vector3d X = kTo.Apply(problem.points_target.col(j));
      if (X.z() <= 1e-6) in_front = false;  // ProjectPoints' min_depth_m
      const double x = X.x() / X.z(), y = X.y() / X.z();
      out->s_px(2 * j) = cam.au * x + cam.auv * y + cam.u0;
      out->s_px(2 * j + 1) = cam.av * y + cam.v0;
      out->Z_m(j) = X.z();
      xs[j] = x;
      ys[j] = y;
    }
    out->in_front = in_front;
  } else {
    // Unknown target: image by (22)-(24) at the scaled pose, depths Z = rho dhat* for L (eq. 21).
    scale = problem.d_hat_m;
    PointVec rho;
    out->in_front = PredictImage(*scene, R, Y.head<3>(), &out->s_px, &rho) == EstimateStatus::kOk;
    out->Z_m = rho * scale;
    for (int j = 0; j < n; ++j) {
      const Eigen::Vector2d m = cam.PixelToNormalised(out->s_px.segment<2>(2 * j));
      xs[j] = m.x();
      ys[j] = m.y();
    }
  }
  out->attractive = -Y;  // eq. (11): V_Y = 1/2 ||Y||^2
  out->visibility.setZero();
  out->joints.setZero();
  out->V_s = out->V_q = 0.0;
  out->ok = true;
  out->has_J = false;
  out->has_J_lu = false;

  // Normalised image coordinates f = (u - W/2) / (W/2), (v - H/2) / (H/2): the border is |f| = 1.
  const double hu = 0.5 * cam.width_px, hv = 0.5 * cam.height_px;
  const double ihu = 1.0 / hu, ihv = 1.0 / hv;
  ImageVec f(2 * n);
  bool inside = true;
  for (int j = 0; j < n; ++j) {
    f(2 * j) = (out->s_px(2 * j) - hu) * ihu;
    f(2 * j + 1) = (out->s_px(2 * j + 1) - hv) * ihv;
    inside = inside && std::abs(f(2 * j)) < 1.0 && std::abs(f(2 * j + 1)) < 1.0;
  }
  out->inside = inside;

  const bool need_M = (want_visibility || want_joints);
  if (!need_M) return;
  // M = blockdiag(s R^T, Jr) for the gradient forces, M^{-1} = blockdiag(R / s, Jr^{-1}) for the
  // pseudo-inverse ones, applied as their 3 x 3 blocks, each only when a force of that kind is asked for.
  const bool vis_gradient = opt.repulsion != Repulsion::kPseudoInverse;
  const bool joint_gradient = opt.repulsion == Repulsion::kGradient;
  const bool want_j = want_joints && problem.robot != nullptr;
  Eigen::Matrix3d Jr = Eigen::Matrix3d::Identity(), Jr_inv = Eigen::Matrix3d::Identity();
  if ((want_visibility && vis_gradient) || (want_j && joint_gradient)) Jr = trig.RightJacobian();
  if ((want_visibility && !vis_gradient) || (want_j && !joint_gradient)) Jr_inv = trig.RightJacobianInverse();
  auto minus_Mt = [&](const Vector6d& v) {  // -M^T v
    Vector6d r;
    r.head<3>() = -(scale * (R * v.head<3>()));
    r.tail<3>() = -(Jr.transpose() * v.tail<3>());
    return r;
  };
  auto minus_Minv = [&](const Vector6d& v) {  // -M^{-1} v
    Vector6d r;
    if (scale == 1.0) {  // known target: x / 1 = x, without the three divisions
      r.head<3>() = -(R * v.head<3>());
    } else {
      r.head<3>() = -((R * v.head<3>()) / scale);
    }
    r.tail<3>() = -(Jr_inv * v.tail<3>());
    return r;
  };

  if (want_visibility && out->in_front && out->inside) {
    ImageVec b(2 * n), grad(2 * n);
    const double bu = 1.0 - opt.alpha_px / hu, bv = 1.0 - opt.alpha_px / hv;  // band edges
    for (int j = 0; j < n; ++j) {
      b(2 * j) = bu;
      b(2 * j + 1) = bv;
    }
    out->V_s = BarrierPotential(opt.barrier, f, b, &grad);
    if (out->V_s > 0.0) {
      // F_s = -(L' M)^+ grad V_s = -M^{-1} L'^+ grad V_s (eq. 14), L' the interaction of f: the rows of
      // L (PointInteraction) divided by W/2 and H/2. L' is never stored: the pseudo-inverse needs only
      // L'^T L' and L'^T grad, the gradient force only L'^T grad, accumulated point by point.
      const double au = cam.au * ihu, auv = cam.auv * ihu, av = cam.av * ihv;  // a of L, divided by W/2, H/2
      // Without skew (a_uv = 0, the usual camera) l_u = au l0 and l_v = av l1 exactly, and l_u(1) = l_v(0) = 0:
      // the sums below skip those products (adding them added zeros: the same bits).
      const bool no_skew = cam.auv == 0.0;
      // The rows of the normalised point's interaction (PointInteraction), then L' = diag(1/hu, 1/hv) a Lm.
      // Element by element in scalars (the same operations as the row expressions au l0 + auv l1, av l1 and
      // Ltg += g l^T): built as Eigen rows they went through the stack and stalled the loads that followed.
      auto rows = [&](int j, double (&l0)[6], double (&l1)[6]) {
        const double x = xs[j], y = ys[j], iz = 1.0 / out->Z_m(j);
        const double xy = x * y;
        l0[0] = -iz, l0[1] = 0.0, l0[2] = x * iz, l0[3] = xy, l0[4] = -(1.0 + x * x), l0[5] = y;
        l1[0] = 0.0, l1[1] = -iz, l1[2] = y * iz, l1[3] = 1.0 + y * y, l1[4] = -xy, l1[5] = -x;
      };
      // Without skew: l_u = au l0 and l_v = av l1 straight from the scalars (the same products as au * l0[i]; a
      // vectorised product of the arrays just stored would load them in pairs and stall).
      auto rows_no_skew = [&](int j, double (&lu)[6], double (&lv)[6]) {
        const double x = xs[j], y = ys[j], iz = 1.0 / out->Z_m(j);
        const double xy = x * y;
        lu[0] = au * -iz, lu[1] = 0.0, lu[2] = au * (x * iz), lu[3] = au * xy, lu[4] = au * -(1.0 + x * x);
        lu[5] = au * y;
        lv[0] = 0.0, lv[1] = av * -iz, lv[2] = av * (y * iz), lv[3] = av * (1.0 + y * y), lv[4] = av * -xy;
        lv[5] = av * -x;
      };
      if (vis_gradient) {
        // F_s = -(L' M)^T grad V_s = -grad_Y V_s.
        // Scalars throughout (Eigen's paired loads of entries just stored one by one would stall).
        double Ltg_u[6] = {}, Ltg_v[6] = {};
        for (int j = 0; j < n; ++j) {
          const double gu = grad(2 * j), gv = grad(2 * j + 1);
          if (gu == 0.0 && gv == 0.0) continue;  // a point outside the band adds nothing
          double l0[6], l1[6];
          if (no_skew) {
            rows_no_skew(j, l0, l1);
            Ltg_u[0] += gu * l0[0];
            for (int i = 2; i < 6; ++i) Ltg_u[i] += gu * l0[i];
            for (int i = 1; i < 6; ++i) Ltg_v[i] += gv * l1[i];
          } else {
            rows(j, l0, l1);
            for (int i = 0; i < 6; ++i) {
              Ltg_u[i] += gu * (au * l0[i] + auv * l1[i]);
              Ltg_v[i] += gv * (av * l1[i]);
            }
          }
        }
        Vector6d Ltg;
        for (int i = 0; i < 6; ++i) Ltg(i) = Ltg_u[i] + Ltg_v[i];
        out->visibility = minus_Mt(Ltg);
      } else {
        NormalEquations ne;  // (zero-filled here only: 42 doubles)
        for (int j = 0; j < n; ++j) {
          const double gu = grad(2 * j), gv = grad(2 * j + 1);
          double l0[6], l1[6], l_u[6], l_v[6];
          if (no_skew) {
            rows_no_skew(j, l_u, l_v);
            ne.AddPointNoSkew(l_u, gu, l_v, gv);
          } else {
            rows(j, l0, l1);
            for (int i = 0; i < 6; ++i) {
              l_u[i] = au * l0[i] + auv * l1[i];
              l_v[i] = av * l1[i];
            }
            ne.Add(Eigen::Map<const NormalEquations::Row>(l_u), gu);
            ne.Add(Eigen::Map<const NormalEquations::Row>(l_v), gv);
          }
        }
        Vector6d x;
        if (ne.Solve(&x)) {
          out->visibility = minus_Minv(x);
        } else {
          out->ok = false;
        }
      }
    }
  }

  if (want_j) {
    const RobotModel& robot = *problem.robot;
    const Joints qn = robot.Normalise(q);
    const Vector6d b = Vector6d::Constant(1.0 - 2.0 * opt.joint_influence);
    bool inside_limits = true;
    for (int i = 0; i < 6; ++i) inside_limits = inside_limits && std::abs(qn(i)) < 1.0;
    if (inside_limits) {
      Vector6d grad;
      out->V_q = BarrierPotential(opt.barrier, qn, b, &grad);
      // An arm with a block-structured Jacobian (core/robot.h) gets J and its two 3 x 3 inverses here in every
      // case, for the joint step from this pose (cheaper than the 6 x 6 LU the step would do otherwise).
      const JacobianStructure structure = robot.jacobian_structure();
      const bool blocks = structure != JacobianStructure::kGeneral;
      if (out->V_q > 0.0 || blocks) {
        Eigen::Vector3d wrist_to_camera;
        robot.StepJacobian(q, &out->J_q, &wrist_to_camera);
        out->has_J = true;
        if (blocks || joint_gradient) {
          out->J_lu.Factor(out->J_q, structure, wrist_to_camera);
          out->has_J_lu = true;
        }
      }
      if (out->V_q > 0.0) {
        // F_q = -(dq'/dY)^+ grad V_q with dq'/dY = D J^{-1} M (eq. 12 in normalised joints q' = D q + c):
        // its inverse is M^{-1} J D^{-1}.
        const Vector6d D = robot.NormaliseScale();
        if (joint_gradient) {
          // F_q = -(D J^{-1} M)^T grad V_q = -M^T J^{-T} D grad V_q = -grad_Y V_q. The factor of J is kept for
          // the joint step from this pose.
          const Vector6d x = out->J_lu.SolveTransposed(grad.cwiseProduct(D));
          if (x.allFinite()) {
            out->joints = minus_Mt(x);
          } else {
            out->ok = false;
          }
        } else {
          out->joints = minus_Minv(out->J_q * grad.cwiseQuotient(D));
        }
      }
    } else {
      out->ok = false;
    }
  }
}

// ---------------------------------------------------------------------------------------------------------
// Joint step of eq. (10) (core/joint_path.h, shared with the other planner families).
bool JointStep(const Matrix6d& J, const Vector6d& Y, const Vector6d& dY, double min_ratio, Joints* dq,
               double translation_scale) {
  return JointPathStep(J, Y, dY, min_ratio, translation_scale, dq);
}

bool MakeProblemScene(const PlanningProblem& p, ScaledScene* scene, std::string* error) {
  std::string why;
  const EstimateStatus st = MakeScaledScene(p.camera, p.n_star, p.desired_image_px, p.plane_ratios, scene, &why);
  if (st != EstimateStatus::kOk) {
    if (error) *error = "unknown target: " + std::string(ToString(st)) + (why.empty() ? "" : ": " + why);
    return false;
  }
  return true;
}

// The joint-band fade, kept apart from the force kernel: Descend multiplies chi by it.
double JointFade(const PotentialFieldOptions& options, double distance_to_goal) {
  if (!(options.joint_fade_radius > 0.0)) return 1.0;
  return std::min(1.0, distance_to_goal / options.joint_fade_radius);
}

namespace {

// One leg of an escape: a descent from (Y, q) attracted to `goal`, with step eps, at most max_steps steps
// (-1: the usual limit).
struct DescentLeg {
  Vector6d Y = Vector6d::Zero();
  Joints q = Joints::Zero();
  Vector6d goal = Vector6d::Zero();
  double eps = 0.0;
  long max_steps = -1;
};

bool ValidateProblem(const PlanningProblem& p, std::string* why) {
  return p.IsValid(false, "potential_field", why);
}

}  // namespace

namespace {

// One descent with the given options, on a termination already started (an escape that plans again shares
// its clock). With a leg (the escapes), the descent starts at leg->Y, leg->q with the step leg->eps and is
// attracted to leg->goal instead of Y* = 0, for at most leg->max_steps steps.
PlanResult Descend(const PlanningProblem& problem, const Termination& termination,
                   const PotentialFieldOptions& options, const DescentLeg* leg = nullptr) {
  PlanResult r;
  r.control = ControlLaw::kTracking;
  std::string why;
  if (!ValidateProblem(problem, &why)) {
    r.status = Status::kInvalidInput;
    r.message = why;
    return r;
  }
  PotentialFieldOptions opt = options;  // a copy: alpha_px is capped at the goal image's margin below
  const bool use_vis = opt.gamma > 0.0;
  const bool use_joints = opt.chi > 0.0 && problem.robot != nullptr;
  const bool has_robot = problem.robot != nullptr;

  // Known target: Y = [t ; theta-u]; unknown target: the scaled state [t / d* ; theta-u] of (20).
  ScaledScene scene_storage;
  const ScaledScene* scene = nullptr;
  double scale = 1.0;
  if (!problem.target_known) {
    if (!MakeProblemScene(problem, &scene_storage, &why)) {
      r.status = Status::kInvalidInput;
      r.message = why;
      return r;
    }
    scene = &scene_storage;
    scale = problem.d_hat_m;
  }
  Vector6d Y = leg ? leg->Y : PoseToY(problem.target_known ? problem.desired_T_initial : problem.initial_scaled);
  const Vector6d goal = leg ? leg->goal : Vector6d::Zero();
  const double eps = leg ? leg->eps : Y.norm() / opt.n_poses;
  long max_steps = std::min<long>(termination.max_iterations, long(opt.max_steps_factor) * opt.n_poses);
  if (leg && leg->max_steps >= 0) max_steps = std::min(max_steps, leg->max_steps);
  // Room for the straight path and a quarter more (a path that goes round a border or a joint limit is longer;
  // beyond that the vectors grow geometrically): reserving for max_steps would make every plan touch, and
  // glibc give back, megabytes it never uses.
  const size_t cap = static_cast<size_t>(std::min<long>(max_steps, long(opt.n_poses) + opt.n_poses / 4)) + 2;
  r.poses_Y.reserve(cap);
  r.image_px.reserve(cap, 2 * problem.n_points());
  r.depths.reserve(cap, problem.n_points());
  r.force_attractive.reserve(cap);
  r.force_visibility.reserve(cap);
  r.force_joints.reserve(cap);
  if (has_robot) r.joints.reserve(cap);

  Joints q = leg ? leg->q : problem.q_initial;
  double gamma = opt.gamma, chi = opt.chi;
  // The forces at the current pose and at the candidate next one: two buffers whose roles swap at each
  // accepted step (no copy of the image, depths and Jacobian per pose).
  ForceTerms ft_buffers[2];
  ForceTerms* ftp = &ft_buffers[0];
  ForceTerms* fnextp = &ft_buffers[1];
  auto record = [&](const Vector6d& Yk, const Joints& qk, const ForceTerms& f) {
    r.poses_Y.push_back(Yk);
    r.image_px.push_back(f.s_px);
    r.depths.push_back(f.Z_m);
    r.force_attractive.push_back(f.attractive);
    r.force_visibility.push_back(f.visibility);
    r.force_joints.push_back(f.joints);
    if (has_robot) r.joints.push_back(qk);
  };
  auto finish = [&](Status s, std::string msg) {
    r.status = s;
    r.message = std::move(msg);
    r.final_distance = (r.poses_Y.empty() ? Y : r.poses_Y.back()).norm();
    r.plan_time_ms = 1e3 * termination.ElapsedS();
    return std::move(r);  // r is not used after finish: no copy of a large plan
  };

  if (!leg && Y.norm() <= kGoalToleranceY) {  // already at the goal: the problem is solved, one pose (Y* = 0)
    ComputeForces(problem, opt, Vector6d::Zero(), q, false, false, ftp, scene);
    record(Vector6d::Zero(), q, *ftp);
    std::ostringstream os;
    os << "initial pose is the desired pose (||Y|| = " << Y.norm() << " <= " << kGoalToleranceY << ")";
    return finish(Status::kSuccess, os.str());
  }
  // A point of the goal image inside the repulsion band would push the path away from the goal for ever (the
  // attraction vanishes there, the repulsion does not): the band is narrowed to the goal image's margin, so the
  // goal is outside it and the total force vanishes only there.
  std::string note;
  if (use_vis) {
    ForceTerms goal;
    ComputeForces(problem, opt, Vector6d::Zero(), q, false, false, &goal, scene);
    const double goal_margin_px = problem.camera.MinMarginPx(goal.s_px);
    if (goal.in_front && goal_margin_px > 0.0 && goal_margin_px < opt.alpha_px) {
      std::ostringstream os;
      os << "alpha_px lowered from " << opt.alpha_px << " to " << goal_margin_px
         << " px, the margin of the desired image";
      note = os.str();
      opt.alpha_px = goal_margin_px;
    }
  }

  ComputeForces(problem, opt, Y, q, use_vis, use_joints, ftp, scene);
  if (use_vis && !(ftp->in_front && ftp->inside)) {
    record(Y, q, *ftp);
    return finish(Status::kInvalidInput, "a target point is outside the initial image or behind the camera");
  }
  double best = (Y - goal).norm();
  double window_start_best = best;
  JacobianLu lu_storage;  // the joint step's factor when the joint force did not factor J
  long window_start = 0;

  for (long k = 0;; ++k) {
    const ForceTerms& ft = *ftp;
    record(Y, q, ft);
    r.iterations = k;
    if ((Y - goal).norm() <= eps * (1.0 + 1e-9)) {
      // Last step: reach Y* = 0 (or the leg's goal) exactly (a step no longer than eps).
      const Vector6d dY = goal - Y;
      Joints dq = Joints::Zero();
      if (has_robot && !(ft.has_J_lu ? JointPathStep(ft.J_lu, Y, dY, opt.min_jacobian_ratio, scale, &dq)
                                     : JointStep(ft.has_J ? ft.J_q : problem.robot->CameraJacobian(q), Y, dY,
                                                 opt.min_jacobian_ratio, &dq, scale))) {
        return finish(Status::kPlanningFailed, "the joint path meets a singularity of the arm");
      }
      q += dq;
      Y = goal;
      if (leg) {  // an intermediate goal is checked as any other step
        ComputeForces(problem, opt, Y, q, use_vis, use_joints, fnextp, scene);
        if ((use_vis && !(fnextp->in_front && fnextp->inside)) || (use_joints && !fnextp->ok)) {
          return finish(Status::kPlanningFailed, "the leg's goal is outside the image or the joint ranges");
        }
      } else {
        ComputeForces(problem, opt, Y, q, false, false, fnextp, scene);
      }
      record(Y, q, *fnextp);
      r.iterations = k + 1;
      return finish(Status::kSuccess, note);
    }
    if (k >= max_steps) {
      return finish(Status::kNotConverged, "iteration limit " + std::to_string(max_steps) + " reached at ||Y|| = " +
                                               std::to_string(Y.norm()));
    }
    if (termination.TimeUp()) return finish(Status::kTimeout, "time limit reached");

    Vector6d F = ft.attractive + goal + gamma * ft.visibility +
                 chi * JointFade(opt, (Y - goal).norm()) * ft.joints;  // eq. (7); attraction to the goal
    const double Fn = F.norm();
    if (!(Fn > 1e-12) || !ft.ok) {
      if (!ft.ok) return finish(Status::kPlanningFailed, "rank-deficient interaction matrix or a joint beyond its limit");
      return finish(Status::kLocalMinimum, "total force vanished at ||Y|| = " + std::to_string(Y.norm()));
    }
    // Transition (1), with the step halved while it would take a point out of the image.
    double step = eps;
    Vector6d Ynext;
    Joints qnext = q;
    ForceTerms& fnext = *fnextp;
    bool accepted = false;
    // Joint path (10): q_{k+1} = q_k + J^{-1}(q_k) M(Y_k) (Y_{k+1} - Y_k), J factored once for every halving
    // (and not again when the joint force already did), M(Y_k) from one evaluation of the pose's trigonometry.
    const JacobianLu* lu = nullptr;  // the joint force's factor, or this step's (no copy of either)
    if (has_robot) {
      if (ft.has_J_lu) {
        lu = &ft.J_lu;
      } else {
        lu_storage.Factor(ft.has_J ? ft.J_q : problem.robot->CameraJacobian(q));
        lu = &lu_storage;
      }
      if (!lu->WellConditioned(opt.min_jacobian_ratio)) {
        return finish(Status::kPlanningFailed, "the joint path meets a singularity of the arm at ||Y|| = " +
                                                   std::to_string(Y.norm()));
      }
    }
    for (int h = 0; h <= opt.max_step_halvings; ++h, step *= 0.5) {
      Ynext = Y + step * F / Fn;
      if (has_robot) qnext = q + lu->Solve(ApplyM(ft.trig, ft.R, Ynext - Y, scale));
      ComputeForces(problem, opt, Ynext, qnext, use_vis, use_joints, &fnext, scene);
      const bool image_ok = !use_vis || (fnext.in_front && fnext.inside);
      const bool joints_ok = !use_joints || fnext.ok;  // ok is false once a joint is at or beyond its limit
      if (image_ok && joints_ok) {
        accepted = true;
        break;
      }
    }
    if (!accepted) return finish(Status::kPlanningFailed, "no step keeps every point inside the image and every joint within its limits");
    Y = Ynext;
    q = qnext;
    std::swap(ftp, fnextp);

    // Stagnation: over a window, the best ||Y|| must drop by a fraction of what free motion would give.
    best = std::min(best, (Y - goal).norm());
    if (k + 1 - window_start >= opt.stall_window) {
      const double gained = window_start_best - best;
      if (gained < opt.stall_progress * opt.stall_window * eps) {
        if (r.escapes >= opt.max_escapes || (use_vis == false && use_joints == false)) {
          return finish(Status::kLocalMinimum, "no progress over " + std::to_string(opt.stall_window) +
                                                   " steps at ||Y|| = " + std::to_string(Y.norm()) + " after " +
                                                   std::to_string(r.escapes) + " escapes");
        }
        // The paper's escape: raise gamma and chi.
        ++r.escapes;
        gamma *= opt.escape_factor;
        chi *= opt.escape_factor;
      }
      window_start = k + 1;
      window_start_best = best;
    }
  }
}

}  // namespace

namespace {

// SplitMix64: the escapes' generator, seeded by the option `seed` and the bits of the problem's start, so that
// a case always gives the same plan whatever ran before it.
class EscapeRng {
 public:
  EscapeRng(int seed, const PlanningProblem& problem) : state_(0x9e3779b97f4a7c15ULL * std::uint64_t(seed)) {
    const Vector6d Y0 = PoseToY(problem.target_known ? problem.desired_T_initial : problem.initial_scaled);
    for (int i = 0; i < 6; ++i) {
      std::uint64_t bits;
      std::memcpy(&bits, &Y0(i), sizeof bits);
      state_ ^= bits;
      Next();
    }
  }
  std::uint64_t Next() {
    std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  double Unit() { return double(Next() >> 11) * 0x1.0p-53; }  // [0, 1)
  double Normal() {  // Box-Muller
    const double u = 1.0 - Unit(), v = Unit();
    return std::sqrt(-2.0 * std::log(u)) * std::cos(6.283185307179586 * v);
  }
  Vector6d Direction() {
    Vector6d d;
    do {
      for (int i = 0; i < 6; ++i) d(i) = Normal();
    } while (!(d.norm() > 1e-9));
    return d.normalized();
  }

 private:
  std::uint64_t state_;
};

bool Escapable(Status s) {
  return s == Status::kLocalMinimum || s == Status::kNotConverged || s == Status::kPlanningFailed;
}

// The plan cut after its pose nearest the goal (a stall dithers about its minimum; what comes after adds
// nothing). Every kept pose passed the step checks.
void CutAtBest(PlanResult* r) {
  if (r->poses_Y.empty()) return;
  size_t best = 0;
  for (size_t k = 1; k < r->poses_Y.size(); ++k) {
    if (r->poses_Y[k].norm() < r->poses_Y[best].norm()) best = k;
  }
  const size_t n = best + 1;
  r->poses_Y.resize(n);
  if (r->image_px.size() > n) r->image_px.resize(n);
  if (r->depths.size() > n) r->depths.resize(n);
  if (r->joints.size() > n) r->joints.resize(n);
  if (r->force_attractive.size() > n) r->force_attractive.resize(n);
  if (r->force_visibility.size() > n) r->force_visibility.resize(n);
  if (r->force_joints.size() > n) r->force_joints.resize(n);
  r->final_distance = r->poses_Y.back().norm();
}

// `tail` continues `head` from its last pose (tail's first pose is that pose, dropped). Status and message are
// tail's.
PlanResult Join(PlanResult head, const PlanResult& tail) {  // head by value: a moved-in path grows in place
  PlanResult r = std::move(head);
  auto append = [](auto* to, const auto& from) {
    if (from.size() > 1) to->insert(to->end(), from.begin() + 1, from.end());
  };
  append(&r.poses_Y, tail.poses_Y);
  r.image_px.append(tail.image_px, 1);
  r.depths.append(tail.depths, 1);
  append(&r.joints, tail.joints);
  append(&r.force_attractive, tail.force_attractive);
  append(&r.force_visibility, tail.force_visibility);
  append(&r.force_joints, tail.force_joints);
  r.status = tail.status;
  r.message = tail.message;
  r.iterations += tail.iterations;
  r.escapes += tail.escapes;
  r.final_distance = r.poses_Y.empty() ? tail.final_distance : r.poses_Y.back().norm();
  return r;
}

DescentLeg LegFrom(const PlanResult& from, const PlanningProblem& problem, double eps, const Vector6d& goal,
                   long max_steps = -1) {
  DescentLeg leg;
  leg.Y = from.poses_Y.back();
  leg.q = from.joints.empty() ? problem.q_initial : from.joints.back();
  leg.goal = goal;
  leg.eps = eps;
  leg.max_steps = max_steps;
  return leg;
}

std::string Fmt(double x) {
  std::ostringstream os;
  os << x;
  return os.str();
}

// Escape switch_repulsion: the pseudo-inverse force is not the gradient of any potential and can stall away
// from the goal where the gradient of V_Y + gamma V_s + chi V_q still points somewhere; the stalled path is
// dropped and the whole plan is made again with the gradient form (every step of it is checked as any other: a
// success keeps every point inside the image and every joint within its limits).
PlanResult SwitchRepulsion(const PlanningProblem& problem, const Termination& termination,
                           const PotentialFieldOptions& options, const PlanResult& first) {
  PotentialFieldOptions other = options;
  other.repulsion = Repulsion::kGradient;
  PlanResult second = Descend(problem, termination, other);
  second.escapes += first.escapes + 1;
  second.iterations += first.iterations;
  std::ostringstream os;
  os << "route: repulsion gradient (escape switch_repulsion after " << ToString(options.repulsion)
     << " ended in local_minimum: " << first.message << ")";
  if (!second.message.empty()) os << "; " << second.message;
  second.message = os.str();
  second.plan_time_ms = 1e3 * termination.ElapsedS();
  return second;
}

// What the escapes from a stalled first descent share (random_walk, virtual_goal, hybrid_rrtconnect).
struct EscapeRun {
  const PlanningProblem& problem;
  const Termination& termination_in;  // the caller's: the sampling planner gets what is left of it
  const Termination& termination;     // started by Solve, shared by every descent
  const PotentialFieldOptions& options;
  PlanResult& first;  // the stalled first descent (Solve's, taken over by an escape that returns it)
  Vector6d Y0;              // the start
  double eps;               // the step of every leg
  std::string why;          // how the first descent ended, quoted by every message

  // r with `route` before its message and the time spent so far.
  PlanResult Done(PlanResult r, const std::string& route) const {
    r.message = route + (r.message.empty() ? "" : "; " + r.message);
    r.plan_time_ms = 1e3 * termination.ElapsedS();
    return r;
  }
};

// hybrid_rrtconnect: the sampling planner's margins, loosened to the start's own (it refuses a point nearer
// than its alpha_px to the border, a joint nearer than joint_margin to a limit), which the descent does not
// need.
struct SamplingMargins {
  double alpha_px = 0.0;
  double joint_margin = 0.0;
};

SamplingMargins HybridMargins(const PlanningProblem& problem, const PotentialFieldOptions& options) {
  double margin_px = problem.camera.MinMarginPx(problem.initial_image_px);
  margin_px = std::min(margin_px, problem.camera.MinMarginPx(problem.desired_image_px));
  SamplingMargins m;
  m.alpha_px = std::max(1e-3, std::min(options.alpha_px, 0.9 * margin_px));
  m.joint_margin =
      problem.robot ? std::max(0.0, std::min(0.02, 0.9 * problem.robot->MinJointMargin(problem.q_initial))) : 0.0;
  return m;
}

// The seed of search `attempt` (0-based) of hybrid_rrtconnect: seed, seed + 7919, ... in OMPL's [1, 2^31 - 1).
int AttemptSeed(int seed, int attempt) {
  const long long s = (static_cast<long long>(seed) - 1 + 7919LL * attempt) % 2147483646LL;
  return static_cast<int>(1 + s);
}

// hybrid_rrtconnect: a sampled path from the start by ompl_rrtconnect (from the registry), in the time left:
// up to hybrid_attempts searches, each with its own seed and hybrid_iterations, until one gives a valid path
// (a search that did not run, e.g. no goal configuration, is not repeated). Returns the escape's result when it
// ends here (no sampling planner, or no sampled path), else nothing, with the path in *sampled and the attempt
// (1-based) in *attempt.
std::optional<PlanResult> SamplePath(const EscapeRun& run, const Registry* registry, const SamplingMargins& m,
                                     PlanResult* sampled, int* attempt) {
  const PlannerSpec* spec = registry ? registry->Find("ompl_rrtconnect") : nullptr;
  if (spec == nullptr) {
    return run.Done(run.first, "hybrid_rrtconnect: no ompl_rrtconnect in the registry after " + run.why);
  }
  std::string failures;
  for (int a = 0; a < run.options.hybrid_attempts; ++a) {
    Options o;
    o.Set("n_poses", std::to_string(run.options.n_poses));
    o.Set("seed", std::to_string(AttemptSeed(run.options.seed, a)));
    // The search's budget is its iteration count (the same plan whatever the machine's load); the clock is
    // only a safety cap, and ompl_rrtconnect's message says which of the two stopped it.
    o.Set("iterations", std::to_string(run.options.hybrid_iterations));
    o.Set("time_s", Fmt(run.options.hybrid_time_cap_s));
    o.Set("min_margin_px", Fmt(m.alpha_px));  // the sampling planner's hard margin (docs/planner_options.md)
    if (run.problem.robot != nullptr) o.Set("joint_margin", Fmt(m.joint_margin));
    std::string error;
    std::unique_ptr<Planner> rrt = registry->Create("ompl_rrtconnect", o, &error);
    if (!rrt) return run.Done(run.first, "hybrid_rrtconnect: " + error);
    Termination rest = run.termination_in;
    rest.max_time_s = run.termination_in.max_time_s - run.termination.ElapsedS();
    *sampled = rrt->Solve(run.problem, rest);
    *attempt = a + 1;
    if (sampled->status == Status::kSuccess && sampled->poses_Y.size() >= 2) return std::nullopt;
    failures += (a ? "; " : "") + std::string(ToString(sampled->status)) + " (" + sampled->message + ")";
    const bool searched = sampled->iterations > 0;
    if (!searched || sampled->status == Status::kInvalidInput || run.termination.TimeUp()) break;
  }
  run.first.message = "hybrid_rrtconnect: ompl_rrtconnect ended in " + failures + " after " + run.why;
  run.first.plan_time_ms = 1e3 * run.termination.ElapsedS();
  return std::move(run.first);
}

// Re-smoothing: descents from waypoint to waypoint (the last one is Y* = 0), from the start, with the
// repulsion bands inside the sampled path's clearance (half its alpha_px and joint_margin): the sampled path
// runs inside the planner's own bands, where their repulsion would push the descent off it. Returns true with
// the joined path in *path, or false with the leg that failed in *stop.
bool Resmooth(const EscapeRun& run, const PlanResult& sampled, const SamplingMargins& margins, PlanResult* path,
              std::string* stop) {
  PotentialFieldOptions smooth_opt = run.options;
  smooth_opt.alpha_px = 0.5 * margins.alpha_px;
  smooth_opt.joint_influence = std::max(1e-3, 0.5 * margins.joint_margin);
  // The waypoints split the sampled path into hybrid_waypoints pieces of equal length in Y (a joint-space
  // path, equally spaced in the joints, can make long excursions in Y between two of its poses).
  const size_t n = sampled.poses_Y.size();
  std::vector<double> arc(n, 0.0);
  for (size_t k = 1; k < n; ++k) arc[k] = arc[k - 1] + (sampled.poses_Y[k] - sampled.poses_Y[k - 1]).norm();
  const int m = run.options.hybrid_waypoints;
  bool smooth = true;
  size_t idx = 0;
  for (int w = 1; w <= m && smooth; ++w) {
    while (idx + 1 < n && arc[idx] < arc[n - 1] * w / m) ++idx;
    const Vector6d goal = w == m ? Vector6d::Zero() : sampled.poses_Y[idx];
    PlanResult leg;
    if (w == 1) {
      DescentLeg l;
      l.Y = run.Y0;
      l.q = run.problem.q_initial;
      l.goal = goal;
      l.eps = run.eps;
      leg = Descend(run.problem, run.termination, smooth_opt, &l);
      *path = leg;
    } else {
      const DescentLeg l = LegFrom(*path, run.problem, run.eps, goal);
      leg = Descend(run.problem, run.termination, smooth_opt, &l);
      *path = Join(std::move(*path), leg);  // appended in place: no copy of the path per leg
    }
    if (leg.status != Status::kSuccess) {
      smooth = false;
      *stop = "leg " + std::to_string(w) + " ended in " + ToString(leg.status) + ": " + leg.message;
    }
  }
  return smooth;
}

// Escape hybrid_rrtconnect: a sampled path from the start, then potential-field descents through its
// waypoints; when one of them fails, the sampled path itself.
PlanResult HybridRrtConnect(const EscapeRun& run, const Registry* registry) {
  const SamplingMargins margins = HybridMargins(run.problem, run.options);
  PlanResult sampled;
  int attempt = 1;
  if (std::optional<PlanResult> ended = SamplePath(run, registry, margins, &sampled, &attempt)) return std::move(*ended);
  const std::string search = attempt > 1 ? " (search " + std::to_string(attempt) + ")" : "";
  PlanResult path;
  std::string stop;
  if (Resmooth(run, sampled, margins, &path, &stop)) {
    path.escapes = run.first.escapes + 1;
    path.message.clear();
    return run.Done(std::move(path), "route: hybrid_rrtconnect, the ompl_rrtconnect path" + search +
                          " re-smoothed by the potential field through " + std::to_string(run.options.hybrid_waypoints) + " waypoints (after " +
                          run.why + ")");
  }
  sampled.escapes = run.first.escapes + 1;
  sampled.message.clear();
  sampled.control = ControlLaw::kTracking;
  return run.Done(std::move(sampled), "route: hybrid_rrtconnect, the ompl_rrtconnect path" + search +
                                   " as sampled (re-smoothing stopped, " +
                               stop + ") (after " + run.why + ")");
}

// The intermediate goal W of attempt a from the stalled pose Ys, and the walk's step limit (-1: the usual).
// Returns false when virtual_goal drew a direction along Ys (the attempt is skipped).
bool AttemptGoal(const EscapeRun& run, EscapeRng* rng, const Vector6d& Ys, int a, Vector6d* W, long* walk_steps) {
  const double d = std::max(Ys.norm(), run.eps);
  *walk_steps = -1;
  if (run.options.escape == Escape::kRandomWalk) {
    *W = Ys + run.options.escape_scale * d * rng->Direction();
    *walk_steps = run.options.n_poses / 2;
    return true;
  }
  Vector6d e = rng->Direction();
  if (Ys.norm() > 0.0) e -= e.dot(Ys) / Ys.squaredNorm() * Ys;
  if (!(e.norm() > 1e-9)) return false;
  *W = 0.5 * Ys + run.options.escape_scale * d * (1.0 + 0.5 * a) * e.normalized();
  return true;
}

// random_walk and virtual_goal after every attempt failed: the nearest stalled path (random_walk) or the first
// descent (virtual_goal), with the status and message of the failure.
PlanResult NoAttemptReached(const EscapeRun& run, const PlanResult& base) {
  const Escape escape = run.options.escape;
  PlanResult out = escape == Escape::kRandomWalk ? base : run.first;
  out.status = run.first.status == Status::kPlanningFailed && escape == Escape::kVirtualGoal ? run.first.status
                                                                                             : Status::kLocalMinimum;
  if (run.termination.TimeUp()) out.status = Status::kTimeout;
  out.escapes = run.first.escapes + run.options.escape_attempts;
  out.message = std::string(ToString(escape)) + ": no attempt of " + std::to_string(run.options.escape_attempts) +
                " reached the goal (nearest ||Y|| = " + Fmt(base.final_distance) + ") after " + run.why;
  out.plan_time_ms = 1e3 * run.termination.ElapsedS();
  return out;
}

// Escapes random_walk and virtual_goal: from the stalled path cut at its pose nearest the goal, a descent to
// an intermediate goal, then to Y* = 0, at most escape_attempts times.
PlanResult WalkOrVirtualGoal(const EscapeRun& run) {
  const Escape escape = run.options.escape;
  EscapeRng rng(run.options.seed, run.problem);
  PlanResult base = run.first;
  CutAtBest(&base);
  const PlanResult stalled = base;
  const char* name = ToString(escape);
  for (int a = 0; a < run.options.escape_attempts && !run.termination.TimeUp(); ++a) {
    const PlanResult& from = escape == Escape::kRandomWalk ? base : stalled;
    Vector6d W;
    long walk_steps = -1;
    if (!AttemptGoal(run, &rng, from.poses_Y.back(), a, &W, &walk_steps)) continue;
    const DescentLeg to_w = LegFrom(from, run.problem, run.eps, W, walk_steps);
    const PlanResult walk = Descend(run.problem, run.termination, run.options, &to_w);
    if (walk.status == Status::kInvalidInput || walk.status == Status::kTimeout) break;
    const PlanResult via = Join(from, walk);
    const DescentLeg to_goal = LegFrom(via, run.problem, run.eps, Vector6d::Zero());
    const PlanResult home = Descend(run.problem, run.termination, run.options, &to_goal);
    PlanResult joined = Join(via, home);
    joined.escapes = run.first.escapes + a + 1;
    if (home.status == Status::kSuccess) {
      std::ostringstream os;
      os << "route: " << name << ", attempt " << a + 1 << " (via Y = [" << W.transpose().format(
          Eigen::IOFormat(4, Eigen::DontAlignCols, " ", " ")) << "], after " << run.why << ")";
      joined.message.clear();
      return run.Done(joined, os.str());
    }
    if (escape == Escape::kRandomWalk) {
      CutAtBest(&joined);
      if (joined.final_distance < base.final_distance) base = joined;  // RPP keeps the lower minimum
    }
  }
  return NoAttemptReached(run, base);
}

}  // namespace

// ---------------------------------------------------------------------------------------------------------
// Joint-space attraction (docs/potential_field.md, "Joint-space attraction"): the state is x = q', attracted to
// x* by V_x = 1/2 ||x - x*||^2; the image barrier is mapped to x through ds = L' Tc, Tc = J dq, dq = D^{-1} dx
// (transposes only: the forces are minus one gradient), the joint barrier acts on x directly. The joint box is
// convex, so the attraction alone never leaves it; what remains is visibility and the arm's singularities.
void ComputeJointForces(const PlanningProblem& problem, const PotentialFieldOptions& opt, const Pose& desired_T_base,
                        const Joints& q, const Joints& x_goal, bool want_visibility, bool want_joints,
                        JointForceTerms* out) {
  const RobotModel& robot = *problem.robot;
  const Camera& cam = problem.camera;
  const int n = problem.n_points();
  const Joints x = robot.Normalise(q);
  Pose base_T_camera;
  robot.CameraPoseAndJacobian(q, &base_T_camera, &out->J);  // one recursion for the pose and J
  out->camera_in_desired = desired_T_base * base_T_camera;
  out->J_lu.Factor(out->J);
  const Pose kTo = out->camera_in_desired.Inverse() * problem.desired_T_target;
  out->s_px.resize(2 * n);
  out->Z_m.resize(n);
  double xs[kMaxPoints], ys[kMaxPoints];
  bool in_front = true;
  for (int j = 0; j < n; ++j) {
    const Eigen::Vector3d X = kTo.Apply(problem.points_target.col(j));
    if (X.z() <= 1e-6) in_front = false;  // ProjectPoints' min_depth_m, as ComputeForces
    const double u = X.x() / X.z(), v = X.y() / X.z();
    out->s_px(2 * j) = cam.au * u + cam.auv * v + cam.u0;
    out->s_px(2 * j + 1) = cam.av * v + cam.v0;
    out->Z_m(j) = X.z();
    xs[j] = u;
    ys[j] = v;
  }
  out->in_front = in_front;
  const double hu = 0.5 * cam.width_px, hv = 0.5 * cam.height_px;
  const double ihu = 1.0 / hu, ihv = 1.0 / hv;
  ImageVec f(2 * n);
  bool inside = true;
  for (int j = 0; j < n; ++j) {
    f(2 * j) = (out->s_px(2 * j) - hu) * ihu;
    f(2 * j + 1) = (out->s_px(2 * j + 1) - hv) * ihv;
    inside = inside && std::abs(f(2 * j)) < 1.0 && std::abs(f(2 * j + 1)) < 1.0;
  }
  out->inside = inside;
  bool within = true;
  for (int i = 0; i < 6; ++i) within = within && std::abs(x(i)) < 1.0;
  out->within_limits = within;
  out->attractive = -(x - x_goal);
  out->visibility.setZero();
  out->joints.setZero();
  out->V_s = out->V_q = 0.0;

  if (want_visibility && in_front && inside) {
    ImageVec b(2 * n), grad(2 * n);
    const double bu = 1.0 - opt.alpha_px / hu, bv = 1.0 - opt.alpha_px / hv;
    for (int j = 0; j < n; ++j) {
      b(2 * j) = bu;
      b(2 * j + 1) = bv;
    }
    out->V_s = BarrierPotential(opt.barrier, f, b, &grad);
    if (out->V_s > 0.0) {
      // g = L'^T grad_f V_s, the gradient of V_s in the camera twist (L' = the point interaction with its u rows
      // divided by W/2 and its v rows by H/2, as ComputeForces); then grad_x V_s = D^{-1} J^T g.
      Vector6d g = Vector6d::Zero();
      const double au = cam.au * ihu, auv = cam.auv * ihu, av = cam.av * ihv;
      for (int j = 0; j < n; ++j) {
        const double gu = grad(2 * j), gv = grad(2 * j + 1);
        if (gu == 0.0 && gv == 0.0) continue;
        const double u = xs[j], v = ys[j], iz = 1.0 / out->Z_m(j), uv = u * v;
        const double l0[6] = {-iz, 0.0, u * iz, uv, -(1.0 + u * u), v};
        const double l1[6] = {0.0, -iz, v * iz, 1.0 + v * v, -uv, -u};
        for (int i = 0; i < 6; ++i) g(i) += gu * (au * l0[i] + auv * l1[i]) + gv * (av * l1[i]);
      }
      out->visibility = -(out->J.transpose() * g).cwiseQuotient(robot.NormaliseScale());
    }
  }
  if (want_joints && within) {
    const Vector6d b = Vector6d::Constant(1.0 - 2.0 * opt.joint_influence);
    Vector6d grad;
    out->V_q = BarrierPotential(opt.barrier, x, b, &grad);
    if (out->V_q > 0.0) out->joints = -grad;
  }
}

bool UsesJointAttraction(const PotentialFieldOptions& options, const PlanningProblem& problem) {
  if (problem.robot == nullptr || !problem.target_known) return false;
  if (options.attraction == Attraction::kJoint) return true;
  return options.attraction == Attraction::kAuto && options.chi > 0.0;
}

namespace {
int DetSign(const Matrix6d& J) {
  const double d = J.determinant();
  return d > 0.0 ? 1 : (d < 0.0 ? -1 : 0);
}

// A regular configuration (Hadamard ratio >= min_ratio) on the side `sign` of every singularity. det J changes sign
// only through 0: between two poses one step apart (at most eps = ||x_0 - x*|| / n_poses) the sign can differ
// only if the ratio falls from one end's value to 0 and rises to the other's within the step, a change of at
// least kSignCheckRatio when either end is above it; the determinant (a second LU, a fifth of a step's work) is
// computed only below it. Tested against the full check
// at every pose of every success (HardFamilies.JointAttractionNeverSucceedsOutsideTheImageOrTheJointRanges).
constexpr double kSignCheckRatio = 0.1;
bool RegularOnSide(const JointForceTerms& f, double min_ratio, int sign) {
  if (!f.J_lu.WellConditioned(min_ratio)) return false;
  return f.J_lu.WellConditioned(kSignCheckRatio) || DetSign(f.J) == sign;
}
}  // namespace

bool JointGoal(const PlanningProblem& problem, const PotentialFieldOptions& options, Joints* q_goal, std::string* why) {
  const RobotModel& robot = *problem.robot;
  const Joints lo = robot.q_min(), hi = robot.q_max();
  std::vector<Joints> seeds = {problem.q_initial, 0.5 * (lo + hi)};
  std::mt19937_64 rng(20020501);  // fixed, as ompl_rrtconnect's: the goal does not depend on the `seed` option
  for (int k = 0; k < 48; ++k) {
    Joints s;
    for (int i = 0; i < 6; ++i) s(i) = std::uniform_real_distribution<double>(lo(i), hi(i))(rng);
    seeds.push_back(s);
  }
  const int start_sign = DetSign(robot.CameraJacobian(problem.q_initial));
  int other_side = 0;
  for (const Joints& seed : seeds) {
    Joints q;
    if (!robot.InverseKinematics(problem.base_T_desired, seed, &q) || !(robot.MinJointMargin(q) > 0.0)) continue;
    const Matrix6d J = robot.CameraJacobian(q);
    if (!JacobianLu(J).WellConditioned(options.min_jacobian_ratio)) continue;
    if (DetSign(J) != start_sign) {
      ++other_side;
      continue;
    }
    // The same pose at q +- 2 pi k: the turn of each revolute joint nearest the start (a range wider than
    // 2 pi holds more than one).
    constexpr double kTwoPi = 6.283185307179586;
    for (int i = 0; i < 6; ++i) {
      if (robot.joints()[static_cast<size_t>(i)].type != JointType::kRevolute) continue;
      for (int k = -2; k <= 2; ++k) {
        const double c = q(i) + kTwoPi * k;
        if (c > lo(i) && c < hi(i) && std::abs(c - problem.q_initial(i)) < std::abs(q(i) - problem.q_initial(i))) {
          q(i) = c;
        }
      }
    }
    *q_goal = q;
    return true;
  }
  std::ostringstream os;
  os << "no inverse-kinematics solution of the desired pose inside the joint limits, regular and on the start's "
        "side of every singularity, from "
     << seeds.size() << " seeds";
  if (other_side > 0) os << " (" << other_side << " across a singularity)";
  *why = os.str();
  return false;
}

namespace {

// theta-u made continuous along a path, from its end backwards (PoseToY gives theta in [0, pi]; a path that
// turns through pi would jump to the opposite axis): the end keeps its value (Y* = 0 after a success).
void UnwrapThetaU(std::vector<Vector6d>* ys) {
  constexpr double kTwoPi = 6.283185307179586;
  for (size_t k = ys->size(); k-- > 1;) {
    const Eigen::Vector3d next = (*ys)[k].tail<3>();
    const Eigen::Vector3d tu = (*ys)[k - 1].tail<3>();
    const double th = tu.norm();
    if (th < 1e-9) continue;
    const Eigen::Vector3d axis = tu / th;
    Eigen::Vector3d best = tu;
    for (int turns = -2; turns <= 2; ++turns) {
      if (turns == 0) continue;
      const Eigen::Vector3d c = (th + kTwoPi * turns) * axis;
      if ((c - next).norm() < (best - next).norm()) best = c;
    }
    (*ys)[k - 1].tail<3>() = best;
  }
}

// The joint-space descent: transition (1) in x = q' with the step eps = ||x_0 - x*|| / n_poses, every step
// checked (every point in front and strictly inside the image, every joint strictly inside its range, the arm
// regular and on the start's side of every singularity) and halved while it is not; the stall test and the
// paper's gain raise as Descend. The plan has the camera poses Y_k = PoseToY(camera in F*), the images, the
// depths and q_k, so every check after planning applies unchanged; the forces it stores are in x units.
PlanResult DescendJoints(const PlanningProblem& problem, const Termination& termination,
                         const PotentialFieldOptions& options, const Joints* goal = nullptr) {
  PlanResult r;
  r.control = ControlLaw::kTracking;
  std::string why;
  if (!ValidateProblem(problem, &why)) {
    r.status = Status::kInvalidInput;
    r.message = why;
    return r;
  }
  const Vector6d Y0 = PoseToY(problem.desired_T_initial);
  if (Y0.norm() <= kGoalToleranceY) return Descend(problem, termination, options);  // the goal: one pose
  PotentialFieldOptions opt = options;
  const RobotModel& robot = *problem.robot;
  const bool use_vis = opt.gamma > 0.0, use_joints = opt.chi > 0.0;
  auto finish = [&](Status s, std::string msg) {
    UnwrapThetaU(&r.poses_Y);
    r.status = s;
    r.message = s == Status::kSuccess ? std::move(msg) : "attraction joint: " + msg;
    r.final_distance = r.poses_Y.empty() ? Y0.norm() : r.poses_Y.back().norm();
    r.plan_time_ms = 1e3 * termination.ElapsedS();
    return std::move(r);
  };
  Joints q_goal;
  if (goal != nullptr) {
    q_goal = *goal;
  } else if (!JointGoal(problem, opt, &q_goal, &why)) {
    return finish(Status::kPlanningFailed, why);
  }
  const Joints x_goal = robot.Normalise(q_goal);
  const Pose desired_T_base = problem.base_T_desired.Inverse();

  // Goals inside a band (as Descend): the band is narrowed so that the goal sits on its edge, where the barrier
  // and its gradient vanish, and the total force vanishes at the goal only.
  std::string note;
  ForceTerms goal_image;
  ComputeForces(problem, opt, Vector6d::Zero(), problem.q_initial, false, false, &goal_image);
  if (use_vis) {
    const double goal_margin_px = problem.camera.MinMarginPx(goal_image.s_px);
    if (goal_image.in_front && goal_margin_px > 0.0 && goal_margin_px < opt.alpha_px) {
      std::ostringstream os;
      os << "alpha_px lowered from " << opt.alpha_px << " to " << goal_margin_px
         << " px, the margin of the desired image; ";
      note += os.str();
      opt.alpha_px = goal_margin_px;
    }
  }
  const double goal_edge = x_goal.cwiseAbs().maxCoeff();
  if (use_joints && goal_edge > 1.0 - 2.0 * opt.joint_influence) {
    const double influence = 0.5 * (1.0 - goal_edge);
    std::ostringstream os;
    os << "joint_influence lowered from " << opt.joint_influence << " to " << influence
       << ", the margin of the goal configuration; ";
    note += os.str();
    opt.joint_influence = influence;
  }

  long max_steps = std::min<long>(termination.max_iterations, long(opt.max_steps_factor) * opt.n_poses);
  const size_t cap = static_cast<size_t>(std::min<long>(max_steps, long(opt.n_poses) + opt.n_poses / 4)) + 2;
  for (auto* v : {&r.poses_Y, &r.force_attractive, &r.force_visibility, &r.force_joints, &r.joints}) v->reserve(cap);
  r.image_px.reserve(cap, 2 * problem.n_points());
  r.depths.reserve(cap, problem.n_points());
  JointForceTerms buffers[2];
  JointForceTerms* ftp = &buffers[0];
  JointForceTerms* fnextp = &buffers[1];
  auto record = [&](const Joints& qk, const JointForceTerms& f) {
    r.poses_Y.push_back(PoseToY(f.camera_in_desired));
    r.image_px.push_back(f.s_px);
    r.depths.push_back(f.Z_m);
    r.force_attractive.push_back(f.attractive);
    r.force_visibility.push_back(f.visibility);
    r.force_joints.push_back(f.joints);
    r.joints.push_back(qk);
  };

  Joints q = problem.q_initial;
  ComputeJointForces(problem, opt, desired_T_base, q, x_goal, use_vis, use_joints, ftp);
  if (use_vis && !(ftp->in_front && ftp->inside)) {
    record(q, *ftp);
    return finish(Status::kInvalidInput, "a target point is outside the initial image or behind the camera");
  }
  if (!ftp->within_limits) {
    record(q, *ftp);
    return finish(Status::kPlanningFailed, "a joint is at or beyond its limit at the start");
  }
  if (!ftp->J_lu.WellConditioned(opt.min_jacobian_ratio)) {
    record(q, *ftp);
    return finish(Status::kPlanningFailed, "the arm is singular at the start");
  }
  const int start_sign = DetSign(ftp->J);
  Joints x = robot.Normalise(q);
  const double eps = (x - x_goal).norm() / opt.n_poses;
  const Vector6d D = robot.NormaliseScale();
  double gamma = opt.gamma, chi = opt.chi;
  // A step moves no image point by more than half the band (the poses are what the spline and the checks see:
  // a longer jump could zigzag across the band and the spline between two poses leave the image).
  const double max_step_px = 0.5 * opt.alpha_px;
  double best = (x - x_goal).norm();
  double window_start_best = best;
  long window_start = 0;
  double px_per_x = 0.0, accepted_moved_px = 0.0, window_travel = 0.0;
  for (long k = 0;; ++k) {
    const JointForceTerms& ft = *ftp;
    record(q, ft);
    r.iterations = k;
    if ((x - x_goal).norm() <= eps * (1.0 + 1e-9)) {
      // Last step: onto q* exactly, checked as any other; its pose is Y* = 0 (to the inverse kinematics'
      // 1e-10) and is recorded as such, with the desired image.
      ComputeJointForces(problem, opt, desired_T_base, q_goal, x_goal, use_vis, use_joints, fnextp);
      const bool ok = (!use_vis || (fnextp->in_front && fnextp->inside)) && fnextp->within_limits &&
                      RegularOnSide(*fnextp, opt.min_jacobian_ratio, start_sign);
      if (!ok) return finish(Status::kPlanningFailed, "the last step onto the goal configuration is not valid");
      const double residual = PoseToY(fnextp->camera_in_desired).norm();
      if (!(residual < 1e-8)) {
        return finish(Status::kPlanningFailed, "the goal configuration does not give the desired pose (||Y|| = " +
                                                   std::to_string(residual) + ")");
      }
      record(q_goal, *fnextp);
      r.poses_Y.back().setZero();
      r.image_px.mutable_back() = goal_image.s_px;
      r.depths.mutable_back() = goal_image.Z_m;
      r.iterations = k + 1;
      return finish(Status::kSuccess, "route: joint descent (attraction joint" +
                                          (note.empty() ? "" : "; " + note.substr(0, note.size() - 2)) + ")");
    }
    if (k >= max_steps) {
      return finish(Status::kNotConverged, "iteration limit " + std::to_string(max_steps) +
                                               " reached at ||q' - q'*|| = " + std::to_string((x - x_goal).norm()));
    }
    if (termination.TimeUp()) return finish(Status::kTimeout, "time limit reached");
    const Vector6d F = ft.attractive + gamma * ft.visibility + chi * ft.joints;
    const double Fn = F.norm();
    if (!(Fn > 1e-12)) {
      return finish(Status::kLocalMinimum,
                    "total force vanished at ||q' - q'*|| = " + std::to_string((x - x_goal).norm()));
    }
    // The image motion of the last step predicts this one's (px per unit of x): a step that would move a point
    // by more than max_step_px starts shorter, so that it is evaluated once.
    double step = px_per_x > 0.0 ? std::min(eps, 0.9 * max_step_px / px_per_x) : eps;
    Joints qnext = q;
    const char* refused = "";
    bool accepted = false;
    for (int h = 0; h <= opt.max_step_halvings; ++h, step *= 0.5) {
      qnext = q + (step / Fn) * F.cwiseQuotient(D);
      ComputeJointForces(problem, opt, desired_T_base, qnext, x_goal, use_vis, use_joints, fnextp);
      double moved_px = 0.0;
      for (int j = 0; j < problem.n_points(); ++j) {
        moved_px = std::max(moved_px, (fnextp->s_px.segment<2>(2 * j) - ft.s_px.segment<2>(2 * j)).norm());
      }
      if (use_vis && !(fnextp->in_front && fnextp->inside)) {
        refused = "a point would leave the image";
      } else if (moved_px > max_step_px && h < opt.max_step_halvings) {
        refused = "an image point would move too far";
        step *= 2.0 * std::max(0.05, 0.9 * max_step_px / moved_px);  // then halved by the loop
      } else if (!fnextp->within_limits) {
        refused = "a joint would leave its range";
      } else if (!RegularOnSide(*fnextp, opt.min_jacobian_ratio, start_sign)) {
        refused = "the joint path meets a singularity of the arm";
      } else {
        accepted = true;
        accepted_moved_px = moved_px;
        break;
      }
    }
    if (!accepted) {
      return finish(Status::kPlanningFailed, std::string("no step is valid (") + refused + ") at ||q' - q'*|| = " +
                                                 std::to_string((x - x_goal).norm()));
    }
    px_per_x = accepted_moved_px / step;
    window_travel += step;
    q = qnext;
    x = robot.Normalise(q);
    std::swap(ftp, fnextp);
    best = std::min(best, (x - x_goal).norm());
    if (k + 1 - window_start >= opt.stall_window) {
      const double gained = window_start_best - best;
      // Free motion would have gained the window's travel (its steps are shortened where the image moves fast).
      if (gained < opt.stall_progress * window_travel) {
        if (r.escapes >= opt.max_escapes || (!use_vis && !use_joints)) {
          return finish(Status::kLocalMinimum, "no progress over " + std::to_string(opt.stall_window) +
                                                   " steps at ||q' - q'*|| = " + std::to_string((x - x_goal).norm()) +
                                                   " after " + std::to_string(r.escapes) + " escapes");
        }
        ++r.escapes;
        gamma *= opt.escape_factor;
        chi *= opt.escape_factor;
      }
      window_start = k + 1;
      window_start_best = best;
      window_travel = 0.0;
    }
  }
}

// The same goal pose at other turns of the revolute joints whose range is wider than 2 pi (viper850's joints 4
// and 6): q* + 2 pi k inside the ranges, the nearest to q_initial (in x) first, at most kMaxGoalTurns.
constexpr int kMaxGoalTurns = 4;
std::vector<Joints> GoalTurns(const RobotModel& robot, const Joints& q_goal, const Joints& q_initial) {
  constexpr double kTwoPi = 6.283185307179586;
  const Joints lo = robot.q_min(), hi = robot.q_max();
  std::vector<Joints> out = {q_goal};
  for (int i = 0; i < 6; ++i) {
    if (robot.joints()[static_cast<size_t>(i)].type != JointType::kRevolute) continue;
    const size_t n = out.size();
    for (int k = -2; k <= 2; ++k) {
      const double c = q_goal(i) + kTwoPi * k;
      if (k == 0 || !(c > lo(i) && c < hi(i))) continue;
      for (size_t m = 0; m < n; ++m) {
        Joints q = out[m];
        q(i) = c;
        out.push_back(q);
      }
    }
  }
  const Joints x0 = robot.Normalise(q_initial);
  std::stable_sort(out.begin(), out.end(), [&](const Joints& a, const Joints& b) {
    return (robot.Normalise(a) - x0).squaredNorm() < (robot.Normalise(b) - x0).squaredNorm();
  });
  if (out.size() > static_cast<size_t>(kMaxGoalTurns)) out.resize(kMaxGoalTurns);
  return out;
}

// The joint descent towards q* and, when it fails (a stall, a singularity), towards the other turns of q*
// (GoalTurns): a turn of the forearm roll undone by the flange roll is a motion the camera hardly sees. The
// first descent's failure is what an escape then starts from.
PlanResult PlanJoints(const PlanningProblem& problem, const Termination& termination,
                      const PotentialFieldOptions& options) {
  std::string why;
  Joints q_goal;
  if (!ValidateProblem(problem, &why) || PoseToY(problem.desired_T_initial).norm() <= kGoalToleranceY ||
      !JointGoal(problem, options, &q_goal, &why)) {
    return DescendJoints(problem, termination, options);  // reports it
  }
  const std::vector<Joints> turns = GoalTurns(*problem.robot, q_goal, problem.q_initial);
  PlanResult first;
  long iterations = 0;
  for (size_t c = 0; c < turns.size(); ++c) {
    PlanResult r = DescendJoints(problem, termination, options, &turns[c]);
    iterations += r.iterations;
    if (r.status == Status::kSuccess) {
      if (c > 0) {
        r.message.insert(r.message.size() - 1, "; goal turn " + std::to_string(c + 1) + " of " +
                                                   std::to_string(turns.size()) + ", the nearer ones failed");
      }
      r.iterations = iterations;
      r.plan_time_ms = 1e3 * termination.ElapsedS();
      return r;
    }
    if (!Escapable(r.status)) return r;
    if (c == 0) first = std::move(r);
  }
  if (turns.size() > 1) first.message += " (and at " + std::to_string(turns.size() - 1) + " other turns of the goal)";
  first.iterations = iterations;
  first.plan_time_ms = 1e3 * termination.ElapsedS();
  return first;
}

}  // namespace

PlanResult PotentialFieldPlanner::Solve(const PlanningProblem& problem, const Termination& termination_in) {
  Termination termination = termination_in;
  termination.Start();
  PlanResult first = UsesJointAttraction(options_, problem) ? PlanJoints(problem, termination, options_)
                                                             : Descend(problem, termination, options_);
  const Escape escape = options_.escape;
  if (escape == Escape::kRaiseGains) return first;
  if (escape == Escape::kSwitchRepulsion) {
    if (first.status != Status::kLocalMinimum || options_.repulsion == Repulsion::kGradient) return first;
    return SwitchRepulsion(problem, termination, options_, first);
  }
  if (!Escapable(first.status) || first.poses_Y.empty()) return first;
  const Vector6d Y0 = PoseToY(problem.target_known ? problem.desired_T_initial : problem.initial_scaled);
  const EscapeRun run{problem, termination_in, termination, options_, first, Y0, Y0.norm() / options_.n_poses,
                      std::string(ToString(first.status)) + ": " + first.message};
  if (escape == Escape::kHybridRrtConnect) return HybridRrtConnect(run, registry_);
  return WalkOrVirtualGoal(run);  // random_walk and virtual_goal
}

namespace {
// gamma = chi = 0: nothing keeps the straight path in the image or the joints within their limits.
PlannerCapabilities StraightLineCapabilities() {
  PlannerCapabilities c;
  c.keeps_visibility = false;
  c.keeps_joint_limits = false;
  return c;
}
}  // namespace

void RegisterPotentialField(Registry* registry) {
  registry->Add(PlannerSpec::WithOptions(
      "potential_field",
      "Mezouar-Chaumette potential field: attraction to the goal, repulsion from the image border and joint limits",
      PotentialFieldOptions::Table().Info(),
      [registry](const Options& o, std::string* error) -> std::unique_ptr<Planner> {
        PotentialFieldOptions p;
        if (!PotentialFieldOptions::FromOptions(o, &p, error)) return nullptr;
        return std::make_unique<PotentialFieldPlanner>("potential_field", p, registry);
      }));
  registry->Add(PlannerSpec::WithOptions(
      "straight_line", "The potential field with both repulsions off (gamma = chi = 0): a straight camera path",
      PotentialFieldOptions::Table().Info({"gamma", "chi", "attraction"}),
      [](const Options& o, std::string* error) -> std::unique_ptr<Planner> {
        PotentialFieldOptions p;
        if (!PotentialFieldOptions::FromOptions(o, &p, error)) return nullptr;
        p.gamma = 0.0;
        p.chi = 0.0;
        p.attraction = Attraction::kPose;  // the straight camera path
        return std::make_unique<PotentialFieldPlanner>("straight_line", p);
      },
      StraightLineCapabilities()));
}

}  // namespace vsplan
