#include "core/scenario.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "core/limits.h"
#include "core/text.h"
#include "core/yaml_util.h"
#include "test_util.h"

namespace vsplan {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

// A complete scenario using every section.
const char* kFull = R"(
name: full_case
description: every key given
camera:
  width_px: 800
  height_px: 600
  intrinsics: {au: 900, av: 910, auv: 1.5, u0: 400, v0: 300}
estimated_camera:
  error_percent: 10
target:
  kind: points
  points_m: [[-0.1, -0.1, 0], [0.1, -0.1, 0], [0.1, 0.1, 0], [-0.1, 0.1, 0], [0, 0, 0.05]]
desired:
  translation_m: [0.01, -0.02, 0.5]
  theta_u_deg: [10, -20, 30]
initial:
  frame: camera_in_desired
  translation_mm: [100, -50, 20]
  theta_u_deg: [0, 0, 45]
planner:
  name: my_planner
  options: {gamma: 2, chi: 0.5, mode: fast}
  max_time_s: 12.5
  max_iterations: 5000
control:
  gain: 0.7
  period_s: 0.02
  feed_forward: false
noise:
  sigma_px: 0.25
  seed: 42
stop:
  convergence_px: 0.3
  extra_time_s: 5
  max_time_s: 90
)";

// The smallest valid scenario: every optional key absent.
const char* kMinimal = R"(
camera: {}
target: {kind: planar4}
desired: {translation_m: [0, 0, 0.5]}
initial: {translation_m: [0.05, 0, -0.1], theta_u_deg: [0, 0, 20]}
)";

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << "test bug: '" << from << "' not in the base scenario";
  if (pos != std::string::npos) text.replace(pos, from.size(), to);
  return text;
}

bool Load(const std::string& yaml, Scenario* sc, std::string* error, const std::vector<std::string>& overrides = {}) {
  return LoadScenarioFromString(yaml, "bench/case.yaml", overrides, sc, error);
}

// Loading must fail with one line naming the source and containing every fragment.
void ExpectError(const std::string& yaml, const std::vector<std::string>& fragments,
                 const std::vector<std::string>& overrides = {}) {
  Scenario sc;
  std::string error;
  EXPECT_FALSE(Load(yaml, &sc, &error, overrides));
  EXPECT_EQ(error.rfind("bench/case.yaml: ", 0), 0u) << error;
  EXPECT_EQ(error.find('\n'), std::string::npos) << error;
  for (const auto& f : fragments) EXPECT_NE(error.find(f), std::string::npos) << "'" << f << "' not in: " << error;
}

void ExpectPoseNear(const Pose& a, const Pose& b, double tol) {
  EXPECT_LT((a.R - b.R).cwiseAbs().maxCoeff(), tol);
  EXPECT_LT((a.t - b.t).cwiseAbs().maxCoeff(), tol);
}

std::string Vec(const Eigen::VectorXd& v) {
  std::ostringstream os;
  os << std::setprecision(17) << "[";
  for (int i = 0; i < v.size(); ++i) os << (i ? ", " : "") << v(i);
  os << "]";
  return os.str();
}

TEST(ScenarioTest, FullScenarioFieldsAreAsWritten) {
  Scenario sc;
  std::string error;
  ASSERT_TRUE(Load(kFull, &sc, &error)) << error;
  EXPECT_EQ(sc.source, "bench/case.yaml");
  EXPECT_EQ(sc.name, "full_case");
  EXPECT_EQ(sc.description, "every key given");

  EXPECT_EQ(sc.camera_true.width_px, 800);
  EXPECT_EQ(sc.camera_true.height_px, 600);
  EXPECT_DOUBLE_EQ(sc.camera_true.au, 900.0);
  EXPECT_DOUBLE_EQ(sc.camera_true.av, 910.0);
  EXPECT_DOUBLE_EQ(sc.camera_true.auv, 1.5);
  EXPECT_DOUBLE_EQ(sc.camera_true.u0, 400.0);
  EXPECT_DOUBLE_EQ(sc.camera_true.v0, 300.0);
  // error_percent: 10 scales every intrinsic parameter by 1.1.
  EXPECT_DOUBLE_EQ(sc.camera_estimated.au, 990.0);
  EXPECT_DOUBLE_EQ(sc.camera_estimated.av, 1001.0);
  EXPECT_DOUBLE_EQ(sc.camera_estimated.auv, 1.65);
  EXPECT_DOUBLE_EQ(sc.camera_estimated.u0, 440.0);
  EXPECT_DOUBLE_EQ(sc.camera_estimated.v0, 330.0);
  EXPECT_EQ(sc.camera_estimated.width_px, 800);

  EXPECT_EQ(sc.target_kind, "points");
  ASSERT_EQ(sc.points_target.cols(), 5);
  EXPECT_TRUE(sc.points_target.col(1).isApprox(Eigen::Vector3d(0.1, -0.1, 0.0)));
  EXPECT_TRUE(sc.points_target.col(4).isApprox(Eigen::Vector3d(0.0, 0.0, 0.05)));

  EXPECT_TRUE(sc.desired_T_target.t.isApprox(Eigen::Vector3d(0.01, -0.02, 0.5)));
  EXPECT_LT((RotationToThetaU(sc.desired_T_target.R) - Eigen::Vector3d(10, -20, 30) * kDeg).norm(), 1e-12);
  // translation_mm is millimetres.
  EXPECT_TRUE(sc.desired_T_initial.t.isApprox(Eigen::Vector3d(0.1, -0.05, 0.02)));
  EXPECT_LT((RotationToThetaU(sc.desired_T_initial.R) - Eigen::Vector3d(0, 0, 45) * kDeg).norm(), 1e-12);

  EXPECT_FALSE(sc.has_robot);
  EXPECT_EQ(sc.planner, "my_planner");
  EXPECT_EQ(sc.planner_options.values().size(), 3u);
  double gamma = 0.0;
  ASSERT_TRUE(sc.planner_options.GetDouble("gamma", 0.0, &gamma, &error));
  EXPECT_DOUBLE_EQ(gamma, 2.0);
  std::string mode;
  sc.planner_options.GetString("mode", "", &mode);
  EXPECT_EQ(mode, "fast");
  EXPECT_DOUBLE_EQ(sc.plan_max_time_s, 12.5);
  EXPECT_EQ(sc.plan_max_iterations, 5000);
  EXPECT_DOUBLE_EQ(sc.control.gain, 0.7);
  EXPECT_DOUBLE_EQ(sc.control.period_s, 0.02);
  EXPECT_FALSE(sc.control.feed_forward);
  EXPECT_DOUBLE_EQ(sc.noise.sigma_px, 0.25);
  EXPECT_EQ(sc.noise.seed, 42u);
  EXPECT_DOUBLE_EQ(sc.stop.convergence_px, 0.3);
  EXPECT_DOUBLE_EQ(sc.stop.extra_time_s, 5.0);
  EXPECT_DOUBLE_EQ(sc.stop.max_time_s, 90.0);
  EXPECT_TRUE(sc.IsValid(&error)) << error;
}

