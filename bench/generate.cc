#include "bench/generate.h"
#include "bench/seed_seq.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <sstream>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/SVD>

#include "core/camera.h"
#include "core/joint_path.h"
#include "core/robot.h"
#include "core/geometry.h"
#include "core/scenario.h"
#include "core/text.h"

namespace vsplan {

namespace {

constexpr double kPi = 3.14159265358979323846;  // the value core/scenario.cc converts degrees with
constexpr double kMinDepthM = 0.05;             // generated points are at least this far in front of a camera

using Params = std::vector<std::pair<std::string, std::string>>;

const Params kCameraDefaults = {{"width_px", "640"}, {"height_px", "480"}, {"au", "800"},
                                {"av", "800"},       {"u0", "320"},        {"v0", "240"}};

Params WithCamera(Params p) {
  p.insert(p.end(), kCameraDefaults.begin(), kCameraDefaults.end());
  return p;
}

// Uniform doubles from the raw 64-bit output: the top 53 bits, so the draws are the same with any standard
// library (std::uniform_real_distribution is implementation-defined).
class Draw {
 public:
  Draw(std::uint64_t seed, long index) {
    const std::uint64_t i = static_cast<std::uint64_t>(index);
    // std::seed_seq{these four words}, computed faster (bench/seed_seq.h; the same state).
    FixedSeedSeq<4> seq({static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                         static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(i >> 32)});
    rng_.seed(seq);
  }
  double Unit() { return static_cast<double>(rng_() >> 11) * (1.0 / 9007199254740992.0); }  // [0, 1)
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Unit(); }
  // Uniform in the unit ball (rejection from the cube).
  Eigen::Vector3d InBall() {
    for (;;) {
      const Eigen::Vector3d v(Uniform(-1, 1), Uniform(-1, 1), Uniform(-1, 1));
      if (v.squaredNorm() <= 1.0) return v;
    }
  }
  // Uniform on the unit sphere.
  Eigen::Vector3d Direction() {
    for (;;) {
      const Eigen::Vector3d v = InBall();
      if (v.squaredNorm() > 1e-6) return v.normalized();
    }
  }

