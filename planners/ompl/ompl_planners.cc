// OMPL sampling planners (issue 4). See ompl_planners.h for the spaces, the validity rules, the options and
// the statuses.
#include "planners/ompl/ompl_planners.h"

#include "core/joint_path.h"
#include "core/metrics.h"
#include "planners/common/image_model.h"
#include "planners/ompl/ompl_messages.h"
#include "planners/ompl/ompl_options.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <functional>
#include <limits>
#include <memory>
#include <mutex>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/LU>

#include <ompl/base/MotionValidator.h>
#include <ompl/base/PlannerData.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/objectives/StateCostIntegralObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>
#include <ompl/util/Exception.h>
#include <ompl/util/RandomNumbers.h>

namespace vsplan {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;

using ompl_family::Algorithm;
using ompl_family::AlgorithmName;
using ompl_family::Objective;
using ompl_family::OmplOptions;

constexpr double kMinDepthM = 1e-3;         // a point is in front when Z > 1e-3 m
constexpr double kBaseResolution = 0.002;   // base motion-check step, fraction of the maximum extent
constexpr double kMinStepFraction = 1e-6;   // smallest halved step, fraction of the base step
constexpr double kClearanceOffset = 0.05;   // c + 0.05 in the clearance cost 1 / (c + 0.05)
constexpr int kRandomIkSeeds = 48;
constexpr double kSearchPadPx = 0.5;        // extra image clearance of the search's state checks (Model)


// ---------------------------------------------------------------------------------------------------------
// The geometry of one problem, independent of OMPL: a state x is Y (free flyer, or any unknown target: the
// scaled Y of eq. 20) or q (arm, known target).
class Model {
 public:
  // The margin the re-check of the resampled path allows below min_margin_px: the one plan-check tolerance of
  // core/metrics.h (kPlanMarginTolerancePx), so that an interpolated pose 0.003 px inside the band does not
  // turn a valid search result into planning_failed. The search itself uses 0.
  void SetTolerancePx(double t) {
    tolerance_px_ = t;
    pad_px_ = 0.0;
  }
  // The extra clearance the search keeps beyond min_margin_px (kSearchPadPx, or less when an end of the
  // search is nearer the margin than that; never negative). The search checks states only (motions at
  // states at most min_margin_px / 2 of image motion apart), and a resampled pose between two checked states
  // can dip a few hundredths of a pixel below a margin the checked states just clear: measured 0.011 to 0.035
  // px on arm_workspace (seed 1 cases 92, 440, 448), which made the re-check refuse a valid search result.
  void SetSearchPadPx(double pad) { pad_px_ = std::max(0.0, pad); }
  Model(const PlanningProblem& p, const OmplOptions& o)
      : p_(p), o_(o), arm_(p.robot != nullptr && p.target_known) {
    if (arm_) desired_T_base_ = p.base_T_desired.Inverse();
    max_step_px_ = 0.5 * o.min_margin_px;
    half_min_px_ = 0.5 * std::min(p.camera.width_px, p.camera.height_px);
  }

  // False with *error when the image model is undefined (unknown target without a scaled scene).
  bool Init(std::string* error) { return img_.Init(p_, error); }
  const ImageModel& image() const { return img_; }
  bool arm() const { return arm_; }
  void SetBounds(const Vector6d& lo, const Vector6d& hi) {
    lo_ = lo;
    hi_ = hi;
  }
  const Vector6d& lo() const { return lo_; }
  const Vector6d& hi() const { return hi_; }
  void SetBaseStep(double step) { base_step_ = step; }