TEST(ScenarioTest, DefaultsWhenOptionalKeysAreAbsent) {
  Scenario sc;
  std::string error;
  ASSERT_TRUE(Load(kMinimal, &sc, &error)) << error;
  EXPECT_EQ(sc.name, "case");  // the file stem of bench/case.yaml
  EXPECT_EQ(sc.description, "");
  const Camera def;
  for (const Camera* c : {&sc.camera_true, &sc.camera_estimated}) {
    EXPECT_EQ(c->width_px, 640);
    EXPECT_EQ(c->height_px, 480);
    EXPECT_DOUBLE_EQ(c->au, 800.0);
    EXPECT_DOUBLE_EQ(c->av, 800.0);
    EXPECT_DOUBLE_EQ(c->auv, 0.0);
    EXPECT_DOUBLE_EQ(c->u0, 320.0);
    EXPECT_DOUBLE_EQ(c->v0, 240.0);
  }
  EXPECT_EQ(sc.target_kind, "planar4");
  ASSERT_EQ(sc.points_target.cols(), 4);
  EXPECT_TRUE(sc.points_target.isApprox(PlanarFourPoints(0.2)));
  EXPECT_TRUE(sc.desired_T_target.R.isIdentity(1e-15));  // theta_u_deg defaults to 0
  EXPECT_FALSE(sc.has_robot);
  EXPECT_EQ(sc.planner, "potential_field");
  EXPECT_TRUE(sc.planner_options.values().empty());
  EXPECT_DOUBLE_EQ(sc.plan_max_time_s, 30.0);
  EXPECT_EQ(sc.plan_max_iterations, 1000000);
  EXPECT_DOUBLE_EQ(sc.control.gain, 1.0);
  EXPECT_DOUBLE_EQ(sc.control.period_s, 0.04);
  EXPECT_TRUE(sc.control.feed_forward);
  EXPECT_DOUBLE_EQ(sc.noise.sigma_px, 0.0);
  EXPECT_EQ(sc.noise.seed, 1u);
  EXPECT_DOUBLE_EQ(sc.stop.convergence_px, 0.5);
  EXPECT_DOUBLE_EQ(sc.stop.extra_time_s, 20.0);
  EXPECT_DOUBLE_EQ(sc.stop.max_time_s, 0.0);
  EXPECT_EQ(sc.control.ramp_s, 0.0);
}

// control.ramp_s (the soft start): read into the control section, >= 0 and a duration.
TEST(ScenarioTest, ControlRampIsReadAndBounded) {
  Scenario sc;
  std::string error;
  ASSERT_TRUE(Load(kMinimal, &sc, &error, {"control.ramp_s=1.5"})) << error;
  EXPECT_DOUBLE_EQ(sc.control.ramp_s, 1.5);
  ExpectError(kMinimal, {"control.ramp_s: must be a finite number >= 0, got -1"}, {"control.ramp_s=-1"});
  ExpectError(kMinimal, {"control.ramp_s: must be <= 1e+06 s, got 1e+07"}, {"control.ramp_s=1e7"});
  ExpectError(kMinimal, {"control.ramp_s: expected a number"}, {"control.ramp_s=soon"});
}

TEST(ScenarioTest, BuiltInTargetSizeAndIntrinsicMatrix) {
  Scenario sc;
  std::string error;
  const std::string yaml = Replace(Replace(kMinimal, "target: {kind: planar4}", "target: {kind: three_planes9, size_m: 0.4}"),
                                   "camera: {}", "camera: {matrix: [[700, 2, 310], [0, 710, 250], [0, 0, 1]]}");
  ASSERT_TRUE(Load(yaml, &sc, &error)) << error;
  EXPECT_TRUE(sc.points_target.isApprox(ThreePlanesNinePoints(0.4)));
  EXPECT_DOUBLE_EQ(sc.camera_true.au, 700.0);
  EXPECT_DOUBLE_EQ(sc.camera_true.auv, 2.0);
  EXPECT_DOUBLE_EQ(sc.camera_true.u0, 310.0);
  EXPECT_DOUBLE_EQ(sc.camera_true.av, 710.0);
  EXPECT_DOUBLE_EQ(sc.camera_true.v0, 250.0);
}

TEST(ScenarioTest, ExplicitEstimatedIntrinsicsDefaultToTheTrueCamera) {
  Scenario sc;
  std::string error;
  const std::string yaml = Replace(kMinimal, "camera: {}",
                                   "camera: {intrinsics: {au: 850}}\nestimated_camera: {intrinsics: {u0: 300}}");
  ASSERT_TRUE(Load(yaml, &sc, &error)) << error;
  EXPECT_DOUBLE_EQ(sc.camera_estimated.au, 850.0);
  EXPECT_DOUBLE_EQ(sc.camera_estimated.u0, 300.0);
  EXPECT_DOUBLE_EQ(sc.camera_true.u0, 320.0);
}

TEST(ScenarioTest, MissingDesired) {
  ExpectError(Replace(kMinimal, "desired: {translation_m: [0, 0, 0.5]}", ""), {"desired: missing required key"});
}

TEST(ScenarioTest, WrongTypeForIntrinsic) {
  ExpectError(Replace(kFull, "au: 900", "au: abc"), {"camera.intrinsics.au: expected a number, got 'abc'"});
  ExpectError(Replace(kFull, "au: 900", "au: {x: 1}"), {"camera.intrinsics.au: expected a number, got a map"});
  ExpectError(Replace(kFull, "au: 900", "au: [1, 2]"), {"camera.intrinsics.au: expected a number"});
  ExpectError(Replace(kFull, "au: 900", "au:"), {"camera.intrinsics.au: expected a number"});
}

TEST(ScenarioTest, NonFiniteNumbersAreRejected) {
  ExpectError(Replace(kFull, "[0.01, -0.02, 0.5]", "[0.01, .nan, 0.5]"),
              {"desired.translation_m", "element 2", "finite", ".nan"});
  ExpectError(Replace(kFull, "[0.01, -0.02, 0.5]", "[0.01, nan, 0.5]"), {"desired.translation_m", "finite"});
  ExpectError(Replace(kFull, "[0.01, -0.02, 0.5]", "[0.01, \"NaN\", 0.5]"), {"desired.translation_m", "finite"});
  ExpectError(Replace(kFull, "gain: 0.7", "gain: .inf"), {"control.gain", "finite"});
  ExpectError(Replace(kFull, "gain: 0.7", "gain: 1e999"), {"control.gain", "finite"});
}

TEST(ScenarioTest, UnknownKeysAreErrors) {
  ExpectError(Replace(kFull, "camera:\n", "camera:\n  foo: 1\n"), {"camera.foo: unknown key"});
  ExpectError(std::string(kMinimal) + "contorl: {gain: 2}\n", {"contorl: unknown key"});
  ExpectError(Replace(kFull, "gain: 0.7", "gian: 0.7"), {"control.gian: unknown key"});
  ExpectError(Replace(kFull, "au: 900", "au: 900, focal: 3"), {"camera.intrinsics.focal: unknown key"});
  ExpectError(Replace(kFull, "gain: 0.7", "gain: 0.7\n  gain: 0.8"), {"control.gain: duplicate key"});
}

TEST(ScenarioTest, TargetBehindTheCameras) {
  // The initial camera 1 m ahead of the desired one along its optical axis: the target (Z* = 0.5) is behind it.
  ExpectError(Replace(kMinimal, "[0.05, 0, -0.1]", "[0, 0, 1.0]"),
              {"initial: target point 1 is behind the initial camera (Z = -0.5 m"});
  ExpectError(Replace(kMinimal, "[0, 0, 0.5]", "[0, 0, -0.3]"), {"desired: target point 1 is behind the desired camera"});
}

