// A tracker of the planned reference other than the paper's feed-forward law (issue 15, part 3): the
// controller hands it the measured image and takes its twist. Implementations live above core
// (planners/classic/predictive.h); core only sees this interface.
#pragma once

#include "core/types.h"

namespace vsplan {

class ReferenceTracker {
 public:
  virtual ~ReferenceTracker() = default;
  // The camera twist (v m/s, w rad/s, camera frame) at time t for the measured image s. False if the law is
  // undefined (a failed solve with no usable previous solution).
  virtual bool Compute(double t_s, const ImageVec& s_measured, Vector6d* twist) = 0;
};

}  // namespace vsplan
