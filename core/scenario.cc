#include "core/scenario.h"
#include "core/yaml_util.h"
#include "core/limits.h"
#include "core/log.h"
#include "core/text.h"

#include <yaml-cpp/yaml.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <set>
#include <sstream>
#include <tuple>

namespace vsplan {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kMinDepthM = 1e-3;   // every target point must be at Z > this in both cameras
constexpr double kRigidTol = 1e-6;    // tolerance on a rigid-transform matrix given in the file
constexpr double kConsistencyTol = 1e-6;

std::string Num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

std::string Join(const std::string& a, const std::string& b) { return JoinKey(a, b); }

std::string Describe(const YAML::Node& n) { return DescribeYaml(n); }

// YamlBoundsProblem refused the text (its message is already kept).
struct BoundsRefused {};

// A number as written with few digits, as a person types it: at most 5 significant digits, no exponent ("2.8",
// "-1.57", "3.1416", "45"; not "0.20824441339449887" or "1e-3").
bool ShortDecimal(const std::string& text) {
  if (text.size() > 8 || text.find_first_of("eE") != std::string::npos) return false;
  std::string digits;
  for (char c : text) {
    if (std::isdigit(static_cast<unsigned char>(c))) digits += c;
  }
  const size_t first = digits.find_first_not_of('0');
  return first == std::string::npos || digits.size() - first <= 5;
}

// "2.8" has a fraction, "3", "3.0" and "-0" do not.
bool HasFraction(const std::string& text) {
  const size_t dot = text.find('.');
  return dot != std::string::npos && text.find_first_of("123456789", dot) != std::string::npos;
}

// The radians rule of theta_u_deg (docs/scenario.md, "Plausibility warnings"): a rotation that is a valid angle
// in radians (0 < |theta u| <= pi), written as a person types radians (every component a short decimal, one at
// least with a fraction: 2.8, 1.57, 0.785). Degrees typed by hand are rarely both that small and fractional;
// machine-written files (%.17g, the generated header) are not checked.
std::string RadiansProblem(const YAML::Node& tu, const Eigen::Vector3d& deg) {
  const double angle = deg.norm();
  if (!(angle > 0.0) || angle > kPi + 5e-4) return "";
  bool fraction = false;
  std::string written;
  for (int i = 0; i < 3; ++i) {
    const std::string text = tu[i].Scalar();
    if (!ShortDecimal(text)) return "";
    fraction = fraction || HasFraction(text);
    written += (i == 0 ? "[" : ", ") + text;
  }
  if (!fraction) return "";
  std::ostringstream os;
  os << written << "] is a rotation of " << angle << " deg; read as radians it would be " << std::setprecision(4)
     << angle * 180.0 / kPi << " deg (the key is in degrees: were radians meant?)";
  return os.str();
}

// The scenario reader: the shared checks of YamlReader, plus lists, matrices, poses and intrinsics.
class Reader : public YamlReader {
 public:
  // Plausibility warnings found while reading ("KEY: message"), and whether the radians rule applies (not to a
  // file `vsplan generate` wrote).
  std::vector<std::string> warnings;
  bool hand_written = true;

  // A list of exactly `count` finite numbers. `where` prefixes the problem ("point 3: ").
  bool Numbers(const YAML::Node& n, const std::string& key, int count, double* out, const std::string& where = "") {
    if (!n.IsDefined() || !n.IsSequence() || static_cast<int>(n.size()) != count) {
      return Fail(key, where + "expected a list of " + std::to_string(count) + " numbers, got " + Describe(n));
    }
    for (int i = 0; i < count; ++i) {
      if (!Number(n[i], key, &out[i], where + "element " + std::to_string(i + 1) + ": ")) return false;
    }
    return true;
  }

  // A list of `rows` lists of `cols` numbers.
  bool Matrix(const YAML::Node& n, const std::string& key, int rows, int cols, Eigen::MatrixXd* out) {
    const std::string shape = std::to_string(rows) + " rows of " + std::to_string(cols) + " numbers";
    if (!n.IsDefined() || !n.IsSequence() || static_cast<int>(n.size()) != rows) {
      return Fail(key, "expected a list of " + shape + ", got " + Describe(n));
    }
    out->resize(rows, cols);
    for (int r = 0; r < rows; ++r) {
      Eigen::VectorXd row(cols);
      if (!Numbers(n[r], key, cols, row.data(), "row " + std::to_string(r + 1) + ": ")) return false;
      out->row(r) = row.transpose();
    }
    return true;
  }

  template <int N>
  bool Vector(const YAML::Node& n, const std::string& key, Eigen::Matrix<double, N, 1>* out) {
    return Numbers(n, key, N, out->data());
  }

  // A pose map (keys already checked by the caller): either `matrix` (4 x 4 rigid transform) or
  // `translation_m` | `translation_mm` (required) with `theta_u_deg` (default 0).
  bool ReadPose(const YAML::Node& m, const std::string& path, Pose* out) {
    const YAML::Node mat = m["matrix"], tm = m["translation_m"], tmm = m["translation_mm"], tu = m["theta_u_deg"];
    if (mat.IsDefined()) {
      if (tm.IsDefined() || tmm.IsDefined() || tu.IsDefined()) {
        return Fail(path, "give either matrix or translation/theta_u_deg, not both");
      }
      Eigen::MatrixXd M;
      if (!Matrix(mat, Join(path, "matrix"), 4, 4, &M)) return false;
      return RigidFromMatrix(M, Join(path, "matrix"), out);
    }
    if (tm.IsDefined() && tmm.IsDefined()) return Fail(path, "give translation_m or translation_mm, not both");
    if (!tm.IsDefined() && !tmm.IsDefined()) {
      return Fail(Join(path, "translation_m"), "missing required key (or translation_mm, or matrix)");
    }
    Eigen::Vector3d t, theta_u_deg = Eigen::Vector3d::Zero();
    if (tm.IsDefined() && !Vector<3>(tm, Join(path, "translation_m"), &t)) return false;
    if (tmm.IsDefined()) {
      if (!Vector<3>(tmm, Join(path, "translation_mm"), &t)) return false;
      t *= 1e-3;
    }
    if (tu.IsDefined() && !Vector<3>(tu, Join(path, "theta_u_deg"), &theta_u_deg)) return false;
    if (tu.IsDefined() && hand_written && path != "disturbances.hand_eye_error") {  // an error is small by nature
      const std::string radians = RadiansProblem(tu, theta_u_deg);
      if (!radians.empty()) warnings.push_back(Join(path, "theta_u_deg") + ": " + radians);
    }
    *out = Pose::FromThetaU(t, theta_u_deg * (kPi / 180.0));
    return true;
  }