  Pose CameraInDesired(const Vector6d& x) const {
    return arm_ ? desired_T_base_ * p_.robot->CameraPose(x) : YToPose(x);
  }
  // Image and depths at x; false when a point is at Z <= 1e-3 m.
  bool Image(const Vector6d& x, ImageVec* s, PointVec* Z) const {
    if (!arm_) return img_.Image(x, s, Z, kMinDepthM);  // Y space: known target, or (22)-(24) for an unknown one
    const Pose kTo = CameraInDesired(x).Inverse() * p_.desired_T_target;
    return ProjectPoints(p_.camera, kTo, p_.points_target, s, Z, kMinDepthM);
  }
  bool InBounds(const Vector6d& x) const {
    for (int i = 0; i < 6; ++i) {
      if (!(x(i) >= lo_(i) && x(i) <= hi_(i))) return false;
    }
    return true;
  }
  bool JacobianOk(const Vector6d& q) const {
    if (!arm_) return true;
    return JacobianLu(p_.robot->CameraJacobian(q)).WellConditioned(o_.min_jacobian_ratio);  // core/joint_path.h
  }
  // The sign of det J(q) with an arm (0 without): it changes only through a singularity, so configurations
  // of opposite signs are joined by no regular joint path, and a motion whose ends or checked states differ in
  // sign has crossed one (between two checked states, where the Hadamard ratio test alone cannot see it).
  int DetSign(const Vector6d& q) const {
    if (!arm_) return 0;
    const double d = p_.robot->CameraJacobian(q).determinant();
    return d > 0.0 ? 1 : (d < 0.0 ? -1 : 0);
  }
  // Full validity check; *s (and *Z) receive the image (and the depths) when every point is in front.
  bool Valid(const Vector6d& x, ImageVec* s, PointVec* Z) const {
    if (!InBounds(x) || !Image(x, s, Z)) return false;
    return p_.camera.MinMarginPx(*s) >= o_.min_margin_px - tolerance_px_ + pad_px_ && JacobianOk(x);
  }
  bool Valid(const Vector6d& x, ImageVec* s) const {
    PointVec Z;
    return Valid(x, s, &Z);
  }
  bool Valid(const Vector6d& x) const {
    ImageVec s;
    return Valid(x, &s);
  }
  // Pixels beyond the margin min_margin_px (negative inside it or outside the image; -inf behind the camera).
  double ClearancePx(const Vector6d& x) const {
    ImageVec s;
    PointVec Z;
    if (!Image(x, &s, &Z)) return -std::numeric_limits<double>::infinity();
    return p_.camera.MinMarginPx(s) - o_.min_margin_px;
  }
  double ClearanceCost(const Vector6d& x) const {
    const double c = std::max(0.0, ClearancePx(x)) / half_min_px_;
    return 1.0 / (c + kClearanceOffset);
  }
  // Why x is not valid, for messages.
  std::string WhyInvalid(const Vector6d& x) const {
    std::ostringstream os;
    ImageVec s;
    PointVec Z;
    if (!InBounds(x)) {
      if (arm_) {
        for (int i = 0; i < 6; ++i) {
          if (!(x(i) >= lo_(i) && x(i) <= hi_(i))) {
            os << "joint " << i + 1 << " = " << x(i) << " is outside [" << lo_(i) << ", " << hi_(i)
               << "] (the limits shrunk by joint_margin = " << o_.joint_margin << ")";
            break;
          }
        }
      } else {
        os << "outside the planning box";
      }
    } else if (!Image(x, &s, &Z)) {
      os << "a point is behind the camera (Z <= " << kMinDepthM << " m)";
    } else if (p_.camera.MinMarginPx(s) < o_.min_margin_px - tolerance_px_ + pad_px_) {
      os << "a point is " << p_.camera.MinMarginPx(s) << " px from the image border, min_margin_px = " << o_.min_margin_px;
      if (pad_px_ > 0.0) os << " (the search keeps " << pad_px_ << " px more)";
    } else if (!JacobianOk(x)) {
      os << "the arm is at a singularity (|det J| / prod ||J_i|| < " << o_.min_jacobian_ratio << ")";
    } else {
      os << "valid";
    }
    return os.str();
  }

  // The segment a -> b (linear interpolation in state coordinates), a assumed valid. Walks from a with the
  // base step, halving a step while some image point moves by more than min_margin_px / 2 between two checked
  // states. *last_valid_t receives the fraction of the segment known valid. s_a: the image at a when the
  // caller has it (else it is computed); s_b, Z_b (optional) receive the image and depths at b when the
  // segment is valid (b is the last state checked).
  bool CheckSegment(const Vector6d& a, const Vector6d& b, double* last_valid_t, const ImageVec* s_a = nullptr,
                    ImageVec* s_b = nullptr, PointVec* Z_b = nullptr) const {
    *last_valid_t = 0.0;
    ImageVec s_prev, s;
    PointVec Z;
    if (s_a != nullptr) {
      s_prev = *s_a;
    } else if (!Image(a, &s_prev, &Z)) {
      return false;
    }
    const double len = (b - a).norm();
    if (!(len > 0.0)) {
      const bool v = Valid(b, &s, &Z);
      if (v) {
        *last_valid_t = 1.0;
        if (s_b != nullptr) *s_b = s;
        if (Z_b != nullptr) *Z_b = Z;
      }
      return v;
    }
    const double dt0 = std::min(1.0, base_step_ / len);
    const double dt_min = dt0 * kMinStepFraction;
    double t = 0.0, dt = dt0;
    const int n = p_.n_points();
    const int sign_a = DetSign(a);
    while (t < 1.0) {
      const double tn = std::min(1.0, t + dt);
      const Vector6d x = tn >= 1.0 ? b : Vector6d(a + tn * (b - a));
      if (!Valid(x, &s, &Z) || DetSign(x) != sign_a) {  // invalid, or a singularity crossed since t
        *last_valid_t = t;
        return false;
      }
      double disp = 0.0;
      for (int j = 0; j < n; ++j) disp = std::max(disp, (s.segment<2>(2 * j) - s_prev.segment<2>(2 * j)).norm());
      if (disp > max_step_px_) {
        if (dt <= dt_min) {  // the image moves too fast to be checked: refuse the motion
          *last_valid_t = t;
          return false;
        }
        dt *= 0.5;
        continue;
      }
      t = tn;
      s_prev = s;
      dt = std::min(dt0, 2.0 * dt);
    }
    *last_valid_t = 1.0;
    if (s_b != nullptr) *s_b = s_prev;
    if (Z_b != nullptr) *Z_b = Z;
    return true;
  }

