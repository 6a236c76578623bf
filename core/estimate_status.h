// Outcome of an estimator (pose, homography, fundamental matrix, scaled reconstruction).
#pragma once

#include <exception>
#include <string>

namespace vsplan {

enum class EstimateStatus {
  kOk,             // estimate computed; every check passed
  kTooFewPoints,   // fewer points than the estimator's minimum
  kCollinear,      // the points (model or image) lie on one line: the problem has no unique solution
  kBehindCamera,   // a point is not in front of a camera in the estimate (or in no candidate)
  kRankDeficient,  // duplicated points or otherwise too little independent data (linear system rank)
  kNotConverged,   // the refinement stopped without converging (the estimate is the best one found)
  kInvalidInput,   // NaN/inf, mismatched sizes, invalid camera or indices
};

inline const char* ToString(EstimateStatus s) {
  switch (s) {
    case EstimateStatus::kOk: return "ok";
    case EstimateStatus::kTooFewPoints: return "too_few_points";
    case EstimateStatus::kCollinear: return "collinear";
    case EstimateStatus::kBehindCamera: return "behind_camera";
    case EstimateStatus::kRankDeficient: return "rank_deficient";
    case EstimateStatus::kNotConverged: return "not_converged";
    case EstimateStatus::kInvalidInput: return "invalid_input";
  }
  return "invalid_input";
}

// Runs body() and turns any exception (OpenCV's cv::Exception, Ceres, the standard library) into
// fail(out, kInvalidInput, what) and false: the public estimators let no exception escape.
template <typename Out, typename Body>
bool CatchAll(Out* out, void (*fail)(Out*, EstimateStatus, const std::string&), Body&& body) {
  try {
    return body();
  } catch (const std::exception& e) {
    fail(out, EstimateStatus::kInvalidInput, std::string("unexpected exception: ") + e.what());
  } catch (...) {
    fail(out, EstimateStatus::kInvalidInput, "unexpected exception");
  }
  return false;
}

}  // namespace vsplan
