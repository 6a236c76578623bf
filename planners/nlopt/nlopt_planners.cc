#include "planners/nlopt/nlopt_planners.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <limits>
#include <memory>
#include <new>
#include <sstream>
#include <stdexcept>

#include <nlopt.hpp>

#include "planners/nlopt/trajectory_model.h"

namespace vsplan {

using nlopt_traj::ModelSettings;
using nlopt_traj::PathCost;
using nlopt_traj::TrajectoryModel;
using nlopt_traj::Violation;

namespace {

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

// The sampled constraints are tightened by this much (px, mm, percent of range) from the first round, so that
// the dense re-check between fine poses usually passes without a repair round.
constexpr double kInitialPad = 0.1;

// Callback state shared by the objective and the constraints: NLopt asks for both at the same x, so the model
// is evaluated once per x (and its finite-difference Jacobian once per x when a gradient is wanted).
struct Search {
  const TrajectoryModel* model = nullptr;
  const Termination* termination = nullptr;
  double search_end_s = std::numeric_limits<double>::infinity();  // elapsed time (s) at which the search stops
  double pad = kInitialPad;
  double feasible_tol = 1e-6;  // constraint units
  int n = 0, mc = 0;

  bool cached = false, cached_grad = false;
  std::vector<double> x, g, grad_cost, jac;  // jac row-major mc x n
  double cost = 0.0;

  long n_evals = 0;        // objective calls by NLopt
  long n_model = 0;        // model evaluations, finite differences included
  bool stopped_by_termination = false;

  bool have_feasible = false;
  double best_cost = std::numeric_limits<double>::infinity();
  std::vector<double> best_x;
  double least_violation = std::numeric_limits<double>::infinity();
  std::vector<double> least_x;

  void Init(const TrajectoryModel* m, const Termination* t, double search_end) {
    model = m;
    termination = t;
    search_end_s = search_end;
    n = m->n_vars();
    mc = m->n_constraints();
    x.assign(n, 0.0);
    g.assign(mc, 0.0);
    grad_cost.assign(n, 0.0);
    jac.assign(static_cast<size_t>(mc) * n, 0.0);
  }

  // The search's share of the Termination is used up (the rest is kept for the dense output).
  bool Over() const { return termination->ElapsedS() > search_end_s || termination->TimeUp(); }
  [[noreturn]] void Stop() {
    stopped_by_termination = true;
    throw nlopt::forced_stop();
  }

