// SPDX-License-Identifier: MIT
// The one checked conversion of every array argument of the bindings (issue #26): a state,
// a gain matrix, a list of times. pybind11's Eigen caster copies whatever NumPy can cast, so a
// complex x0 lost its imaginary part, ["3000", "150", ...] was read as numbers, and a wrong
// shape or type came back as a TypeError quoting the private signature. Here a bound function
// declares its argument as Vec<"x0"> (a 1-D float64 array, an Eigen::VectorXd) or Mat<"A">
// (2-D): real numbers only (float, int; not bool, complex, strings or objects), the right number
// of dimensions, else slosh.ValidationError "x0 = <what was given>: <rule>" naming the argument.
// The sizes and the finiteness are the library's own checks (e.g. "x0.size() = 3: ...",
// "x0[3] = nan: must be finite"), which name the argument too.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstddef>
#include <stdexcept>
#include <string>

#include <Eigen/Core>

namespace slosh::python {

namespace py = pybind11;

/// An argument's name as a template argument (a string literal, e.g. Vec<"x0">).
template <std::size_t N>
struct ArgName {
  char text[N]{};
  constexpr ArgName(const char (&s)[N]) {  // NOLINT: implicit, for Vec<"x0">
    for (std::size_t i = 0; i < N; ++i) text[i] = s[i];
  }
};

/// What was given, for the message: "list (as NumPy: <U4, shape (8,))", "numpy.ndarray
/// (complex128, shape (8,))", "str".
inline std::string describe_argument(const py::handle& src, const py::object& as_array) {
  std::string s = py::str(py::type::handle_of(src).attr("__qualname__"));
  const std::string module = py::str(py::type::handle_of(src).attr("__module__"));
  if (module != "builtins") s = module + "." + s;
  if (as_array) {
    const std::string dtype = py::str(as_array.attr("dtype"));
    const std::string shape = py::str(as_array.attr("shape"));
    s += py::isinstance<py::array>(src) ? " (" : " (as NumPy: ";
    s += dtype + ", shape " + shape + ")";
  }
  return s;
}

/// `src` as a C-contiguous float64 array of `ndim` dimensions, or std::invalid_argument (the
/// module's slosh.ValidationError) "<name> = <what was given>: <rule>".
inline py::array_t<double, py::array::c_style> checked_array(const char* name,
                                                             const py::handle& src, int ndim) {
  const std::string want = ndim == 1 ? "a 1-D array (or sequence) of real numbers"
                                     : "a 2-D array (or nested sequence) of real numbers";
  const auto refuse = [&](const py::object& as_array, const std::string& rule) {
    throw std::invalid_argument(std::string(name) + " = " + describe_argument(src, as_array) +
                                ": must be " + want + rule);
  };
  const py::module_ np = py::module_::import("numpy");
  py::object a;
  try {
    a = np.attr("asarray")(src);
  } catch (py::error_already_set& e) {
    refuse(py::object(), std::string(" (NumPy cannot read it: ") + e.what() + ")");
  }
  const char kind = py::str(a.attr("dtype").attr("kind")).cast<std::string>().at(0);
  switch (kind) {
    case 'f':
    case 'i':
    case 'u':
      break;
    case 'c':
      refuse(a, "; complex values are refused (the imaginary part would be dropped)");
      break;
    case 'U':
    case 'S':
      refuse(a, "; strings are refused, even numeric ones (convert them with float() first)");
      break;
    case 'b':
      refuse(a, "; booleans are refused");
      break;
    default:
      refuse(a, "; its elements are not numbers (dtype kind '" + std::string(1, kind) + "')");
  }
  const int got = a.attr("ndim").cast<int>();
  if (got != ndim) refuse(a, "; it has " + std::to_string(got) + " dimension(s)");
  return np.attr("ascontiguousarray")(a, py::arg("dtype") = np.attr("float64"))
      .cast<py::array_t<double, py::array::c_style>>();
}

/// A 1-D float64 argument named Name, checked by checked_array(): an Eigen::VectorXd `value`.
/// (A member, not a base: pybind11's own Eigen caster would claim a class derived from Eigen.)
template <ArgName Name>
struct Vec {
  Eigen::VectorXd value;
  operator const Eigen::VectorXd&() const { return value; }  // NOLINT: implicit by design
};

/// A 2-D float64 argument named Name, checked by checked_array(): an Eigen::MatrixXd `value`.
template <ArgName Name>
struct Mat {
  Eigen::MatrixXd value;
  operator const Eigen::MatrixXd&() const { return value; }  // NOLINT: implicit by design
};

/// True when `src` is already what checked_array() returns (pybind11's first, no-conversion
/// pass over overloads: anything else waits for the converting pass, which explains a refusal).
inline bool is_float64_array(const py::handle& src, int ndim) {
  return py::isinstance<py::array_t<double>>(src) &&
         py::array(py::reinterpret_borrow<py::object>(src)).ndim() == ndim;
}

}  // namespace slosh::python

namespace pybind11::detail {

template <slosh::python::ArgName Name>
struct type_caster<slosh::python::Vec<Name>> {
  PYBIND11_TYPE_CASTER(slosh::python::Vec<Name>, const_name("numpy.ndarray[numpy.float64[m]]"));
  bool load(handle src, bool convert) {
    if (!convert && !slosh::python::is_float64_array(src, 1)) return false;
    const auto a = slosh::python::checked_array(Name.text, src, 1);
    value.value = Eigen::Map<const Eigen::VectorXd>(a.data(), a.shape(0));
    return true;
  }
  static handle cast(const slosh::python::Vec<Name>& v, return_value_policy p, handle parent) {
    return type_caster<Eigen::VectorXd>::cast(v.value, p, parent);
  }
};

template <slosh::python::ArgName Name>
struct type_caster<slosh::python::Mat<Name>> {
  PYBIND11_TYPE_CASTER(slosh::python::Mat<Name>, const_name("numpy.ndarray[numpy.float64[m, n]]"));
  bool load(handle src, bool convert) {
    if (!convert && !slosh::python::is_float64_array(src, 2)) return false;
    const auto a = slosh::python::checked_array(Name.text, src, 2);
    using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
    value.value = Eigen::Map<const RowMajor>(a.data(), a.shape(0), a.shape(1));
    return true;
  }
  static handle cast(const slosh::python::Mat<Name>& m, return_value_policy p, handle parent) {
    return type_caster<Eigen::MatrixXd>::cast(m.value, p, parent);
  }
};

}  // namespace pybind11::detail
