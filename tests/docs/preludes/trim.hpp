// Prelude `trim` (tests/docs/extract_snippets.cmake; after `two_mass`): `trim`, the state a
// controller is tuned at: the vehicle at rest (every state 0).
#include <slosh/slosh.hpp>

const Eigen::VectorXd trim = Eigen::VectorXd::Zero(vehicle.state_size());
