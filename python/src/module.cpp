// SPDX-License-Identifier: MIT
// The extension module slosh._slosh (imported by the package slosh, python/slosh/__init__.py).
#include "common.hpp"
#include "slosh/version.hpp"

PYBIND11_MODULE(_slosh, m) {
  namespace sp = slosh::python;
  m.doc() =
      "slosh: dynamics and control of space vehicles with liquid fuel slosh (C++ core, pybind11 "
      "bindings). SI units throughout (m, kg, s, N, rad). See docs/python.md.";
  m.attr("__version__") = SLOSH_VERSION_STRING;
  // Order matters where a default argument is an object of a class bound earlier.
  sp::bind_errors(m);
  sp::bind_models(m);
  sp::bind_integration(m);
  sp::bind_control(m);
  sp::bind_analysis(m);
  sp::bind_vehicles(m);
  sp::bind_tanks(m);
  sp::bind_propellant(m);
  sp::bind_plants(m);  // after bind_vehicles (overloads) and bind_propellant (slosh.tanks)
  sp::bind_excitation(m);
  sp::bind_spatial(m);
#if defined(SLOSH_PYTHON_CAMPAIGN)
  sp::bind_campaign(m);
#endif
  sp::bind_reference(m);
}
