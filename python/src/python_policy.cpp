// SPDX-License-Identifier: MIT
// Python callables in the integration loop: a policy(t, x) -> (delta, M) (run through the
// library's double-only policy path, core_callable.cpp) and event functions g(t, x); the GIL
// handling of the core. The integration runs with the GIL released; every call into Python
// takes it back for the duration of the call.
#include <signal.h>

#include <chrono>
#include <cstring>
#include <exception>
#include <string>

#include "common.hpp"

namespace slosh::python {

PyHandle::PyHandle(PyObject* borrowed)
    : obj_((Py_XINCREF(borrowed), borrowed), [](PyObject* p) {
        py::gil_scoped_acquire gil;  // the last copy may be dropped by the integration thread
        Py_XDECREF(p);
      }) {}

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

Inputs<double> PyPolicyFunction::call(double t, const Eigen::Ref<const Eigen::VectorXd>& x) const {
  py::gil_scoped_acquire gil;
  const py::object result = py::handle(fn.get())(t, array_of(x));
  return to_inputs(result, "the policy");
}

Inputs<double> PyPolicyFunction::clamped(const Inputs<double>& u) const {
  if (!limits) return u;
  // Limited<P>'s clamp (a NaN passes through, and the run then fails on it)
  return {clamp_symmetric<double>(u.delta, limits->delta_max),
          clamp_symmetric<double>(u.M, limits->moment_max)};
}

Inputs<double> PyPolicyFunction::with_errors(const Inputs<double>& u) const {
  Inputs<double> v = u;
  for (const ActuatorErrorParameters& e : errors) {  // ActuatorErrors<P>'s arithmetic, in turn
    v.delta = v.delta * e.delta_scale + e.delta_bias;
    v.M = v.M * e.moment_scale + e.moment_bias;
  }
  return v;
}

Inputs<double> PyPolicyFunction::operator()(double t,
                                            const Eigen::Ref<const Eigen::VectorXd>& x) const {
  return with_errors(clamped(call(t, x)));
}

Inputs<double> PyPolicyFunction::operator()(double t, const Eigen::Ref<const Eigen::VectorXd>& x,
                                            PolicySample& report) const {
  if (!limits && errors.empty())
    return call(t, x);  // requested = command (CallablePolicy's default)
  report.requested = call(t, x);
  const Inputs<double> u = clamped(report.requested);
  report.saturated = u.delta != report.requested.delta || u.M != report.requested.M;
  return with_errors(u);
}

// --- Ctrl-C during a run without the GIL ------------------------------------------------------

namespace {

// Static storage: the handler may run on any thread at any time, also after a scope ended.
std::atomic<bool> g_sigint{false};  // set by the handler
static_assert(std::atomic<bool>::is_always_lock_free, "the SIGINT handler needs a lock-free flag");
int g_depth = 0;                 // nested scopes (main thread, GIL held)
struct sigaction g_previous {};  // the handler the outermost scope replaced

extern "C" void slosh_sigint_handler(int) { g_sigint.store(true, std::memory_order_relaxed); }

/// True in the main thread while SIGINT is Python's default handler (a program that installed
/// its own, or ignores SIGINT, keeps it: nothing is swapped then). GIL held.
bool python_default_sigint() {
  // The main thread's identity and the default handler, looked up once (owned references kept
  // for the life of the process).
  static const unsigned long main_ident =
      py::module_::import("threading").attr("main_thread")().attr("ident").cast<unsigned long>();
  static PyObject* const getsignal =
      py::object(py::module_::import("signal").attr("getsignal")).release().ptr();
  static PyObject* const default_handler =
      py::object(py::module_::import("signal").attr("default_int_handler")).release().ptr();
  if (PyThread_get_thread_ident() != main_ident) return false;
  return py::handle(getsignal)(SIGINT).is(py::handle(default_handler));
}

}  // namespace

SigintScope::SigintScope() : uncaught_(std::uncaught_exceptions()) {
  if (g_depth > 0) {  // a run inside a Python callback of a run: the outer scope's handler
    ++g_depth;
    active_ = true;
    return;
  }
  if (!python_default_sigint()) return;
  struct sigaction ours {};
  ours.sa_handler = slosh_sigint_handler;
  ours.sa_flags = SA_ONSTACK;  // as Python's own handler
  sigemptyset(&ours.sa_mask);
  g_sigint.store(false);
  if (::sigaction(SIGINT, &ours, &g_previous) != 0) return;
  g_depth = 1;
  active_ = true;
}

SigintScope::~SigintScope() {
  if (!active_) return;
  if (--g_depth > 0) return;
  ::sigaction(SIGINT, &g_previous, nullptr);  // Python's handler again
  // A Ctrl-C that came after the run's last check and raised nothing (no exception in flight):
  // hand it to Python, which raises KeyboardInterrupt at its next check.
  if (g_sigint.exchange(false) && !reported_ && std::uncaught_exceptions() == uncaught_)
    PyErr_SetInterrupt();
}

const std::atomic<bool>* SigintScope::stop() const { return active_ ? &g_sigint : nullptr; }

bool SigintScope::interrupted() const { return active_ && g_sigint.load(); }

EventFunction make_event(const py::object& fn, Eigen::Index state_size) {
  // A DepletingVehicle's burn-out event stays the C++ BurnoutEvent (no GIL; and
  // DepletingVehicle::required_events() recognizes it, so the run does not add a second one).
  if (py::isinstance<tanks::BurnoutEvent>(fn)) {
    const auto e = fn.cast<tanks::BurnoutEvent>();
    if (e.index >= state_size)
      throw std::invalid_argument(
          "simulate: events: BurnoutEvent.index = " + std::to_string(e.index) +
          ": must be < x0.size() = " + std::to_string(state_size) +
          " (the liquid mass's index in the state of the plant flown)");
    return EventFunction(e);
  }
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
