// Prelude `body` (tests/docs/extract_snippets.cmake): `body`, the dry vehicle of thesis
// Table 3.1, for the tank fragments that build a vehicle around an equivalent model.
#include <slosh/models/presets.hpp>

const slosh::RigidBody body = slosh::presets::avum_two_mass().parameters.body;
