// SPDX-License-Identifier: MIT
// The SUNDIALS side of the CVODE room: the SUNDIALS 6.x headers it uses, the version and
// precision checks, owning handles (std::unique_ptr with the SUNDIALS deleters) and the names
// of CVODE's return flags. Every SUNDIALS header that slosh uses is included here.
#pragma once

#include <cstdlib>
#include <memory>
#include <string>
#include <type_traits>

#include <cvodes/cvodes.h>
#include <cvodes/cvodes_ls.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_nvector.h>
#include <sundials/sundials_types.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include "slosh/ode/result.hpp"

#if !defined(SUNDIALS_VERSION_MAJOR) || SUNDIALS_VERSION_MAJOR != 6
#error "slosh/cvode/ (slosh::Cvode) targets the SUNDIALS 6.x API (tested with 6.4.1)"
#endif

namespace slosh {

static_assert(std::is_same_v<sunrealtype, double>,
              "slosh::Cvode needs SUNDIALS built in double precision");
static_assert(IntegrationError::kTooMuchWork == CV_TOO_MUCH_WORK,
              "IntegrationError::kTooMuchWork must be CVODE's CV_TOO_MUCH_WORK");

}  // namespace slosh

namespace slosh::detail {

/// Name of a CVODE return flag (CVodeGetReturnFlagName mallocs the string; freed here).
inline std::string cvode_flag_name(long flag) {
  char* name = CVodeGetReturnFlagName(flag);
  std::string result = name != nullptr ? name : "UNKNOWN";
  std::free(name);  // NOLINT(cppcoreguidelines-no-malloc): allocated by SUNDIALS with malloc
  return result;
}

/// Name of a CVLS return flag (CVodeGetLinReturnFlagName mallocs the string; freed here).
inline std::string cvls_flag_name(long flag) {
  char* name = CVodeGetLinReturnFlagName(flag);
  std::string result = name != nullptr ? name : "UNKNOWN";
  std::free(name);  // NOLINT(cppcoreguidelines-no-malloc)
  return result;
}

struct SunContextDeleter {
  void operator()(SUNContext ctx) const noexcept { SUNContext_Free(&ctx); }
};
struct NVectorDeleter {
  void operator()(N_Vector v) const noexcept { N_VDestroy(v); }
};
struct SunMatrixDeleter {
  void operator()(SUNMatrix m) const noexcept { SUNMatDestroy(m); }
};
struct SunLinSolDeleter {
  void operator()(SUNLinearSolver s) const noexcept { SUNLinSolFree(s); }
};
struct SunNonlinSolDeleter {
  void operator()(SUNNonlinearSolver s) const noexcept { SUNNonlinSolFree(s); }
};
struct CvodeMemDeleter {
  void operator()(void* mem) const noexcept { CVodeFree(&mem); }
};

using UniqueSunContext = std::unique_ptr<std::remove_pointer_t<SUNContext>, SunContextDeleter>;
using UniqueNVector = std::unique_ptr<std::remove_pointer_t<N_Vector>, NVectorDeleter>;
using UniqueSunMatrix = std::unique_ptr<std::remove_pointer_t<SUNMatrix>, SunMatrixDeleter>;
using UniqueSunLinSol = std::unique_ptr<std::remove_pointer_t<SUNLinearSolver>, SunLinSolDeleter>;
using UniqueSunNonlinSol =
    std::unique_ptr<std::remove_pointer_t<SUNNonlinearSolver>, SunNonlinSolDeleter>;
using UniqueCvodeMem = std::unique_ptr<void, CvodeMemDeleter>;

}  // namespace slosh::detail
