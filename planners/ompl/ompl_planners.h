// OMPL sampling planners behind the common interface (issue 4): ompl_rrtconnect, ompl_rrtstar, ompl_prmstar,
// ompl_bitstar (ompl::geometric::RRTConnect, RRTstar, PRMstar, BITstar, OMPL 1.5). OMPL headers stay inside
// planners/ompl/ompl_planners.cc and ompl_messages.cc (the module vsplan_ompl); the names, options and
// capabilities are in ompl_options.h, without OMPL, for the host's registry (issue 13).
//
// Known or unknown target (like potential_field). Two configuration spaces:
//   - with an arm (problem.robot != nullptr) and a known target: joint space, a 6-D box = the joint limits shrunk by
//     joint_margin * (q_max - q_min) on each side. Start q_initial; goal = an inverse-kinematics solution of
//     base_T_desired (seeds: q_initial, the mid-range, then 48 fixed pseudo-random seeds in the box; the first
//     solution inside the box, valid, and with det J of the sign of q_initial's is used: a solution across a
//     singularity, another wrist or elbow branch, is joined to the start by no regular path; else
//     planning_failed, naming that case). Camera in F*:
//     base_T_desired^-1 * robot.CameraPose(q).
//   - without an arm (free-flying camera): Y = [t ; theta-u] (6-D RealVectorStateSpace), box = the bounding box
//     of the segment [Y_i, 0] enlarged by box_margin on every axis (m for t, rad for theta-u, the mixed norm
//     of docs/conventions.md). Start Y_i = PoseToY(desired_T_initial), goal Y* = 0.
//   - unknown target (section IV), with or without an arm: the scaled Y = [t / d* ; theta-u] (eq. 20), the same
//     box around [Y_i, 0] with Y_i = PoseToY(initial_scaled), the image and depths (Z = rho dhat*) predicted by
//     (22)-(24) (planners/common/image_model.h). With an arm the joints follow the final resampled path by
//     eq. (10), dq = J^{-1}(q) M(Y, dhat*) dY from q_initial; a joint outside its limits shrunk by joint_margin,
//     or a near-singular J (min_jacobian_ratio), makes the result planning_failed.
//
// State validity: every point strictly in front (Z > 1e-3 m) and at least min_margin_px inside the estimated
// camera's image (Camera::MinMarginPx >= min_margin_px); with an arm also inside the shrunk joint box and away from
// a singularity (|det J| / prod_i ||J_i|| >= min_jacobian_ratio, the potential field's test).
//
// Motion validity (our own ompl::base::MotionValidator): the segment is walked from its start with a base step
// of 0.002 * the space's maximum extent (setStateValidityCheckingResolution(0.002)), and a step is halved
// (down to 1e-6 of the base step) until no image point moves by more than min_margin_px / 2 between two checked
// states. A point that is >= min_margin_px inside at every checked state and moves <= min_margin_px / 2 between them
// cannot cross the border between two checks (to first order in the step), whatever the depth or the arm's
// lever arm; with an arm, a motion along which det J changes sign has crossed a singularity (possibly between
// two checked states, beyond the reach of the Hadamard-ratio test) and is refused; the fixed 0.002 alone does not ensure this (in joint space 0.002 * extent is ~0.03 rad, which
// moves the viper850's camera image by ~25-40 px).
//
// After solving: the path is simplified (option simplify, OMPL's PathSimplifier with the objective, bounded
// by its own loop caps, cut by the Termination), then resampled to exactly n_poses + 1 states equally spaced
// along the path (in Y, or in joint space then mapped to Y, which is made continuous through theta = pi), and
// every resampled state and every segment between consecutive ones is re-checked; a violation is
// planning_failed. The last pose is Y* = 0 exactly only for an exact solution (joint space: the IK residual,
// <= 1e-10, is snapped to 0). Forces are not computed: the force vectors hold zeros (docs/cli.md).
//
// The Termination bounds all the work, post-processing included. With a finite limit, the search and the
// simplifier stop a reserve before it: twice the time of (n_poses + 1) validity checks (8 timed on the start
// state) plus 1 ms, at least 10 % and at most 50 % of the time left (the simplifier is skipped when the search
// used up its share). The resampling re-check polls the Termination every 64 poses and, once it fires, stops:
// timeout, the poses checked so far kept.
//
// A start closer than joint_margin to a joint limit, or a start / desired image with a point less than min_margin_px
// inside, is invalid_input (checked before OMPL runs, with a message naming the cause).
//
// Statuses: EXACT_SOLUTION -> success; APPROXIMATE_SOLUTION -> not_converged (path kept, not simplified);
// TIMEOUT -> timeout; INVALID_START / INVALID_GOAL (or our own checks of the start, the goal and the options
// against the problem) -> invalid_input; IK failure, CRASH / ABORT / an exception, an invalid resampled path
// -> planning_failed. OMPL's console output is silenced (LOG_NONE and no output handler).
//
// Options: the table OmplOptions::Table() in ompl_options.cc (keys, defaults, bounds, units), documented in
// docs/planner_options.md. OMPL 1.5's seed is process-global: Solve calls of these planners are serialised by a
// process-wide mutex (the clock starts once it is held); different seeds in parallel threads are not supported
// by OMPL itself. The option `iterations` and Termination::max_iterations (the smaller) bound OMPL's own
// iterations, counted as evaluations of the termination condition: a budget that does not depend on the
// machine's load (time_s is then a safety cap; a message says which of the two stopped the search). `iterations` reports RRTstar / BITstar numIterations(), PRMstar milestoneCount(), RRTConnect the
// number of tree vertices.
#pragma once

#include "core/planner.h"

namespace vsplan {

// The four planners with the code itself as their factories (in the module; the host declares them from
// ompl_family::AddSpecs and loads the module on first use).
void RegisterOmpl(Registry* registry);

}  // namespace vsplan
