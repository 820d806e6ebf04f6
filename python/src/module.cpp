// The fastsim._core extension: the C++ classes the Python package (python/fastsim) builds on. Errors of
// the library reach Python with their message: InputError (bad input: a map name, an action shape, a
// masked action) as ValueError, InvariantError (a bug) as RuntimeError.
#include <pybind11/pybind11.h>

#include "python/src/py_vec_env.hpp"
#include "sim/common/error.hpp"

namespace fastsim::py {
void bind_reference(pyb::module_& m);
void bind_network(pyb::module_& m);
void bind_policy(pyb::module_& m);
void bind_simulation(pyb::module_& m);
void bind_timing(pyb::module_& m);
void bind_sampler(pyb::module_& m);
}  // namespace fastsim::py

PYBIND11_MODULE(_core, m) {
  namespace py = fastsim::py;
  m.doc() = "fastsim's C++ core: VecEnv, the reference run, the network, policies, the simulator";
  pybind11::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const fastsim::InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const fastsim::InvariantError& e) {
      PyErr_SetString(PyExc_RuntimeError, e.what());
    }
  });
  py::bind_vec_env(m);
  py::bind_reference(m);
  py::bind_network(m);
  py::bind_policy(m);
  py::bind_simulation(m);
  py::bind_timing(m);
  py::bind_sampler(m);
  m.attr("kFeatures") = fastsim::rl::kFeatures;
  m.attr("kActions") = fastsim::rl::kActions;
}
