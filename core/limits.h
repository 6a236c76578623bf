// The documented maxima of count-like and time-like inputs (docs/scenario.md, "Limits"), and the thresholds
// of the degenerate-target checks. Every one is checked where the input is read, with the number in the
// message; the arithmetic that uses them is 64-bit.
#pragma once

namespace vsplan {

// Input files (docs/scenario.md, "Limits"; issue 25, finding 4), checked on the open file's size (fstat) before a
// byte is read: a scenario file at most kMaxScenarioFileMiB, a suite file at most kMaxSuiteFileMiB, and the
// scenario files one suite reads (each `file:` item, a file listed twice counted twice) at most
// kMaxSuiteScenarioTextMiB together. yaml-cpp's tree takes about 80 times the text (a 16 MiB scenario file of
// points: 1.3 GB and 9 s before the point count refused it), so 1 MiB is at most about 0.1 GB and 1 s, and the
// largest shipped file is 3 KB. The environment variable kMaxInputEnv (a whole number of MiB, 1 to 1048576)
// replaces both per-file caps; the total is then the larger of kMaxSuiteScenarioTextMiB and that number.
constexpr long long kMaxScenarioFileMiB = 1;
constexpr long long kMaxSuiteFileMiB = 16;
constexpr long long kMaxSuiteScenarioTextMiB = 1024;
constexpr const char* kMaxInputEnv = "VSPLAN_MAX_INPUT_MB";
// YAML input (scenario and suite files, --set values): at most this many nested lists and maps (aliases count
// with the depth of what they name), checked on the parser's events before any tree is built; yaml-cpp's own
// limit (500) came after building them and said only "bad file". Shipped files nest at most 4 deep.
constexpr int kMaxYamlDepth = 64;
// One scalar of YAML input (a key or a value: `description`, `name`, a planner option): at most this many bytes.
constexpr long long kMaxScalarBytes = 65536;

// Plausibility warnings (docs/scenario.md, "Plausibility warnings"): valid, but a unit slip is likelier than an
// intent; a warning on stderr, not a refusal. control.period_s outside [kPlausiblePeriodMinS, kPlausiblePeriodMaxS]
// (40 ms written as 40 s); control.gain x control.period_s above kPlausibleGainPeriod (the discrete loop
// e(k+1) = (1 - lambda T) e(k) overshoots every period above 1 and diverges above 2); a translation (desired,
// initial, robot.target_in_base, disturbances.hand_eye_error) longer than kPlausibleTranslationM (millimetres
// written as metres); theta_u_deg that reads as radians (core/scenario.cc, RadiansProblem).
constexpr double kPlausiblePeriodMinS = 1e-4;
constexpr double kPlausiblePeriodMaxS = 1.0;
constexpr double kPlausibleGainPeriod = 1.0;
constexpr double kPlausibleTranslationM = 20.0;

// Samples of one simulated run: ceil(run time / control.period_s). The record of a run keeps every sample
// (about 1.3 KB each with the fixed-size image vectors), so this bounds a run to about 260 MB.
constexpr long long kMaxSimSteps = 200000;
// `planner.options.n_poses` (every planner that has the option): poses per plan - 1.
constexpr long long kMaxPlanPoses = 100000;
// Every duration key (control.period_s, control.reference_period_s, stop.extra_time_s, stop.max_time_s,
// stop.max_wall_s, planner.max_time_s, disturbances.frame_period_s): at most this, about 11.6 days.
constexpr double kMaxTimeS = 1e6;
// `noise.sigma_px`: at most this (1e6 px, far beyond any image). Larger, the noise draws overflow to inf
// (1e308 px: "non-finite input" from the planner, without the key).
constexpr double kMaxNoiseSigmaPx = 1e6;
// Default of `stop.max_wall_s`: the wall-clock limit of one simulation (a safety net; a run within
// kMaxSimSteps takes seconds).
constexpr double kDefaultMaxWallS = 600.0;

// Degenerate targets (Scenario::IsValid). Relative to the target's extent D (the largest distance between
// two of its points): two points closer than kDegenerateRelTol * D coincide; the points are collinear when
// the second singular value of the centred point matrix is below kDegenerateRelTol times the first; three
// plane points are collinear when their triangle's area is below kDegenerateRelTol * (longest side)^2 / 2.
constexpr double kDegenerateRelTol = 1e-6;
// The largest distance between two target points (the squared extents above stay far from overflow).
constexpr double kMaxTargetExtentM = 1e6;
// In the desired and the initial image (true camera), the RMS spread of the points about their centroid
// along the image direction where it is smallest must be at least this: below it the interaction matrix
// is numerically rank-deficient and no control law is defined.
constexpr double kMinImageSpreadPx = 1.0;

}  // namespace vsplan
