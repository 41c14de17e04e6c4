// SPDX-License-Identifier: MIT
// Vega AVUM with four inner masses (thesis Table 3.2): Lyapunov control, figures 3.10-3.18.
#include "mass_spring_lyapunov.hpp"

int main(int argc, char** argv) {
  return slosh::examples::mass_spring_lyapunov_main<4>(
      argc, argv, "four_mass", slosh::presets::avum_four_mass(), "Table 3.2");
}