  // Camera pose in F* as Y for every state of a path. Free flyer: the states themselves. Arm: PoseToY of the
  // forward kinematics, made continuous through theta = pi by choosing, from the last state backwards, the
  // equivalent theta-u (theta - 2 pi or theta + 2 pi along the same axis) nearest to its successor.
  std::vector<Vector6d> PathY(const std::vector<Vector6d>& xs) const {
    if (!arm_) return xs;
    std::vector<Vector6d> ys(xs.size());
    for (size_t k = 0; k < xs.size(); ++k) ys[k] = PoseToY(CameraInDesired(xs[k]));
    for (size_t k = ys.size(); k-- > 1;) {
      const Eigen::Vector3d next = ys[k].tail<3>();
      const Eigen::Vector3d tu = ys[k - 1].tail<3>();
      const double th = tu.norm();
      if (th < 1e-9) continue;
      const Eigen::Vector3d u = tu / th;
      Eigen::Vector3d best = tu;
      for (const double alt : {th - 2.0 * M_PI, th + 2.0 * M_PI}) {
        const Eigen::Vector3d c = alt * u;
        if ((c - next).norm() < (best - next).norm()) best = c;
      }
      ys[k - 1].tail<3>() = best;
    }
    return ys;
  }

 private:
  double tolerance_px_ = 0.0;
  double pad_px_ = 0.0;
  const PlanningProblem& p_;
  OmplOptions o_;
  bool arm_;
  ImageModel img_;
  Pose desired_T_base_;
  Vector6d lo_ = Vector6d::Zero(), hi_ = Vector6d::Zero();
  double base_step_ = 1e-3;
  double max_step_px_ = 10.0;
  double half_min_px_ = 240.0;
};

Vector6d ToVec(const ob::State* s) {
  const double* v = s->as<ob::RealVectorStateSpace::StateType>()->values;
  Vector6d x;
  for (int i = 0; i < 6; ++i) x(i) = v[i];
  return x;
}

class ValidityChecker : public ob::StateValidityChecker {
 public:
  ValidityChecker(const ob::SpaceInformationPtr& si, const Model* m) : ob::StateValidityChecker(si), m_(m) {
    specs_.clearanceComputationType = ob::StateValidityCheckerSpecs::EXACT;
  }
  bool isValid(const ob::State* s) const override { return m_->Valid(ToVec(s)); }
  double clearance(const ob::State* s) const override { return m_->ClearancePx(ToVec(s)); }

 private:
  const Model* m_;
};

class MotionValidator : public ob::MotionValidator {
 public:
  MotionValidator(const ob::SpaceInformationPtr& si, const Model* m) : ob::MotionValidator(si), m_(m) {}
  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    const Vector6d b = ToVec(s2);
    double t = 0.0;
    // Reject cheaply on the end state first (as OMPL's DiscreteMotionValidator does).
    const bool ok = m_->Valid(b) && m_->CheckSegment(ToVec(s1), b, &t);
    (ok ? valid_ : invalid_)++;
    return ok;
  }
  bool checkMotion(const ob::State* s1, const ob::State* s2, std::pair<ob::State*, double>& last_valid) const override {
    double t = 0.0;
    const bool ok = m_->CheckSegment(ToVec(s1), ToVec(s2), &t);
    if (!ok) {
      if (last_valid.first != nullptr) si_->getStateSpace()->interpolate(s1, s2, t, last_valid.first);
      last_valid.second = t;
    }
    (ok ? valid_ : invalid_)++;
    return ok;
  }

 private:
  const Model* m_;
};

// Integral of 1 / (c + 0.05) along the path, c the normalised clearance beyond the margin min_margin_px.
class ClearanceObjective : public ob::StateCostIntegralObjective {
 public:
  ClearanceObjective(const ob::SpaceInformationPtr& si, const Model* m)
      : ob::StateCostIntegralObjective(si, false), m_(m) {}
  ob::Cost stateCost(const ob::State* s) const override { return ob::Cost(m_->ClearanceCost(ToVec(s))); }

 private:
  const Model* m_;
};

bool ValidateProblem(const PlanningProblem& p, std::string* why) {
  return p.IsValid(false, "the OMPL planners", why);
}

// OMPL's seed is process-global (ompl::RNG::setSeed): one OMPL plan at a time.
std::mutex& OmplMutex() {
  static std::mutex m;
  return m;
}

// The ends and bounds of the search: joint space (arm) or Y (free camera).
struct SearchSpace {
  Vector6d x_start, x_goal, lo, hi;
};

// The planners whose iteration count OMPL reports in their own way (null unless the one in use).
struct PlannerHandles {
  std::shared_ptr<og::RRTstar> rrtstar;
  std::shared_ptr<og::PRMstar> prmstar;
  std::shared_ptr<og::BITstar> bitstar;
};

// Sets the outcome of the plan; false, so that a stage that ends the plan can `return Stop(...)`.
bool Stop(PlanResult* r, Status s, std::string msg) {
  r->status = s;
  r->message = std::move(msg);
  return false;
}

// Stop at the top level: the plan, moved out (r is not used after Finish: no copy of a large plan).
PlanResult Finish(PlanResult* r, Status s, std::string msg) {
  Stop(r, s, std::move(msg));
  return std::move(*r);
}

constexpr int kPosesPerTimeCheck = 64;  // resampled poses between two polls of the Termination

// A 6-D real vector space bounded by [lo, hi].
std::shared_ptr<ob::RealVectorStateSpace> BoundedSpace(const Vector6d& lo, const Vector6d& hi) {
  auto space = std::make_shared<ob::RealVectorStateSpace>(6);
  ob::RealVectorBounds bounds(6);
  for (int i = 0; i < 6; ++i) {
    bounds.setLow(i, lo(i));
    bounds.setHigh(i, hi(i));
  }
  space->setBounds(bounds);
  return space;
}

