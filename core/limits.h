// The documented maxima of count-like and time-like inputs (docs/scenario.md, "Limits"), and the thresholds
// of the degenerate-target checks. Every one is checked where the input is read, with the number in the
// message; the arithmetic that uses them is 64-bit.
#pragma once

namespace vsplan {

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
