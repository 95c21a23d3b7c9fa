/// \file module.cpp
/// The _pyccr extension module: registers ccr::Error as pyccr.CcrError and calls one
/// bind_<topic> per header (bind_model.cpp, bind_kinematics.cpp, ...).

#include "common.hpp"

#ifndef PYCCR_VERSION
#error "PYCCR_VERSION (the CMake project version) must be defined by the build"
#endif

namespace pyccr {
void bind_model(py::module_& m);
void bind_kinematics(py::module_& m);
void bind_cables(py::module_& m);
void bind_paths(py::module_& m);
void bind_solver(py::module_& m);
void bind_scenario(py::module_& m);
void bind_frames(py::module_& m);
void bind_workspace(py::module_& m);
void bind_statics(py::module_& m);
}  // namespace pyccr

PYBIND11_MODULE(_pyccr, m) {
  namespace py = pybind11;
  m.doc() = "pyccr: kinematics, cable lengths and closed-loop IK of cable-driven continuum robots (ccr bindings).";
  m.attr("__version__") = PYCCR_VERSION;
  m.attr("HAS_SCENARIOS") = static_cast<bool>(CCR_PYTHON_HAS_SCENARIOS);
  py::register_exception<ccr::Error>(m, "CcrError", PyExc_ValueError);
  pyccr::bind_model(m);  // first: the enums and Robot, which the others extend
  pyccr::bind_kinematics(m);
  pyccr::bind_cables(m);
  pyccr::bind_paths(m);
  pyccr::bind_solver(m);
  pyccr::bind_scenario(m);
  pyccr::bind_frames(m);
  pyccr::bind_workspace(m);
  pyccr::bind_statics(m);
}