 private:
  std::mt19937_64 rng_;
};

std::string G(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string Vec(const Eigen::Vector3d& v) { return "[" + G(v.x()) + ", " + G(v.y()) + ", " + G(v.z()) + "]"; }

std::string JointsYaml(const Joints& q) {
  std::string s = "[";
  for (int i = 0; i < 6; ++i) s += (i ? ", " : "") + G(q(i));
  return s + "]";
}


Camera MakeCamera(const FamilyConfig& c) {
  Camera cam;
  cam.width_px = static_cast<int>(c.values.at("width_px"));
  cam.height_px = static_cast<int>(c.values.at("height_px"));
  cam.au = c.values.at("au");
  cam.av = c.values.at("av");
  cam.auv = 0.0;
  cam.u0 = c.values.at("u0");
  cam.v0 = c.values.at("v0");
  return cam;
}

// The pose as LoadScenario builds it from translation_m and theta_u_deg.
Pose PoseFromDegrees(const Eigen::Vector3d& t, const Eigen::Vector3d& theta_u_deg) {
  return Pose::FromThetaU(t, theta_u_deg * (kPi / 180.0));
}

// Min over points of the margin in the image of camera cTo; -inf when a point is closer than kMinDepthM.
double Margin(const Camera& cam, const Pose& cTo, const Points3& X) {
  ImageVec s;
  PointVec Z;
  if (!ProjectPoints(cam, cTo, X, &s, &Z, kMinDepthM)) return -INFINITY;
  return cam.MinMarginPx(s);
}

struct Geometry {
  Eigen::Vector3d desired_t, desired_tu_deg, initial_t, initial_tu_deg;
  // The hard families (below) fill these in; by default the planar4 target of size_m, frame camera_in_desired.
  // Both forms of a case are made from these fields: the scenario text (ScenarioYaml) and the Scenario itself
  // (ScenarioOf, what the text loads as, bit for bit).
  std::string target_kind = "planar4";  // target.kind: planar4 | three_planes9 (of size_m) | points
  Points3 target_points;                // kind points: target.points_m
  bool target_known = true;             // false: target.known false, plane_points [1, 2, 3] and d_hat_m
  double d_hat_m = 0.0;
  bool initial_target_in_camera = false;  // initial.frame: target_in_camera (else camera_in_desired)
  bool has_error_percent = false;       // estimated_camera.error_percent
  double error_percent = 0.0;
  bool has_errors_percent = false;      // estimated_camera.errors_percent (au, av, u0, v0; auv 0)
  Eigen::Vector4d errors_percent = Eigen::Vector4d::Zero();
  double noise_sigma_px = 0.0;          // noise.sigma_px (its seed: 1 + index)
  long noise_seed = 1;
  std::string robot_model;              // robot.model and q_initial_rad (empty: no robot)
  Joints q_initial = Joints::Zero();
  bool has_reference_period = false;    // control.reference_period_s
  double reference_period_s = 0.0;
  double gain = 1.0;           // control.gain
};

// stop.convergence_px: 0.5 px, and 0.5 + 2 sigma with pixel noise: a noisy desired image is matched by no pose
// to 0.5 px (6 degrees of freedom against 2n noisy coordinates), so the loop would never settle (the paper
// suite's err20 variant, 0.5 px noise, likewise uses 1.5 px).
double ConvergencePx(const Geometry& g) { return 0.5 + 2.0 * g.noise_sigma_px; }

std::string ScenarioYaml(const FamilyConfig& c, long index, const Geometry& g) {
  std::ostringstream os;
  os << kGeneratedHeader << c.family << " --seed " << c.seed << " --index " << index;
  if (c.family == "optical_axis_rotation") os << " --param count=" << c.count;
  for (const auto& kv : c.given) os << " --param " << kv.first << "=" << kv.second;
  os << "\n# (docs/bench.md). Numbers are written with %.17g, so this file is the case exactly.\n";
  os << "name: " << GeneratedCaseName(c, index) << "\n";
  os << "description: \"generated " << c.family << " case " << index << " of seed " << c.seed << "\"\n";
  const Camera cam = MakeCamera(c);
  os << "camera:\n  width_px: " << cam.width_px << "\n  height_px: " << cam.height_px << "\n";
  os << "  intrinsics: {au: " << G(cam.au) << ", av: " << G(cam.av) << ", auv: 0, u0: " << G(cam.u0)
     << ", v0: " << G(cam.v0) << "}\n";
  if (g.target_kind == "points") {
    os << "target:\n  kind: points\n  points_m: [";
    for (int i = 0; i < g.target_points.cols(); ++i) os << (i ? ", " : "") << Vec(g.target_points.col(i));
    os << "]\n";
  } else {
    os << "target:\n  kind: " << g.target_kind << "\n  size_m: " << G(c.values.at("size_m")) << "\n";
    if (!g.target_known) os << "  known: false\n  plane_points: [1, 2, 3]\n  d_hat_m: " << G(g.d_hat_m) << "\n";
  }
  os << "desired:\n  translation_m: " << Vec(g.desired_t) << "\n  theta_u_deg: " << Vec(g.desired_tu_deg) << "\n";
  os << "initial:\n  frame: " << (g.initial_target_in_camera ? "target_in_camera" : "camera_in_desired")
     << "\n  translation_m: " << Vec(g.initial_t) << "\n  theta_u_deg: " << Vec(g.initial_tu_deg) << "\n";
  if (!g.robot_model.empty()) os << "robot:\n  model: " << g.robot_model << "\n  q_initial_rad: " << JointsYaml(g.q_initial) << "\n";
  if (g.has_error_percent) os << "estimated_camera:\n  error_percent: " << G(g.error_percent) << "\n";
  if (g.has_errors_percent) {
    os << "estimated_camera:\n  errors_percent: {au: " << G(g.errors_percent[0]) << ", av: " << G(g.errors_percent[1])
       << ", auv: 0, u0: " << G(g.errors_percent[2]) << ", v0: " << G(g.errors_percent[3]) << "}\n";
  }
  os << "planner:\n  name: potential_field\n";
  os << "control:\n  gain: " << G(g.gain) << "\n  period_s: 0.04\n  feed_forward: true\n";
  if (g.has_reference_period) os << "  reference_period_s: " << G(g.reference_period_s) << "\n";
  os << "noise:\n  sigma_px: " << G(g.noise_sigma_px) << "\n  seed: " << g.noise_seed << "\n";
  os << "stop:\n  convergence_px: " << G(ConvergencePx(g)) << "\n  extra_time_s: 20\n  max_time_s: 0\n";
  return os.str();
}

// The Scenario that LoadScenarioFromString reads from ScenarioYaml(c, index, g), built without the text: the
// same fields from the same doubles (the text writes them with %.17g, which reads back exactly), with the
// reader's computations (PoseFromDegrees is its pose, the frames and base_T_target as it derives them), then the
// loader's semantic checks (Scenario::IsValid). False with *error (IsValid's "KEY: problem") when it refuses.
bool ScenarioOf(const FamilyConfig& c, long index, const Geometry& g, const std::string& source, Scenario* out,
                std::string* error) {
  Scenario sc;
  sc.source = source;
  sc.name = GeneratedCaseName(c, index);
  sc.description = "generated " + c.family + " case " + std::to_string(index) + " of seed " + std::to_string(c.seed);
  sc.camera_true = MakeCamera(c);
  sc.camera_estimated = g.has_error_percent ? sc.camera_true.WithError(g.error_percent) : sc.camera_true;
  if (g.has_errors_percent) {
    const Eigen::Vector4d& e = g.errors_percent;
    sc.camera_estimated = sc.camera_true.WithErrors(e[0], e[1], 0.0, e[2], e[3]);
  }
  sc.target_kind = g.target_kind;
  sc.points_target = g.target_kind == "points"          ? g.target_points
                     : g.target_kind == "three_planes9" ? ThreePlanesNinePoints(c.values.at("size_m"))
                                                        : PlanarFourPoints(c.values.at("size_m"));
  if (!g.target_known) {
    sc.target_known = false;
    sc.plane_points = {{0, 1, 2}};
    sc.d_hat_m = g.d_hat_m;
  }
  sc.desired_T_target = PoseFromDegrees(g.desired_t, g.desired_tu_deg);
  const Pose initial_pose = PoseFromDegrees(g.initial_t, g.initial_tu_deg);
  sc.desired_T_initial = g.initial_target_in_camera ? sc.desired_T_target * initial_pose.Inverse() : initial_pose;
  if (!g.robot_model.empty()) {
    if (!MakeRobot(g.robot_model, &sc.robot)) {
      *error = "robot.model: unknown robot '" + g.robot_model + "'";
      return false;
    }
    sc.has_robot = true;
    sc.q_initial = g.q_initial;
    const Pose initial_T_target = sc.desired_T_initial.Inverse() * sc.desired_T_target;
    sc.base_T_target = sc.robot.CameraPose(sc.q_initial) * initial_T_target;
  }
  sc.planner = "potential_field";
  sc.control.gain = g.gain;
  sc.control.period_s = 0.04;
  sc.control.feed_forward = true;
  if (g.has_reference_period) sc.control.reference_period_s = g.reference_period_s;
  sc.noise.sigma_px = g.noise_sigma_px;
  sc.noise.seed = static_cast<std::uint64_t>(g.noise_seed);
  sc.stop.convergence_px = ConvergencePx(g);
  sc.stop.extra_time_s = 20.0;
  sc.stop.max_time_s = 0.0;
  if (!sc.IsValid(error)) return false;
  *out = std::move(sc);
  return true;
}

// The loader recognises a generated file by the same header (core/scenario.h).
constexpr bool SameText(const char* a, const char* b) { return *a == *b && (*a == '\0' || SameText(a + 1, b + 1)); }
static_assert(SameText(kGeneratedHeader, kGeneratedScenarioHeader), "bench/generate.h and core/scenario.h disagree");

// The end of the message of a case whose draws all failed (max_draws is capped at kMaxDraws, bench/generate.h).
constexpr const char* kRelaxOrRaise = "relax the family's parameters, or raise max_draws, at most 1000000";

bool RandomDisplacement(const FamilyConfig& c, long index, Geometry* g, std::string* error) {
  const auto& v = c.values;
  const Camera cam = MakeCamera(c);
  const Points3 X = PlanarFourPoints(v.at("size_m"));
  const double margin = v.at("margin_px");
  Draw draw(c.seed, index);
  const long max_draws = static_cast<long>(v.at("max_draws"));
  // 1. The desired pose: the target centre at depth Z in [depth_min_m, depth_max_m], seen within
  //    centre_fraction of the half image from the principal point, tilted by at most tilt_deg.
  bool found = false;
  for (long k = 0; k < max_draws && !found; ++k) {
    const double Z = draw.Uniform(v.at("depth_min_m"), v.at("depth_max_m"));
    const double f = v.at("centre_fraction");
    const Eigen::Vector2d px(cam.u0 + draw.Uniform(-f, f) * 0.5 * cam.width_px,
                             cam.v0 + draw.Uniform(-f, f) * 0.5 * cam.height_px);
    const Eigen::Vector2d m = cam.PixelToNormalised(px);
    g->desired_t = Eigen::Vector3d(m.x() * Z, m.y() * Z, Z);
    g->desired_tu_deg = draw.Direction() * draw.Uniform(0.0, v.at("tilt_deg"));
    found = Margin(cam, PoseFromDegrees(g->desired_t, g->desired_tu_deg), X) >= margin;
  }
  if (!found) {
    *error = "case " + std::to_string(index) + ": generation stopped after max_draws = " + std::to_string(max_draws) +
             " draws: no desired pose had every point " + G(margin) + " px inside the image (" + kRelaxOrRaise + ")";
    return false;
  }
  const Pose dTo = PoseFromDegrees(g->desired_t, g->desired_tu_deg);
  // 2. The initial camera in F*: a translation uniform in the ball of radius translation_m and a rotation of
  //    angle uniform in [0, rotation_deg] about a uniformly random axis, redrawn until the margin holds.
  found = false;
  for (long k = 0; k < max_draws && !found; ++k) {
    g->initial_t = draw.InBall() * v.at("translation_m");
    g->initial_tu_deg = draw.Direction() * draw.Uniform(0.0, v.at("rotation_deg"));
    const Pose desired_T_initial = PoseFromDegrees(g->initial_t, g->initial_tu_deg);
    found = Margin(cam, desired_T_initial.Inverse() * dTo, X) >= margin;
  }
  if (!found) {
    *error = "case " + std::to_string(index) + ": generation stopped after max_draws = " + std::to_string(max_draws) +
             " draws: no initial pose had every point " + G(margin) + " px inside the image (" + kRelaxOrRaise + ")";
    return false;
  }
  return true;
}

bool OpticalAxisRotation(const FamilyConfig& c, long index, Geometry* g, std::string* error) {
  const auto& v = c.values;
  const double from = v.at("from_deg"), to = v.at("to_deg");
  const double angle = c.count > 1 ? from + (to - from) * static_cast<double>(index) / static_cast<double>(c.count - 1)
                                   : from;
  g->desired_t = Eigen::Vector3d(0.0, 0.0, v.at("depth_m"));
  g->desired_tu_deg = Eigen::Vector3d::Zero();
  g->initial_t = Eigen::Vector3d::Zero();
  g->initial_tu_deg = Eigen::Vector3d(0.0, 0.0, angle);
  const Camera cam = MakeCamera(c);
  const Points3 X = PlanarFourPoints(v.at("size_m"));
  const Pose dTo = PoseFromDegrees(g->desired_t, g->desired_tu_deg);
  const Pose iTo = PoseFromDegrees(g->initial_t, g->initial_tu_deg).Inverse() * dTo;
  if (Margin(cam, dTo, X) < 0.0 || Margin(cam, iTo, X) < 0.0) {
    *error = "the target does not fit in the image (size_m or depth_m)";
    return false;
  }
  return true;
}


// ---------------------------------------------------------------------------------------------------------
// The hard families (docs/bench.md, "The hard families"; issue 12).

Eigen::Vector3d ThetaUDeg(const Eigen::Matrix3d& R) { return RotationToThetaU(R) * (180.0 / kPi); }

// A target pose in a camera: its centre seen at a pixel uniform within +-fraction x (width/2, height/2) of the
// principal point, at a depth uniform in [depth_min_m, depth_max_m], its plane turned by theta-u with a uniform
// axis and an angle uniform in [0, tilt_deg].
Pose DrawTargetPose(Draw* draw, const Camera& cam, double fraction, double depth_min_m, double depth_max_m,
                    double tilt_deg) {
  const double Z = draw->Uniform(depth_min_m, depth_max_m);
  const Eigen::Vector2d px(cam.u0 + draw->Uniform(-fraction, fraction) * 0.5 * cam.width_px,
                           cam.v0 + draw->Uniform(-fraction, fraction) * 0.5 * cam.height_px);
  const Eigen::Vector2d m = cam.PixelToNormalised(px);
  const Eigen::Vector3d tu_deg = draw->Direction() * draw->Uniform(0.0, tilt_deg);
  return PoseFromDegrees(Eigen::Vector3d(m.x() * Z, m.y() * Z, Z), tu_deg);
}

// n points uniform in a square of side size_m (z = 0, planar) or in a cube of that side, redrawn until they are
// well spread: no two closer than size_m / 10, the centred point matrix far from a line (and, not planar, from
// a plane), so that the loader's degeneracy checks (docs/scenario.md) never refuse them.
Points3 DrawPoints(Draw* draw, int n, bool planar, double size_m) {
  Points3 X(3, n);
  for (;;) {
    for (int i = 0; i < n; ++i) {
      X.col(i) = Eigen::Vector3d(draw->Uniform(-0.5, 0.5), draw->Uniform(-0.5, 0.5),
                                 planar ? 0.0 : draw->Uniform(-0.5, 0.5)) * size_m;
    }
    double dmin = INFINITY;
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j) dmin = std::min(dmin, (X.col(i) - X.col(j)).norm());
    const Eigen::MatrixXd C = X.colwise() - X.rowwise().mean();
    const Eigen::Vector3d sv = Eigen::JacobiSVD<Eigen::MatrixXd>(C).singularValues();
    if (dmin >= 0.1 * size_m && sv(1) >= 0.3 * sv(0) && (planar || sv(2) >= 0.2 * sv(0))) return X;
  }
}

// A rotation of angle_deg about an axis drawn uniformly in the cone of half-angle cone_deg around the optical
// axis +z or, with probability 1/2, around -z (both senses of turning).
Eigen::Vector3d ConeAxis(Draw* draw, double cone_deg) {
  const double cos_a = draw->Uniform(std::cos(cone_deg * kPi / 180.0), 1.0);
  const double phi = draw->Uniform(0.0, 2.0 * kPi);
  const double sin_a = std::sqrt(std::max(0.0, 1.0 - cos_a * cos_a));
  const double sign = draw->Unit() < 0.5 ? 1.0 : -1.0;
  return sign * Eigen::Vector3d(sin_a * std::cos(phi), sin_a * std::sin(phi), cos_a);
}

// The case loads (the loader's checks, on the Scenario its text reads as: ScenarioOf): the last check of every
// hard family, so that a draw the loader would refuse (an image spread too small, a point too close) is redrawn
// instead of shipped.
bool Loads(const FamilyConfig& c, long index, const Geometry& g) {
  Scenario sc;
  std::string error;
  return ScenarioOf(c, index, g, GeneratedCaseName(c, index), &sc, &error);
}

std::string NoDraw(const FamilyConfig& c, long index) {
  return "case " + std::to_string(index) + ": generation stopped after max_draws = " +
         std::to_string(static_cast<long>(c.values.at("max_draws"))) +
         " draws: none satisfied the family's conditions (" + kRelaxOrRaise + ")";
}

void SetInitialInDesired(const Pose& desired_T_initial, Geometry* g) {
  g->initial_t = desired_T_initial.t;
  g->initial_tu_deg = ThetaUDeg(desired_T_initial.R);
}

void SetDesired(const Pose& dTo, Geometry* g) {
  g->desired_t = dTo.t;
  g->desired_tu_deg = ThetaUDeg(dTo.R);
}

bool GivenDisplacement(const FamilyConfig& c, long index, Geometry* g, std::string* error) {
  const auto& v = c.values;
  g->gain = v.at("gain");
  const Camera cam = MakeCamera(c);
  const double margin = v.at("margin_px");
  // The convention of bench/scenarios/paper/known_planar.yaml: theta-u is the initial camera's rotation
  // relative to the desired one, and t the motion from the initial to the desired position, so that the
  // initial camera sits at -t in F*.
  const Pose desired_T_initial = PoseFromDegrees(-1e-3 * Eigen::Vector3d(v.at("tx_mm"), v.at("ty_mm"), v.at("tz_mm")),
                                                  Eigen::Vector3d(v.at("rx_deg"), v.at("ry_deg"), v.at("rz_deg")));
  const Pose i_from_d = desired_T_initial.Inverse();
  const int n_lo = static_cast<int>(v.at("points_min")), n_hi = static_cast<int>(v.at("points_max"));
  Draw draw(c.seed, index);
  const Points3 centre = Points3::Zero(3, 1);
  for (long k = 0; k < static_cast<long>(v.at("max_draws")); ++k) {
    const int n = std::min(n_hi, n_lo + static_cast<int>(draw.Unit() * (n_hi - n_lo + 1)));
    const bool planar = draw.Unit() < v.at("planar_fraction");
    const double size = draw.Uniform(v.at("size_min_m"), v.at("size_max_m"));
    const Pose dTo = DrawTargetPose(&draw, cam, v.at("centre_fraction"), v.at("depth_min_m"), v.at("depth_max_m"),
                                    v.at("tilt_deg"));
    if (Margin(cam, i_from_d * dTo, centre) < margin) continue;  // cheap: the centre must be seen by both
    const Points3 X = DrawPoints(&draw, n, planar, size);
    if (Margin(cam, dTo, X) < margin || Margin(cam, i_from_d * dTo, X) < margin) continue;
    SetDesired(dTo, g);
    SetInitialInDesired(desired_T_initial, g);
    g->target_kind = "points";
    g->target_points = X;
    if (Loads(c, index, *g)) return true;
  }
  *error = NoDraw(c, index);
  return false;
}

bool LargeRotation(const FamilyConfig& c, long index, Geometry* g, std::string* error) {
  const auto& v = c.values;
  g->gain = v.at("gain");
  const Camera cam = MakeCamera(c);
  const Points3 X = PlanarFourPoints(v.at("size_m"));
  const double margin = v.at("margin_px");
  Draw draw(c.seed, index);
  for (long k = 0; k < static_cast<long>(v.at("max_draws")); ++k) {
    const Pose dTo = DrawTargetPose(&draw, cam, v.at("centre_fraction"), v.at("depth_min_m"), v.at("depth_max_m"),
                                    v.at("tilt_deg"));
    const double angle_deg = draw.Uniform(v.at("rotation_min_deg"), v.at("rotation_max_deg"));
    const Eigen::Vector3d axis = ConeAxis(&draw, v.at("cone_deg"));
    const Pose desired_T_initial = PoseFromDegrees(draw.InBall() * v.at("translation_m"), axis * angle_deg);
    if (Margin(cam, dTo, X) < margin || Margin(cam, desired_T_initial.Inverse() * dTo, X) < margin) continue;
    SetDesired(dTo, g);
    SetInitialInDesired(desired_T_initial, g);
    if (Loads(c, index, *g)) return true;
  }
  *error = NoDraw(c, index);
  return false;
}

bool BorderStart(const FamilyConfig& c, long index, Geometry* g, std::string* error) {
  const auto& v = c.values;
  g->gain = v.at("gain");
  const Camera cam = MakeCamera(c);
  const Points3 X = PlanarFourPoints(v.at("size_m"));
  Draw draw(c.seed, index);
  for (long k = 0; k < static_cast<long>(v.at("max_draws")); ++k) {
    const Pose dTo = DrawTargetPose(&draw, cam, v.at("centre_fraction"), v.at("depth_min_m"), v.at("depth_max_m"),
                                    v.at("tilt_deg"));
    const Pose desired_T_initial = PoseFromDegrees(
        draw.InBall() * v.at("translation_m"),
        ConeAxis(&draw, v.at("cone_deg")) * draw.Uniform(v.at("rotation_min_deg"), v.at("rotation_max_deg")));
    const double m0 = Margin(cam, desired_T_initial.Inverse() * dTo, X);
    if (Margin(cam, dTo, X) < v.at("margin_px") || m0 < v.at("band_min_px") || m0 > v.at("band_max_px")) continue;
    SetDesired(dTo, g);
    SetInitialInDesired(desired_T_initial, g);
    if (Loads(c, index, *g)) return true;
  }
  *error = NoDraw(c, index);
  return false;
}

// The true d*: the distance from the desired camera to the plane of points 1-3 (the plane Pi).
double DistanceToPlane123(const Pose& dTo, const Points3& X) {
  const Eigen::Vector3d p1 = dTo.Apply(X.col(0)), p2 = dTo.Apply(X.col(1)), p3 = dTo.Apply(X.col(2));
  return std::abs((p2 - p1).cross(p3 - p1).normalized().dot(p1));
}

bool UnknownCalibrated(const FamilyConfig& c, long index, Geometry* g, std::string* error) {
  const auto& v = c.values;
  g->gain = v.at("gain");
  const Camera cam = MakeCamera(c);
  const double margin = v.at("margin_px");
  Draw draw(c.seed, index);
  for (long k = 0; k < static_cast<long>(v.at("max_draws")); ++k) {
    const bool planar = draw.Unit() < v.at("planar_fraction");
    const Points3 X = planar ? PlanarFourPoints(v.at("size_m")) : ThreePlanesNinePoints(v.at("size_m"));
    const Pose dTo = DrawTargetPose(&draw, cam, v.at("centre_fraction"), v.at("depth_min_m"), v.at("depth_max_m"),
                                    v.at("tilt_deg"));
    const Pose desired_T_initial = PoseFromDegrees(
        draw.InBall() * v.at("translation_m"),
        ConeAxis(&draw, v.at("cone_deg")) * draw.Uniform(v.at("rotation_min_deg"), v.at("rotation_max_deg")));
    const double error_percent = draw.Uniform(v.at("error_min_percent"), v.at("error_max_percent"));
    const double log_f = std::log(v.at("d_hat_factor"));
    const double d_hat_scale = std::exp(draw.Uniform(-log_f, log_f));
    if (Margin(cam, dTo, X) < margin || Margin(cam, desired_T_initial.Inverse() * dTo, X) < margin) continue;
    const double d_star = DistanceToPlane123(dTo, X);
    SetDesired(dTo, g);
    SetInitialInDesired(desired_T_initial, g);
    g->target_kind = planar ? "planar4" : "three_planes9";
    g->target_known = false;
    g->d_hat_m = d_star * d_hat_scale;
    g->has_error_percent = true;
    g->error_percent = error_percent;
    g->has_reference_period = true;
    g->reference_period_s = v.at("reference_period_s");
    if (Loads(c, index, *g)) return true;
  }
  *error = NoDraw(c, index);
  return false;
}

// Issue 26: the unknown target under large, unequal calibration errors. Each of au, av, u0, v0 is off by a
// magnitude uniform in [error_min_percent, error_max_percent] with a random sign (the true camera has no skew);
// dhat* off by a factor in [1/d_hat_factor, d_hat_factor] (log-uniform); the initial camera rotated by
// [rotation_min_deg, rotation_max_deg] about an axis within cone_deg of the optical axis and moved by a
// distance uniform in [translation_min_m, translation_max_m] in a direction drawn on the sphere; planar and
// non-planar targets; in a share noise_fraction of the cases, pixel noise of noise_sigma_px (seed 1 + index).
bool UnknownUncalibrated(const FamilyConfig& c, long index, Geometry* g, std::string* error) {
  const auto& v = c.values;
  g->gain = v.at("gain");
  const Camera cam = MakeCamera(c);
  const double margin = v.at("margin_px");
  if (v.at("error_min_percent") < 0.0 || v.at("error_max_percent") >= 100.0) {
    *error = "error_min_percent, error_max_percent: magnitudes in [0, 100) (each error gets a random sign), got " +
             G(v.at("error_min_percent")) + ", " + G(v.at("error_max_percent"));
    return false;
  }
  Draw draw(c.seed, index);
  for (long k = 0; k < static_cast<long>(v.at("max_draws")); ++k) {
    const bool planar = draw.Unit() < v.at("planar_fraction");
    const Points3 X = planar ? PlanarFourPoints(v.at("size_m")) : ThreePlanesNinePoints(v.at("size_m"));
    const Pose dTo = DrawTargetPose(&draw, cam, v.at("centre_fraction"), v.at("depth_min_m"), v.at("depth_max_m"),
                                    v.at("tilt_deg"));
    const Eigen::Vector3d t = draw.Direction() * draw.Uniform(v.at("translation_min_m"), v.at("translation_max_m"));
    const Pose desired_T_initial = PoseFromDegrees(
        t, ConeAxis(&draw, v.at("cone_deg")) * draw.Uniform(v.at("rotation_min_deg"), v.at("rotation_max_deg")));
    Eigen::Vector4d e;
    for (int i = 0; i < 4; ++i) {
      const double sign = draw.Unit() < 0.5 ? -1.0 : 1.0;
      e[i] = sign * draw.Uniform(v.at("error_min_percent"), v.at("error_max_percent"));
    }
    const double log_f = std::log(v.at("d_hat_factor"));
    const double d_hat_scale = std::exp(draw.Uniform(-log_f, log_f));
    const bool noisy = draw.Unit() < v.at("noise_fraction");
    if (Margin(cam, dTo, X) < margin || Margin(cam, desired_T_initial.Inverse() * dTo, X) < margin) continue;
    const double d_star = DistanceToPlane123(dTo, X);
    SetDesired(dTo, g);
    SetInitialInDesired(desired_T_initial, g);
    g->target_kind = planar ? "planar4" : "three_planes9";
    g->target_known = false;
    g->d_hat_m = d_star * d_hat_scale;
    g->has_errors_percent = true;
    g->errors_percent = e;
    g->noise_sigma_px = noisy ? v.at("noise_sigma_px") : 0.0;
    g->noise_seed = 1 + index;
    g->has_reference_period = true;
    g->reference_period_s = v.at("reference_period_s");
    if (Loads(c, index, *g)) return true;
  }
  *error = NoDraw(c, index);
  return false;
}

// The joint path of the straight camera path Y(s) = (1 - s) Y0 (what straight_line plans: the potential
// field without repulsion), by eq. (10) in `steps` equal steps from q_initial. False when the Jacobian's
// Hadamard ratio (as planners/potential_field) falls below min_ratio on the way: a singular path.
bool StraightJointPath(const RobotModel& robot, const Joints& q_initial, const Pose& desired_T_initial, int steps,
                       double min_ratio, double* min_margin, Joints* q_end) {
  const Vector6d Y0 = PoseToY(desired_T_initial);
  Joints q = q_initial;
  double mm = robot.MinJointMargin(q);
  for (int k = 0; k < steps; ++k) {
    const Vector6d Y = (1.0 - static_cast<double>(k) / steps) * Y0;
    Joints dq;  // the joint path of eq. (10), core/joint_path.h
    if (!JointPathStep(robot.CameraJacobian(q), Y, -Y0 / steps, min_ratio, 1.0, &dq)) return false;
    q += dq;
    mm = std::min(mm, robot.MinJointMargin(q));
  }
  *min_margin = mm;
  *q_end = q;
  return true;
}

bool ArmWorkspace(const FamilyConfig& c, long index, Geometry* g, std::string* error) {
  const auto& v = c.values;
  g->gain = v.at("gain");
  const Camera cam = MakeCamera(c);
  const Points3 X = PlanarFourPoints(v.at("size_m"));
  const double margin = v.at("margin_px");
  const int which = static_cast<int>(v.at("robot"));
  const std::string model = which == 1 ? "viper850" : which == 2 ? "afma6" : (index % 2 == 0 ? "viper850" : "afma6");
  RobotModel robot;
  MakeRobot(model, &robot);
  const Joints lo = robot.q_min(), hi = robot.q_max();
  const double edge = v.at("edge_fraction");
  Draw draw(c.seed, index);
  for (long k = 0; k < static_cast<long>(v.at("max_draws")); ++k) {
    // The desired configuration: uniform within the limits, except one joint (drawn) within edge_fraction of
    // its range from one of its limits. The initial camera: the desired one turned by an angle in
    // [rotation_min_deg, rotation_max_deg] about an axis within cone_deg of its optical axis (so that the
    // target stays in view) and moved within translation_m; q_i by inverse kinematics from q_d (the same arm
    // configuration). A large rotation about the camera centre is what bends the joint path of the
    // straight camera path, and the joint near its limit is the one it then drives out of range.
    Joints q_d;
    for (int i = 0; i < 6; ++i) q_d(i) = draw.Uniform(lo(i), hi(i));
    const int j = std::min(5, static_cast<int>(draw.Unit() * 6));
    const double r = hi(j) - lo(j), u = draw.Uniform(v.at("edge_min_fraction"), edge);
    q_d(j) = draw.Unit() < 0.5 ? lo(j) + u * r : hi(j) - u * r;
    // Both ends at least joint_margin inside every range: the sampling planners' default joint_margin, so
    // that no baseline refuses a case for its start or finds no goal configuration in its box.
    if (robot.MinJointMargin(q_d) < v.at("joint_margin")) continue;
    const Pose dTo = DrawTargetPose(&draw, cam, v.at("centre_fraction"), v.at("depth_min_m"), v.at("depth_max_m"),
                                    v.at("tilt_deg"));
    const double angle_deg = draw.Uniform(v.at("rotation_min_deg"), v.at("rotation_max_deg"));
    const Eigen::Vector3d axis = ConeAxis(&draw, v.at("cone_deg"));
    const Pose desired_T_initial = PoseFromDegrees(draw.InBall() * v.at("translation_m"), axis * angle_deg);
    const Pose iTo = desired_T_initial.Inverse() * dTo;
    if (Margin(cam, dTo, X) < margin || Margin(cam, iTo, X) < margin) continue;
    Joints q_i;
    if (!robot.InverseKinematics(robot.CameraPose(q_d) * desired_T_initial, q_d, &q_i)) continue;
    if (robot.MinJointMargin(q_i) < v.at("joint_margin")) continue;
    // q_i and q_d on the same side of every singularity (det J of the same sign): the inverse kinematics from
    // q_d can land on another branch (wrist flip), and then no regular joint path joins the two.
    if (robot.CameraJacobian(q_i).determinant() * robot.CameraJacobian(q_d).determinant() <= 0.0) continue;
    double path_margin = 0.0;
    Joints q_end;
    if (!StraightJointPath(robot, q_i, desired_T_initial, static_cast<int>(v.at("path_steps")),
                           v.at("min_jacobian_ratio"), &path_margin, &q_end)) {
      continue;  // a singularity between the two configurations
    }
    if (path_margin > -v.at("exit_margin")) continue;  // the straight path must leave a joint range clearly
    SetDesired(dTo, g);
    g->initial_target_in_camera = true;
    g->initial_t = iTo.t;
    g->initial_tu_deg = ThetaUDeg(iTo.R);
    g->robot_model = model;
    g->q_initial = q_i;
    if (Loads(c, index, *g)) return true;
  }
  *error = NoDraw(c, index);
  return false;
}

}  // namespace

