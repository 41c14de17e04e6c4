// SPDX-License-Identifier: MIT
// The translation unit that builds the test programs' precompiled header (tests/CMakeLists.txt,
// slosh_test_pch); it defines nothing.
