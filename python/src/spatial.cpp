// SPDX-License-Identifier: MIT
// slosh.spatial: the 3-D vehicle and its controllers (docs/spatial.md).
#include "common.hpp"

namespace slosh::python {

void bind_spatial(py::module_& parent) {
  py::module_ m = parent.def_submodule("spatial", "The 3-D vehicle and its controllers (docs/spatial.md).");
  (void)m;
}

}  // namespace slosh::python