std::vector<std::string> FamilyNames() {
  return {"random_displacement", "optical_axis_rotation", "given_displacement", "large_rotation",
          "border_start",        "arm_workspace",          "unknown_calibrated", "unknown_uncalibrated"};
}

std::string FamilySummary(const std::string& family) {
  static const std::pair<const char*, const char*> kSummaries[] = {
      {"random_displacement", "square target at a random depth and place, a random displacement (bounded translation "
                              "and rotation)"},
      {"optical_axis_rotation", "centred target, the camera rotated about its optical axis from from_deg to to_deg "
                                "(nothing random)"},
      {"given_displacement", "the paper's 168 deg / 0.64 m displacement from random placements of the target"},
      {"large_rotation", "a rotation near 180 deg about the optical axis with a translation, the target anywhere"},
      {"border_start", "the initial image within 10-40 px of the border"},
      {"arm_workspace", "an eye-in-hand arm (viper850 or afma6) whose straight camera path drives a joint out of "
                        "its range"},
      {"unknown_calibrated", "unknown target (reconstructed from the images), intrinsic error up to 50 %, dhat* off"},
      {"unknown_uncalibrated", "unknown target, each intrinsic 10-50 % off with either sign, dhat* x [0.5, 2], "
                               "100-180 deg, noise in a share"}};
  for (const auto& s : kSummaries) {
    if (family == s.first) return s.second;
  }
  return "";
}