// The plan ends at pose k of n_poses + 1, cut by the time limit while doing `what`: the poses so far are kept.
bool OutOfTime(PlanResult* r, int k, int n_poses, const char* what) {
  std::ostringstream os;
  os << "time limit reached while " << what << ": " << k << " of the " << n_poses + 1
     << " poses kept, the rest not computed";
  r->final_distance = r->poses_Y.empty() ? r->final_distance : r->poses_Y.back().norm();
  return Stop(r, Status::kTimeout, os.str());
}

// n_poses + 1 states equally spaced along the path xs (state-space arc length), the ends kept exactly.
std::vector<Vector6d> Resample(const std::vector<Vector6d>& xs, int n_poses) {
  std::vector<double> cum(xs.size(), 0.0);
  for (size_t k = 1; k < xs.size(); ++k) cum[k] = cum[k - 1] + (xs[k] - xs[k - 1]).norm();
  const double L = cum.back();
  const int N = n_poses;
  std::vector<Vector6d> dense(N + 1);
  size_t seg = 0;
  for (int k = 0; k <= N; ++k) {
    if (k == 0) {
      dense[k] = xs.front();
      continue;
    }
    if (k == N) {
      dense[k] = xs.back();
      continue;
    }
    const double sk = L * k / N;
    while (seg + 2 < xs.size() && cum[seg + 1] < sk) ++seg;
    const double len = cum[seg + 1] - cum[seg];
    const double a = len > 0.0 ? std::clamp((sk - cum[seg]) / len, 0.0, 1.0) : 0.0;
    dense[k] = xs[seg] + a * (xs[seg + 1] - xs[seg]);
  }
  return dense;
}

// Iterations done by the planner, each counted the way its algorithm counts them.
long Iterations(const og::SimpleSetup& ss, const PlannerHandles& h) {
  if (h.rrtstar) return h.rrtstar->numIterations();
  if (h.prmstar) return static_cast<long>(h.prmstar->milestoneCount());
  if (h.bitstar) return h.bitstar->numIterations();
  ob::PlannerData pd(ss.getSpaceInformation());
  ss.getPlanner()->getPlannerData(pd);
  return static_cast<long>(pd.numVertices());
}

// What the search was given and what stopped it.
struct SearchBudget {
  double time_s = 0.0;        // wall-clock time it was given
  long iterations = 0;        // evaluations of the termination condition allowed (0: no iteration budget)
  long evaluations = 0;       // evaluations done
  bool by_iterations = false; // the iteration budget stopped it (deterministic), not the clock
  // "the iteration budget (N evaluations)" or "the time limit (X s, wall clock)": what ended the search.
  std::string Stop() const {
    std::ostringstream os;
    if (by_iterations) {
      os << "the iteration budget (" << iterations << " evaluations of the termination condition)";
    } else {
      os << "the time limit (" << time_s << " s, wall clock: depends on the machine's load)";
    }
    return os.str();
  }
};

// OMPL's status mapped to the plan's: true when OMPL has a solution (exact or approximate) to take further.
bool AcceptStatus(const ob::PlannerStatus& status, const SearchBudget& budget, PlanResult* r) {
  switch (static_cast<ob::PlannerStatus::StatusType>(status)) {
    case ob::PlannerStatus::EXACT_SOLUTION:
    case ob::PlannerStatus::APPROXIMATE_SOLUTION:
      return true;
    case ob::PlannerStatus::INVALID_START:
      return Stop(r, Status::kInvalidInput, "OMPL: invalid start state");
    case ob::PlannerStatus::INVALID_GOAL:
      return Stop(r, Status::kInvalidInput, "OMPL: invalid goal state");
    case ob::PlannerStatus::TIMEOUT: {
      std::ostringstream os;
      os << "no path found within " << budget.Stop();
      return Stop(r, Status::kTimeout, os.str());
    }
    default:
      return Stop(r, Status::kPlanningFailed, "OMPL: " + status.asString());
  }
}

class OmplPlanner final : public Planner {
 public:
  explicit OmplPlanner(OmplOptions o) : o_(o) {}
  std::string name() const override { return AlgorithmName(o_.algorithm); }
  PlanResult Solve(const PlanningProblem& problem, const Termination& termination) override;

 private:
  PlanResult SolveLocked(const PlanningProblem& problem, Termination* term);
  // Stages of SolveLocked, in the order it calls them; a stage returning false has ended the plan in *r.
  bool SetUpEnds(const PlanningProblem& problem, Model* model, SearchSpace* sp, PlanResult* r) const;
  bool FindGoalJoints(const PlanningProblem& problem, const Model& model, SearchSpace* sp, PlanResult* r) const;
  PlannerHandles ConfigureSetup(og::SimpleSetup* ss, const SearchSpace& sp, Model* model) const;
  double PostReserveS(const Model& model, const Vector6d& x_start, const Termination& t) const;
  ob::PlannerStatus RunSearch(og::SimpleSetup* ss, const Termination& t, double search_end_s,
                              const std::function<bool()>& search_over, SearchBudget* budget) const;
  bool TakePath(og::SimpleSetup* ss, bool exact, const std::function<bool()>& search_over, const Vector6d& x_goal,
                std::vector<Vector6d>* xs, bool* reached, PlanResult* r) const;
  bool FillPlan(Model* model, const std::vector<Vector6d>& dense, const std::vector<Vector6d>& ys, bool arm,
                bool reached, const Termination& t, PlanResult* r) const;
  bool FollowJointsBy10(const PlanningProblem& problem, const Model& model, const std::vector<Vector6d>& ys,
                        const Termination& t, PlanResult* r) const;
  OmplOptions o_;
};

