// SPDX-License-Identifier: MIT
// The consumer's one translation unit that compiles slosh's separately compiled numerics.
#include <slosh/src.hpp>
