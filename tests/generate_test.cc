// The generated families built directly as a Scenario (GenerateCaseScenario, what a suite's workers run) are
// the scenarios their text loads as (GenerateCaseYaml, then LoadScenarioFromString), bit for bit, over many
// seeded cases of every family and through a suite (BuildCaseScenario).
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "bench/generate.h"
#include "bench/seed_seq.h"
#include "bench/suite.h"
#include "core/planner.h"
#include "core/scenario.h"

namespace vsplan {
namespace {

// Every field of a scenario as text, doubles as their 64 bits: two dumps are equal only when the scenarios are
// the same bit for bit (a -0 is not a 0, a NaN is its own bits).
class Dump {
 public:
  Dump& operator()(const char* key, double v) {
    std::uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    char buf[24];
    std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(bits));
    text_ += std::string(key) + "=" + buf + "\n";
    return *this;
  }
  Dump& operator()(const char* key, const std::string& v) {
    text_ += std::string(key) + "='" + v + "'\n";
    return *this;
  }
  Dump& Int(const char* key, long long v) {
    text_ += std::string(key) + "=" + std::to_string(v) + "\n";
    return *this;
  }
  template <typename Derived>
  Dump& Matrix(const char* key, const Eigen::MatrixBase<Derived>& m) {
    Int((std::string(key) + ".rows").c_str(), m.rows());
    Int((std::string(key) + ".cols").c_str(), m.cols());
    for (Eigen::Index i = 0; i < m.rows(); ++i)
      for (Eigen::Index j = 0; j < m.cols(); ++j) (*this)(key, m(i, j));
    return *this;
  }
  Dump& Pose(const char* key, const vsplan::Pose& p) {
    Matrix((std::string(key) + ".R").c_str(), p.R);
    return Matrix((std::string(key) + ".t").c_str(), p.t);
  }
  Dump& Camera(const char* key, const vsplan::Camera& c) {
    const std::string k = key;
    (*this)((k + ".au").c_str(), c.au)((k + ".av").c_str(), c.av)((k + ".auv").c_str(), c.auv);
    (*this)((k + ".u0").c_str(), c.u0)((k + ".v0").c_str(), c.v0);
    Int((k + ".width_px").c_str(), c.width_px);
    return Int((k + ".height_px").c_str(), c.height_px);
  }
  const std::string& text() const { return text_; }

