// Prelude `two_mass` (tests/docs/extract_snippets.cmake): what the README's first usage snippet
// defines in its main(): the Table 3.1 `preset`, its fixed-size `vehicle` and the simulation
// `options` (60 s), for the snippets that continue it.
#include <slosh/cvode.hpp>

const auto preset = slosh::presets::avum_two_mass();
const auto vehicle = slosh::make_vehicle<2>(preset.parameters);
const slosh::SimulationOptions options = [] {
  slosh::SimulationOptions o;
  o.cvode.stop_time = 60.0;
  return o;
}();