TEST(ScenarioTest, BadRigidMatrix) {
  const std::string not_orthonormal =
      "desired: {matrix: [[1, 0.1, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0.5], [0, 0, 0, 1]]}";
  ExpectError(Replace(kMinimal, "desired: {translation_m: [0, 0, 0.5]}", not_orthonormal),
              {"desired.matrix", "orthonormal"});
  const std::string reflection = "desired: {matrix: [[-1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0.5], [0, 0, 0, 1]]}";
  ExpectError(Replace(kMinimal, "desired: {translation_m: [0, 0, 0.5]}", reflection), {"desired.matrix", "determinant"});
  const std::string last_row = "desired: {matrix: [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0.5], [0, 0, 1, 1]]}";
  ExpectError(Replace(kMinimal, "desired: {translation_m: [0, 0, 0.5]}", last_row), {"desired.matrix", "last row"});
  const std::string short_row = "desired: {matrix: [[1, 0, 0, 0], [0, 1, 0], [0, 0, 1, 0.5], [0, 0, 0, 1]]}";
  ExpectError(Replace(kMinimal, "desired: {translation_m: [0, 0, 0.5]}", short_row), {"desired.matrix", "row 2"});
}

TEST(ScenarioTest, RigidMatrixIsAccepted) {
  Scenario sc;
  std::string error;
  const std::string yaml = Replace(kMinimal, "desired: {translation_m: [0, 0, 0.5]}",
                                   "desired: {matrix: [[0, -1, 0, 0.1], [1, 0, 0, 0], [0, 0, 1, 0.5], [0, 0, 0, 1]]}");
  ASSERT_TRUE(Load(yaml, &sc, &error)) << error;
  EXPECT_LT((RotationToThetaU(sc.desired_T_target.R) - Eigen::Vector3d(0, 0, 90 * kDeg)).norm(), 1e-12);
  EXPECT_TRUE(sc.desired_T_target.t.isApprox(Eigen::Vector3d(0.1, 0, 0.5)));
}

TEST(ScenarioTest, TooShortList) {
  ExpectError(Replace(kMinimal, "[0, 0, 0.5]", "[0, 0.5]"),
              {"desired.translation_m: expected a list of 3 numbers, got a list of 2"});
  ExpectError(Replace(kFull, "[0, 0, 0.05]]", "[0, 0]]"), {"target.points_m: point 5: expected a list of 3 numbers"});
  ExpectError(Replace(kMinimal, "{kind: planar4}", "{kind: points, points_m: [[0, 0, 0], [1, 0, 0], [0, 1, 0]]}"),
              {"target.points_m: expected 4 to 32 points, got 3"});
}

TEST(ScenarioTest, OtherBounds) {
  ExpectError(Replace(kFull, "gain: 0.7", "gain: 0"), {"control.gain", "> 0"});
  ExpectError(Replace(kFull, "period_s: 0.02", "period_s: -1"), {"control.period_s", "> 0"});
  ExpectError(Replace(kFull, "period_s: 0.02", "period_s: 0.02\n  reference_period_s: -0.1"),
              {"control.reference_period_s", ">= 0"});
  ExpectError(Replace(kFull, "sigma_px: 0.25", "sigma_px: -0.1"), {"noise.sigma_px", ">= 0"});
  ExpectError(Replace(kFull, "seed: 42", "seed: -3"), {"noise.seed", "must be an integer in [0, 18446744073709551615]"});
  ExpectError(Replace(kFull, "convergence_px: 0.3", "convergence_px: 0"), {"stop.convergence_px"});
  ExpectError(Replace(kFull, "extra_time_s: 5", "extra_time_s: -5"), {"stop.extra_time_s"});
  ExpectError(Replace(kFull, "feed_forward: false", "feed_forward: maybe"), {"control.feed_forward", "true or false"});
  ExpectError(Replace(kFull, "au: 900", "au: -900"), {"camera:", "a_u must be > 0"});
  ExpectError(Replace(kFull, "width_px: 800", "width_px: 0"), {"camera.width_px"});
  ExpectError(Replace(kFull, "max_iterations: 5000", "max_iterations: 2.5"), {"planner.max_iterations", "integer"});
  ExpectError(Replace(kFull, "kind: points", "kind: cube"), {"target.kind", "cube"});
  ExpectError(Replace(kFull, "frame: camera_in_desired", "frame: world"), {"initial.frame", "world"});
  ExpectError(Replace(kFull, "error_percent: 10", "error_percent: 10\n  intrinsics: {au: 1}"),
              {"estimated_camera", "give one of"});
  ExpectError(Replace(kFull, "options: {gamma: 2,", "options: {gamma: [2],"), {"planner.options.gamma"});
}

// Issue 25, finding 8: each message names the key and the value that is wrong, not a consequence of it.
TEST(ScenarioTest, MessagesNameTheKeyAndTheValue) {
  // Huge noise overflowed the draws: "non-finite input" from the planner, without the key.
  ExpectError(Replace(kFull, "sigma_px: 0.25", "sigma_px: 1e308"), {"noise.sigma_px: must be <= 1e+06 px, got 1e+308"});
  // A coordinate of 1e300 m: the distances overflow; "the target spans inf m" named no value.
  ExpectError(Replace(kFull, "[-0.1, -0.1, 0], [0.1, -0.1, 0]", "[-0.1, -0.1, 0], [1e300, -0.1, 0]"),
              {"target.points_m: point 2 has a coordinate of 1e+300 m", "more than the 1e+06 m allowed"});
  // A skew of 1e6 px squeezes the images onto a line: the camera's key, not target.size_m.
  ExpectError(Replace(kFull, "auv: 1.5", "auv: 1e6"), {"camera.intrinsics.auv: 1e+06 px", "with auv = 0"});
  // 100,000 nested lists: yaml-cpp says "bad file"; the message says the nesting is too deep (and, since the
  // bound of issue 25 finding 4, at which depth: InputIsBoundedBeforeParsing).
  ExpectError("camera: " + std::string(100000, '['), {"nesting deeper than 64 levels"});
  ExpectError(kFull, {"nesting deeper than 64 levels"}, {"noise.sigma_px=" + std::string(3000, '[')});
}

