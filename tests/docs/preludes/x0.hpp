// Prelude `x0` (tests/docs/extract_snippets.cmake): `x0`, the thesis initial state of the
// two-mass vehicle (Table 3.1), for the fragments that fly a two-mass vehicle from `x0`.
#include <slosh/models/presets.hpp>

const Eigen::VectorXd x0 = slosh::presets::avum_two_mass().x0;