std::vector<std::pair<std::string, std::string>> FamilyParameterDefaults(const std::string& family) {
  if (family == "random_displacement") {
    return WithCamera({{"size_m", "0.2"},
                       {"translation_m", "0.2"},
                       {"rotation_deg", "45"},
                       {"margin_px", "20"},
                       {"depth_min_m", "0.4"},
                       {"depth_max_m", "0.8"},
                       {"centre_fraction", "0.25"},
                       {"tilt_deg", "15"},
                       {"max_draws", "100000"}});
  }
  if (family == "optical_axis_rotation") {
    return WithCamera({{"from_deg", "0"}, {"to_deg", "180"}, {"size_m", "0.2"}, {"depth_m", "0.6"}});
  }
  if (family == "given_displacement") {
    return WithCamera({{"tx_mm", "300"},          {"ty_mm", "550"},          {"tz_mm", "120"},
                       {"rx_deg", "28"},          {"ry_deg", "78"},          {"rz_deg", "147"},
                       {"points_min", "4"},       {"points_max", "12"},      {"planar_fraction", "0.5"},
                       {"size_min_m", "0.08"},    {"size_max_m", "0.2"},     {"depth_min_m", "0.3"},
                       {"depth_max_m", "1.2"},    {"centre_fraction", "1"},  {"tilt_deg", "60"},
                       {"margin_px", "20"},       {"gain", "5"},             {"max_draws", "1000000"}});
  }
  if (family == "large_rotation") {
    return WithCamera({{"size_m", "0.1"},          {"rotation_min_deg", "150"}, {"rotation_max_deg", "180"},
                       {"cone_deg", "30"},         {"translation_m", "0.3"},    {"margin_px", "20"},
                       {"depth_min_m", "0.4"},     {"depth_max_m", "0.8"},      {"centre_fraction", "1"},
                       {"tilt_deg", "30"},         {"gain", "5"},               {"max_draws", "100000"}});
  }
  if (family == "border_start") {
    return WithCamera({{"size_m", "0.2"},       {"translation_m", "0.3"}, {"rotation_min_deg", "150"},
                       {"rotation_max_deg", "180"},   {"cone_deg", "30"},
                       {"band_min_px", "10"},   {"band_max_px", "40"},    {"margin_px", "20"},
                       {"depth_min_m", "0.4"},  {"depth_max_m", "0.8"},   {"centre_fraction", "0.25"},
                       {"tilt_deg", "15"},      {"gain", "5"},            {"max_draws", "100000"}});
  }
  if (family == "arm_workspace") {
    return {{"robot", "0"},           {"size_m", "0.12"},       {"translation_m", "0.1"},
            {"rotation_min_deg", "60"}, {"rotation_max_deg", "150"}, {"cone_deg", "30"}, {"margin_px", "20"},      {"depth_min_m", "0.35"},
            {"depth_max_m", "0.7"},   {"centre_fraction", "0.3"}, {"tilt_deg", "30"},
            {"edge_min_fraction", "0.1"}, {"edge_fraction", "0.2"}, {"joint_margin", "0.02"}, {"exit_margin", "0.005"},  {"path_steps", "500"},
            {"min_jacobian_ratio", "0.02"}, {"gain", "1"},          {"max_draws", "100000"}, {"width_px", "640"},
            {"height_px", "480"},     {"au", "400"},            {"av", "400"},
            {"u0", "320"},            {"v0", "240"}};
  }
  if (family == "unknown_calibrated") {
    return WithCamera({{"size_m", "0.2"},              {"planar_fraction", "0.5"},    {"translation_m", "0.4"},
                       {"rotation_min_deg", "160"},    {"rotation_max_deg", "180"},   {"cone_deg", "30"},   {"margin_px", "20"},
                       {"depth_min_m", "0.5"},         {"depth_max_m", "1"},          {"centre_fraction", "0.25"},
                       {"tilt_deg", "15"},             {"error_min_percent", "0"},    {"error_max_percent", "50"},
                       {"d_hat_factor", "2"},          {"reference_period_s", "0.16"}, {"gain", "5"},
                       {"max_draws", "100000"}});
  }
  if (family == "unknown_uncalibrated") {
    return WithCamera({{"size_m", "0.2"},              {"planar_fraction", "0.5"},    {"translation_min_m", "0.3"},
                       {"translation_max_m", "0.8"},   {"rotation_min_deg", "100"},   {"rotation_max_deg", "180"},
                       {"cone_deg", "30"},             {"margin_px", "20"},           {"depth_min_m", "0.5"},
                       {"depth_max_m", "1"},           {"centre_fraction", "0.25"},   {"tilt_deg", "15"},
                       {"error_min_percent", "10"},    {"error_max_percent", "50"},   {"d_hat_factor", "2"},
                       {"noise_fraction", "0.3"},      {"noise_sigma_px", "0.5"},     {"reference_period_s", "0.16"},
                       {"gain", "5"},                  {"max_draws", "100000"}});
  }
  return {};
}