// Issue 25, finding 4: input is bounded before it is parsed (core/limits.h): the nesting depth and the scalars on
// the parser's events, the file's size on the open file, each refused with the key or file, the value and the cap.
TEST(ScenarioTest, InputIsBoundedBeforeParsing) {
  // Nesting: 64 levels of lists and maps are read (and then refused for what they are), 65 are not.
  const auto nested = [](int levels) { return std::string(levels - 1, '[') + std::string(levels - 1, ']'); };
  EXPECT_EQ(YamlBoundsProblem("a: " + nested(64)), "");
  const std::string over = YamlBoundsProblem("a: " + nested(65));
  EXPECT_EQ(over.rfind("line 1, column 67: a[1][1][1]", 0), 0u) << over;
  EXPECT_NE(over.find("[1][1]...: nesting deeper than 64 levels of lists and maps"), std::string::npos) << over;
  const std::string deep = YamlBoundsProblem("camera: " + std::string(100000, '['));
  // Unclosed, each '[' is a list and a map (a possible single-pair key): yaml-cpp's own depth, 64 at column 41.
  EXPECT_EQ(deep.rfind("line 1, column 41: camera[1][1]", 0), 0u) << deep;
  EXPECT_NE(deep.find(": nesting deeper than 64 levels of lists and maps"), std::string::npos) << deep;
  ExpectError("camera: " + std::string(100000, '['),
              {"bench/case.yaml: line 1, column 41: camera[1]", "nesting deeper than 64 levels of lists and maps"});
  // An alias counts with the depth of what it names: 40 + 40 levels through *a.
  const std::string alias = "a: &a " + nested(40) + "\nb: " + std::string(39, '[') + "*a" + std::string(39, ']');
  EXPECT_NE(YamlBoundsProblem(alias).find("b[1][1]"), std::string::npos) << YamlBoundsProblem(alias);
  EXPECT_NE(YamlBoundsProblem(alias).find("nesting deeper than 64 levels of lists and maps (through an alias)"),
            std::string::npos);
  EXPECT_EQ(YamlBoundsProblem("a: &a " + nested(30) + "\nb: " + std::string(30, '[') + "*a" + std::string(30, ']')), "");
  // A --set value counts the levels of its key path.
  ExpectError(kFull, {"--set 'a.b.c=", "the value: line 1, column 62: [1][1]", "nesting deeper than 64 levels"},
              {"a.b.c=" + nested(63)});
  Scenario unused;
  std::string why;
  EXPECT_FALSE(Load(kFull, &unused, &why, {"a.b.c=" + nested(62)}));  // 64 levels: refused for the unknown key a
  EXPECT_NE(why.find("a: unknown key"), std::string::npos) << why;
  // One scalar at most 64 KiB: a 100 MB description was accepted (525 MB of memory).
  ExpectError(Replace(kFull, "description: every key given", "description: " + std::string(65537, 'x')),
              {"bench/case.yaml: description: a value of 65537 bytes ('xxxxxxxxxxxxxxxxxxxx...'), more than the 65536 "
               "bytes (64 KiB) allowed for one scalar"});
  Scenario sc;
  std::string error;
  ASSERT_TRUE(Load(Replace(kFull, "description: every key given", "description: " + std::string(65536, 'x')), &sc,
                   &error)) << error;
  EXPECT_EQ(sc.description.size(), 65536u);
  ExpectError(std::string(kFull) + "? " + std::string(70000, 'k') + "\n: 1\n",
              {"bench/case.yaml: (top level): a key of 70000 bytes ('kkkkkkkkkkkkkkkkkkkk...')", "65536 bytes (64 KiB)"});
  ExpectError(Replace(kFull, "mode: fast}", "mode: " + std::string(70000, 'f') + "}"),
              {"bench/case.yaml: planner.options.mode: a value of 70000 bytes ('ffffffffffffffffffff...')"});
  // Target points: at most 32 (kMaxPoints), the count in the message.
  std::string points = "[[-0.1, -0.1, 0], [0.1, -0.1, 0], [0.1, 0.1, 0], [-0.1, 0.1, 0]";
  for (int i = 0; i < 4996; ++i) points += ", [0, 0, 0.05]";
  ExpectError(Replace(kFull, "[[-0.1, -0.1, 0], [0.1, -0.1, 0], [0.1, 0.1, 0], [-0.1, 0.1, 0], [0, 0, 0.05]]", points + "]"),
              {"target.points_m: expected 4 to 32 points, got 5000"});
}

// Issue 25, finding 4: a scenario file is at most 1 MiB (kMaxScenarioFileMiB), checked on its size before a byte is
// read (a 91 MB file of 4 M points ran 99 s into bad_alloc); VSPLAN_MAX_INPUT_MB replaces the cap.
TEST(ScenarioTest, FileSizeIsCappedBeforeReading) {
  const std::string path = ::testing::TempDir() + "scenario_test_big.yaml";
  {
    std::ofstream f(path);
    f << kMinimal;
    const std::string pad = "# padding                                                                 \n";
    while (static_cast<long long>(f.tellp()) + static_cast<long long>(pad.size()) <= kMaxScenarioFileMiB * 1048576) f << pad;
    f << std::string(static_cast<size_t>(kMaxScenarioFileMiB * 1048576 - static_cast<long long>(f.tellp())), '\n');
  }
  Scenario sc;
  std::string error;
  ::unsetenv(kMaxInputEnv);
  EXPECT_TRUE(LoadScenario(path, {}, &sc, &error)) << error;  // exactly the cap
  std::ofstream(path, std::ios::app) << "\n";
  EXPECT_FALSE(LoadScenario(path, {}, &sc, &error));
  EXPECT_EQ(error, path + ": the file is 1048577 bytes, more than the 1 MiB (1048576 bytes) allowed for a scenario "
                          "file (VSPLAN_MAX_INPUT_MB=N raises it to N MiB)");
  ::setenv(kMaxInputEnv, "2", 1);
  EXPECT_TRUE(LoadScenario(path, {}, &sc, &error)) << error;
  ::setenv(kMaxInputEnv, "0x10", 1);
  EXPECT_FALSE(LoadScenario(path, {}, &sc, &error));
  EXPECT_EQ(error.rfind(path + ": VSPLAN_MAX_INPUT_MB (the size cap of an input file, MiB): ", 0), 0u) << error;
  ::unsetenv(kMaxInputEnv);
  std::remove(path.c_str());
  // Not a regular file, or missing: the reason.
  EXPECT_FALSE(LoadScenario(::testing::TempDir(), {}, &sc, &error));
  EXPECT_NE(error.find(": cannot read the file: not a regular file"), std::string::npos) << error;
  EXPECT_FALSE(LoadScenario(path, {}, &sc, &error));
  EXPECT_EQ(error, path + ": cannot read the file: No such file or directory");
}

// Issue 25, finding 9: a unit slip is warned about, not refused (Scenario::warnings; docs/scenario.md,
// "Plausibility warnings"): the scenario loads as before.
TEST(ScenarioTest, UnitSlipsAreWarnedNotRefused) {
  const auto warnings = [](const std::string& yaml, const std::vector<std::string>& sets) {
    Scenario sc;
    std::string error;
    EXPECT_TRUE(Load(yaml, &sc, &error, sets)) << error;
    return sc.warnings;
  };
  EXPECT_EQ(warnings(kFull, {}), std::vector<std::string>());
  // 40 ms written as 40 s: the period, and gain x period far beyond stability.
  EXPECT_EQ(warnings(kFull, {"control.period_s=40"}),
            std::vector<std::string>(
                {"control.period_s: 40 s is outside the plausible range [0.0001, 1] s of a control period (milliseconds "
                 "written as seconds?)",
                 "control.gain x control.period_s = 0.7 x 40 s = 28, above 1: the discrete loop e(k+1) = (1 - gain T) "
                 "e(k) overshoots every period above 1 and diverges above 2"}));
  EXPECT_EQ(warnings(kFull, {"control.period_s=5e-5", "stop.max_time_s=5"}),
            std::vector<std::string>({"control.period_s: 5e-05 s is outside the plausible range [0.0001, 1] s of a "
                                      "control period (microseconds written as seconds?)"}));
  EXPECT_EQ(warnings(kFull, {"control.gain=60"}).size(), 1u);  // 60 x 0.02 s = 1.2
  EXPECT_EQ(warnings(kFull, {"control.gain=40"}).size(), 0u);  // 40 x 0.02 s = 0.8
  // theta-u in radians: 2.8 rad meant, 2.8 deg read.
  EXPECT_EQ(warnings(kFull, {"initial.theta_u_deg=[0, 0, 2.8]"}),
            std::vector<std::string>({"initial.theta_u_deg: [0, 0, 2.8] is a rotation of 2.8 deg; read as radians it "
                                      "would be 160.4 deg (the key is in degrees: were radians meant?)"}));
  EXPECT_EQ(warnings(kFull, {"desired.theta_u_deg=[0.5, -1.2, 0]"}).size(), 1u);
  EXPECT_EQ(warnings(kFull, {"initial.theta_u_deg=[0, 0, 1.571]"}).size(), 1u);
  EXPECT_EQ(warnings(kFull, {"initial.theta_u_deg=[0, 0, 3.1416]"}).size(), 1u);
  // Not radians: integers, beyond pi, machine-written digits, a vsplan-generated file.
  EXPECT_EQ(warnings(kFull, {"initial.theta_u_deg=[0, 0, 3]"}).size(), 0u);
  EXPECT_EQ(warnings(kFull, {"initial.theta_u_deg=[0, 0, 3.5]"}).size(), 0u);
  EXPECT_EQ(warnings(kFull, {"initial.theta_u_deg=[0, 0, 12.5]"}).size(), 0u);
  EXPECT_EQ(warnings(kFull, {"desired.theta_u_deg=[-0.89067885061132412, -1.2034772012856416, -0.4818074766858837]"})
                .size(),
            0u);
  EXPECT_EQ(warnings(std::string(kGeneratedScenarioHeader) + "random_displacement --seed 1 --index 0\n" + kFull,
                     {"initial.theta_u_deg=[0, 0, 2.8]"})
                .size(),
            0u);
  // A length in millimetres written as metres: a translation beyond 20 m.
  EXPECT_EQ(warnings(kFull, {"initial.translation_mm=[0, 0, -30000]"}),
            std::vector<std::string>(
                {"initial: a translation of 30 m, beyond 20 m (a length in millimetres written as metres?)"}));
  EXPECT_EQ(warnings(kFull, {"initial.translation_mm=[0, 0, -19000]"}).size(), 0u);
  // The same rules on a scenario built in code.
  Scenario sc;
  sc.control.period_s = 2.0;
  sc.control.gain = 0.1;
  EXPECT_EQ(PlausibilityWarnings(sc).size(), 1u);
}

