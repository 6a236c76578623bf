// The entry points of the module libvsplan_estimators.so (estimators_module.h).
#include "estimators/estimators_module.h"

#include "core/log.h"
#include "core/plugin.h"

namespace {

bool Decompose(const vsplan::Camera& cam, const Eigen::Matrix3d& G, const vsplan::ImageVec& s_current_px,
               const vsplan::ImageVec& s_desired_px, const vsplan::DecompositionOptions& opt,
               vsplan::HomographyDecomposition* out) {
  return vsplan::DecomposeHomography(cam, G, s_current_px, s_desired_px, opt, out);
}

const vsplan::EstimatorsApi kApi = {&vsplan::EstimatePose, &vsplan::EstimateHomography, &Decompose,
                                    &vsplan::PlaneDistanceRatios, &vsplan::ReconstructNonPlanar};

}  // namespace

VSPLAN_PLUGIN_EXPORT const vsplan::EstimatorsApi* vsplan_estimators_api(int api_version) {
  return api_version == vsplan::kEstimatorsApiVersion ? &kApi : nullptr;
}

VSPLAN_PLUGIN_EXPORT void vsplan_attach_log(const vsplan::LogHost* host) { vsplan::ForwardLogTo(*host); }
