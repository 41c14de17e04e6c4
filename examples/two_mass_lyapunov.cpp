// SPDX-License-Identifier: MIT
// Vega AVUM with two inner masses (thesis Table 3.1): Lyapunov control, figures 3.3-3.9.
#include "mass_spring_lyapunov.hpp"

int main(int argc, char** argv) {
  return slosh::examples::mass_spring_lyapunov_main<2>(
      argc, argv, "two_mass", slosh::presets::avum_two_mass(), "Table 3.1");
}
