// Prelude `using_slosh` (tests/docs/extract_snippets.cmake): the unqualified names of the
// reference pages' declaration listings (`using namespace slosh`).
#include <slosh/cvode.hpp>

using namespace slosh;
