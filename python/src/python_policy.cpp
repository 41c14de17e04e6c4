// SPDX-License-Identifier: MIT
// Python callables in the integration loop: a policy(t, x) -> (delta, M) (run through the
// library's double-only policy path, core_callable.cpp) and event functions g(t, x); the GIL
// handling of the core. The integration runs with the GIL released; every call into Python
// takes it back for the duration of the call.
#include <signal.h>

#include <chrono>
#include <cstring>
#include <string>

#include "common.hpp"

namespace slosh::python {

PyHandle::PyHandle(PyObject* borrowed)
    : obj_(borrowed, [](PyObject* p) {
        py::gil_scoped_acquire gil;  // the last copy may be dropped by the integration thread
        Py_XDECREF(p);
      }) {
  Py_XINCREF(borrowed);
}

double steady_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

GilRelease::GilRelease() : state_(PyEval_SaveThread()) {}
GilRelease::~GilRelease() { PyEval_RestoreThread(static_cast<PyThreadState*>(state_)); }

namespace {

/// A 1-D float64 array holding a copy of x (the policy may keep it).
py::array_t<double> array_of(const Eigen::Ref<const Eigen::VectorXd>& x) {
  py::array_t<double> a(x.size());
  std::memcpy(a.mutable_data(), x.data(), static_cast<std::size_t>(x.size()) * sizeof(double));
  return a;
}

[[noreturn]] void raise_type_error(const std::string& message) {
  PyErr_SetString(PyExc_TypeError, message.c_str());
  throw py::error_already_set();
}

double as_double(PyObject* item, const char* who) {
  const double v = PyFloat_AsDouble(item);
  if (v == -1.0 && PyErr_Occurred() != nullptr) {
    PyErr_Clear();
    raise_type_error(std::string(who) + ": delta and M must be numbers, got " +
                     Py_TYPE(item)->tp_name);
  }
  return v;
}

}  // namespace

Inputs<double> to_inputs(const py::handle& r, const char* who) {
  PyObject* o = r.ptr();
  if (PyTuple_Check(o) && PyTuple_GET_SIZE(o) == 2)
    return {as_double(PyTuple_GET_ITEM(o, 0), who), as_double(PyTuple_GET_ITEM(o, 1), who)};
  if (py::isinstance<Inputs<double>>(r)) return r.cast<Inputs<double>>();
  if (PySequence_Check(o) != 0 && !PyUnicode_Check(o) && PySequence_Size(o) == 2) {
    py::object d = py::reinterpret_steal<py::object>(PySequence_GetItem(o, 0));
    py::object m = py::reinterpret_steal<py::object>(PySequence_GetItem(o, 1));
    if (d && m) return {as_double(d.ptr(), who), as_double(m.ptr(), who)};
    throw py::error_already_set();
  }
  PyErr_Clear();
  raise_type_error(std::string(who) + " must return (delta [rad], M [N m]): a 2-tuple or an " +
                   "slosh.Inputs, got " + Py_TYPE(o)->tp_name);
}

Inputs<double> PyPolicyFunction::operator()(double t,
                                            const Eigen::Ref<const Eigen::VectorXd>& x) const {
  Inputs<double> u;
  {
    py::gil_scoped_acquire gil;
    const py::object result = py::handle(fn.get())(t, array_of(x));
    u = to_inputs(result, "the policy");
  }
  if (limits) {  // Limited<P>'s clamp (a NaN passes through, and the run then fails on it)
    u.delta = clamp_symmetric<double>(u.delta, limits->delta_max);
    u.M = clamp_symmetric<double>(u.M, limits->moment_max);
  }
  return u;
}

Inputs<double> PyPolicyFunction::operator()(double t, const Eigen::Ref<const Eigen::VectorXd>& x,
                                            PolicySample& report) const {
  if (!limits) return (*this)(t, x);  // requested = command (CallablePolicy's default)
  const PyPolicyFunction bare{fn, std::nullopt};
  report.requested = bare(t, x);
  const Inputs<double> u{clamp_symmetric<double>(report.requested.delta, limits->delta_max),
                         clamp_symmetric<double>(report.requested.M, limits->moment_max)};
  report.saturated = u.delta != report.requested.delta || u.M != report.requested.M;
  return u;
}

// --- Ctrl-C during a run without the GIL ------------------------------------------------------

namespace {

std::atomic<bool>* g_sigint_flag = nullptr;  // the SigintScope in force (main thread only)

extern "C" void slosh_sigint_handler(int) {
  if (std::atomic<bool>* f = g_sigint_flag) f->store(true, std::memory_order_relaxed);
}

/// True in the main thread of the main interpreter while SIGINT is Python's default handler
/// (a program that installed its own, or ignores SIGINT, keeps it: nothing is swapped then).
bool python_default_sigint() {
  const py::module_ threading = py::module_::import("threading");
  if (!threading.attr("current_thread")().is(threading.attr("main_thread")())) return false;
  const py::module_ signal_module = py::module_::import("signal");
  return signal_module.attr("getsignal")(SIGINT).is(signal_module.attr("default_int_handler"));
}

}  // namespace

SigintScope::SigintScope() {
  if (!python_default_sigint()) return;
  struct sigaction ours {};
  ours.sa_handler = slosh_sigint_handler;
  sigemptyset(&ours.sa_mask);
  auto* previous = new struct sigaction;
  g_sigint_flag = &flag_;
  if (::sigaction(SIGINT, &ours, previous) != 0) {
    g_sigint_flag = nullptr;
    delete previous;
    return;
  }
  previous_ = previous;
}

SigintScope::~SigintScope() {
  if (previous_ == nullptr) return;
  auto* previous = static_cast<struct sigaction*>(previous_);
  ::sigaction(SIGINT, previous, nullptr);  // Python's handler again
  g_sigint_flag = nullptr;
  delete previous;
}

EventFunction make_event(const py::object& fn) {
  if (PyCallable_Check(fn.ptr()) == 0)
    throw py::type_error("simulate: every event must be a callable g(t, x) -> float");
  PyHandle h(fn.ptr());
  return [h](double t, const Eigen::Ref<const Eigen::VectorXd>& x) -> double {
    py::gil_scoped_acquire gil;
    const py::object r = py::handle(h.get())(t, array_of(x));
    const double v = PyFloat_AsDouble(r.ptr());
    if (v == -1.0 && PyErr_Occurred() != nullptr) throw py::error_already_set();
    return v;
  };
}

}  // namespace slosh::python
