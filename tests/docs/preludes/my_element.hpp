// Prelude `my_element` (tests/docs/extract_snippets.cmake): the unqualified names of
// docs/architecture.md (`using namespace slosh`) and `MyParameters`, the parameter aggregate
// of the element the "How to add an element" listing declares.
#include <array>
#include <string_view>

#include <slosh/slosh.hpp>

using namespace slosh;
struct MyParameters {
  double m = 0.0;
};
