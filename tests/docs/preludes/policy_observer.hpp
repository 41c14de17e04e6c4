// Prelude `policy_observer` (tests/docs/extract_snippets.cmake; after `two_mass` and `x0`): a
// `policy` (the library's PD law, tuned on `vehicle` at `x0`) and an `observer` of simulate()
// (called at every sample; here it counts them).
#include <slosh/cvode.hpp>

const slosh::PdAttitude policy =
    slosh::PdAttitude::tuned(vehicle, x0, 0.5, 0.7, 5.0 * slosh::presets::kDeg);
inline long observed_samples = 0;
const auto observer = [](double, const Eigen::VectorXd&, const slosh::PolicySample&) {
  ++observed_samples;
};
