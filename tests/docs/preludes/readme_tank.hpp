// Prelude `readme_tank` (tests/docs/extract_snippets.cmake; with `body`): what the README's
// snippet "From tank geometry to a simulation" defines for the depletion snippet after it: the
// alias `tk` and the liquid density `rho` [kg/m^3], and the headers that snippet includes.
#include <slosh/cvode.hpp>
#include <slosh/tanks/axisymmetric.hpp>

namespace tk = slosh::tanks;
const double rho = 1000.0;
