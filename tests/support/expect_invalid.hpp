// SPDX-License-Identifier: MIT
// A test's check that bad input is refused by name: `f()` must throw std::invalid_argument
// whose message contains `field` (or every one of `parts`: the field, the value, the rule).
#pragma once

#include <initializer_list>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace slosh::test {

template <class F>
void expect_invalid(F&& f, const std::string& field) {
  try {
    f();
    ADD_FAILURE() << "no exception; expected one naming " << field;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos)
        << "message '" << e.what() << "' does not name " << field;
  }
}

template <class F>
void expect_invalid(F&& f, std::initializer_list<const char*> parts) {
  try {
    f();
    ADD_FAILURE() << "no exception; expected one naming " << *parts.begin();
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    for (const char* p : parts)
      EXPECT_NE(msg.find(p), std::string::npos) << "message '" << msg << "' lacks '" << p << "'";
  }
}

}  // namespace slosh::test