PlanResult OmplPlanner::Solve(const PlanningProblem& problem, const Termination& termination_in) {
  std::lock_guard<std::mutex> lock(OmplMutex());
  Termination term = termination_in;
  term.Start();
  PlanResult r;
  try {
    r = SolveLocked(problem, &term);
  } catch (const ompl::Exception& e) {
    r = PlanResult();
    r.status = Status::kPlanningFailed;
    r.message = std::string("OMPL exception: ") + e.what();
  } catch (const std::exception& e) {
    r = PlanResult();
    r.status = Status::kPlanningFailed;
    r.message = std::string("exception: ") + e.what();
  } catch (...) {
    r = PlanResult();
    r.status = Status::kPlanningFailed;
    r.message = "unknown exception";
  }
  r.control = ControlLaw::kTracking;
  if (r.poses_Y.empty()) {
    r.final_distance = PoseToY(problem.target_known ? problem.desired_T_initial : problem.initial_scaled).norm();
  }
  r.plan_time_ms = 1e3 * term.ElapsedS();
  return r;
}

PlanResult OmplPlanner::SolveLocked(const PlanningProblem& problem, Termination* term) {
  PlanResult r;  // returned by value at every exit: moved, no copy of a large plan
  r.control = ControlLaw::kTracking;
  r.final_distance = PoseToY(problem.target_known ? problem.desired_T_initial : problem.initial_scaled).norm();
  std::string why;
  if (!o_.IsValid(&why)) return Finish(&r, Status::kInvalidInput, "options: " + why);
  if (!ValidateProblem(problem, &why)) return Finish(&r, Status::kInvalidInput, why);

  RouteOmplMessages();  // OMPL's messages into vsplan's log (core/log.h)

  Model model(problem, o_);
  if (!model.Init(&why)) return Finish(&r, Status::kInvalidInput, why);
  const bool arm = model.arm();
  // Unknown target with an arm: the search is in Y, the joints follow by eq. (10) afterwards.
  const bool joints_by_10 = !arm && problem.robot != nullptr;
  SearchSpace sp;
  if (!SetUpEnds(problem, &model, &sp, &r)) return r;
  if (arm && !FindGoalJoints(problem, model, &sp, &r)) return r;

  // Same seed => same sequence of RNG seeds for every RNG built from here on (space samplers, planner,
  // simplifier). OMPL 1.5 reseeds its global seed generator on every call (the "already started" error it
  // logs is silenced).
  ompl::RNG::setSeed(static_cast<std::uint_fast32_t>(o_.seed));

  // The ends were checked without the pad; the search keeps it, less where an end is nearer the margin.
  model.SetSearchPadPx(std::min({kSearchPadPx, model.ClearancePx(sp.x_start), model.ClearancePx(sp.x_goal)}));

  og::SimpleSetup ss(BoundedSpace(sp.lo, sp.hi));
  const PlannerHandles handles = ConfigureSetup(&ss, sp, &model);

  const Termination& t = *term;
  const double search_end_s = t.max_time_s - PostReserveS(model, sp.x_start, t);  // elapsed time at which the search stops
  const std::function<bool()> search_over = [&t, search_end_s] { return t.ElapsedS() > search_end_s || t.TimeUp(); };
  SearchBudget budget;
  const ob::PlannerStatus status = RunSearch(&ss, t, search_end_s, search_over, &budget);
  r.iterations = Iterations(ss, handles);
  if (!AcceptStatus(status, budget, &r)) return r;
  const bool exact = static_cast<ob::PlannerStatus::StatusType>(status) == ob::PlannerStatus::EXACT_SOLUTION;
  std::vector<Vector6d> xs;
  bool reached = false;
  if (!TakePath(&ss, exact, search_over, sp.x_goal, &xs, &reached, &r)) return r;

  const std::vector<Vector6d> dense = Resample(xs, o_.n_poses);
  std::vector<Vector6d> ys = model.PathY(dense);
  if (reached) {
    if (!(ys.back().norm() < 1e-8)) {
      std::ostringstream os;
      os << "the goal joints do not give the desired pose (||Y|| = " << ys.back().norm() << ")";
      return Finish(&r, Status::kPlanningFailed, os.str());
    }
    ys.back().setZero();
  }
  if (!FillPlan(&model, dense, ys, arm, reached, t, &r)) return r;
  if (joints_by_10 && !FollowJointsBy10(problem, model, ys, t, &r)) return r;
  if (!reached) {
    std::ostringstream os;
    os << (exact ? "OMPL reported an exact solution that does not end on the goal"
                 : "OMPL found an approximate solution only")
       << ": it ends at ||Y|| = " << r.final_distance << " from the goal";
    if (arm) os << " (joint-space distance " << (xs.back() - sp.x_goal).norm() << ")";
    if (!exact) os << ", search stopped by " << budget.Stop();
    return Finish(&r, Status::kNotConverged, os.str());
  }
  return Finish(&r, Status::kSuccess, "");
}