// No shipped scenario file raises a plausibility warning (the rules are meant for slips, not for the paper's cases).
TEST(ScenarioTest, ShippedScenariosRaiseNoPlausibilityWarning) {
  int loaded = 0;
  for (const char* dir : {"bench", "examples", "results"}) {
    for (const auto& e : std::filesystem::recursive_directory_iterator(testing_util::SourcePath(dir))) {
      if (!e.is_regular_file() || e.path().extension() != ".yaml") continue;
      std::ifstream f(e.path());
      std::stringstream text;
      text << f.rdbuf();
      if (text.str().find("\ncamera:") == std::string::npos) continue;  // a suite
      Scenario sc;
      std::string error;
      ASSERT_TRUE(LoadScenario(e.path().string(), {}, &sc, &error)) << error;
      EXPECT_EQ(sc.warnings, std::vector<std::string>()) << e.path();
      ++loaded;
    }
  }
  EXPECT_GE(loaded, 11);
}

TEST(ScenarioTest, MalformedYamlDoesNotThrow) {
  Scenario sc;
  std::string error;
  EXPECT_NO_THROW(EXPECT_FALSE(Load("camera: [1, 2\n", &sc, &error)));
  EXPECT_NE(error.find("bench/case.yaml: line"), std::string::npos) << error;
  EXPECT_NO_THROW(EXPECT_FALSE(Load("- 1\n- 2\n", &sc, &error)));
  EXPECT_NE(error.find("bench/case.yaml: "), std::string::npos) << error;
  EXPECT_NO_THROW(EXPECT_FALSE(Load("", &sc, &error)));
  EXPECT_NE(error.find("camera: missing required key"), std::string::npos) << error;
  EXPECT_NO_THROW(EXPECT_FALSE(Load(std::string(kMinimal) + "camera: {}\n", &sc, &error)));
}

TEST(ScenarioTest, Overrides) {
  Scenario sc;
  std::string error;
  ASSERT_TRUE(Load(kFull, &sc, &error,
                   {"control.gain=2.5", "desired.translation_m=[0, 0, 0.6]", "noise.seed = 7",
                    "planner.options.beta=3", "stop.max_time_s=0"}))
      << error;
  EXPECT_DOUBLE_EQ(sc.control.gain, 2.5);
  EXPECT_TRUE(sc.desired_T_target.t.isApprox(Eigen::Vector3d(0, 0, 0.6)));
  EXPECT_EQ(sc.noise.seed, 7u);
  EXPECT_EQ(sc.planner_options.values().at("beta"), "3");
  EXPECT_DOUBLE_EQ(sc.stop.max_time_s, 0.0);

  // New key paths: the sections are absent from kMinimal and get created.
  ASSERT_TRUE(Load(kMinimal, &sc, &error, {"noise.sigma_px=0.5", "planner.options.gamma=4", "robot.model=none"}))
      << error;
  EXPECT_DOUBLE_EQ(sc.noise.sigma_px, 0.5);
  EXPECT_EQ(sc.planner_options.values().at("gamma"), "4");

  // An override is read like the file: a bad value fails with the key.
  ExpectError(kMinimal, {"control.gain: expected a number, got 'fast'"}, {"control.gain=fast"});
  ExpectError(kMinimal, {"desired.translation_m: expected a list of 3 numbers"}, {"desired.translation_m=0.5"});
  ExpectError(kMinimal, {"camera.fov: unknown key"}, {"camera.fov=60"});
}

TEST(ScenarioTest, MalformedOverrides) {
  ExpectError(kMinimal, {"--set 'abc': expected key.path=value"}, {"abc"});
  ExpectError(kMinimal, {"--set '=5': expected key.path=value"}, {"=5"});
  ExpectError(kMinimal, {"--set 'a..b=1': expected key.path=value"}, {"a..b=1"});
  ExpectError(kMinimal, {"--set 'desired.translation_m.x=1'", "not a map"}, {"desired.translation_m.x=1"});
  ExpectError(kMinimal, {"--set 'control.gain=[1'", "not valid YAML"}, {"control.gain=[1"});
}