bool MakeFamilyConfig(const std::string& family, std::uint64_t seed, long count,
                      const std::vector<std::pair<std::string, std::string>>& params, FamilyConfig* out,
                      std::string* error) {
  const Params defaults = FamilyParameterDefaults(family);
  if (defaults.empty()) {
    std::string known;
    for (const auto& f : FamilyNames()) known += (known.empty() ? "" : ", ") + f;
    *error = "family: unknown family '" + family + "' (known: " + known + ")";
    return false;
  }
  FamilyConfig c;
  c.family = family;
  c.seed = seed;
  c.count = count;
  if (count < 1) {
    *error = "count: must be >= 1, got " + std::to_string(count);
    return false;
  }
  for (const auto& kv : defaults) c.values[kv.first] = std::atof(kv.second.c_str());
  for (const auto& kv : params) {
    if (c.values.count(kv.first) == 0) {
      std::string known = "count, seed";
      for (const auto& d : defaults) known += ", " + d.first;
      *error = kv.first + ": unknown parameter of family " + family + " (expected one of: " + known + ")";
      return false;
    }
    for (const auto& g : c.given) {
      if (g.first == kv.first) {
        *error = kv.first + ": duplicate parameter";
        return false;
      }
    }
    double v = 0.0;
    std::string problem;
    if (!ParseDecimal(kv.second, &v, &problem)) {  // the grammar of every reader (core/text.h): no 0x10
      *error = kv.first + ": " + problem;
      return false;
    }
    c.values[kv.first] = v;
    c.given.push_back(kv);
  }
  // Bounds: (key, lower, lower strict, upper, integer)
  struct Bound {
    const char* key;
    double lo;
    bool strict;
    double hi;
    bool integer;
  };
  const double kInf = INFINITY;
  const Bound bounds[] = {{"width_px", 1, false, 1e6, true},     {"height_px", 1, false, 1e6, true},
                          {"au", 0, true, kInf, false},          {"av", 0, true, kInf, false},
                          {"size_m", 0, true, kInf, false},      {"translation_m", 0, false, kInf, false},
                          {"rotation_deg", 0, false, 180, false}, {"margin_px", 0, false, kInf, false},
                          {"depth_min_m", 0, true, kInf, false}, {"depth_max_m", 0, true, kInf, false},
                          {"centre_fraction", 0, false, 1, false}, {"tilt_deg", 0, false, 89, false},
                          {"max_draws", 1, false, static_cast<double>(kMaxDraws), true},    {"depth_m", 0, true, kInf, false},
                          {"from_deg", -360, false, 360, false}, {"to_deg", -360, false, 360, false},
                          {"rotation_min_deg", 0, false, 180, false}, {"rotation_max_deg", 0, false, 180, false},
                          {"cone_deg", 0, false, 90, false},     {"points_min", 4, false, 32, true},
                          {"points_max", 4, false, 32, true},    {"planar_fraction", 0, false, 1, false},
                          {"size_min_m", 0, true, kInf, false},  {"size_max_m", 0, true, kInf, false},
                          {"band_min_px", 0, false, kInf, false}, {"band_max_px", 0, false, kInf, false},
                          {"robot", 0, false, 2, true},          {"edge_fraction", 0.01, true, 0.5, false},
                          {"edge_min_fraction", 0, false, 0.5, false},
                          {"exit_margin", 0, false, 0.5, false}, {"path_steps", 10, false, 1e6, true},
                          {"min_jacobian_ratio", 0, false, 0.99, false}, {"error_min_percent", -90, false, 1000, false},
                          {"error_max_percent", -90, false, 1000, false}, {"d_hat_factor", 1, false, 100, false},
                          {"reference_period_s", 0, false, 10, false}, {"tx_mm", -1e6, false, 1e6, false},
                          {"ty_mm", -1e6, false, 1e6, false},    {"tz_mm", -1e6, false, 1e6, false},
                          {"rx_deg", -360, false, 360, false},   {"ry_deg", -360, false, 360, false},
                          {"rz_deg", -360, false, 360, false},   {"gain", 0, true, 1e3, false},
                          {"translation_min_m", 0, false, kInf, false}, {"translation_max_m", 0, false, kInf, false},
                          {"noise_fraction", 0, false, 1, false}, {"noise_sigma_px", 0, false, 100, false}};
  for (const Bound& b : bounds) {
    const auto it = c.values.find(b.key);
    if (it == c.values.end()) continue;
    const double v = it->second;
    const bool ok = (b.strict ? v > b.lo : v >= b.lo) && v <= b.hi && (!b.integer || v == std::floor(v));
    if (!ok) {
      std::ostringstream os;
      os << b.key << ": must be " << (b.integer ? "an integer " : "") << (b.strict ? "> " : ">= ") << b.lo;
      if (std::isfinite(b.hi)) os << " and <= " << b.hi;
      os << ", got " << v;
      if (std::string(b.key) == "max_draws" && v > b.hi) {
        os << " (the draws of one case are tried one after the other before the case is refused: " << kMaxDraws
           << " take a few seconds at most, 1e9 took many minutes)";
      }
      *error = os.str();
      return false;
    }
  }
  const char* ordered[][2] = {{"depth_min_m", "depth_max_m"},           {"rotation_min_deg", "rotation_max_deg"},
                              {"points_min", "points_max"},             {"size_min_m", "size_max_m"},
                              {"band_min_px", "band_max_px"},           {"error_min_percent", "error_max_percent"},
                              {"edge_min_fraction", "edge_fraction"},   {"translation_min_m", "translation_max_m"}};
  for (const auto& o : ordered) {
    if (c.values.count(o[0]) && c.values[o[0]] > c.values[o[1]]) {
      *error = std::string(o[0]) + ": must be <= " + o[1];
      return false;
    }
  }
  *out = c;
  return true;
}

