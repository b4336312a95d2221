/// The compiled part of the Python package `octosim` (python/octosim/__init__.py wraps it).

#include "common.hpp"
#include "env.hpp"
#include "run.hpp"
#include "simulation.hpp"
#include "sweep.hpp"

PYBIND11_MODULE(_octosim, m) {
  m.doc() = "octosim's engine: run, Simulation and sweep (README \"Python\")";
  octosim::python::register_errors(m);
  octosim::python::register_run(m);
  octosim::python::register_simulation(m);
  octosim::python::register_sweep(m);
  octosim::python::register_env(m);
  m.attr("__version__") = OCTOSIM_VERSION;
  m.attr("git_commit") = OCTOSIM_GIT_COMMIT;
}