// The bounds of the search (the joint limits shrunk by joint_margin, or the box around the start and the goal
// in Y) and its start; the start and the goal image checked.
bool OmplPlanner::SetUpEnds(const PlanningProblem& problem, Model* model, SearchSpace* sp, PlanResult* r) const {
  Vector6d& x_start = sp->x_start;
  Vector6d& x_goal = sp->x_goal;
  Vector6d& lo = sp->lo;
  Vector6d& hi = sp->hi;
  if (model->arm()) {
    const RobotModel& robot = *problem.robot;
    const Joints qmin = robot.q_min(), qmax = robot.q_max();
    lo = qmin + o_.joint_margin * (qmax - qmin);
    hi = qmax - o_.joint_margin * (qmax - qmin);
    model->SetBounds(lo, hi);
    x_start = problem.q_initial;
  } else {
    x_start = model->image().StartY();
    x_goal.setZero();
    lo = x_start.cwiseMin(x_goal) - Vector6d::Constant(o_.box_margin);
    hi = x_start.cwiseMax(x_goal) + Vector6d::Constant(o_.box_margin);
    model->SetBounds(lo, hi);
  }
  if (!model->Valid(x_start)) return Stop(r, Status::kInvalidInput, "invalid start: " + model->WhyInvalid(x_start));
  // The goal image does not depend on the arm: check it before the inverse kinematics.
  ImageVec s;
  PointVec Z;
  const bool front = model->image().Image(Vector6d::Zero(), &s, &Z, kMinDepthM);
  if (!front) return Stop(r, Status::kInvalidInput, "invalid goal: a point is behind the desired camera");
  if (problem.camera.MinMarginPx(s) < o_.min_margin_px) {
    std::ostringstream os;
    os << "invalid goal: a point of the desired image is " << problem.camera.MinMarginPx(s)
       << " px from the image border, min_margin_px = " << o_.min_margin_px;
    return Stop(r, Status::kInvalidInput, os.str());
  }
  return true;
}

// The goal joints of an arm: the first valid inverse-kinematics solution of the desired pose, from q_initial,
// the middle of the bounds, then kRandomIkSeeds seeds drawn from a fixed generator.
bool OmplPlanner::FindGoalJoints(const PlanningProblem& problem, const Model& model, SearchSpace* sp,
                                 PlanResult* r) const {
  const RobotModel& robot = *problem.robot;
  const Vector6d& lo = sp->lo;
  const Vector6d& hi = sp->hi;
  std::vector<Joints> seeds = {problem.q_initial, 0.5 * (lo + hi)};
  std::mt19937_64 rng(20020501);  // fixed: the goal configuration does not depend on the `seed` option
  for (int k = 0; k < kRandomIkSeeds; ++k) {
    Joints q;
    for (int i = 0; i < 6; ++i) q(i) = std::uniform_real_distribution<double>(lo(i), hi(i))(rng);
    seeds.push_back(q);
  }
  // Only a solution on the start's side of every singularity (det J of the same sign) can be reached by a
  // regular path; a solution on the other side (another wrist or elbow branch) is skipped.
  const int start_sign = model.DetSign(problem.q_initial);
  int other_side = 0;
  for (const Joints& seed : seeds) {
    Joints q;
    if (robot.InverseKinematics(problem.base_T_desired, seed, &q) && model.Valid(q)) {
      if (model.DetSign(q) != start_sign) {
        ++other_side;
        continue;
      }
      sp->x_goal = q;
      return true;
    }
  }
  if (other_side > 0) {
    return Stop(r, Status::kPlanningFailed,
                "every inverse-kinematics solution of the desired pose found inside the joint limits (" +
                    std::to_string(other_side) + " from " + std::to_string(seeds.size()) +
                    " seeds) is across a singularity from q_initial (det J of the other sign): no regular joint "
                    "path reaches it");
  }
  return Stop(r, Status::kPlanningFailed, "no inverse-kinematics solution of the desired pose inside the joint limits "
                                          "(shrunk by joint_margin) and away from singularities, from " +
                                              std::to_string(seeds.size()) + " seeds");
}

// The validity checker, the motion validator, the start and the goal, the objective and the planner of the
// chosen algorithm; the setup done.
PlannerHandles OmplPlanner::ConfigureSetup(og::SimpleSetup* ss, const SearchSpace& sp, Model* model) const {
  const ob::StateSpacePtr& space = ss->getStateSpace();
  const ob::SpaceInformationPtr si = ss->getSpaceInformation();
  si->setStateValidityChecker(std::make_shared<ValidityChecker>(si, model));
  si->setMotionValidator(std::make_shared<MotionValidator>(si, model));
  si->setStateValidityCheckingResolution(kBaseResolution);
  model->SetBaseStep(kBaseResolution * space->getMaximumExtent());

  ob::ScopedState<ob::RealVectorStateSpace> start(space), goal(space);
  for (int i = 0; i < 6; ++i) {
    start[i] = sp.x_start(i);
    goal[i] = sp.x_goal(i);
  }
  ss->setStartAndGoalStates(start, goal);

  ob::OptimizationObjectivePtr objective = std::make_shared<ob::PathLengthOptimizationObjective>(si);
  if (o_.objective == Objective::kLengthClearance) {
    auto multi = std::make_shared<ob::MultiOptimizationObjective>(si);
    multi->addObjective(objective, 1.0);
    multi->addObjective(std::make_shared<ClearanceObjective>(si, model), o_.clearance_weight);
    multi->lock();
    // Admissible: the length term alone, the clearance term is >= 0.
    multi->setCostToGoHeuristic(&ob::goalRegionCostToGo);
    objective = multi;
  }
  ss->setOptimizationObjective(objective);

  PlannerHandles h;
  switch (o_.algorithm) {
    case Algorithm::kRRTConnect: {
      auto p = std::make_shared<og::RRTConnect>(si);
      if (o_.range > 0.0) p->setRange(o_.range);
      ss->setPlanner(p);
      break;
    }
    case Algorithm::kRRTstar: {
      h.rrtstar = std::make_shared<og::RRTstar>(si);
      if (o_.range > 0.0) h.rrtstar->setRange(o_.range);
      ss->setPlanner(h.rrtstar);
      break;
    }
    case Algorithm::kPRMstar:
      h.prmstar = std::make_shared<og::PRMstar>(si);
      ss->setPlanner(h.prmstar);
      break;
    case Algorithm::kBITstar:
      h.bitstar = std::make_shared<og::BITstar>(si);
      // BIT*'s pruning (after a better solution) runs without looking at the termination condition: measured
      // 10-16 ms past it on unknown_nonplanar_bad (the conformance check HonoursAShortTimeLimit failed on about
      // half of its runs once the state checks got faster). Off, the search stops within the Termination.
      h.bitstar->setPruning(false);
      ss->setPlanner(h.bitstar);
      break;
  }
  ss->setup();
  return h;
}