std::string GeneratedCaseName(const FamilyConfig& config, long index) {
  return config.family + "_s" + std::to_string(config.seed) + "_i" + std::to_string(index);
}

namespace {

// The geometry of case `index` (GenerateCaseYaml, GenerateCaseScenario).
bool GenerateGeometry(const FamilyConfig& config, long index, Geometry* g, std::string* error) {
  if (index < 0 || index >= config.count) {
    *error = "index: must be in [0, " + std::to_string(config.count - 1) + "], got " + std::to_string(index);
    return false;
  }
  using Generator = bool (*)(const FamilyConfig&, long, Geometry*, std::string*);
  const std::pair<const char*, Generator> generators[] = {
      {"random_displacement", RandomDisplacement}, {"optical_axis_rotation", OpticalAxisRotation},
      {"given_displacement", GivenDisplacement},   {"large_rotation", LargeRotation},
      {"border_start", BorderStart},               {"arm_workspace", ArmWorkspace},
      {"unknown_calibrated", UnknownCalibrated},   {"unknown_uncalibrated", UnknownUncalibrated}};
  Generator generate = nullptr;
  for (const auto& kv : generators) {
    if (config.family == kv.first) generate = kv.second;
  }
  return generate != nullptr ? generate(config, index, g, error)
                             : (*error = "family: unknown family '" + config.family + "'", false);
}

}  // namespace

bool GenerateCaseYaml(const FamilyConfig& config, long index, std::string* yaml, std::string* error) {
  Geometry g;
  if (!GenerateGeometry(config, index, &g, error)) return false;
  *yaml = ScenarioYaml(config, index, g);
  return true;
}

bool GenerateCaseScenario(const FamilyConfig& config, long index, const std::string& source, Scenario* scenario,
                          std::string* error, bool* refused) {
  if (refused != nullptr) *refused = false;
  Geometry g;
  if (!GenerateGeometry(config, index, &g, error)) return false;
  std::string problem;
  if (!ScenarioOf(config, index, g, source, scenario, &problem)) {
    *error = OneLineMessage(source + ": " + problem);
    if (refused != nullptr) *refused = true;
    return false;
  }
  return true;
}

}  // namespace vsplan
