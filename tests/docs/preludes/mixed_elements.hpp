// Prelude `mixed_elements` (tests/docs/extract_snippets.cmake): the unqualified names of
// docs/architecture.md (`using namespace slosh`) and the parameters of a vehicle with one
// mass-spring mode and one pendulum: `body` (Table 3.1), `fixed`, `spring` and `pendulum`
// (the first mode of Table 3.1 and of Table 4.1).
#include <slosh/slosh.hpp>

using namespace slosh;
const RigidBody body = presets::avum_two_mass().parameters.body;
const FixedMass fixed = presets::avum_two_mass().parameters.fixed;
const MassSpringMode spring = presets::avum_two_mass().parameters.modes[0];
const PendulumMode pendulum = presets::pendulum_table_4_1().parameters.pendulums[0];