TEST(ScenarioTest, TargetInCameraFrameGivesTheSameInitialPose) {
  const Pose desired = Pose::FromThetaU(Eigen::Vector3d(0.02, -0.01, 0.6), Eigen::Vector3d(5, -3, 10) * kDeg);
  const Pose initial = Pose::FromThetaU(Eigen::Vector3d(0.15, -0.05, -0.2), Eigen::Vector3d(10, 20, 60) * kDeg);
  const Pose iTo = initial.Inverse() * desired;
  auto yaml = [&](const std::string& frame, const Pose& p) {
    return "camera: {}\ntarget: {kind: three_planes9}\ndesired: {translation_m: " + Vec(desired.t) +
           ", theta_u_deg: " + Vec(RotationToThetaU(desired.R) / kDeg) + "}\ninitial: {frame: " + frame +
           ", translation_m: " + Vec(p.t) + ", theta_u_deg: " + Vec(RotationToThetaU(p.R) / kDeg) + "}\n";
  };
  Scenario a, b;
  std::string error;
  ASSERT_TRUE(Load(yaml("camera_in_desired", initial), &a, &error)) << error;
  ASSERT_TRUE(Load(yaml("target_in_camera", iTo), &b, &error)) << error;
  ExpectPoseNear(a.desired_T_initial, initial, 1e-12);
  ExpectPoseNear(b.desired_T_initial, a.desired_T_initial, 1e-12);
  // The paper's relation: R_i = *R_o iR_o^T, t_i = -R_i it_o + *t_o.
  const Eigen::Matrix3d Ri = desired.R * iTo.R.transpose();
  EXPECT_LT((b.desired_T_initial.R - Ri).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((b.desired_T_initial.t - (-Ri * iTo.t + desired.t)).cwiseAbs().maxCoeff(), 1e-12);
}

// Joints strictly inside the limits of `robot`, away from the middle.
Joints InsideJoints(const RobotModel& robot) {
  const Joints mid = 0.5 * (robot.q_min() + robot.q_max()), range = robot.q_max() - robot.q_min();
  Vector6d f;
  f << 0.10, -0.12, 0.08, 0.15, -0.10, 0.05;
  return mid + (f.array() * range.array()).matrix();
}

TEST(ScenarioTest, RobotWithInitialJoints) {
  RobotModel robot;
  ASSERT_TRUE(MakeRobot("viper850", &robot));
  const Joints q = InsideJoints(robot);
  Scenario sc;
  std::string error;
  ASSERT_TRUE(Load(std::string(kMinimal) + "robot: {model: viper850, q_initial_rad: " + Vec(q) + "}\n", &sc, &error))
      << error;
  EXPECT_TRUE(sc.has_robot);
  EXPECT_EQ(sc.robot.name(), "viper850");
  EXPECT_LT((sc.q_initial - q).cwiseAbs().maxCoeff(), 1e-15);
  // bTo = bTc(q_i) * iT_o.
  ExpectPoseNear(sc.base_T_target, robot.CameraPose(q) * sc.desired_T_initial.Inverse() * sc.desired_T_target, 1e-12);
  EXPECT_TRUE(sc.IsValid(&error)) << error;
}

TEST(ScenarioTest, RobotJointOutOfLimits) {
  RobotModel robot;
  ASSERT_TRUE(MakeRobot("viper850", &robot));
  Joints q = InsideJoints(robot);
  q(2) = robot.q_max()(2) + 0.5;
  ExpectError(std::string(kMinimal) + "robot: {model: viper850, q_initial_rad: " + Vec(q) + "}\n",
              {"robot.q_initial_rad: joint 3 = ", "outside its limits"});
  ExpectError(std::string(kMinimal) + "robot: {model: viper850, q_initial_rad: [0, 0, 0]}\n",
              {"robot.q_initial_rad: expected a list of 6 numbers"});
  ExpectError(std::string(kMinimal) + "robot: {model: puma560, q_initial_rad: [0, 0, 0, 0, 0, 0]}\n",
              {"robot.model: unknown robot 'puma560'"});
  ExpectError(std::string(kMinimal) + "robot: {model: viper850}\n", {"robot.q_initial_rad: missing required key"});
  ExpectError(std::string(kMinimal) + "robot: {q_initial_rad: [0, 0, 0, 0, 0, 0]}\n", {"robot.q_initial_rad"});
}

TEST(ScenarioTest, TargetInBaseSolvedByInverseKinematics) {
  RobotModel robot;
  ASSERT_TRUE(MakeRobot("viper850", &robot));
  const Joints q = InsideJoints(robot);
  Scenario ref;
  std::string error;
  ASSERT_TRUE(Load(std::string(kMinimal) + "robot: {model: viper850, q_initial_rad: " + Vec(q) + "}\n", &ref, &error))
      << error;
  const Pose bTo = ref.base_T_target;
  const Joints seed = q + Joints::Constant(0.03);
  const std::string robot_yaml = "robot:\n  model: viper850\n  target_in_base: {translation_m: " + Vec(bTo.t) +
                                 ", theta_u_deg: " + Vec(RotationToThetaU(bTo.R) / kDeg) + "}\n  q_seed_rad: " +
                                 Vec(seed) + "\n";
  Scenario sc;
  ASSERT_TRUE(Load(std::string(kMinimal) + robot_yaml, &sc, &error)) << error;
  ExpectPoseNear(sc.base_T_target, bTo, 1e-12);
  // The solved joints put the camera at the initial pose: bTc(q) * iT_o = bTo.
  ExpectPoseNear(robot.CameraPose(sc.q_initial) * sc.desired_T_initial.Inverse() * sc.desired_T_target, bTo, 1e-8);
  ExpectPoseNear(robot.CameraPose(sc.q_initial), robot.CameraPose(q), 1e-8);
  EXPECT_TRUE(robot.WithinLimits(sc.q_initial));

  // An unreachable target: the error names robot.target_in_base.
  ExpectError(std::string(kMinimal) +
                  "robot: {model: viper850, target_in_base: {translation_m: [50, 0, 0]}}\n",
              {"robot.target_in_base:"});
}

TEST(ScenarioTest, LoadFromFile) {
  const std::string path = ::testing::TempDir() + "scenario_test_file.yaml";
  {
    std::ofstream f(path);
    f << kMinimal;
  }
  Scenario sc;
  std::string error;
  ASSERT_TRUE(LoadScenario(path, {"control.gain=3"}, &sc, &error)) << error;
  EXPECT_EQ(sc.name, "scenario_test_file");
  EXPECT_EQ(sc.source, path);
  EXPECT_DOUBLE_EQ(sc.control.gain, 3.0);
  EXPECT_FALSE(LoadScenario(path, {"control.gain=x"}, &sc, &error));
  EXPECT_EQ(error.rfind(path + ": control.gain: ", 0), 0u) << error;
  std::remove(path.c_str());
  EXPECT_FALSE(LoadScenario(path, {}, &sc, &error));
  EXPECT_EQ(error.rfind(path + ": ", 0), 0u) << error;
}

TEST(ScenarioTest, IsValidChecksTheStruct) {
  Scenario sc;
  std::string error;
  ASSERT_TRUE(Load(kMinimal, &sc, &error)) << error;
  EXPECT_TRUE(sc.IsValid(&error)) << error;
  Scenario bad = sc;
  bad.control.gain = std::nan("");
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_EQ(error.rfind("control.gain: ", 0), 0u) << error;
  bad = sc;
  bad.points_target = Points3(3, 2);
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_EQ(error.rfind("target: ", 0), 0u) << error;
}

// ---- Range errors, bounded work, no silent input (issue 10) ----

// Only decimal numbers: yaml-cpp's own conversions (and strtod) would read 0x280 as 640.
TEST(ScenarioTest, NonDecimalNumbersAreRejected) {
  ExpectError(Replace(kFull, "width_px: 800", "width_px: 0x320"), {"camera.width_px", "'0x320'", "no hexadecimal"});
  ExpectError(Replace(kFull, "au: 900", "au: 0x384"), {"camera.intrinsics.au", "'0x384'", "no hexadecimal"});
  ExpectError(Replace(kFull, "au: 900", "au: 0x1p3"), {"camera.intrinsics.au", "'0x1p3'"});
  ExpectError(Replace(kFull, "au: 900", "au: 0o1604"), {"camera.intrinsics.au", "'0o1604'"});
  ExpectError(Replace(kFull, "au: 900", "au: 9_00"), {"camera.intrinsics.au", "'9_00'"});
  ExpectError(Replace(kFull, "seed: 42", "seed: 0x2a"), {"noise.seed", "'0x2a'"});
  ExpectError(Replace(kFull, "max_iterations: 5000", "max_iterations: 0x10"), {"planner.max_iterations", "'0x10'"});
  ExpectError(Replace(kFull, "gain: 0.7", "gain: .inf"), {"control.gain", "finite"});
  // The decimal forms of YAML 1.2 are all accepted.
  Scenario sc;
  std::string error;
  ASSERT_TRUE(Load(Replace(kFull, "gain: 0.7", "gain: +.7e0"), &sc, &error)) << error;
  EXPECT_DOUBLE_EQ(sc.control.gain, 0.7);
  ASSERT_TRUE(Load(Replace(kFull, "width_px: 800", "width_px: 8e2"), &sc, &error)) << error;
  EXPECT_EQ(sc.camera_true.width_px, 800);
  ASSERT_TRUE(Load(Replace(kFull, "width_px: 800", "width_px: 0800"), &sc, &error)) << error;
  EXPECT_EQ(sc.camera_true.width_px, 800);  // decimal, not yaml-cpp's C octal
}

// 1e-320 is a finite number that a double holds only as a subnormal: a range error, not "not finite".
TEST(ScenarioTest, SubnormalNumberIsARangeErrorNamingTheValue) {
  ExpectError(Replace(kFull, "au: 900", "au: 1e-320"), {"camera.intrinsics.au", "'1e-320'", "too small"});
  ExpectError(Replace(kFull, "au: 900", "au: 1e999"), {"camera.intrinsics.au", "'1e999'", "out of the range"});
  Scenario sc;
  std::string error;
  ASSERT_TRUE(Load(Replace(kFull, "auv: 1.5", "auv: 0e-400"), &sc, &error)) << error;  // an exact zero
  EXPECT_EQ(sc.camera_true.auv, 0.0);
}

// shared/repro/plane_points_1e300.yaml: a float -> int conversion out of range was undefined behaviour.
TEST(ScenarioTest, PlanePointsOutOfRangeNameTheValue) {
  const std::string unknown9 = Replace(kMinimal, "target: {kind: planar4}", "target: {kind: three_planes9, known: false}");
  ExpectError(unknown9, {"target.plane_points", "element 1", "1e+300"}, {"target.plane_points=[1e300, 2, 3]"});
  ExpectError(unknown9, {"target.plane_points", "element 3", "-5"}, {"target.plane_points=[1, 2, -5]"});
  ExpectError(unknown9, {"target.plane_points", "point 10 does not exist"}, {"target.plane_points=[1, 2, 10]"});
}

TEST(ScenarioTest, DurationsHaveADocumentedMaximum) {
  ExpectError(kMinimal, {"stop.extra_time_s", "must be <= 1e+06 s", "1e+10"}, {"stop.extra_time_s=1e10"});
  ExpectError(kMinimal, {"stop.max_time_s", "must be <= 1e+06 s", "1e+10"}, {"stop.max_time_s=1e10"});
  ExpectError(kMinimal, {"control.period_s", "must be <= 1e+06 s", "1e+308"}, {"control.period_s=1e308"});
  ExpectError(kMinimal, {"disturbances.frame_period_s", "1e+300"}, {"disturbances.frame_period_s=1e300"});
  ExpectError(kMinimal, {"planner.max_time_s", "1e+300"}, {"planner.max_time_s=1e300"});
  ExpectError(kMinimal, {"stop.max_wall_s", "1e+300"}, {"stop.max_wall_s=1e300"});
  ExpectError(kMinimal, {"stop.max_wall_s", ">= 0"}, {"stop.max_wall_s=-1"});
}

// ceil(time / period) was converted to int: 1e10 s or a period of 1e-300 s overflowed into a run of 0 steps.
TEST(ScenarioTest, ControlPeriodsPerRunHaveADocumentedMaximum) {
  ExpectError(kMinimal, {"stop.extra_time_s", "at control.period_s = 1e-300 s", "more than the 200000"},
              {"control.period_s=1e-300"});
  ExpectError(kMinimal, {"stop.extra_time_s", "2e+08 control periods", "200000"}, {"control.period_s=1e-7"});
  ExpectError(kMinimal, {"stop.max_time_s", "2.5e+06 control periods"}, {"stop.max_time_s=1e5"});
  ExpectError(kMinimal, {"disturbances.frame_period_s", "control periods"}, {"disturbances.frame_period_s=1e5"});
  ExpectError(kMinimal, {"control.reference_period_s", "control periods"}, {"control.reference_period_s=1e5"});
  Scenario sc;
  std::string error;
  EXPECT_TRUE(Load(kMinimal, &sc, &error, {"stop.max_time_s=8000", "control.period_s=0.04"})) << error;
  EXPECT_DOUBLE_EQ(sc.stop.max_wall_s, kDefaultMaxWallS);
}

TEST(ScenarioTest, DegenerateTargetsAreRejectedWithTheReason) {
  const std::string points = Replace(kMinimal, "target: {kind: planar4}", "target: {kind: points, points_m: POINTS}");
  auto with = [&](const std::string& pts) { return Replace(points, "POINTS", pts); };
  ExpectError(with("[[0.1, 0, 0], [0.1, 0, 0], [0.1, 0, 0], [0.1, 0, 0]]"), {"target.points_m", "all the points coincide"});
  ExpectError(with("[[-0.1, 0, 0], [0, 0, 0], [0.1, 0, 0], [0.2, 0, 0]]"), {"target.points_m", "collinear"});
  ExpectError(with("[[-0.1, 0, 0.01], [0, 0, 0.01], [0.1, 0, 0.01], [0.2, 0, 0.01]]"),
              {"target.points_m", "collinear"});
  ExpectError(with("[[-0.1, -0.1, 0], [0.1, -0.1, 0], [0.1, 0.1, 0], [0.1, 0.1, 0]]"),
              {"target.points_m", "points 3 and 4 coincide"});
  ExpectError(kMinimal, {"target.size_m", "degenerate in the desired image", "at least 1 px"}, {"target.size_m=1e-12"});
  ExpectError(kMinimal, {"target.size_m", "has a coordinate of -5e+299 m", "more than the 1e+06 m allowed"},
              {"target.size_m=1e300"});
  // The spread is measured in the image: a target 1 km away is as degenerate as a tiny one.
  ExpectError(kMinimal, {"target.size_m", "degenerate in the desired image"},
              {"desired.translation_m=[0, 0, 1e5]", "initial.translation_m=[0, 0, 0]"});
  // A camera with a_u = 1e-300 px sees every point at the principal point.
  ExpectError(kMinimal, {"target.size_m", "degenerate"}, {"camera.intrinsics.au=1e-300"});
  // The initial image too.
  ExpectError(kMinimal, {"target.size_m", "degenerate in the initial image"}, {"initial.translation_m=[0, 0, -1e4]"});
  // The plane of an unknown non-planar target.
  const std::string unknown = with("[[-0.1, -0.1, 0], [0, 0, 0], [0.1, 0.1, 0], [0.1, -0.1, 0.05], [-0.1, 0.1, 0.02]]");
  ExpectError(unknown, {"target.plane_points", "points 1, 2 and 3 are collinear"}, {"target.known=false"});
  Scenario sc;
  std::string error;
  EXPECT_TRUE(Load(unknown, &sc, &error, {"target.known=false", "target.plane_points=[1, 2, 4]"})) << error;
  EXPECT_TRUE(Load(unknown, &sc, &error)) << error;  // a known target does not use plane_points
}

// Every documented threshold is relative: a small target seen from close by, and a wide one from afar, load.
TEST(ScenarioTest, SmallButVisibleTargetsLoad) {
  Scenario sc;
  std::string error;
  EXPECT_TRUE(Load(kMinimal, &sc, &error, {"target.size_m=1e-4", "desired.translation_m=[0, 0, 0.01]",
                                           "initial.translation_m=[0, 0, 0]"}))
      << error;
  EXPECT_TRUE(Load(kMinimal, &sc, &error, {"target.size_m=100", "desired.translation_m=[0, 0, 500]",
                                           "initial.translation_m=[0, 0, 0]"}))
      << error;
}

// An arm's disturbance without an arm would be silently unused.
TEST(ScenarioTest, ArmDisturbancesNeedARobot) {
  ExpectError(kMinimal, {"disturbances.hand_eye_error", "needs a robot"},
              {"disturbances.hand_eye_error={translation_m: [0.01, 0, 0]}"});
  ExpectError(kMinimal, {"disturbances.velocity_limits.joint", "needs a robot"}, {"disturbances.velocity_limits.joint=1"});
  ExpectError(kMinimal, {"disturbances.acceleration_limits.joint", "needs a robot"},
              {"disturbances.acceleration_limits.joint=1"});
  Scenario sc;
  std::string error;
  EXPECT_TRUE(Load(kMinimal, &sc, &error, {"disturbances.velocity_limits.linear_mps=1"})) << error;
}

// Keys and values with newlines or control characters, and yaml-cpp's own messages, stay on one line.
TEST(ScenarioTest, ErrorMessagesAreOneLine) {
  ExpectError(std::string(kMinimal) + "\"bad\\nkey\\x01\": 1\n", {"bad\\nkey\\x01: unknown key"});
  ExpectError(kMinimal, {"camera.intrinsics.au", "'8\\n00'"}, {"camera.intrinsics.au=\"8\\n00\""});
  ExpectError(kMinimal, {"control.gain\\n: unknown key"}, {"control.gain\n=1"});
  ExpectError(kMinimal, {"not valid YAML"}, {"control.gain=[1,\n{"});
  ExpectError("camera: {\n\x01\n", {"invalid YAML"});
  ExpectError(kMinimal, {"target.kind", "'cu\\tbe'"}, {"target.kind=\"cu\\tbe\""});
}

// The planner.options keys that come from --set, so that a planner swap can refuse the ones it lacks.
TEST(ScenarioTest, PlannerOptionKeysFromOverridesAreRecorded) {
  Scenario sc;
  std::string error;
  ASSERT_TRUE(Load(kFull, &sc, &error,
                   {"planner.options.beta=3", "planner.options={gamma: 1, delta: 2}", "planner={options: {eps: 1}}"}))
      << error;
  EXPECT_EQ(sc.planner_options_set, std::vector<std::string>({"eps"}));  // the last override replaced the map
  ASSERT_TRUE(Load(kFull, &sc, &error, {"planner.options.beta=3", "planner.options.gamma=1"})) << error;
  EXPECT_EQ(sc.planner_options_set, std::vector<std::string>({"beta", "gamma"}));
  ASSERT_TRUE(Load(kFull, &sc, &error)) << error;
  EXPECT_TRUE(sc.planner_options_set.empty());
}

TEST(TextTest, DecimalNumbersOnly) {
  double v = 0.0;
  std::string problem;
  for (const char* ok : {"1", "-2.5", ".5", "+1e-3", "8e2", "5.", "0e-400", "1.7976931348623157e308"}) {
    EXPECT_TRUE(ParseDecimal(ok, &v, &problem)) << ok << ": " << problem;
  }
  for (const char* bad : {"0x280", "0X1p3", "-0x10", "0o17", "0b101", "1_000", " 1", "1 ", "", ".", "e5", "1e",
                          "inf", "-.Inf", "nan", "1e999", "1e-320", "4.9e-324", "1,5"}) {
    EXPECT_FALSE(ParseDecimal(bad, &v, &problem)) << bad;
    EXPECT_NE(problem.find(std::string("'") + bad + "'"), std::string::npos) << problem;
  }
  long long i = 0;
  EXPECT_TRUE(ParseDecimalInteger("1e6", 0, 2000000, &i, &problem) && i == 1000000) << problem;
  EXPECT_FALSE(ParseDecimalInteger("99999999999999999999", 0, 10, &i, &problem));
  EXPECT_NE(problem.find("must be an integer in [0, 10], got '99999999999999999999'"), std::string::npos) << problem;
  EXPECT_FALSE(ParseDecimalInteger("1e300", 0, 10, &i, &problem));
  EXPECT_NE(problem.find("[0, 10]"), std::string::npos) << problem;
  EXPECT_FALSE(ParseDecimalInteger("0x10", 0, 100, &i, &problem));
  EXPECT_NE(problem.find("expected an integer, got '0x10'"), std::string::npos) << problem;
  std::uint64_t u = 0;
  EXPECT_TRUE(ParseUnsigned64("18446744073709551615", &u, &problem) && u == 18446744073709551615ull);
  EXPECT_FALSE(ParseUnsigned64("18446744073709551616", &u, &problem));
  EXPECT_FALSE(ParseUnsigned64("-1", &u, &problem));
  EXPECT_NE(problem.find("[0, 18446744073709551615], got '-1'"), std::string::npos) << problem;
}

TEST(TextTest, OneLineMessageEscapesControlCharacters) {
  EXPECT_EQ(OneLineMessage("a\nb\rc\td\x01\x7f" "e\\n"), "a\\nb\\rc\\td\\x01\\x7fe\\n");
  EXPECT_EQ(OneLineMessage(OneLineMessage("x\ny")), "x\\ny");  // idempotent
  EXPECT_EQ(OneLineMessage("caf\xc3\xa9"), "caf\xc3\xa9");     // other bytes kept
}

// Planner options are read with the same grammar: hex was accepted by strtod.
TEST(TextTest, PlannerOptionsAreDecimalOnly) {
  Options o({{"gamma", "0x10"}, {"n", "1e3"}, {"m", "0x10"}});
  double d = 0.0;
  int n = 0;
  std::string error;
  EXPECT_FALSE(o.GetDouble("gamma", 1.0, &d, &error));
  EXPECT_NE(error.find("option 'gamma': expected a number, got '0x10'"), std::string::npos) << error;
  EXPECT_TRUE(o.GetInt("n", 0, &n, &error) && n == 1000) << error;
  EXPECT_FALSE(o.GetInt("m", 0, &n, &error));
}

TEST(ScenarioTargetsTest, PlanarFourPoints) {
  const Points3 P = PlanarFourPoints(0.3);
  ASSERT_EQ(P.cols(), 4);
  Eigen::Matrix<double, 3, 4> expected;
  expected << -0.15, 0.15, 0.15, -0.15,  //
      -0.15, -0.15, 0.15, 0.15,          //
      0, 0, 0, 0;
  EXPECT_LT((P - expected).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(ScenarioTargetsTest, ThreePlanesNinePoints) {
  const double s = 0.2;
  const Points3 P = ThreePlanesNinePoints(s);
  ASSERT_EQ(P.cols(), 9);
  std::vector<Eigen::Vector3d> normals;
  for (int plane = 0; plane < 3; ++plane) {
    const Eigen::Vector3d a = P.col(3 * plane), b = P.col(3 * plane + 1), c = P.col(3 * plane + 2);
    const Eigen::Vector3d n = (b - a).cross(c - a);
    ASSERT_GT(n.norm(), 1e-3 * s * s) << "plane " << plane << " points are collinear";
    normals.push_back(n.normalized());
    // No point of another plane lies on this one (each plane holds exactly its 3 points).
    for (int j = 0; j < 9; ++j) {
      if (j / 3 != plane) {
        EXPECT_GT(std::fabs(normals.back().dot(P.col(j) - a)), 1e-3 * s) << plane << " " << j;
      }
    }
  }
  for (int i = 0; i < 3; ++i) {
    for (int j = i + 1; j < 3; ++j) EXPECT_GT(normals[i].cross(normals[j]).norm(), 0.1) << "parallel planes";
  }
  // No three of the nine points are collinear; all within `s` of the origin.
  for (int i = 0; i < 9; ++i) {
    EXPECT_LE(P.col(i).norm(), s);
    for (int j = i + 1; j < 9; ++j) {
      for (int k = j + 1; k < 9; ++k) {
        EXPECT_GT((P.col(j) - P.col(i)).cross(P.col(k) - P.col(i)).norm(), 1e-3 * s * s) << i << j << k;
      }
    }
  }
  // The first three points are on Z = 0.
  EXPECT_LT(P.row(2).head<3>().cwiseAbs().maxCoeff(), 1e-15);
}

}  // namespace
}  // namespace vsplan