  void Ensure(const double* xin, bool need_grad) {
    if (!cached || std::memcmp(xin, x.data(), sizeof(double) * n) != 0) {
      std::copy(xin, xin + n, x.begin());
      model->Evaluate(x.data(), pad, &cost, g.data());
      ++n_model;
      cached = true;
      cached_grad = false;
      double viol = 0.0;
      bool finite = std::isfinite(cost);
      for (double gi : g) {
        finite = finite && std::isfinite(gi);
        viol = std::max(viol, gi);
      }
      if (!finite) viol = std::numeric_limits<double>::infinity();
      if (finite && viol <= feasible_tol && cost < best_cost) {
        have_feasible = true;
        best_cost = cost;
        best_x = x;
      }
      if (viol < least_violation) {
        least_violation = viol;
        least_x = x;
      }
    }
    if (need_grad && !cached_grad) {
      // Central differences, h_i = cbrt(eps) max(1, |x_i|), over the representable step (x + h) - (x - h).
      const double h0 = std::cbrt(DBL_EPSILON);
      std::vector<double> xp = x, gp(mc), gm(mc);
      for (int i = 0; i < n; ++i) {
        if (Over()) Stop();  // a gradient costs 2 n model evaluations: poll between them
        const double h = h0 * std::max(1.0, std::abs(x[i]));
        const double a = x[i] + h, b = x[i] - h, d = a - b;
        double cp = 0.0, cm = 0.0;
        xp[i] = a;
        model->Evaluate(xp.data(), pad, &cp, gp.data());
        xp[i] = b;
        model->Evaluate(xp.data(), pad, &cm, gm.data());
        xp[i] = x[i];
        n_model += 2;
        grad_cost[i] = (cp - cm) / d;
        for (int c = 0; c < mc; ++c) jac[static_cast<size_t>(c) * n + i] = (gp[c] - gm[c]) / d;
      }
      cached_grad = true;
    }
  }
};

double Objective(unsigned n, const double* x, double* grad, void* data) {
  auto* S = static_cast<Search*>(data);
  ++S->n_evals;
  if (S->Over()) S->Stop();
  S->Ensure(x, grad != nullptr);
  if (grad != nullptr) std::copy(S->grad_cost.begin(), S->grad_cost.end(), grad);
  (void)n;
  return S->cost;
}

void Constraints(unsigned m, double* result, unsigned n, const double* x, double* grad, void* data) {
  auto* S = static_cast<Search*>(data);
  S->Ensure(x, grad != nullptr);
  std::copy(S->g.begin(), S->g.end(), result);
  if (grad != nullptr) std::copy(S->jac.begin(), S->jac.end(), grad);
  (void)m;
  (void)n;
}

bool ValidateProblem(const PlanningProblem& p, std::string* why) {
  return p.IsValid(false, "the NLopt planners", why);
}

// Image margin (px) of the target seen from the camera at Y; -inf when a point is at Z <= 1e-3 m.
double EndMargin(const PlanningProblem& p, const ImageModel& model, const Vector6d& Y) {
  ImageVec s;
  PointVec Z;
  if (!model.Image(Y, &s, &Z, 1e-3)) {
    return -std::numeric_limits<double>::infinity();
  }
  return p.camera.MinMarginPx(s);
}

// What the set-up stage of NloptPlanner::Solve decides before the trajectory model is built.
struct NloptSetup {
  Vector6d Yi = Vector6d::Zero();  // initial pose of the path
  ModelSettings ms;
  std::string notes;  // "; ..." remarks on lowered margins, appended to the final message
  bool desired_outside = false;
  bool start_singular = false;
};

// How the rounds of NLopt ended, and the point chosen from them.
struct RoundsOutcome {
  Violation v;
  std::string result_text = "not run";
  nlopt::result last = nlopt::FAILURE;
  int rounds = 0;
  std::vector<double> chosen;
};

class NloptPlanner final : public Planner {
 public:
  NloptPlanner(NloptAlgorithm algorithm, NloptPlannerOptions options) : algorithm_(algorithm), options_(options) {}
  std::string name() const override { return NloptAlgorithmName(algorithm_); }
  PlanResult Solve(const PlanningProblem& problem, const Termination& termination) override;

 private:
  // Stages of Solve, in the order it calls them.
  bool SetUp(const PlanningProblem& problem, NloptSetup* setup, std::string* why) const;
  double PostReserveS(const TrajectoryModel& model, const std::vector<double>& x, const Termination& term) const;
  RoundsOutcome RunRounds(const TrajectoryModel& model, double start_norm, std::vector<double> x, Search* S,
                          const Termination& term, PlanResult* r) const;
  void Optimise(Search* S, const std::vector<double>& lb, const std::vector<double>& ub, const std::vector<double>& tol,
                long evals_left, double time_left, double start_norm, std::vector<double>* xr,
                RoundsOutcome* out) const;
  PlanResult Conclude(const TrajectoryModel& model, const NloptSetup& setup, const Search& S, const RoundsOutcome& out,
                      const Termination& term, PlanResult* r) const;
  PlanResult Finish(Status s, const std::string& msg, const Termination& term, PlanResult* r) const;

