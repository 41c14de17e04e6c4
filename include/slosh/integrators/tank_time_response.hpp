// SPDX-License-Identifier: MIT
// Time-domain responses of excited tanks with CVODE: slosh/excitation/time_domain.hpp (the
// tank problem, simulate_tank() over any stepper, the harmonic fits; no SUNDIALS) together with
// the CVODE stepper that simulate_tank(tank, motion, CvodeOptions) builds (link slosh::cvode).
// It lives in integrators/, the room that joins the SUNDIALS-free rooms with the CVODE wrapper,
// so that nothing in excitation/ includes SUNDIALS.
#pragma once

#include "slosh/cvode/stepper.hpp"
#include "slosh/excitation/time_domain.hpp"
