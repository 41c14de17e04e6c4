// SPDX-License-Identifier: MIT
// Forwarding header, former name of slosh/integrators/csv_writer.hpp (deprecated: kept one
// minor version, CHANGELOG "Deprecated"; a header cannot be marked [[deprecated]]). Include
// slosh/integrators/csv_writer.hpp.
#pragma once

#include "slosh/integrators/csv_writer.hpp"