  bool RigidFromMatrix(const Eigen::MatrixXd& M, const std::string& key, Pose* out) {
    const Eigen::RowVector4d last(0.0, 0.0, 0.0, 1.0);
    const double last_err = (M.row(3) - last).cwiseAbs().maxCoeff();
    if (last_err > kRigidTol) return Fail(key, "last row must be 0 0 0 1");
    const Eigen::Matrix3d R = M.block<3, 3>(0, 0);
    const double orth_err = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
    if (orth_err > kRigidTol) {
      return Fail(key, "the rotation block is not orthonormal (max |R^T R - I| = " + Num(orth_err) + ")");
    }
    const double det = R.determinant();
    if (std::fabs(det - 1.0) > kRigidTol) {
      return Fail(key, "the rotation block must have determinant +1, got " + Num(det));
    }
    // Project onto SO(3) so the residual (<= 1e-6) does not accumulate downstream.
    Eigen::JacobiSVD<Eigen::Matrix3d> svd(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
    out->R = svd.matrixU() * svd.matrixV().transpose();
    out->t = M.block<3, 1>(0, 3);
    return true;
  }

  // Reads `intrinsics` ({au, av, auv, u0, v0}; missing ones keep the value in *cam) or `matrix` (3 x 3 K)
  // from the camera map `m`.
  bool ReadIntrinsics(const YAML::Node& m, const std::string& path, Camera* cam) {
    const YAML::Node intr = m["intrinsics"], mat = m["matrix"];
    if (intr.IsDefined() && mat.IsDefined()) return Fail(path, "give intrinsics or matrix, not both");
    if (intr.IsDefined()) {
      const std::string ip = Join(path, "intrinsics");
      if (!CheckKeys(intr, ip, {"au", "av", "auv", "u0", "v0"})) return false;
      const std::pair<const char*, double*> fields[] = {
          {"au", &cam->au}, {"av", &cam->av}, {"auv", &cam->auv}, {"u0", &cam->u0}, {"v0", &cam->v0}};
      for (const auto& f : fields) {
        const YAML::Node v = intr[f.first];
        if (v.IsDefined() && !Number(v, Join(ip, f.first), f.second)) return false;
      }
    }
    if (mat.IsDefined()) {
      const std::string mp = Join(path, "matrix");
      Eigen::MatrixXd K;
      if (!Matrix(mat, mp, 3, 3, &K)) return false;
      if (K(1, 0) != 0.0 || K(2, 0) != 0.0 || K(2, 1) != 0.0 || K(2, 2) != 1.0) {
        return Fail(mp, "expected [[au, auv, u0], [0, av, v0], [0, 0, 1]]");
      }
      cam->au = K(0, 0);
      cam->auv = K(0, 1);
      cam->u0 = K(0, 2);
      cam->av = K(1, 1);
      cam->v0 = K(1, 2);
    }
    return true;
  }

};

const std::vector<std::string> kPoseKeys = {"translation_m", "translation_mm", "theta_u_deg", "matrix"};

std::vector<std::string> WithPoseKeys(std::vector<std::string> extra) {
  extra.insert(extra.end(), kPoseKeys.begin(), kPoseKeys.end());
  return extra;
}

std::string Trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}

// The planner.options keys an override sets: planner.options.K=V, planner.options={K: V}, planner={options: {K: V}}.
void PlannerOptionKeys(const std::vector<std::string>& parts, const YAML::Node& value, std::vector<std::string>* keys) {
  if (parts.size() >= 3 && parts[0] == "planner" && parts[1] == "options") {
    keys->push_back(parts[2]);
    return;
  }
  YAML::Node opts;
  if (parts.size() == 2 && parts[0] == "planner" && parts[1] == "options") opts.reset(value);
  if (parts.size() == 1 && parts[0] == "planner" && value.IsMap()) opts.reset(value["options"]);
  if (!opts.IsDefined() || !opts.IsMap()) return;
  for (const auto& kv : opts) {
    if (kv.first.IsScalar()) keys->push_back(kv.first.Scalar());
  }
}

// "a.b.c=value": sets root.a.b.c to the YAML value, creating the intermediate maps. Adds the planner.options
// keys it sets to *option_keys.
bool ApplyOverride(YAML::Node* root, const std::string& ov, std::string* err, std::vector<std::string>* option_keys) {
  const std::string name = "--set '" + ov + "'";
  const auto eq = ov.find('=');
  std::vector<std::string> parts;
  if (eq != std::string::npos) {
    std::stringstream ss(Trim(ov.substr(0, eq)));
    std::string part;
    while (std::getline(ss, part, '.')) parts.push_back(Trim(part));
    const std::string key = Trim(ov.substr(0, eq));
    if (!key.empty() && key.back() == '.') parts.push_back("");
  }
  if (eq == std::string::npos || parts.empty() ||
      std::any_of(parts.begin(), parts.end(), [](const std::string& p) { return p.empty(); })) {
    *err = name + ": expected key.path=value";
    return false;
  }
  YAML::Node value;
  try {
    const std::string bound = YamlBoundsProblem(ov.substr(eq + 1), static_cast<int>(parts.size()));
    if (!bound.empty()) {
      *err = name + ": the value: " + bound;
      return false;
    }
    value = YAML::Load(ov.substr(eq + 1));
  } catch (const YAML::Exception& e) {
    *err = name + ": the value is not valid YAML (" + YamlErrorMessage(e) + ")";
    return false;
  }
  if (!root->IsDefined() || root->IsNull()) root->reset(YAML::Node(YAML::NodeType::Map));
  if (!root->IsMap()) {
    *err = name + ": the document is not a map";
    return false;
  }
  YAML::Node cur;
  cur.reset(*root);
  std::string path;
  for (size_t i = 0; i + 1 < parts.size(); ++i) {
    path = Join(path, parts[i]);
    YAML::Node child = cur[parts[i]];
    if (!child.IsDefined() || child.IsNull()) {
      cur[parts[i]] = YAML::Node(YAML::NodeType::Map);
      child.reset(cur[parts[i]]);
    } else if (!child.IsMap()) {
      *err = name + ": " + path + " is not a map";
      return false;
    }
    cur.reset(child);
  }
  cur[parts.back()] = value;
  PlannerOptionKeys(parts, value, option_keys);
  return true;
}

std::string JointUnit(const DhJoint& j) { return j.type == JointType::kPrismatic ? " m" : " rad"; }

// "" when q is inside the limits, else "joint 3 = 2.9 rad is outside its limits [-2.8, 2.8]".
std::string JointLimitProblem(const RobotModel& robot, const Joints& q) {
  for (int i = 0; i < 6; ++i) {
    const DhJoint& j = robot.joints()[static_cast<size_t>(i)];
    if (!std::isfinite(q(i)) || q(i) < j.q_min || q(i) > j.q_max) {
      return "joint " + std::to_string(i + 1) + " = " + Num(q(i)) + JointUnit(j) + " is outside its limits [" +
             Num(j.q_min) + ", " + Num(j.q_max) + "]";
    }
  }
  return "";
}

bool PoseIsRigid(const Pose& p) {
  return p.R.allFinite() && p.t.allFinite() &&
         (p.R.transpose() * p.R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() <= kRigidTol &&
         p.R.determinant() > 0.0;
}

// "" when every point is at Z > kMinDepthM in the camera cTo, else the problem for point j (1-based).
std::string DepthProblem(const Pose& cTo, const Points3& X, const std::string& camera_name) {
  for (int j = 0; j < X.cols(); ++j) {
    const double Z = cTo.Apply(X.col(j)).z();
    if (!(Z > kMinDepthM)) {
      return "target point " + std::to_string(j + 1) + (Z <= 0.0 ? " is behind the " : " is too close to the ") +
             camera_name + " camera (Z = " + Num(Z) + " m, must be > " + Num(kMinDepthM) + " m)";
    }
  }
  return "";
}

// "" when the target is not degenerate (core/limits.h: coincident or collinear points), else the problem.
std::string TargetShapeProblem(const Points3& X) {
  const int n = static_cast<int>(X.cols());
  double extent = 0.0;
  for (int j = 0; j < n; ++j) {
    for (int k = j + 1; k < n; ++k) extent = std::max(extent, (X.col(j) - X.col(k)).norm());
  }
  if (!(extent > 0.0)) return "all the points coincide";
  if (!std::isfinite(extent)) {  // the distances overflow: name the coordinate, not "inf m"
    Eigen::Index row = 0, col = 0;
    X.cwiseAbs().maxCoeff(&row, &col);
    return "point " + std::to_string(col + 1) + " has a coordinate of " + Num(X(row, col)) +
           " m: the target spans more than the " + Num(kMaxTargetExtentM) + " m allowed";
  }
  if (!(extent <= kMaxTargetExtentM)) {
    return "the target spans " + Num(extent) + " m, more than the " + Num(kMaxTargetExtentM) + " m allowed";
  }
  for (int j = 0; j < n; ++j) {
    for (int k = j + 1; k < n; ++k) {
      const double d = (X.col(j) - X.col(k)).norm();
      if (d <= kDegenerateRelTol * extent) {
        return "points " + std::to_string(j + 1) + " and " + std::to_string(k + 1) + " coincide (" + Num(d) +
               " m apart, the target spans " + Num(extent) + " m; at least " + Num(kDegenerateRelTol) +
               " of it is needed)";
      }
    }
  }
  const Eigen::Matrix<double, 3, Eigen::Dynamic> centred = X.colwise() - X.rowwise().mean();
  const Eigen::Vector3d sv = Eigen::JacobiSVD<Eigen::MatrixXd>(centred).singularValues();
  if (sv(1) <= kDegenerateRelTol * sv(0)) {
    return "the points are collinear (second singular value of the centred points " + Num(sv(1)) +
           " m, at most " + Num(kDegenerateRelTol) + " of the first, " + Num(sv(0)) + " m)";
  }
  return "";
}

// The RMS spread (px) of an image's points about their centroid, along the image direction where it is
// smallest: the square root of the smaller eigenvalue of their 2 x 2 covariance.
double MinorImageSpreadPx(const ImageVec& s) {
  const int n = static_cast<int>(s.size() / 2);
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (int j = 0; j < n; ++j) mean += s.segment<2>(2 * j);
  mean /= n;
  Eigen::Matrix2d C = Eigen::Matrix2d::Zero();
  for (int j = 0; j < n; ++j) {
    const Eigen::Vector2d d = s.segment<2>(2 * j) - mean;
    C += d * d.transpose() / n;
  }
  const double tr = C.trace(), det = C.determinant();
  const double lmin = 0.5 * tr - std::sqrt(std::max(0.0, 0.25 * tr * tr - det));
  return std::sqrt(std::max(0.0, lmin));
}

// "" when the image of the target through `cam` from cTo is spread enough for a control law
// (kMinImageSpreadPx), else the problem.
std::string ImageSpreadProblem(const Camera& cam, const Pose& cTo, const Points3& X, const std::string& which) {
  ImageVec s;
  ProjectPoints(cam, cTo, X, &s, nullptr);
  const double spread = MinorImageSpreadPx(s);
  if (spread >= kMinImageSpreadPx) return "";
  return "the target is degenerate in the " + which + " image: its points spread " + Num(spread) +
         " px (RMS about their centroid, across their narrowest image direction), at least " +
         Num(kMinImageSpreadPx) + " px is needed for a control law (too small, too far, seen edge-on or "
         "collinear)";
}

// The keys of the flat sections the loop consumes as they are (control, noise, stop, timing): the name, the
// field of the section's struct (core/scenario.h) and what Scenario::IsValid requires of it. The reader's key
// list, the reading and the checks all come from these rows.
enum class Bound { kNone, kPositive, kNonNegative };  // > 0, >= 0 (and finite)
enum class Span { kNone, kDuration, kLoop };  // kDuration: at most kMaxTimeS; kLoop: also at most kMaxSimSteps periods

template <class S>
struct Key {
  const char* name;
  double S::*number;         // a number bounded by `bound`,
  bool S::*flag;             // or a flag (true/false, or one of the two words of `choice`),
  std::uint64_t S::*seed;    // or a 64-bit seed,
  int S::*integer;           // or an integer in [lo, hi]
  Bound bound;
  Span span;
  // a flag written as a word: choice[0] sets it false, choice[1] true; with `integer`, one of up to three
  // words stored as its index (choice[2] may be null)
  const char* choice[4];
  int lo, hi;
};

template <class S>
Key<S> Number(const char* name, double S::*field, Bound bound, Span span = Span::kNone) {
  return {name, field, nullptr, nullptr, nullptr, bound, span, {nullptr, nullptr, nullptr, nullptr}, 0, 0};
}
template <class S>
Key<S> Flag(const char* name, bool S::*field) {
  return {name, nullptr, field, nullptr, nullptr, Bound::kNone, Span::kNone, {nullptr, nullptr, nullptr, nullptr}, 0, 0};
}
// One of two words, stored as a flag: `if_false` or `if_true`.
template <class S>
Key<S> Choice(const char* name, bool S::*field, const char* if_false, const char* if_true) {
  return {name, nullptr, field, nullptr, nullptr, Bound::kNone, Span::kNone, {if_false, if_true, nullptr, nullptr}, 0, 0};
}
// One of four words, stored as its index 0 to 3.
template <class S>
Key<S> Word(const char* name, int S::*field, const char* w0, const char* w1, const char* w2, const char* w3) {
  return {name, nullptr, nullptr, nullptr, field, Bound::kNone, Span::kNone, {w0, w1, w2, w3}, 0, 3};
}
template <class S>
Key<S> Seed(const char* name, std::uint64_t S::*field) {
  return {name, nullptr, nullptr, field, nullptr, Bound::kNone, Span::kNone, {nullptr, nullptr, nullptr, nullptr}, 0, 0};
}
template <class S>
Key<S> Integer(const char* name, int S::*field, int lo, int hi) {
  return {name, nullptr, nullptr, nullptr, field, Bound::kNone, Span::kNone, {nullptr, nullptr}, lo, hi};
}

const Key<ControlSettings> kControlKeys[] = {
    Number("gain", &ControlSettings::gain, Bound::kPositive),
    Number("period_s", &ControlSettings::period_s, Bound::kPositive, Span::kDuration),
    Number("reference_period_s", &ControlSettings::reference_period_s, Bound::kNonNegative, Span::kLoop),
    Flag("feed_forward", &ControlSettings::feed_forward),
    Number("ramp_s", &ControlSettings::ramp_s, Bound::kNonNegative, Span::kDuration),
    // the tracker and its two options (issue 15, planners/classic/predictive.h)
    Choice("tracker", &ControlSettings::tracker_predictive, "feed_forward", "predictive"),
    Integer("horizon", &ControlSettings::horizon, 1, 50),
    Number("effort_weight", &ControlSettings::effort_weight, Bound::kNonNegative),
    // the Broyden-corrected interaction matrix of the feed-forward law (issue 12, planners/classic/broyden.h)
    // and the on-line estimate of the intrinsics and depth scale (issue 26, planners/classic/adaptive.h)
    Word("jacobian", &ControlSettings::jacobian, "model", "broyden", "adaptive", "auto"),
    Number("broyden_rate", &ControlSettings::broyden_rate, Bound::kPositive),
    Number("broyden_min_motion_px", &ControlSettings::broyden_min_motion_px, Bound::kNonNegative),
    Number("adaptive_min_motion_px", &ControlSettings::adaptive_min_motion_px, Bound::kNonNegative),
    Number("adaptive_noise_px", &ControlSettings::adaptive_noise_px, Bound::kPositive),
    Number("adaptive_prior_percent", &ControlSettings::adaptive_prior_percent, Bound::kPositive),
    // receding-horizon replanning from the current image (issue 26, planners/classic/replanning.h)
    Choice("replan", &ControlSettings::replan, "off", "on"),
    Number("replan_error_px", &ControlSettings::replan_error_px, Bound::kPositive),
    Number("replan_interval_s", &ControlSettings::replan_interval_s, Bound::kNonNegative),
    Integer("replan_max", &ControlSettings::replan_max, 0, 10000),
    Number("replan_time_s", &ControlSettings::replan_time_s, Bound::kPositive, Span::kDuration),
    Choice("replan_anchor", &ControlSettings::replan_anchor, "off", "on"),
    Choice("replan_other_view", &ControlSettings::replan_other_view, "off", "on")};
const Key<NoiseSettings> kNoiseKeys[] = {Number("sigma_px", &NoiseSettings::sigma_px, Bound::kNonNegative),
                                         Seed("seed", &NoiseSettings::seed),
                                         Flag("quantise", &NoiseSettings::quantise)};
const Key<StopSettings> kStopKeys[] = {
    Number("convergence_px", &StopSettings::convergence_px, Bound::kPositive),
    Number("extra_time_s", &StopSettings::extra_time_s, Bound::kNonNegative, Span::kLoop),
    Number("max_time_s", &StopSettings::max_time_s, Bound::kNonNegative, Span::kLoop),
    Number("max_wall_s", &StopSettings::max_wall_s, Bound::kNonNegative, Span::kDuration)};
// `timing`: the law and the limits (read limits first; their bounds are TimingLimits::IsValid's, for topp).
const Key<TimingSettings> kTimingLawKeys[] = {Choice("law", &TimingSettings::topp, "uniform", "topp")};
const Key<TimingLimits> kTimingLimitKeys[] = {
    Number("max_linear_mps", &TimingLimits::max_linear_mps, Bound::kNone),
    Number("max_angular_radps", &TimingLimits::max_angular_radps, Bound::kNone),
    Number("max_linear_mps2", &TimingLimits::max_linear_mps2, Bound::kNone),
    Number("max_angular_radps2", &TimingLimits::max_angular_radps2, Bound::kNone),
    Number("max_joint_velocity", &TimingLimits::max_joint_velocity, Bound::kNone),
    Number("max_joint_acceleration", &TimingLimits::max_joint_acceleration, Bound::kNone),
    Number("max_image_speed_pxps", &TimingLimits::max_image_speed_pxps, Bound::kNone)};

template <class S, std::size_t N>
void AddKeyNames(const Key<S> (&keys)[N], std::vector<std::string>* names) {
  for (const Key<S>& k : keys) names->push_back(k.name);
}

// A word of the two of k.choice into the flag *out.
template <class S>
bool ReadChoice(const YAML::Node& v, const std::string& key, const Key<S>& k, bool* out, Reader* rd) {
  std::string word;
  if (!rd->String(v, key, &word)) return false;
  if (word != k.choice[0] && word != k.choice[1]) {
    return rd->Fail(key, std::string("expected ") + k.choice[0] + " or " + k.choice[1] + ", got '" + word + "'");
  }
  *out = word == k.choice[1];
  return true;
}

// One of the words of k.choice into *out (its index).
template <class S>
bool ReadWord(const YAML::Node& v, const std::string& key, const Key<S>& k, int* out, Reader* rd) {
  std::string word;
  if (!rd->String(v, key, &word)) return false;
  std::string expected;
  for (int i = 0; i < 4 && k.choice[i] != nullptr; ++i) {
    if (word == k.choice[i]) {
      *out = i;
      return true;
    }
    expected += std::string(expected.empty() ? "" : ", ") + k.choice[i];
  }
  return rd->Fail(key, "expected one of " + expected + ", got '" + word + "'");
}

// Reads the keys of the map `m` (the section `name`, keys already checked) into *out as their rows say.
template <class S, std::size_t N>
bool ReadKeys(const YAML::Node& m, const char* name, const Key<S> (&keys)[N], S* out, Reader* rd) {
  for (const Key<S>& k : keys) {
    const YAML::Node v = m[k.name];
    if (!v.IsDefined()) continue;
    const std::string key = Join(name, k.name);
    long long i = 0;
    const bool ok = k.number != nullptr    ? rd->Number(v, key, &(out->*k.number))
                    : k.choice[0] != nullptr && k.integer != nullptr ? ReadWord(v, key, k, &(out->*k.integer), rd)
                    : k.choice[0] != nullptr ? ReadChoice(v, key, k, &(out->*k.flag), rd)
                    : k.flag != nullptr      ? rd->Bool(v, key, &(out->*k.flag))
                    : k.integer != nullptr   ? rd->Integer(v, key, k.lo, k.hi, &i)
                                             : rd->Unsigned64(v, key, &(out->*k.seed));
    if (!ok) return false;
    if (k.integer != nullptr && k.choice[0] == nullptr) out->*k.integer = static_cast<int>(i);
  }
  return true;
}

// Reads the optional section `name` of `root` into *out, key by key as its rows say.
template <class S, std::size_t N>
bool ReadSection(const YAML::Node& root, const char* name, const Key<S> (&keys)[N], S* out, Reader* rd) {
  const YAML::Node m = root[name];
  if (!m.IsDefined()) return true;
  std::vector<std::string> names;
  AddKeyNames(keys, &names);
  return rd->CheckKeys(m, name, names) && ReadKeys(m, name, keys, out, rd);
}

std::string BoundProblem(const std::string& key, double value, Bound bound) {
  const bool strict = bound == Bound::kPositive;
  if (bound == Bound::kNone || (std::isfinite(value) && (strict ? value > 0.0 : value >= 0.0))) return "";
  return key + ": must be a finite number " + (strict ? "> 0" : ">= 0") + ", got " + Num(value);
}

// "" or "KEY: problem" for the first number of the section out of its bound.
template <class S, std::size_t N>
std::string SectionBoundProblem(const char* name, const Key<S> (&keys)[N], const S& s) {
  for (const Key<S>& k : keys) {
    const std::string problem = k.number != nullptr ? BoundProblem(Join(name, k.name), s.*k.number, k.bound) : "";
    if (!problem.empty()) return problem;
  }
  return "";
}

std::string DurationProblem(const std::string& key, double value_s) {
  if (value_s > kMaxTimeS) return key + ": must be <= " + Num(kMaxTimeS) + " s, got " + Num(value_s);
  return "";
}

// A duration of the loop in control periods, checked in doubles before any conversion.
std::string PeriodsProblem(const std::string& key, double value_s, double period_s) {
  const double periods = std::ceil(value_s / period_s);
  if (periods <= static_cast<double>(kMaxSimSteps)) return "";
  return key + ": " + Num(value_s) + " s at control.period_s = " + Num(period_s) + " s is " + Num(periods) +
         " control periods, more than the " + std::to_string(kMaxSimSteps) + " of one run (docs/scenario.md, Limits)";
}

// "" or "KEY: problem" for the first duration of the section over kMaxTimeS.
template <class S, std::size_t N>
std::string SectionDurationProblem(const char* name, const Key<S> (&keys)[N], const S& s) {
  for (const Key<S>& k : keys) {
    if (k.number == nullptr || k.span == Span::kNone) continue;
    const std::string problem = DurationProblem(Join(name, k.name), s.*k.number);
    if (!problem.empty()) return problem;
  }
  return "";
}

// The same for the durations of the loop (kLoop) over kMaxSimSteps control periods.
template <class S, std::size_t N>
std::string SectionPeriodsProblem(const char* name, const Key<S> (&keys)[N], const S& s, double period_s) {
  for (const Key<S>& k : keys) {
    if (k.number == nullptr || k.span != Span::kLoop) continue;
    const std::string problem = PeriodsProblem(Join(name, k.name), s.*k.number, period_s);
    if (!problem.empty()) return problem;
  }
  return "";
}

// The reader, one stage per section, in the order of the file format (docs/scenario.md). Each returns false
// with the first problem in the Reader.

bool ReadNameAndDescription(const YAML::Node& root, const std::string& source, Scenario* sc, Reader* rd) {
  sc->name = std::filesystem::path(source).stem().string();
  if (root["name"].IsDefined()) {
    if (!rd->String(root["name"], "name", &sc->name)) return false;
    if (sc->name.empty()) return rd->Fail("name", "must not be empty");
  }
  return !root["description"].IsDefined() || rd->String(root["description"], "description", &sc->description);
}

// `camera` (required): the true camera.
bool ReadCamera(const YAML::Node& root, Scenario* sc, Reader* rd) {
  const YAML::Node cam = root["camera"];
  if (!cam.IsDefined()) return rd->Fail("camera", "missing required key");
  if (!rd->CheckKeys(cam, "camera", {"width_px", "height_px", "intrinsics", "matrix"})) return false;
  long long w = sc->camera_true.width_px, h = sc->camera_true.height_px;
  if (cam["width_px"].IsDefined() && !rd->Integer(cam["width_px"], "camera.width_px", 1, INT_MAX, &w)) return false;
  if (cam["height_px"].IsDefined() && !rd->Integer(cam["height_px"], "camera.height_px", 1, INT_MAX, &h)) {
    return false;
  }
  sc->camera_true.width_px = static_cast<int>(w);
  sc->camera_true.height_px = static_cast<int>(h);
  return rd->ReadIntrinsics(cam, "camera", &sc->camera_true);
}

// `estimated_camera` (optional): error_percent, errors_percent, or explicit intrinsics (missing ones: the true
// camera's).
bool ReadEstimatedCamera(const YAML::Node& root, Scenario* sc, Reader* rd) {
  sc->camera_estimated = sc->camera_true;
  const YAML::Node est = root["estimated_camera"];
  if (!est.IsDefined()) return true;
  if (!rd->CheckKeys(est, "estimated_camera", {"error_percent", "errors_percent", "intrinsics", "matrix"})) {
    return false;
  }
  const int forms = est["error_percent"].IsDefined() + est["errors_percent"].IsDefined() +
                    (est["intrinsics"].IsDefined() || est["matrix"].IsDefined());
  if (forms > 1) return rd->Fail("estimated_camera", "give one of error_percent, errors_percent or intrinsics");
  if (est["errors_percent"].IsDefined()) {
    const YAML::Node e = est["errors_percent"];
    if (!rd->CheckKeys(e, "estimated_camera.errors_percent", {"au", "av", "auv", "u0", "v0"})) return false;
    double pc[5] = {0, 0, 0, 0, 0};
    const char* names[5] = {"au", "av", "auv", "u0", "v0"};
    for (int i = 0; i < 5; ++i) {
      if (e[names[i]].IsDefined() &&
          !rd->Number(e[names[i]], Join("estimated_camera.errors_percent", names[i]), &pc[i])) {
        return false;
      }
    }
    sc->camera_estimated = sc->camera_true.WithErrors(pc[0], pc[1], pc[2], pc[3], pc[4]);
    return true;
  }
  if (est["error_percent"].IsDefined()) {
    double p = 0.0;
    if (!rd->Number(est["error_percent"], "estimated_camera.error_percent", &p)) return false;
    sc->camera_estimated = sc->camera_true.WithError(p);
    return true;
  }
  return rd->ReadIntrinsics(est, "estimated_camera", &sc->camera_estimated);
}

// `target.known`, `target.plane_points` (1-based in the file) and `target.d_hat_m`.
bool ReadTargetKnowledge(const YAML::Node& tg, Scenario* sc, Reader* rd) {
  if (tg["known"].IsDefined() && !rd->Bool(tg["known"], "target.known", &sc->target_known)) return false;
  if (tg["plane_points"].IsDefined()) {
    double idx[3];
    if (!rd->Numbers(tg["plane_points"], "target.plane_points", 3, idx)) return false;
    for (int i = 0; i < 3; ++i) {
      // Range-checked before the conversion: a point number is 1..kMaxPoints.
      if (idx[i] != std::floor(idx[i]) || idx[i] < 1 || idx[i] > kMaxPoints) {
        return rd->Fail("target.plane_points", "element " + std::to_string(i + 1) +
                                                   ": expected a point number (an integer from 1 to " +
                                                   std::to_string(kMaxPoints) + "), got " + Num(idx[i]));
      }
      sc->plane_points[i] = static_cast<int>(idx[i]) - 1;
    }
  }
  return !tg["d_hat_m"].IsDefined() || rd->Number(tg["d_hat_m"], "target.d_hat_m", &sc->d_hat_m);
}

// `target.points_m` of `kind: points`.
bool ReadTargetPoints(const YAML::Node& tg, Scenario* sc, Reader* rd) {
  if (tg["size_m"].IsDefined()) {
    return rd->Fail("target.size_m", "only used by the built-in kinds (planar4, three_planes9)");
  }
  const YAML::Node pts = tg["points_m"];
  if (!pts.IsDefined()) return rd->Fail("target.points_m", "missing required key (kind: points)");
  if (!pts.IsSequence()) return rd->Fail("target.points_m", "expected a list of [x, y, z], got " + Describe(pts));
  const int n = static_cast<int>(pts.size());
  if (n < 4 || n > kMaxPoints) {
    return rd->Fail("target.points_m",
                    "expected 4 to " + std::to_string(kMaxPoints) + " points, got " + std::to_string(n));
  }
  sc->points_target.resize(3, n);
  for (int j = 0; j < n; ++j) {
    Eigen::Vector3d p;
    if (!rd->Numbers(pts[j], "target.points_m", 3, p.data(), "point " + std::to_string(j + 1) + ": ")) return false;
    sc->points_target.col(j) = p;
  }
  return true;
}

// `target` (required): a built-in kind of size `size_m`, or the points of `kind: points`.
bool ReadTarget(const YAML::Node& root, Scenario* sc, Reader* rd) {
  const YAML::Node tg = root["target"];
  if (!tg.IsDefined()) return rd->Fail("target", "missing required key");
  if (!rd->CheckKeys(tg, "target", {"kind", "size_m", "points_m", "known", "plane_points", "d_hat_m"})) return false;
  if (!ReadTargetKnowledge(tg, sc, rd)) return false;
  if (!tg["kind"].IsDefined()) return rd->Fail("target.kind", "missing required key");
  if (!rd->String(tg["kind"], "target.kind", &sc->target_kind)) return false;
  if (sc->target_kind == "points") return ReadTargetPoints(tg, sc, rd);
  if (sc->target_kind != "planar4" && sc->target_kind != "three_planes9") {
    return rd->Fail("target.kind", "expected planar4, three_planes9 or points, got '" + sc->target_kind + "'");
  }
  if (tg["points_m"].IsDefined()) return rd->Fail("target.points_m", "only allowed with kind: points");
  double size = 0.2;
  if (tg["size_m"].IsDefined() && !rd->Number(tg["size_m"], "target.size_m", &size)) return false;
  if (!(size > 0.0)) return rd->Fail("target.size_m", "must be > 0, got " + Num(size));
  sc->points_target = sc->target_kind == "planar4" ? PlanarFourPoints(size) : ThreePlanesNinePoints(size);
  return true;
}

// `desired` (required): *T_o; `initial` (required): the initial camera in F*, or the target in it (`frame`).
bool ReadPoses(const YAML::Node& root, Scenario* sc, Reader* rd) {
  const YAML::Node des = root["desired"];
  if (!des.IsDefined()) return rd->Fail("desired", "missing required key");
  if (!rd->CheckKeys(des, "desired", kPoseKeys)) return false;
  if (!rd->ReadPose(des, "desired", &sc->desired_T_target)) return false;

  const YAML::Node ini = root["initial"];
  if (!ini.IsDefined()) return rd->Fail("initial", "missing required key");
  if (!rd->CheckKeys(ini, "initial", WithPoseKeys({"frame"}))) return false;
  std::string frame = "camera_in_desired";
  if (ini["frame"].IsDefined() && !rd->String(ini["frame"], "initial.frame", &frame)) return false;
  Pose initial_pose;
  if (!rd->ReadPose(ini, "initial", &initial_pose)) return false;
  if (frame == "camera_in_desired") {
    sc->desired_T_initial = initial_pose;
  } else if (frame == "target_in_camera") {
    sc->desired_T_initial = sc->desired_T_target * initial_pose.Inverse();
  } else {
    return rd->Fail("initial.frame", "expected camera_in_desired or target_in_camera, got '" + frame + "'");
  }
  return true;
}

// The initial joints of a robot: `q_initial_rad` as given, or solved by inverse kinematics from
// `target_in_base` (and the seed `q_seed_rad`); either way base_T_target follows.
bool ReadInitialJoints(const YAML::Node& rb, Scenario* sc, Reader* rd) {
  const YAML::Node qi = rb["q_initial_rad"], tib = rb["target_in_base"], seed = rb["q_seed_rad"];
  if (qi.IsDefined() && tib.IsDefined()) return rd->Fail("robot", "give q_initial_rad or target_in_base, not both");
  if (!qi.IsDefined() && !tib.IsDefined()) {
    return rd->Fail("robot.q_initial_rad", "missing required key (or robot.target_in_base)");
  }
  if (seed.IsDefined() && !tib.IsDefined()) return rd->Fail("robot.q_seed_rad", "only used with robot.target_in_base");
  const Pose initial_T_target = sc->desired_T_initial.Inverse() * sc->desired_T_target;
  std::string problem;
  if (qi.IsDefined()) {
    if (!rd->Vector<6>(qi, "robot.q_initial_rad", &sc->q_initial)) return false;
    problem = JointLimitProblem(sc->robot, sc->q_initial);
    if (!problem.empty()) return rd->Fail("robot.q_initial_rad", problem);
    sc->base_T_target = sc->robot.CameraPose(sc->q_initial) * initial_T_target;
    return true;
  }
  if (!rd->CheckKeys(tib, "robot.target_in_base", kPoseKeys)) return false;
  if (!rd->ReadPose(tib, "robot.target_in_base", &sc->base_T_target)) return false;
  Joints q_seed = 0.5 * (sc->robot.q_min() + sc->robot.q_max());
  if (seed.IsDefined()) {
    if (!rd->Vector<6>(seed, "robot.q_seed_rad", &q_seed)) return false;
    problem = JointLimitProblem(sc->robot, q_seed);
    if (!problem.empty()) return rd->Fail("robot.q_seed_rad", problem);
  }
  const Pose bTc_initial = sc->base_T_target * initial_T_target.Inverse();
  Joints q;
  if (!sc->robot.InverseKinematics(bTc_initial, q_seed, &q) || !sc->robot.WithinLimits(q)) {
    return rd->Fail("robot.target_in_base",
                    "the initial camera pose is not reachable within the joint limits (inverse kinematics "
                    "from the seed did not converge)");
  }
  sc->q_initial = q;
  return true;
}

// `robot` (optional): the model and its initial joints.
bool ReadRobot(const YAML::Node& root, Scenario* sc, Reader* rd) {
  const YAML::Node rb = root["robot"];
  if (!rb.IsDefined()) return true;
  if (!rd->CheckKeys(rb, "robot", {"model", "q_initial_rad", "target_in_base", "q_seed_rad"})) return false;
  std::string model = "none";
  if (rb["model"].IsDefined() && !rd->String(rb["model"], "robot.model", &model)) return false;
  if (model == "none") {
    for (const char* k : {"q_initial_rad", "target_in_base", "q_seed_rad"}) {
      if (rb[k].IsDefined()) return rd->Fail(Join("robot", k), "needs a robot.model other than none");
    }
    return true;
  }
  if (!MakeRobot(model, &sc->robot)) {
    std::string known = "none";
    for (const auto& r : RobotNames()) known += ", " + r;
    return rd->Fail("robot.model", "unknown robot '" + model + "' (known: " + known + ")");
  }
  sc->has_robot = true;
  std::string problem;
  if (!sc->robot.IsValid(&problem)) return rd->Fail("robot.model", problem);
  return ReadInitialJoints(rb, sc, rd);
}

// `planner.options`: a flat map of scalars, kept as strings.
bool ReadPlannerOptions(const YAML::Node& opts, Scenario* sc, Reader* rd) {
  if (!rd->RequireMap(opts, "planner.options")) return false;
  std::set<std::string> seen;
  for (const auto& kv : opts) {
    if (!kv.first.IsScalar()) return rd->Fail("planner.options", "keys must be plain names");
    const std::string key = Join("planner.options", kv.first.Scalar());
    if (!seen.insert(kv.first.Scalar()).second) return rd->Fail(key, "duplicate key");
    if (!kv.second.IsScalar()) return rd->Fail(key, "expected a scalar value, got " + Describe(kv.second));
    sc->planner_options.Set(kv.first.Scalar(), kv.second.Scalar());
  }
  return true;
}

// planner.poses: auto: from the images for a known target seen with a wrong camera (the paper's way), else given.
void ResolveAutoPoses(Scenario* sc) {
  sc->poses_from_images = sc->target_known && !SameIntrinsics(sc->camera_true, sc->camera_estimated);
}

// planner.poses: given with a known target and a calibration error: the plan ends at the estimated camera's image
// of the desired pose, which is not the measured s*; the loop then settles away from it (goal_missed).
void WarnGivenPosesWithCalibrationError(const Scenario& sc) {
  if (!sc.target_known || SameIntrinsics(sc.camera_true, sc.camera_estimated)) return;
  ImageVec s_true, s_est;
  if (!ProjectPoints(sc.camera_true, sc.desired_T_target, sc.points_target, &s_true, nullptr) ||
      !ProjectPoints(sc.camera_estimated, sc.desired_T_target, sc.points_target, &s_est, nullptr)) {
    return;
  }
  double worst = 0.0;
  for (int j = 0; j < s_true.size() / 2; ++j) worst = std::max(worst, (s_true.segment<2>(2 * j) - s_est.segment<2>(2 * j)).norm());
  if (worst > sc.stop.convergence_px) {
    LogWarn(sc.source + ": planner.poses: given with an estimated camera that differs from the true one: the plan ends "
            "at the estimated camera's image of the desired pose, " + Num(worst) + " px from the measured desired image "
            "(planner.poses: auto or from_images estimates the poses from the images and ends at it)");
  }
}

// `planner` (optional).
bool ReadPlanner(const YAML::Node& root, Scenario* sc, Reader* rd) {
  const YAML::Node pl = root["planner"];
  if (!pl.IsDefined()) return true;
  if (!rd->CheckKeys(pl, "planner", {"name", "options", "max_time_s", "max_iterations", "poses"})) return false;
  if (pl["poses"].IsDefined()) {
    std::string src;
    if (!rd->String(pl["poses"], "planner.poses", &src)) return false;
    if (src != "auto" && src != "given" && src != "from_images") {
      return rd->Fail("planner.poses", "expected auto, given or from_images, got '" + src + "'");
    }
    if (src != "auto") {
      sc->poses_from_images = src == "from_images";
      if (src == "given") WarnGivenPosesWithCalibrationError(*sc);
    }
  }
  if (pl["name"].IsDefined() && !rd->String(pl["name"], "planner.name", &sc->planner)) return false;
  if (pl["options"].IsDefined() && !ReadPlannerOptions(pl["options"], sc, rd)) return false;
  if (pl["max_time_s"].IsDefined() && !rd->Number(pl["max_time_s"], "planner.max_time_s", &sc->plan_max_time_s)) {
    return false;
  }
  if (pl["max_iterations"].IsDefined()) {
    long long it = 0;
    if (!rd->Integer(pl["max_iterations"], "planner.max_iterations", 1, LONG_MAX, &it)) return false;
    sc->plan_max_iterations = static_cast<long>(it);
  }
  return true;
}

// `disturbances.velocity_limits` and `disturbances.acceleration_limits`: {linear, angular, joint} each.
bool ReadMotionLimits(const YAML::Node& ds, Disturbances* d, Reader* rd) {
  struct Limits {
    const char* section;
    const char* keys[3];
    double* out[3];
  };
  const Limits limits[] = {
      {"velocity_limits", {"linear_mps", "angular_radps", "joint"}, {&d->max_linear_mps, &d->max_angular_radps, &d->max_joint_velocity}},
      {"acceleration_limits", {"linear_mps2", "angular_radps2", "joint"},
       {&d->max_linear_mps2, &d->max_angular_radps2, &d->max_joint_acceleration}}};
  for (const Limits& l : limits) {
    const YAML::Node n = ds[l.section];
    if (!n.IsDefined()) continue;
    const std::string path = Join("disturbances", l.section);
    if (!rd->CheckKeys(n, path, {l.keys[0], l.keys[1], l.keys[2]})) return false;
    for (int i = 0; i < 3; ++i) {
      if (n[l.keys[i]].IsDefined() && !rd->Number(n[l.keys[i]], Join(path, l.keys[i]), l.out[i])) return false;
    }
  }
  if (ds["limit_mode"].IsDefined()) {
    std::string mode;
    if (!rd->String(ds["limit_mode"], "disturbances.limit_mode", &mode)) return false;
    if (mode != "scale" && mode != "clip") {
      return rd->Fail("disturbances.limit_mode", "expected scale or clip, got '" + mode + "'");
    }
    d->limit_clip = mode == "clip";
  }
  return true;
}

// `timing` (optional, issue 15, core/timing.h): the law and its limits (checked in IsValid).
bool ReadTiming(const YAML::Node& root, Scenario* sc, Reader* rd) {
  const YAML::Node tm = root["timing"];
  if (!tm.IsDefined()) return true;
  std::vector<std::string> names;
  AddKeyNames(kTimingLawKeys, &names);
  AddKeyNames(kTimingLimitKeys, &names);
  return rd->CheckKeys(tm, "timing", names) && ReadKeys(tm, "timing", kTimingLimitKeys, &sc->timing.limits, rd) &&
         ReadKeys(tm, "timing", kTimingLawKeys, &sc->timing, rd);
}

// `disturbances` (optional; docs/simulation.md).
bool ReadDisturbances(const YAML::Node& root, Scenario* sc, Reader* rd) {
  const YAML::Node ds = root["disturbances"];
  if (!ds.IsDefined()) return true;
  Disturbances& d = sc->disturbances;
  if (!rd->CheckKeys(ds, "disturbances",
                     {"depth_scale", "depth_bias_m", "hand_eye_error", "frame_period_s", "latency_periods",
                      "velocity_limits", "acceleration_limits", "limit_mode"})) {
    return false;
  }
  // What acts on the arm needs one: without it the key would be silently unused.
  if (!sc->has_robot) {
    if (ds["hand_eye_error"].IsDefined()) {
      return rd->Fail("disturbances.hand_eye_error", "needs a robot (robot.model other than none)");
    }
    for (const char* l : {"velocity_limits", "acceleration_limits"}) {
      const YAML::Node n = ds[l];
      if (n.IsDefined() && n.IsMap() && n["joint"].IsDefined()) {
        return rd->Fail(Join(Join("disturbances", l), "joint"), "needs a robot (robot.model other than none)");
      }
    }
  }
  const std::pair<const char*, double*> nums[] = {
      {"depth_scale", &d.depth_scale}, {"depth_bias_m", &d.depth_bias_m}, {"frame_period_s", &d.frame_period_s}};
  for (const auto& f : nums) {
    if (ds[f.first].IsDefined() && !rd->Number(ds[f.first], Join("disturbances", f.first), f.second)) return false;
  }
  if (ds["latency_periods"].IsDefined()) {
    long long k = 0;
    if (!rd->Integer(ds["latency_periods"], "disturbances.latency_periods", 0, 1000, &k)) return false;
    d.latency_periods = static_cast<int>(k);
  }
  if (ds["hand_eye_error"].IsDefined()) {
    const YAML::Node he = ds["hand_eye_error"];
    if (!rd->CheckKeys(he, "disturbances.hand_eye_error", WithPoseKeys({}))) return false;
    if (!rd->ReadPose(he, "disturbances.hand_eye_error", &d.hand_eye_error)) return false;
  }
  return ReadMotionLimits(ds, &d, rd);
}

bool ReadScenario(const YAML::Node& document, const std::string& source, Scenario* sc, Reader* rd) {
  // An empty document is an empty map: the first message is then the first missing required key.
  const YAML::Node root = document.IsNull() ? YAML::Node(YAML::NodeType::Map) : document;
  if (!rd->CheckKeys(root, "", {"name", "description", "camera", "estimated_camera", "target", "desired", "initial",
                                "robot", "planner", "control", "noise", "stop", "disturbances", "timing"})) {
    return false;
  }
  sc->source = source;
  // planner.poses: auto unless the file says otherwise (ReadPlanner): the estimated camera is read first.
  if (!ReadNameAndDescription(root, source, sc, rd) || !ReadCamera(root, sc, rd) ||
      !ReadEstimatedCamera(root, sc, rd) || !ReadTarget(root, sc, rd) || !ReadPoses(root, sc, rd) ||
      !ReadRobot(root, sc, rd) || !(ResolveAutoPoses(sc), ReadPlanner(root, sc, rd)) ||
      !ReadSection(root, "control", kControlKeys, &sc->control, rd) ||
      !ReadSection(root, "noise", kNoiseKeys, &sc->noise, rd) ||
      !ReadSection(root, "stop", kStopKeys, &sc->stop, rd) || !ReadDisturbances(root, sc, rd) ||
      !ReadTiming(root, sc, rd)) {
    return false;
  }
  // The semantic checks (camera validity, depths, bounds, joint limits) live in Scenario::IsValid, whose
  // messages are already "KEY: problem".
  std::string problem;
  if (!sc->IsValid(&problem)) return rd->FailWith(problem);
  sc->warnings = rd->warnings;
  for (const std::string& w : PlausibilityWarnings(*sc)) sc->warnings.push_back(w);
  return true;
}

}  // namespace

std::vector<std::string> PlausibilityWarnings(const Scenario& sc) {
  std::vector<std::string> out;
  const double T = sc.control.period_s, gain = sc.control.gain;
  if (T < kPlausiblePeriodMinS || T > kPlausiblePeriodMaxS) {
    out.push_back("control.period_s: " + Num(T) + " s is outside the plausible range [" + Num(kPlausiblePeriodMinS) +
                  ", " + Num(kPlausiblePeriodMaxS) + "] s of a control period (" +
                  (T > kPlausiblePeriodMaxS ? "milliseconds written as seconds?" : "microseconds written as seconds?") +
                  ")");
  }
  if (gain * T > kPlausibleGainPeriod) {
    out.push_back("control.gain x control.period_s = " + Num(gain) + " x " + Num(T) + " s = " + Num(gain * T) +
                  ", above " + Num(kPlausibleGainPeriod) +
                  ": the discrete loop e(k+1) = (1 - gain T) e(k) overshoots every period above 1 and diverges above 2");
  }
  const std::pair<const char*, const Pose*> poses[] = {{"desired", &sc.desired_T_target},
                                                       {"initial", &sc.desired_T_initial},
                                                       {"robot.target_in_base", sc.has_robot ? &sc.base_T_target : nullptr},
                                                       {"disturbances.hand_eye_error", &sc.disturbances.hand_eye_error}};
  for (const auto& p : poses) {
    if (p.second == nullptr) continue;
    const double d = p.second->t.norm();
    if (d > kPlausibleTranslationM) {
      out.push_back(std::string(p.first) + ": a translation of " + Num(d) + " m, beyond " + Num(kPlausibleTranslationM) +
                    " m (a length in millimetres written as metres?)");
    }
  }
  return out;
}

Points3 PlanarFourPoints(double size_m) {
  const double h = 0.5 * size_m;
  Points3 P(3, 4);
  P << -h, h, h, -h,  //
      -h, -h, h, h,   //
      0.0, 0.0, 0.0, 0.0;
  return P;
}

Points3 ThreePlanesNinePoints(double size_m) {
  // In units of s/8, one point per row (docs/scenario.md):
  //   plane A, Z = 0:             (-4,-4, 0) ( 4,-4, 0) ( 0, 0, 0)
  //   plane B, Z = (X - s/4) / 2: ( 4,-2, 1) ( 4, 4, 1) ( 0, 4,-1)
  //   plane C, Z = Y / 2 + s/8:   (-4, 0, 1) (-4, 4, 3) (-2, 2, 2)
  static const double kUnits[9][3] = {{-4, -4, 0}, {4, -4, 0}, {0, 0, 0},  //
                                      {4, -2, 1},  {4, 4, 1},  {0, 4, -1},  //
                                      {-4, 0, 1},  {-4, 4, 3}, {-2, 2, 2}};
  Points3 P(3, 9);
  for (int j = 0; j < 9; ++j) P.col(j) = Eigen::Vector3d(kUnits[j][0], kUnits[j][1], kUnits[j][2]) * (size_m / 8.0);
  return P;
}

namespace {

// The stages of Scenario::IsValid, in order; each returns "" or "KEY: problem".

std::string At(const std::string& key, const std::string& problem) {
  return problem.empty() ? "" : key + ": " + problem;
}

std::string CamerasProblem(const Scenario& sc) {
  std::string problem;
  if (!sc.camera_true.IsValid(&problem)) return At("camera", problem);
  if (!sc.camera_estimated.IsValid(&problem)) return At("estimated_camera", problem);
  if (sc.camera_estimated.width_px != sc.camera_true.width_px ||
      sc.camera_estimated.height_px != sc.camera_true.height_px) {
    return At("estimated_camera", "the image size must be the true camera's");
  }
  return "";
}

// The key a problem of the target's shape or image is reported under.
std::string TargetKey(const Scenario& sc) { return sc.target_kind == "points" ? "target.points_m" : "target.size_m"; }

std::string TargetProblem(const Scenario& sc) {
  const int n = static_cast<int>(sc.points_target.cols());
  if (n < 4 || n > kMaxPoints) {
    return At("target", "expected 4 to " + std::to_string(kMaxPoints) + " points, got " + std::to_string(n));
  }
  if (!sc.points_target.allFinite()) return At("target", "the points must be finite");
  return At(TargetKey(sc), TargetShapeProblem(sc.points_target));
}

// The desired and initial poses: rigid, the target in front of both cameras and spread in both images.
std::string PosesProblem(const Scenario& sc) {
  if (!PoseIsRigid(sc.desired_T_target)) return At("desired", "not a finite rigid transform");
  if (!PoseIsRigid(sc.desired_T_initial)) return At("initial", "not a finite rigid transform");
  const Pose initial_T_target = sc.desired_T_initial.Inverse() * sc.desired_T_target;
  std::string problem = DepthProblem(sc.desired_T_target, sc.points_target, "desired");
  if (!problem.empty()) return At("desired", problem);
  problem = DepthProblem(initial_T_target, sc.points_target, "initial");
  if (!problem.empty()) return At("initial", problem);
  problem = ImageSpreadProblem(sc.camera_true, sc.desired_T_target, sc.points_target, "desired");
  if (problem.empty()) problem = ImageSpreadProblem(sc.camera_true, initial_T_target, sc.points_target, "initial");
  if (problem.empty()) return "";
  // The camera's skew alone may squeeze the image (auv 1e6 px): then it, not the target, is named.
  Camera unskewed = sc.camera_true;
  unskewed.auv = 0.0;
  if (sc.camera_true.auv != 0.0 && ImageSpreadProblem(unskewed, sc.desired_T_target, sc.points_target, "desired").empty() &&
      ImageSpreadProblem(unskewed, initial_T_target, sc.points_target, "initial").empty()) {
    return At("camera.intrinsics.auv", Num(sc.camera_true.auv) + " px: this skew squeezes the target's images: " +
                                           problem + " (with auv = 0 they are spread enough)");
  }
  return At(TargetKey(sc), problem);
}

// The robot: a valid model, q_initial within its limits and consistent with base_T_target.
std::string RobotProblem(const Scenario& sc) {
  if (!sc.has_robot) return "";
  std::string problem;
  if (!sc.robot.IsValid(&problem)) return At("robot.model", problem);
  problem = JointLimitProblem(sc.robot, sc.q_initial);
  if (!problem.empty()) return At("robot.q_initial_rad", problem);
  if (!PoseIsRigid(sc.base_T_target)) return At("robot", "base_T_target is not a finite rigid transform");
  const Pose predicted = sc.robot.CameraPose(sc.q_initial) * sc.desired_T_initial.Inverse() * sc.desired_T_target;
  const double err = std::max((predicted.t - sc.base_T_target.t).cwiseAbs().maxCoeff(),
                              (predicted.R - sc.base_T_target.R).cwiseAbs().maxCoeff());
  if (!(err <= kConsistencyTol)) {
    return At("robot", "q_initial and base_T_target disagree on the initial pose (by " + Num(err) + ")");
  }
  return "";
}

// The plane Pi of an unknown target: three distinct existing points that span a plane (core/limits.h); d_hat.
std::string PlaneProblem(const Scenario& sc) {
  const std::array<int, 3>& pp = sc.plane_points;
  for (int i = 0; i < 3; ++i) {
    if (pp[i] < 0 || pp[i] >= sc.points_target.cols()) {
      return At("target.plane_points", "point " + std::to_string(pp[i] + 1) + " does not exist");
    }
  }
  if (pp[0] == pp[1] || pp[1] == pp[2] || pp[0] == pp[2]) {
    return At("target.plane_points", "the three points must be distinct");
  }
  if (!sc.target_known) {
    const Eigen::Vector3d a = sc.points_target.col(pp[0]), b = sc.points_target.col(pp[1]),
                          c = sc.points_target.col(pp[2]);
    const double side = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
    const double area2 = (b - a).cross(c - a).norm();  // twice the area
    if (!(area2 > kDegenerateRelTol * side * side)) {
      return At("target.plane_points", "points " + std::to_string(pp[0] + 1) + ", " + std::to_string(pp[1] + 1) +
                                           " and " + std::to_string(pp[2] + 1) +
                                           " are collinear: they do not define the plane Pi");
    }
  }
  if (!(sc.d_hat_m >= 0.0) || !std::isfinite(sc.d_hat_m)) return At("target.d_hat_m", "must be a finite number > 0");
  return "";
}

std::string PlannerProblem(const Scenario& sc) {
  if (sc.planner.empty()) return At("planner.name", "must not be empty");
  if (!(sc.plan_max_time_s > 0.0) || !std::isfinite(sc.plan_max_time_s)) {
    return At("planner.max_time_s", "must be a finite number > 0, got " + Num(sc.plan_max_time_s));
  }
  if (sc.plan_max_iterations <= 0) {
    return At("planner.max_iterations", "must be > 0, got " + std::to_string(sc.plan_max_iterations));
  }
  return "";
}

std::string DisturbancesProblem(const Disturbances& d) {
  if (!std::isfinite(d.depth_bias_m)) return At("disturbances.depth_bias_m", "must be finite");
  if (!PoseIsRigid(d.hand_eye_error)) return At("disturbances.hand_eye_error", "not a rigid transform");
  const std::tuple<const char*, double, Bound> bounds[] = {
      {"disturbances.depth_scale", d.depth_scale, Bound::kPositive},
      {"disturbances.frame_period_s", d.frame_period_s, Bound::kNonNegative},
      {"disturbances.velocity_limits.linear_mps", d.max_linear_mps, Bound::kNonNegative},
      {"disturbances.velocity_limits.angular_radps", d.max_angular_radps, Bound::kNonNegative},
      {"disturbances.velocity_limits.joint", d.max_joint_velocity, Bound::kNonNegative},
      {"disturbances.acceleration_limits.linear_mps2", d.max_linear_mps2, Bound::kNonNegative},
      {"disturbances.acceleration_limits.angular_radps2", d.max_angular_radps2, Bound::kNonNegative},
      {"disturbances.acceleration_limits.joint", d.max_joint_acceleration, Bound::kNonNegative}};
  for (const auto& b : bounds) {
    const std::string problem = BoundProblem(std::get<0>(b), std::get<1>(b), std::get<2>(b));
    if (!problem.empty()) return problem;
  }
  return "";
}

// control.jacobian: broyden pairs each new image with the twist commanded since the last one: it needs an image
// every period without latency, and it corrects the feed-forward law (the predictive tracker has its own model).
std::string BroydenProblem(const Scenario& sc) {
  if (sc.control.broyden_rate > 1.0) {
    return At("control.broyden_rate", "must be in (0, 1], got " + Num(sc.control.broyden_rate));
  }
  if (sc.control.jacobian == ControlSettings::kJacobianModel || sc.control.jacobian == ControlSettings::kJacobianAuto) {
    return "";
  }
  const std::string law = sc.control.jacobian_broyden() ? "broyden" : "adaptive";
  if (sc.control.tracker_predictive) {
    return At("control.jacobian",
              law + " corrects the feed_forward tracker; control.tracker: predictive has its own model");
  }
  if (sc.disturbances.latency_periods > 0) {
    return At("control.jacobian", law + " needs current images; disturbances.latency_periods must be 0");
  }
  if (sc.disturbances.frame_period_s > 1.5 * sc.control.period_s) {  // rounded to more than one period
    return At("control.jacobian", law + " needs an image every period; disturbances.frame_period_s must be at most control.period_s");
  }
  return "";
}

// The bounds of the sections the loop consumes (their key tables, and the disturbances).
// `noise.sigma_px` at most kMaxNoiseSigmaPx (core/limits.h): beyond it the draws overflow.
std::string NoiseProblem(const NoiseSettings& n) {
  if (!(n.sigma_px > kMaxNoiseSigmaPx)) return "";
  return "noise.sigma_px: must be <= " + Num(kMaxNoiseSigmaPx) + " px, got " + Num(n.sigma_px);
}

std::string SectionsProblem(const Scenario& sc) {
  for (const std::string& p : {SectionBoundProblem("control", kControlKeys, sc.control), BroydenProblem(sc),
                               SectionBoundProblem("noise", kNoiseKeys, sc.noise), NoiseProblem(sc.noise),
                               SectionBoundProblem("stop", kStopKeys, sc.stop), DisturbancesProblem(sc.disturbances)}) {
    if (!p.empty()) return p;
  }
  return "";
}

// `timing`: the limits of the topp law (TimingLimits::IsValid, "KEY: problem"); uniform ignores a limit <= 0.
std::string TimingProblem(const Scenario& sc) {
  std::string problem;
  if (sc.timing.topp && !sc.timing.limits.IsValid(&problem)) return problem;
  return "";
}

// Durations (core/limits.h): at most kMaxTimeS each, and no duration of the loop longer than the control
// periods of one run (kMaxSimSteps). The quotients are doubles: nothing is converted before the check.
std::string DurationsProblem(const Scenario& sc) {
  const double period_s = sc.control.period_s, frame_s = sc.disturbances.frame_period_s;
  for (const std::string& p : {DurationProblem("planner.max_time_s", sc.plan_max_time_s),
                               SectionDurationProblem("control", kControlKeys, sc.control),
                               SectionDurationProblem("stop", kStopKeys, sc.stop),
                               DurationProblem("disturbances.frame_period_s", frame_s),
                               SectionPeriodsProblem("stop", kStopKeys, sc.stop, period_s),
                               SectionPeriodsProblem("control", kControlKeys, sc.control, period_s),
                               PeriodsProblem("disturbances.frame_period_s", frame_s, period_s)}) {
    if (!p.empty()) return p;
  }
  return "";
}

}  // namespace

bool Scenario::IsValid(std::string* error) const {
  using Stage = std::string (*)(const Scenario&);
  for (const Stage stage : {CamerasProblem, TargetProblem, PosesProblem, RobotProblem, PlaneProblem, PlannerProblem,
                            SectionsProblem, TimingProblem, DurationsProblem}) {
    const std::string problem = stage(*this);
    if (!problem.empty()) {
      if (error) *error = problem;
      return false;
    }
  }
  return true;
}

bool LoadScenarioFromString(const std::string& yaml, const std::string& source,
                            const std::vector<std::string>& overrides, Scenario* out, std::string* error) {
  std::string err;
  bool ok = false;
  try {
    // Depth and scalar sizes on the parser's events, before yaml-cpp builds a tree (core/limits.h); the
    // message is kept in err.
    err = YamlBoundsProblem(yaml);
    if (!err.empty()) throw BoundsRefused();
    YAML::Node root = YAML::Load(yaml);
    ok = true;
    std::vector<std::string> option_keys;
    for (const std::string& ov : overrides) {
      if (!ApplyOverride(&root, ov, &err, &option_keys)) {
        ok = false;
        break;
      }
    }
    if (ok) {
      Scenario sc;
      Reader rd;
      rd.hand_written = yaml.rfind(kGeneratedScenarioHeader, 0) != 0;
      ok = ReadScenario(root, source, &sc, &rd);
      for (const std::string& k : option_keys) {
        if (sc.planner_options.Has(k) && std::find(sc.planner_options_set.begin(), sc.planner_options_set.end(), k) ==
                                             sc.planner_options_set.end()) {
          sc.planner_options_set.push_back(k);
        }
      }
      if (ok && out) {
        *out = sc;
      } else if (!ok) {
        err = rd.error();
      }
    }
  } catch (const BoundsRefused&) {
    ok = false;
  } catch (const YAML::Exception& e) {
    ok = false;
    err = YamlErrorText(e);
  } catch (const std::exception& e) {
    ok = false;
    err = std::string("internal error while reading the scenario: ") + e.what();
  } catch (...) {
    ok = false;
    err = "internal error while reading the scenario";
  }
  if (ok && !out) {
    ok = false;
    err = "no output scenario given";
  }
  if (!ok && error) *error = OneLineMessage(source + ": " + (err.empty() ? "invalid scenario" : err));
  return ok;
}

bool LoadScenario(const std::string& path, const std::vector<std::string>& overrides, Scenario* out,
                  std::string* error) {
  std::string text, problem;
  bool readable = false;
  try {
    readable = ReadInputFile(path, InputKind::kScenario, &text, &problem);  // the size cap before a byte is read
  } catch (const std::exception& e) {
    problem = std::string("cannot read the file: ") + e.what();
  }
  if (!readable) {
    if (error) *error = OneLineMessage(path + ": " + problem);
    return false;
  }
  if (!LoadScenarioFromString(text, path, overrides, out, error)) return false;
  for (const std::string& w : out->warnings) LogWarn(OneLineMessage(path + ": " + w));
  return true;
}

}  // namespace vsplan