 private:
  std::string text_;
};

std::string Bits(const Scenario& sc) {
  Dump d;
  d("source", sc.source)("name", sc.name)("description", sc.description);
  d.Camera("camera_true", sc.camera_true).Camera("camera_estimated", sc.camera_estimated);
  d("target_kind", sc.target_kind).Matrix("points_target", sc.points_target).Int("target_known", sc.target_known);
  for (int p : sc.plane_points) d.Int("plane_point", p);
  d("d_hat_m", sc.d_hat_m).Pose("desired_T_target", sc.desired_T_target).Pose("desired_T_initial", sc.desired_T_initial);
  d.Int("has_robot", sc.has_robot)("robot.name", sc.robot.name()).Pose("robot.hand_eye", sc.robot.hand_eye());
  d.Matrix("robot.q_min", sc.robot.q_min()).Matrix("robot.q_max", sc.robot.q_max());
  d.Matrix("q_initial", sc.q_initial).Pose("base_T_target", sc.base_T_target);
  if (sc.has_robot) d.Pose("robot.CameraPose(q_initial)", sc.robot.CameraPose(sc.q_initial));
  d("planner", sc.planner)("planner_options", sc.planner_options.ToString());
  for (const auto& k : sc.planner_options_set) d("planner_options_set", k);
  for (const auto& k : sc.unused_keys) d("unused_keys", k);
  d("plan_max_time_s", sc.plan_max_time_s).Int("plan_max_iterations", sc.plan_max_iterations);
  d.Int("poses_from_images", sc.poses_from_images);
  const ControlSettings& c = sc.control;
  d("control.gain", c.gain)("control.period_s", c.period_s)("control.reference_period_s", c.reference_period_s);
  d.Int("control.feed_forward", c.feed_forward)("control.ramp_s", c.ramp_s);
  d.Int("control.tracker_predictive", c.tracker_predictive).Int("control.horizon", c.horizon);
  d("control.effort_weight", c.effort_weight).Int("control.jacobian", c.jacobian);
  d("control.broyden_rate", c.broyden_rate)("control.broyden_min_motion_px", c.broyden_min_motion_px);
  d("control.adaptive_min_motion_px", c.adaptive_min_motion_px)("control.adaptive_noise_px", c.adaptive_noise_px);
  d("control.adaptive_prior_percent", c.adaptive_prior_percent).Int("control.replan", c.replan);
  d("control.replan_error_px", c.replan_error_px)("control.replan_interval_s", c.replan_interval_s);
  d.Int("control.replan_max", c.replan_max)("control.replan_time_s", c.replan_time_s);
  d("noise.sigma_px", sc.noise.sigma_px).Int("noise.seed", static_cast<long long>(sc.noise.seed));
  d.Int("noise.quantise", sc.noise.quantise);
  d("stop.convergence_px", sc.stop.convergence_px)("stop.extra_time_s", sc.stop.extra_time_s);
  d("stop.max_time_s", sc.stop.max_time_s)("stop.max_wall_s", sc.stop.max_wall_s);
  const Disturbances& x = sc.disturbances;
  d("dist.depth_scale", x.depth_scale)("dist.depth_bias_m", x.depth_bias_m).Pose("dist.hand_eye_error", x.hand_eye_error);
  d("dist.frame_period_s", x.frame_period_s).Int("dist.latency_periods", x.latency_periods);
  d("dist.max_linear_mps", x.max_linear_mps)("dist.max_angular_radps", x.max_angular_radps);
  d("dist.max_joint_velocity", x.max_joint_velocity)("dist.max_linear_mps2", x.max_linear_mps2);
  d("dist.max_angular_radps2", x.max_angular_radps2)("dist.max_joint_acceleration", x.max_joint_acceleration);
  d.Int("dist.limit_clip", x.limit_clip);
  const TimingLimits& t = sc.timing.limits;
  d.Int("timing.topp", sc.timing.topp)("timing.max_linear_mps", t.max_linear_mps);
  d("timing.max_angular_radps", t.max_angular_radps)("timing.max_linear_mps2", t.max_linear_mps2);
  d("timing.max_angular_radps2", t.max_angular_radps2)("timing.max_joint_velocity", t.max_joint_velocity);
  d("timing.max_joint_acceleration", t.max_joint_acceleration)("timing.max_image_speed_pxps", t.max_image_speed_pxps);
  return d.text();
}

// The first line where two dumps differ (both versions), for a short failure message.
std::string FirstDifference(const std::string& a, const std::string& b) {
  size_t i = 0;
  while (i < a.size() && i < b.size() && a[i] == b[i]) ++i;
  const size_t from = a.rfind('\n', i == 0 ? 0 : i - 1);
  const size_t start = from == std::string::npos ? 0 : from + 1;
  return "loaded: " + a.substr(start, a.find('\n', start) - start) + "\ndirect: " +
         b.substr(start, b.find('\n', start) - start);
}

// Cases [0, n) of `family` for `seed` (and `params`): the direct scenario against the loaded text.
void ExpectDirectIsLoaded(const std::string& family, std::uint64_t seed, long n,
                          const std::vector<std::pair<std::string, std::string>>& params = {}) {
  FamilyConfig c;
  std::string error;
  ASSERT_TRUE(MakeFamilyConfig(family, seed, n, params, &c, &error)) << error;
  for (long i = 0; i < n; ++i) {
    const std::string source = GeneratedCaseName(c, i) + ".yaml";
    std::string yaml;
    Scenario loaded, direct;
    ASSERT_TRUE(GenerateCaseYaml(c, i, &yaml, &error)) << family << " " << i << ": " << error;
    ASSERT_TRUE(LoadScenarioFromString(yaml, source, {}, &loaded, &error)) << error;
    ASSERT_TRUE(GenerateCaseScenario(c, i, source, &direct, &error)) << family << " " << i << ": " << error;
    const std::string a = Bits(loaded), b = Bits(direct);
    ASSERT_TRUE(a == b) << family << " seed " << seed << " case " << i << ":\n" << FirstDifference(a, b) << "\n" << yaml;
  }
}

// The generators' seed sequence gives std::seed_seq's words for every output length (the 624 of a
// std::mt19937_64 above all), and so the same engine state and draws.
TEST(FixedSeedSeq, SameWordsAsStdSeedSeq) {
  std::mt19937_64 rng(5);
  std::vector<std::uint32_t> a, b;
  for (int t = 0; t < 3000; ++t) {
    const std::array<std::uint32_t, 4> v = {static_cast<std::uint32_t>(rng()), static_cast<std::uint32_t>(rng()),
                                            static_cast<std::uint32_t>(t % 3 == 0 ? 0 : rng()),
                                            static_cast<std::uint32_t>(t % 2 == 0 ? 0 : rng())};
    const std::size_t n = t < 700 ? static_cast<std::size_t>(t) : 624;
    a.assign(n, 0);
    b.assign(n, 0);
    std::seed_seq reference(v.begin(), v.end());
    reference.generate(a.begin(), a.end());
    FixedSeedSeq<4>(v).generate(b.begin(), b.end());
    ASSERT_EQ(a, b) << "n = " << n << ", t = " << t;
    if (n == 624) {
      std::seed_seq r2(v.begin(), v.end());
      FixedSeedSeq<4> f2(v);
      std::mt19937_64 e1(r2), e2(f2);
      for (int k = 0; k < 700; ++k) ASSERT_EQ(e1(), e2());
    }
  }
}

TEST(GeneratedScenario, GeneratedScenarioIsTheLoadedText) {
  // Many cases of the two light families, several seeds, defaults and other parameters.
  for (std::uint64_t seed : {1ull, 2ull, 77ull, 123456789012ull}) ExpectDirectIsLoaded("random_displacement", seed, 300);
  ExpectDirectIsLoaded("random_displacement", 5, 200,
                       {{"size_m", "0.13"}, {"rotation_deg", "170"}, {"au", "612.5"}, {"u0", "301.25"}});
  ExpectDirectIsLoaded("optical_axis_rotation", 1, 181);
  ExpectDirectIsLoaded("optical_axis_rotation", 3, 37, {{"from_deg", "-90.5"}, {"to_deg", "270"}, {"depth_m", "0.75"}});
  // The hard families (points targets, unknown targets with an estimated camera, arms).
  for (std::uint64_t seed : {1ull, 9ull}) {
    ExpectDirectIsLoaded("given_displacement", seed, 25);
    ExpectDirectIsLoaded("large_rotation", seed, 40);
    ExpectDirectIsLoaded("border_start", seed, 40);
    ExpectDirectIsLoaded("arm_workspace", seed, 12);
    ExpectDirectIsLoaded("unknown_calibrated", seed, 40);
    ExpectDirectIsLoaded("unknown_uncalibrated", seed, 40);
  }
}

// Issue 25, finding 4: max_draws is at most kMaxDraws (1e6; up to 1e9 meant minutes of silent work per case before
// a refusal), and a case whose draws all fail says that it stopped at max_draws and what to change.
TEST(GeneratedScenario, MaxDrawsIsCappedAndAFailedCaseSaysWhyItStopped) {
  FamilyConfig c;
  std::string error;
  EXPECT_FALSE(MakeFamilyConfig("given_displacement", 1, 1, {{"max_draws", "1e9"}}, &c, &error));
  EXPECT_EQ(error.rfind("max_draws: must be an integer >= 1 and <= 1e+06, got 1e+09 (the draws of one case are tried "
                        "one after the other before the case is refused: 1000000 take a few seconds at most, 1e9 took many "
                        "minutes)",
                        0),
            0u)
      << error;
  EXPECT_FALSE(MakeFamilyConfig("random_displacement", 1, 1, {{"max_draws", "1000001"}}, &c, &error));
  EXPECT_TRUE(MakeFamilyConfig("random_displacement", 1, 1, {{"max_draws", "1e6"}}, &c, &error)) << error;
  std::string yaml;
  ASSERT_TRUE(MakeFamilyConfig("random_displacement", 1, 3, {{"margin_px", "1000"}, {"max_draws", "10"}}, &c, &error));
  EXPECT_FALSE(GenerateCaseYaml(c, 2, &yaml, &error));
  EXPECT_EQ(error, "case 2: generation stopped after max_draws = 10 draws: no desired pose had every point 1000 px "
                   "inside the image (relax the family's parameters, or raise max_draws, at most 1000000)");
  ASSERT_TRUE(MakeFamilyConfig("large_rotation", 1, 1, {{"margin_px", "1000"}, {"max_draws", "5"}}, &c, &error));
  EXPECT_FALSE(GenerateCaseYaml(c, 0, &yaml, &error));
  EXPECT_EQ(error, "case 0: generation stopped after max_draws = 5 draws: none satisfied the family's conditions "
                   "(relax the family's parameters, or raise max_draws, at most 1000000)");
}

TEST(GeneratedScenario, SuiteCaseIsTheLoadedText) {
  // BuildCaseScenario takes the direct path when the variant has no overrides and the text with them: with an
  // override that changes nothing, both give the same case (seeds, planner swap and options included).
  const std::string text =
      "name: t\nscenarios:\n  - family: random_displacement\n    count: 40\n    seed: 3\n"
      "planners:\n  - name: potential_field\n  - name: ibvs_classic\n";
  const Registry& registry = BuiltinRegistry();
  Suite direct;
  std::string error;
  ASSERT_TRUE(LoadSuiteFromString(text, "t.yaml", registry, &direct, &error)) << error;
  Suite through_text = direct;
  through_text.variants[0].overrides = {"noise.sigma_px=0"};
  for (long k = 0; k < CaseCount(direct); ++k) {
    Scenario a, b;
    CaseSeeds sa, sb;
    ASSERT_TRUE(BuildCaseScenario(direct, CaseAt(direct, k), registry, &a, &error, &sa)) << error;
    ASSERT_TRUE(BuildCaseScenario(through_text, CaseAt(through_text, k), registry, &b, &error, &sb)) << error;
    EXPECT_EQ(sa.noise, sb.noise);
    EXPECT_EQ(sa.case_seed, sb.case_seed);
    const std::string da = Bits(a), db = Bits(b);
    EXPECT_TRUE(da == db) << "case " << k << ":\n" << FirstDifference(db, da);
  }
}

}  // namespace
}  // namespace vsplan