// The Termination bounds all the work, post-processing included: the search and the simplifier stop
// post_reserve_s before its limit, and the post-processing stops at the limit (timeout, the poses checked so
// far kept). The post-processing costs about one validity check per resampled pose: time a few checks now,
// keep twice that for the n_poses + 1 poses plus 1 ms, at least a tenth of what is left (OMPL overruns its
// termination condition by a few ms) and at most half.
double OmplPlanner::PostReserveS(const Model& model, const Vector6d& x_start, const Termination& t) const {
  double post_reserve_s = 0.0;
  if (std::isfinite(t.max_time_s)) {
    constexpr int kProbeChecks = 8;
    const double probe_start_s = t.ElapsedS();
    ImageVec s_probe;
    PointVec Z_probe;
    for (int i = 0; i < kProbeChecks; ++i) model.Valid(x_start, &s_probe, &Z_probe);
    const double per_check_s = (t.ElapsedS() - probe_start_s) / kProbeChecks;
    const double left_s = std::max(0.0, t.max_time_s - t.ElapsedS());
    post_reserve_s = std::min(0.5 * left_s, std::max(0.1 * left_s, 2.0 * (o_.n_poses + 1) * per_check_s + 1e-3));
  }
  return post_reserve_s;
}

// The search, within time_s, the search's share of the Termination and the iteration budget (the option
// iterations and Termination::max_iterations, the smaller): *budget says what it was given and what stopped it.
ob::PlannerStatus OmplPlanner::RunSearch(og::SimpleSetup* ss, const Termination& t, double search_end_s,
                                         const std::function<bool()>& search_over, SearchBudget* budget) const {
  budget->time_s = std::min(o_.time_s, std::max(0.0, search_end_s - t.ElapsedS()));
  const double deadline_s = t.ElapsedS() + budget->time_s;
  // A deterministic budget: the planner's own iterations, counted as evaluations of the termination condition
  // (RRTConnect evaluates it once per iteration), so that the same seed gives the same plan whatever the
  // machine's load, as long as the clock does not fire first (it then says so: SearchBudget::Stop).
  long limit = std::numeric_limits<long>::max();
  if (o_.iterations > 0) limit = o_.iterations;
  if (t.max_iterations < std::numeric_limits<long>::max()) limit = std::min(limit, t.max_iterations);
  budget->iterations = limit < std::numeric_limits<long>::max() ? limit : 0;
  ob::PlannerTerminationCondition ptc([&t, &search_over, deadline_s, limit, budget] {
    if (budget->evaluations >= limit) {
      budget->by_iterations = true;
      return true;
    }
    ++budget->evaluations;
    return t.ElapsedS() > deadline_s || search_over();
  });
  return ss->solve(ptc);
}

// The solution path, simplified when exact and time is left, as states *xs (at least two); *reached when it
// ends on the goal.
bool OmplPlanner::TakePath(og::SimpleSetup* ss, bool exact, const std::function<bool()>& search_over,
                           const Vector6d& x_goal, std::vector<Vector6d>* xs, bool* reached, PlanResult* r) const {
  if (!ss->haveSolutionPath()) return Stop(r, Status::kPlanningFailed, "OMPL reported a solution but gave no path");
  og::PathGeometric path = ss->getSolutionPath();
  if (exact && o_.simplify && path.getStateCount() > 2 && !search_over()) {
    // Bounded by the simplifier's own loop caps (deterministic); only the search's share of the Termination
    // cuts it short (and when that is used up, the path is not simplified: OMPL's simplifier does a round of
    // work even with a condition that has already fired).
    ss->getPathSimplifier()->simplify(path, ob::PlannerTerminationCondition(search_over));
  }
  for (std::size_t k = 0; k < path.getStateCount(); ++k) xs->push_back(ToVec(path.getState(k)));
  if (xs->empty()) return Stop(r, Status::kPlanningFailed, "OMPL returned an empty path");
  if (xs->size() == 1) xs->push_back(xs->front());
  // With a GoalState an exact path ends on a copy of the goal; a residual within 1e-9 (state units) is
  // snapped onto it. Anything farther is not the goal.
  *reached = false;
  if (exact && (xs->back() - x_goal).norm() <= 1e-9) {
    xs->back() = x_goal;
    *reached = true;
  }
  return true;
}

