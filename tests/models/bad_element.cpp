// SPDX-License-Identifier: MIT
// Must NOT compile: an element without kinematics. ctest (element_contract.message) checks that
// the compiler's message names the missing piece (tests/CMakeLists.txt).
#include <array>
#include <string_view>

#include "slosh/models/mass_spring.hpp"

struct NoKinematics {
  using Parameters = slosh::MassSpringMode;
  static constexpr int kDof = 1;
  static constexpr std::string_view kName = "q";
  static constexpr std::array<std::string_view, 1> kNames{kName};
  static std::array<double, 1> inertia_coupling(const Parameters&) { return {0.0}; }
  template <class S>
  static S generalized_force(const Parameters&, const S& q, const S&) {
    return -q;
  }
  template <class S>
  static S potential(const Parameters&, const S&) {
    return S(0);
  }
  template <class S>
  static S dissipation(const Parameters&, const S&) {
    return S(0);
  }
  static double mass(const Parameters& p) { return p.m; }
  static double inertia(const Parameters& p) { return p.I; }
  static double rest_x(const Parameters& p) { return p.L; }
  static void validate(const Parameters&, long) {}
};

int main() {
  const slosh::Vehicle<NoKinematics, 1>* v = nullptr;
  return v == nullptr ? 0 : static_cast<int>(v->mode_count());
}
