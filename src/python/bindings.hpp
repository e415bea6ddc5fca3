#pragma once
// Internal: the pieces of the Python extension `vipro._vipro` (module.cpp puts them together).
// The package's Python side (python/vipro/__init__.py) builds the API users see on top of them.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>
#include <string>
#include <vector>

#include "vipro/scene/scene.hpp"

namespace vipro::python {

namespace py = pybind11;

// A validated scene, shared: a Result, a Simulation and the arrays they hand out keep it alive.
// It keeps the overrides it was loaded with: vipro.sweep and vipro.analyze load its source again
// and must apply them too (a name, an agent count given to vipro.load), or they run another scene.
struct Scene {
  std::shared_ptr<const scene::Model> model;
  std::vector<std::string> overrides;
  std::string file;  // the scene file made absolute when loaded ("" for text or the default), so a
                     // sweep or analyze loads it again after the caller changed directory
};

// A buffer handed to numpy without a copy: the array owns the vector through a capsule.
template <class T>
py::array_t<T> adopt(std::vector<T>&& values, std::vector<py::ssize_t> shape) {
  auto* owned = new std::vector<T>(std::move(values));
  py::capsule free_it(owned, [](void* p) { delete static_cast<std::vector<T>*>(p); });
  return py::array_t<T>(shape, owned->data(), free_it);
}

// numpy views: read-only
void make_read_only(py::array& a);

void bind_scene(py::module_& m);       // scene_binding.cpp: SceneError, Scene, load_file/load_string
void bind_run(py::module_& m);         // run_binding.cpp: run
void bind_simulation(py::module_& m);  // simulation_binding.cpp: Simulation
void bind_sweep(py::module_& m);       // sweep_binding.cpp: sweep_csv

}  // namespace vipro::python
