// SPDX-License-Identifier: MIT
// The Python exception classes of slosh and the translation of the library's C++ exceptions
// into them (docs/python.md, "Errors").
//
//   slosh.Error                              base of everything below
//   slosh.ValidationError(Error, ValueError) std::invalid_argument: a bad parameter, option or
//                                            state ("<field> = <value>: <rule>"); .field
//   slosh.NumericalError(Error, ArithmeticError)  slosh::NumericalError
//   slosh.ActuatorLimitError(Error, RuntimeError) slosh::ActuatorLimitError (OnLimit.THROW)
//   slosh.IntegrationError(Error, RuntimeError)   slosh::IntegrationError: .flag, .flag_name,
//                                            .time, .steps, .reason, .partial (None here)
//   slosh.IntegrationFailure(IntegrationError)    slosh::IntegrationFailure: .partial is the
//                                            slosh.Trajectory up to the failure
//
// A Python exception raised inside a Python policy or event reaches the caller as itself (same
// type, value and traceback), with a note naming the failed integration and the attribute
// `slosh_failure` (the slosh.IntegrationFailure, with the partial trajectory).
#include <Python.h>

#include <exception>
#include <stdexcept>
#include <string>

#include "common.hpp"

namespace slosh::python {

namespace {

// Owned references kept for the life of the process (never released: the module's classes must
// outlive every exception object that refers to them).
PyObject* g_error = nullptr;
PyObject* g_validation = nullptr;
PyObject* g_numerical = nullptr;
PyObject* g_actuator = nullptr;
PyObject* g_integration = nullptr;
PyObject* g_failure = nullptr;

PyObject* new_class(py::module_& m, const char* name, const char* doc, py::tuple bases) {
  const std::string qualified = std::string("slosh.") + name;
  PyObject* cls = PyErr_NewExceptionWithDoc(qualified.c_str(), doc, bases.ptr(), nullptr);
  if (cls == nullptr) throw py::error_already_set();
  m.attr(name) = py::handle(cls);
  return cls;
}

/// "<field> = <value>: <rule>" -> "<field>" when the part before " = " is one token (no blank),
/// e.g. "modes[1].c", "x0[3]", "RigidBody.m"; else None.
py::object field_of(const std::string& message) {
  const std::size_t eq = message.find(" = ");
  if (eq == std::string::npos || eq == 0) return py::none();
  const std::string field = message.substr(0, eq);
  if (field.find_first_of(" \t\n") != std::string::npos) return py::none();
  return py::str(field);
}

/// A new exception instance of `cls` with message `what` (a new reference, or null with a
/// Python error set).
PyObject* instance(PyObject* cls, const char* what) {
  return PyObject_CallFunction(cls, "s", what);
}

PyObject* validation_instance(const char* what) {
  PyObject* e = instance(g_validation, what);
  if (e != nullptr) {
    py::object field = field_of(what);
    PyObject_SetAttrString(e, "field", field.ptr());
  }
  return e;
}

void raise(PyObject* e) {
  if (e == nullptr) return;  // a Python error is already set
  PyErr_SetObject(reinterpret_cast<PyObject*>(Py_TYPE(e)), e);
  Py_DECREF(e);
}

PyObject* integration_instance(const IntegrationError& e, const Trajectory* partial);

/// The Python exception object for a C++ exception that caused an integration failure (a new
/// reference; RuntimeError for exceptions of no slosh class).
PyObject* cause_instance(const std::exception_ptr& cause) {
  try {
    std::rethrow_exception(cause);
  } catch (const IntegrationFailure& e) {
    return integration_instance(e, &e.partial());
  } catch (const IntegrationError& e) {
    return integration_instance(e, nullptr);
  } catch (const ActuatorLimitError& e) {
    return instance(g_actuator, e.what());
  } catch (const NumericalError& e) {
    return instance(g_numerical, e.what());
  } catch (const std::invalid_argument& e) {
    return validation_instance(e.what());
  } catch (const std::exception& e) {
    return instance(PyExc_RuntimeError, e.what());
  } catch (...) {
    return instance(PyExc_RuntimeError, "unknown C++ exception");
  }
}

PyObject* integration_instance(const IntegrationError& e, const Trajectory* partial) {
  PyObject* cls = partial != nullptr ? g_failure : g_integration;
  PyObject* obj = instance(cls, e.what());
  if (obj == nullptr) return nullptr;
  py::handle h(obj);
  h.attr("flag") = e.flag();
  h.attr("flag_name") = e.flag_name();
  h.attr("time") = e.time();
  h.attr("steps") = e.steps();
  h.attr("reason") = e.reason();
  if (partial != nullptr) {
    h.attr("partial") = py::cast(PyTrajectory(*partial));
  } else {
    h.attr("partial") = py::none();
  }
  return obj;
}

/// The Python error in `cause` (a Python policy or event raised), if it is one.
bool python_cause(const std::exception_ptr& cause, py::error_already_set** out,
                  std::exception_ptr& holder) {
  if (!cause) return false;
  holder = cause;
  try {
    std::rethrow_exception(cause);
  } catch (py::error_already_set& e) {
    *out = &e;  // lives in the exception object, which `holder` keeps alive
    return true;
  } catch (...) {
    return false;
  }
}

bool interrupted_cause(const std::exception_ptr& cause) {
  if (!cause) return false;
  try {
    std::rethrow_exception(cause);
  } catch (const Interrupted&) {
    return true;
  } catch (...) {
    return false;
  }
}

/// KeyboardInterrupt("slosh: <what>"), with .partial and .slosh_failure (None or a new
/// reference that it steals); raised, or a Python error already set.
void raise_interrupt(const Trajectory& partial, const std::string& what, PyObject* failure) {
  PyObject* k = instance(PyExc_KeyboardInterrupt, ("slosh: " + what).c_str());
  if (k == nullptr) {
    Py_XDECREF(failure);
    return;
  }
  try {
    py::handle h(k);
    h.attr("partial") = py::cast(PyTrajectory(partial));
    h.attr("slosh_failure") = failure != nullptr ? py::handle(failure) : py::none();
  } catch (py::error_already_set&) {
    Py_XDECREF(failure);
    Py_DECREF(k);
    throw;
  }
  Py_XDECREF(failure);
  raise(k);
}

/// Raises the Python exception for an IntegrationError (IntegrationFailure when `partial`).
void raise_integration(const IntegrationError& e, const Trajectory* partial) {
  if (partial != nullptr && interrupted_cause(e.cause())) {
    // Ctrl-C during a built-in policy's run (SigintScope): a KeyboardInterrupt, as Python's
    // own, carrying what was integrated.
    PyObject* failure = integration_instance(e, partial);
    if (failure == nullptr) return;  // a Python error is set
    raise_interrupt(*partial,
                    std::string("simulate() interrupted by Ctrl-C (SIGINT) at t = ") +
                        slosh::detail::format_value(e.time()) +
                        " s; the trajectory up to there is .partial",
                    failure);
    return;
  }
  PyObject* failure = integration_instance(e, partial);
  if (failure == nullptr) return;
  std::exception_ptr holder;
  py::error_already_set* original = nullptr;
  if (python_cause(e.cause(), &original, holder)) {
    // Re-raise the policy's own exception with its traceback; say where it stopped.
    py::object value = original->value();
    if (value) {
      try {
        value.attr("slosh_failure") = py::handle(failure);
        // Ctrl-C seen by a Python policy: the trajectory as .partial, as for a built-in one.
        if (PyErr_GivenExceptionMatches(value.ptr(), PyExc_KeyboardInterrupt) != 0 &&
            partial != nullptr)
          value.attr("partial") = py::cast(PyTrajectory(*partial));
        if (py::hasattr(value, "add_note")) {
          value.attr("add_note")(std::string("slosh: raised inside the integration, which "
                                             "stopped: ") +
                                 e.what() + " (the partial trajectory is .slosh_failure.partial)");
        }
      } catch (py::error_already_set&) {
        PyErr_Clear();  // an exception type that refuses attributes: re-raise it as it is
      }
    }
    Py_DECREF(failure);
    original->restore();
    return;
  }
  if (e.cause()) {
    PyObject* c = cause_instance(e.cause());
    if (c != nullptr) {
      PyException_SetCause(failure, c);  // steals the reference to c
    } else {
      PyErr_Clear();
    }
  }
  raise(failure);
}

}  // namespace

py::handle validation_error_type() { return py::handle(g_validation); }

void raise_keyboard_interrupt(const Trajectory& partial, const std::string& where) {
  raise_interrupt(partial, where, nullptr);
  throw py::error_already_set();
}

void bind_errors(py::module_& m) {
  g_error = new_class(m, "Error", "Base class of the exceptions raised by slosh.",
                      py::make_tuple(py::handle(PyExc_Exception)));
  g_validation = new_class(
      m, "ValidationError",
      "A parameter, option or state breaks a rule (C++ std::invalid_argument). The message is "
      "the library's, e.g. 'modes[0].k = -1: must be > 0'; `field` is the field it names "
      "('modes[0].k'), or None when the message names none.",
      py::make_tuple(py::handle(g_error), py::handle(PyExc_ValueError)));
  g_numerical = new_class(m, "NumericalError",
                          "A computation produced a non-finite value (C++ slosh::NumericalError).",
                          py::make_tuple(py::handle(g_error), py::handle(PyExc_ArithmeticError)));
  g_actuator = new_class(m, "ActuatorLimitError",
                         "An ExactInversion policy with on_limit = OnLimit.THROW met a limit (C++ "
                         "ActuatorLimitError).",
                         py::make_tuple(py::handle(g_error), py::handle(PyExc_RuntimeError)));
  g_integration = new_class(
      m, "IntegrationError",
      "The integrator failed (C++ slosh::IntegrationError). Attributes: flag (the CVODE return "
      "flag), flag_name, time [s] reached, steps, reason, partial (the Trajectory up to the "
      "failure, or None).",
      py::make_tuple(py::handle(g_error), py::handle(PyExc_RuntimeError)));
  g_failure = new_class(m, "IntegrationFailure",
                        "A failed simulate() (C++ slosh::IntegrationFailure): an IntegrationError "
                        "whose `partial` is the Trajectory up to the failure.",
                        py::make_tuple(py::handle(g_integration)));

  py::register_local_exception_translator([](std::exception_ptr p) {
    if (!p) return;
    try {
      std::rethrow_exception(p);
    } catch (const IntegrationFailure& e) {
      raise_integration(e, &e.partial());
    } catch (const IntegrationError& e) {
      raise_integration(e, nullptr);
    } catch (const Interrupted& e) {  // outside an integration (none today): as Python's own
      raise(instance(PyExc_KeyboardInterrupt, e.what()));
    } catch (const ActuatorLimitError& e) {
      raise(instance(g_actuator, e.what()));
    } catch (const NumericalError& e) {
      raise(instance(g_numerical, e.what()));
    } catch (const std::invalid_argument& e) {
      raise(validation_instance(e.what()));
    }
  });
}

}  // namespace slosh::python
