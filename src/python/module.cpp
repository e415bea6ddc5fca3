// vipro._vipro: the engine's Python extension. Users import `vipro` (python/vipro/__init__.py).
#include "bindings.hpp"
#include "call_stop.hpp"
#include "engine_calls.hpp"

#include "vipro/version.hpp"

PYBIND11_MODULE(_vipro, m) {
  m.doc() = "vipro's C++ engine: scenes, runs and step-by-step simulations (import vipro, not this module)";
  m.attr("__version__") = vipro::version;
  vipro::python::bind_scene(m);
  vipro::python::bind_run(m);
  vipro::python::bind_simulation(m);
  vipro::python::bind_sweep(m);
  vipro::python::stop_engines_at_exit();
  vipro::python::install_stop_check();  // Ctrl-C in a load, a sweep's planning, the video, the figures
}
