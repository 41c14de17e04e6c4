// SPDX-License-Identifier: MIT
// slosh.excitation: a tank under prescribed lateral and pitching motion (docs/excitation.md).
#include "common.hpp"

namespace slosh::python {

void bind_excitation(py::module_& parent) {
  py::module_ m = parent.def_submodule(
      "excitation", "A tank's response to prescribed lateral and pitching motion (docs/excitation.md).");
  (void)m;
}

}  // namespace slosh::python