// Images and depths of the resampled poses, each state and each segment between consecutive ones re-checked
// on the way (the segment check ends on the state, so a state costs one check when the segment is short).
bool OmplPlanner::FillPlan(Model* model, const std::vector<Vector6d>& dense, const std::vector<Vector6d>& ys,
                           bool arm, bool reached, const Termination& t, PlanResult* r) const {
  const int N = o_.n_poses;
  r->poses_Y.reserve(N + 1);
  r->image_px.reserve(N + 1, 2 * model->image().n_points());
  r->depths.reserve(N + 1, model->image().n_points());
  if (arm) r->joints.reserve(N + 1);
  model->SetTolerancePx(kPlanMarginTolerancePx);
  ImageVec s_prev;
  for (int k = 0; k <= N; ++k) {
    if (k % kPosesPerTimeCheck == 0 && t.TimeUp()) return OutOfTime(r, k, N, "re-checking the resampled path");
    ImageVec s;
    PointVec Z;
    double tv = 0.0;
    const bool ok = k == 0 ? model->Valid(dense[k], &s, &Z) : model->CheckSegment(dense[k - 1], dense[k], &tv, &s_prev, &s, &Z);
    if (!ok && !model->Valid(dense[k])) {
      return Stop(r, Status::kPlanningFailed, "resampled pose " + std::to_string(k) + " is invalid: " + model->WhyInvalid(dense[k]));
    }
    if (!ok) {
      return Stop(r, Status::kPlanningFailed, "the motion between resampled poses " + std::to_string(k - 1) + " and " +
                                                  std::to_string(k) + " is invalid");
    }
    s_prev = s;
    if (k == N && reached) model->image().Image(Vector6d::Zero(), &s, &Z, kMinDepthM);
    r->poses_Y.push_back(ys[k]);
    r->image_px.push_back(s);
    r->depths.push_back(Z);
    if (arm) r->joints.push_back(dense[k]);
    r->force_attractive.push_back(Vector6d::Zero());
    r->force_visibility.push_back(Vector6d::Zero());
    r->force_joints.push_back(Vector6d::Zero());
  }
  r->final_distance = r->poses_Y.back().norm();
  return true;
}

// Unknown target with an arm: q_k by eq. (10), dq = J^{-1}(q) M(Y, dhat*) dY from q_initial, along the
// resampled path; every q_k must stay inside the joint limits shrunk by joint_margin and J regular.
bool OmplPlanner::FollowJointsBy10(const PlanningProblem& problem, const Model& model, const std::vector<Vector6d>& ys,
                                   const Termination& t, PlanResult* r) const {
  const int N = o_.n_poses;
  const RobotModel& robot = *problem.robot;
  const Joints qmin = robot.q_min(), qmax = robot.q_max();
  const Joints qlo = qmin + o_.joint_margin * (qmax - qmin), qhi = qmax - o_.joint_margin * (qmax - qmin);
  const double scale = model.image().TranslationScale();
  Joints q = problem.q_initial;
  r->joints.clear();
  r->joints.reserve(N + 1);
  for (int k = 0; k <= N; ++k) {
    if (k % kPosesPerTimeCheck == 0 && t.TimeUp()) {
      for (auto* v : {&r->poses_Y, &r->force_attractive, &r->force_visibility, &r->force_joints}) v->resize(k);
      r->image_px.resize(k);
      r->depths.resize(k);
      return OutOfTime(r, k, N, "following the path with the joints by eq. (10)");
    }
    for (int i = 0; i < 6; ++i) {
      if (!(q(i) >= qlo(i) && q(i) <= qhi(i))) {
        std::ostringstream os;
        os << "joint path by eq. (10): at pose " << k << " joint " << i + 1 << " = " << q(i) << " is outside ["
           << qlo(i) << ", " << qhi(i) << "] (the limits shrunk by joint_margin = " << o_.joint_margin << ")";
        return Stop(r, Status::kPlanningFailed, os.str());
      }
    }
    r->joints.push_back(q);
    if (k == N) break;
    const JacobianLu lu(robot.CameraJacobian(q));  // core/joint_path.h
    if (!lu.WellConditioned(o_.min_jacobian_ratio)) {
      std::ostringstream os;
      os << "joint path by eq. (10): the arm is near-singular at pose " << k << " (|det J| / prod ||J_i|| < "
         << o_.min_jacobian_ratio << ")";
      return Stop(r, Status::kPlanningFailed, os.str());
    }
    const Joints dq = lu.Solve(ApplyM(ys[k], ys[k + 1] - ys[k], scale));
    if (!dq.allFinite()) return Stop(r, Status::kPlanningFailed, "joint path by eq. (10): non-finite joint step");
    q += dq;
  }
  return true;
}

}  // namespace

void RegisterOmpl(Registry* registry) {
  ompl_family::AddSpecs(registry, [](Algorithm a) -> PlannerFactory {
    return [a](const Options& o, std::string* error) -> std::unique_ptr<Planner> {
      OmplOptions p;
      if (!OmplOptions::FromOptions(a, o, &p, error)) return nullptr;
      return std::make_unique<OmplPlanner>(p);
    };
  });
}

}  // namespace vsplan