  NloptAlgorithm algorithm_;
  NloptPlannerOptions options_;
};

PlanResult NloptPlanner::Finish(Status s, const std::string& msg, const Termination& term, PlanResult* r) const {
  r->status = s;
  r->message = name() + ": " + msg;
  r->final_distance = r->poses_Y.empty() ? 0.0 : r->poses_Y.back().norm();
  r->plan_time_ms = 1e3 * term.ElapsedS();
  return std::move(*r);  // r is not used after Finish: no copy of a large plan
}

PlanResult NloptPlanner::Solve(const PlanningProblem& problem, const Termination& termination_in) {
  Termination term = termination_in;
  term.Start();
  PlanResult r;
  r.control = ControlLaw::kTracking;
  const NloptPlannerOptions& opt = options_;
  NloptSetup setup;
  std::string why;
  if (!SetUp(problem, &setup, &why)) return Finish(Status::kInvalidInput, why, term, &r);
  const Vector6d& Yi = setup.Yi;
  const TrajectoryModel model(problem, setup.ms);
  const std::vector<double> x(model.n_vars(), 0.0);  // the straight path

  if (Yi.norm() == 0.0) {
    model.Output(x.data(), 1, &r);
    r.poses_Y.resize(1);
    r.image_px.resize(1);
    r.depths.resize(1);
    r.force_attractive.resize(1);
    r.force_visibility.resize(1);
    r.force_joints.resize(1);
    if (!r.joints.empty()) r.joints.resize(1);
    return Finish(Status::kSuccess, "initial pose is the desired pose", term, &r);
  }
  if (setup.desired_outside || setup.start_singular) {
    const Violation v = model.Output(x.data(), opt.n_poses, &r);
    return Finish(Status::kPlanningFailed,
                  std::string(setup.desired_outside ? "a target point is outside the desired image or behind the camera"
                                                    : "the arm is near-singular at q_initial") +
                      ": no admissible path exists; the straight path is returned unoptimised; " + v.ToString(),
                  term, &r);
  }

  const double search_end_s = std::min(opt.time_s, term.max_time_s - PostReserveS(model, x, term));
  Search S;
  S.Init(&model, &term, search_end_s);
  const RoundsOutcome out = RunRounds(model, Yi.norm(), x, &S, term, &r);
  return Conclude(model, setup, S, out, term, &r);
}

// Checks the problem and the options against it, and fits the model settings to the ends of the path: a margin
// the fixed ends cannot meet is lowered (and said so in setup->notes). False, with *why, on invalid input.
bool NloptPlanner::SetUp(const PlanningProblem& problem, NloptSetup* setup, std::string* why) const {
  const NloptPlannerOptions& opt = options_;
  if (!ValidateProblem(problem, why)) return false;
  const Camera& cam = problem.camera;
  if (!(opt.min_margin_px < 0.5 * std::min(cam.width_px, cam.height_px))) {
    *why = "min_margin_px = " + Num(opt.min_margin_px) + " leaves no admissible image region";
    return false;
  }
  ImageModel image;
  if (!image.Init(problem, why)) return false;
  const Vector6d Yi = image.StartY();
  setup->Yi = Yi;

  // Ends of the path: fixed images, the fixed initial joints.
  std::string& notes = setup->notes;
  const double m_i = EndMargin(problem, image, Yi), m_d = EndMargin(problem, image, Vector6d::Zero());
  if (!(m_i > 0.0)) {
    *why = "a target point is outside the initial image or behind the camera";
    return false;
  }
  ModelSettings& ms = setup->ms;
  ms.n_ctrl = opt.n_ctrl;
  ms.n_samples = opt.n_samples;
  PathCost cost_kind = PathCost::kLength;
  nlopt_traj::FromString(opt.cost, &cost_kind);
  ms.cost = cost_kind;
  ms.min_margin_px = opt.min_margin_px;
  ms.joint_margin = opt.joint_margin;
  ms.min_jacobian_ratio = opt.min_jacobian_ratio;
  ms.aggregate_per_sample = algorithm_ == NloptAlgorithm::kCobyla;
  setup->desired_outside = !(m_d > 0.0);
  if (!setup->desired_outside && std::min(m_i, m_d) < opt.min_margin_px) {
    ms.min_margin_px = 0.5 * std::min(m_i, m_d);
    notes += "; min_margin_px lowered to " + Num(ms.min_margin_px) + " px (an end image is " + Num(std::min(m_i, m_d)) +
             " px from the border)";
  }
  if (problem.robot != nullptr) {
    const double jm0 = problem.robot->MinJointMargin(problem.q_initial);
    if (!(jm0 > 0.0)) {
      *why = "q_initial is at or beyond a joint limit";
      return false;
    }
    if (jm0 < opt.joint_margin) {
      ms.joint_margin = 0.5 * jm0;
      notes += "; joint margin lowered to " + Num(ms.joint_margin) + " (q_initial is " + Num(jm0) + " from a limit)";
    }
    double ratio = 0.0;
    Joints dq;
    nlopt_traj::JointStep(*problem.robot, problem.q_initial, Yi, Vector6d::Zero(), &ratio, &dq, image.TranslationScale());
    setup->start_singular = ratio < opt.min_jacobian_ratio;
  }
  return true;
}

// The Termination bounds all the work: the search stops post_reserve_s before its limit, kept for the dense
// output of n_poses + 1 poses (Output, polled, so the limit holds even when the estimate is short). Estimate:
// twice the time of a 64-pose output per 64 poses, plus 1 ms, at most half of what is left.
double NloptPlanner::PostReserveS(const TrajectoryModel& model, const std::vector<double>& x,
                                  const Termination& term) const {
  const NloptPlannerOptions& opt = options_;
  double post_reserve_s = 0.0;
  if (std::isfinite(term.max_time_s)) {
    constexpr int kProbePoses = 64;
    PlanResult probe;
    const double probe_start_s = term.ElapsedS();
    model.Output(x.data(), kProbePoses, &probe);
    const double per_pose_s = (term.ElapsedS() - probe_start_s) / (kProbePoses + 1);
    const double left_s = std::max(0.0, term.max_time_s - term.ElapsedS());
    post_reserve_s = std::min(0.5 * left_s, 2.0 * (opt.n_poses + 1) * per_pose_s + 1e-3);
  }
  return post_reserve_s;
}

// Up to three rounds of NLopt from x, each writing the dense path of its best point into *r; a path feasible at
// the samples but not between them pads the samples and starts the next round from that point.
RoundsOutcome NloptPlanner::RunRounds(const TrajectoryModel& model, double start_norm, std::vector<double> x,
                                      Search* S, const Termination& term, PlanResult* r) const {
  const NloptPlannerOptions& opt = options_;
  const int n = model.n_vars();
  const double search_end_s = S->search_end_s;
  const double bound = start_norm + 1.0;
  const std::vector<double> lb(n, -bound), ub(n, bound);
  const std::vector<double> tol(model.n_constraints(), S->feasible_tol);

  RoundsOutcome out;
  int& rounds = out.rounds;
  constexpr int kMaxRounds = 3;
  out.chosen = x;
  for (; rounds < kMaxRounds;) {
    ++rounds;
    const long evals_left = std::min<long>(opt.max_eval, term.max_iterations) - S->n_evals;
    const double time_left = search_end_s - term.ElapsedS();
    if (evals_left <= 0 || time_left <= 0.0) {
      --rounds;
      if (rounds == 0) {
        out.last = evals_left <= 0 ? nlopt::MAXEVAL_REACHED : nlopt::MAXTIME_REACHED;
        out.result_text = evals_left <= 0 ? "MAXEVAL_REACHED" : "MAXTIME_REACHED";
      }
      break;
    }
    // Restart the bookkeeping of the best point for this pad (the constraints changed).
    S->cached = false;
    S->have_feasible = false;
    S->best_cost = std::numeric_limits<double>::infinity();
    S->least_violation = std::numeric_limits<double>::infinity();
    S->best_x.clear();
    S->least_x.clear();
    std::vector<double> xr = x;
    Optimise(S, lb, ub, tol, evals_left, time_left, start_norm, &xr, &out);
    const bool sample_feasible = S->have_feasible;
    if (sample_feasible) {
      out.chosen = S->best_x;
    } else if (!S->least_x.empty()) {
      out.chosen = S->least_x;
    } else {
      out.chosen = x;
    }
    out.v = model.Output(out.chosen.data(), opt.n_poses, r, &term);
    if (out.v.Ok() || out.v.truncated || !sample_feasible || S->stopped_by_termination || rounds == kMaxRounds) break;
    if (S->n_evals >= std::min<long>(opt.max_eval, term.max_iterations) || term.ElapsedS() >= search_end_s) {
      break;
    }
    // Feasible at the samples, not between them: tighten the samples and restart from this point.
    S->pad += 1.5 * out.v.MaxScaled() + 0.05;
    x = out.chosen;
  }
  if (rounds == 0) out.v = model.Output(out.chosen.data(), opt.n_poses, r, &term);  // no budget left for a single round
  return out;
}

// One run of NLopt from *xr within the budget left; how it ended goes to out->last and out->result_text, with
// every exception NLopt throws mapped to its result code.
void NloptPlanner::Optimise(Search* S, const std::vector<double>& lb, const std::vector<double>& ub,
                            const std::vector<double>& tol, long evals_left, double time_left, double start_norm,
                            std::vector<double>* xr, RoundsOutcome* out) const {
  const NloptPlannerOptions& opt = options_;
  const int n = static_cast<int>(xr->size());
  nlopt::result& last = out->last;
  std::string& result_text = out->result_text;
  try {
    nlopt::algorithm a = nlopt::LD_SLSQP;
    if (algorithm_ == NloptAlgorithm::kCobyla) a = nlopt::LN_COBYLA;
    nlopt::opt o(a, n);
    o.set_lower_bounds(lb);
    o.set_upper_bounds(ub);
    o.set_min_objective(Objective, S);
    o.add_inequality_mconstraint(Constraints, S, tol);
    o.set_xtol_rel(opt.xtol_rel);
    o.set_ftol_rel(opt.ftol_rel);
    o.set_maxeval(static_cast<int>(std::min<long>(evals_left, std::numeric_limits<int>::max())));
    o.set_maxtime(time_left);
    if (algorithm_ == NloptAlgorithm::kCobyla) {
      o.set_initial_step(std::vector<double>(n, 0.1 * std::max(0.1, start_norm)));
    }
    double f = 0.0;
    last = o.optimize(*xr, f);
    result_text = nlopt_result_to_string(static_cast<nlopt_result>(last));
  } catch (const nlopt::roundoff_limited&) {
    last = nlopt::ROUNDOFF_LIMITED;
    result_text = "ROUNDOFF_LIMITED";
  } catch (const nlopt::forced_stop&) {
    last = nlopt::FORCED_STOP;
    result_text = S->stopped_by_termination ? "FORCED_STOP (termination)" : "FORCED_STOP";
  } catch (const std::invalid_argument& e) {
    last = nlopt::INVALID_ARGS;
    result_text = std::string("INVALID_ARGS (") + e.what() + ")";
  } catch (const std::bad_alloc&) {
    last = nlopt::OUT_OF_MEMORY;
    result_text = "OUT_OF_MEMORY";
  } catch (const std::runtime_error& e) {
    last = nlopt::FAILURE;
    result_text = std::string("FAILURE (") + e.what() + ")";
  } catch (const std::exception& e) {
    last = nlopt::FAILURE;
    result_text = std::string("FAILURE (") + e.what() + ")";
  }
}

// The summary message and the status: success when the dense path meets every constraint, else timeout, not
// converged (budget used up) or planning failed, in that order.
PlanResult NloptPlanner::Conclude(const TrajectoryModel& model, const NloptSetup& setup, const Search& S,
                                  const RoundsOutcome& out, const Termination& term, PlanResult* r) const {
  const NloptPlannerOptions& opt = options_;
  const Violation& v = out.v;
  const int rounds = out.rounds;
  r->iterations = S.n_evals;
  double length = 0.0, energy = 0.0;
  const double final_cost = model.Cost(out.chosen.data(), &length, &energy);
  std::ostringstream msg;
  msg << out.result_text << " after " << S.n_evals << " evaluations (" << S.n_model << " with finite differences), "
      << rounds << (rounds == 1 ? " round" : " rounds") << ", pad " << Num(S.pad) << "; cost (" << opt.cost << ") "
      << Num(final_cost) << ", length " << Num(length) << " (straight " << Num(setup.Yi.norm()) << "), energy "
      << Num(energy) << "; " << v.ToString() << setup.notes;
  if (v.Ok()) return Finish(Status::kSuccess, msg.str(), term, r);
  const bool out_of_budget = out.last == nlopt::MAXEVAL_REACHED || out.last == nlopt::MAXTIME_REACHED;
  if (v.truncated) {
    return Finish(Status::kTimeout, msg.str() + "; time limit reached while writing the " +
                                        std::to_string(opt.n_poses + 1) + " poses: " +
                                        std::to_string(r->poses_Y.size()) + " kept, the rest not computed or checked",
                  term, r);
  }
  if (S.stopped_by_termination || term.ElapsedS() > term.max_time_s) {
    return Finish(Status::kTimeout, msg.str() + "; the path breaks a constraint", term, r);
  }
  if (out_of_budget) return Finish(Status::kNotConverged, msg.str() + "; the path breaks a constraint", term, r);
  return Finish(Status::kPlanningFailed, msg.str() + "; the path breaks a constraint", term, r);
}

}  // namespace

void RegisterNlopt(Registry* registry) {
  AddNloptSpecs(registry, [](NloptAlgorithm a) -> PlannerFactory {
    return [a](const Options& o, std::string* error) -> std::unique_ptr<Planner> {
      NloptPlannerOptions p;
      if (!NloptPlannerOptions::FromOptions(o, &p, error)) return nullptr;
      return std::make_unique<NloptPlanner>(a, p);
    };
  });
}

}  // namespace vsplan
