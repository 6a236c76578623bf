// Placeholder translation unit so that the estimators library exists before its first estimator lands.
namespace vsplan {
int EstimatorsVersion() { return 1; }
}  // namespace vsplan
