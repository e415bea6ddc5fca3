// Scenes from Python: the same loader, the same checks and the same errors as the command line.
// A bad scene raises vipro.SceneError with the file, line and column the command line prints.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "call_stop.hpp"
#include "commands.hpp"
#include "vipro/io/files.hpp"
#include "vipro/scene/error.hpp"

namespace vipro::python {

void make_read_only(py::array& a) { a.attr("setflags")(py::arg("write") = false); }

namespace {

std::string describe(const scene::Model& m) {
  return app::describe_network(m) + ", " + app::describe_gain(m) + " gain, " + std::to_string(m.steps) + " steps" +
         (m.physics.enabled ? ", robots" : "");
}

// a load with the GIL released: a random graph redrawn for hours, or 10^8 agents, stop on Ctrl-C
// a Scene writes nothing until vipro.run(out=...), which asks output_limit_gib (Model::outputs_refused)
constexpr scene::Purpose no_files = scene::Purpose::no_files;

// recorded: what metrics.json's `overrides` says in place of the overrides applied (vipro.load's
// graph= as its summary, not its 10^5 links); the Scene keeps the applied ones, to load it again
template <class Load>
Scene load_interruptibly(Load&& load, const std::vector<std::string>& overrides,
                         const std::optional<std::vector<std::string>>& recorded, std::string file = {}) {
  StopToken stop;
  return interruptible(stop, [&](CallStop&) {
    scene::Model model = load();
    if (recorded) model.overrides = *recorded;
    return Scene{std::make_shared<const scene::Model>(std::move(model)), overrides, std::move(file)};
  });
}

}  // namespace

void bind_scene(py::module_& m) {
  // a handle, never released: a static py::object would be freed after the interpreter is gone
  static const py::handle scene_error = py::exception<InputError>(m, "SceneError", PyExc_ValueError).release();
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      py::object err = scene_error(e.what());
      err.attr("file") = e.file();
      err.attr("line") = e.line();
      err.attr("column") = e.column();
      err.attr("message") = e.message();
      PyErr_SetObject(scene_error.ptr(), err.ptr());
    } catch (const io::OutputRefused& e) {  // out= holds what vipro did not write: an OSError, named for it
      PyErr_SetString(PyExc_FileExistsError, e.what());
    } catch (const io::OutputError& e) {
      PyErr_SetString(PyExc_OSError, e.what());
    }
  });

  py::class_<Scene>(m, "Scene", "A validated scene (vipro.load, vipro.Scene.from_dict)")
      .def_property_readonly("name", [](const Scene& s) { return s.model->name; })
      .def_property_readonly("source", [](const Scene& s) { return s.model->source; })
      .def_property_readonly("file", [](const Scene& s) -> py::object {
        return s.file.empty() ? py::none() : py::cast(s.file);
      }, "the scene file it was loaded from, made absolute (None for text, a dict or the default)")
      .def_property_readonly("overrides", [](const Scene& s) { return s.overrides; },
                             "the dotted KEY=VALUE overrides it was loaded with, applied over its source")
      .def_property_readonly("seed", [](const Scene& s) { return s.model->seed; })
      .def_property_readonly("steps", [](const Scene& s) { return s.model->steps; })
      .def_property_readonly("agents", [](const Scene& s) { return s.model->consensus.agents(); })
      .def_property_readonly("dimensions", [](const Scene& s) { return s.model->consensus.dimensions(); })
      .def_property_readonly("order", [](const Scene& s) { return s.model->consensus.order(); },
                             "1: the state is x; 2 (protocol.law = \"second-order\"): x and v")
      .def_property_readonly("delay", [](const Scene& s) -> py::object {
          const core::Consensus& c = s.model->consensus;
          const auto [lo, hi] = c.def().network.delay_range(c.delay());
          return lo == hi ? py::object(py::int_(lo)) : py::object(py::none());
        },
        "d, the delay of every message; None when they differ (per-link delays, jitter: metrics' delay_min, delay_max)")
      .def_property_readonly("every", [](const Scene& s) { return s.model->output.every; },
                             "output.every: the steps kept in states.csv and in Result's arrays")
      .def_property_readonly("physics", [](const Scene& s) { return s.model->physics.enabled; })
      .def_property_readonly("per_link", [](const Scene& s) { return s.model->consensus.def().network.active(); },
                             "whether the network is per link (loss, jitter, radio, ...) rather than one delay")
      .def_property_readonly("warnings", [](const Scene& s) { return s.model->warnings; })
      .def_property_readonly("description", [](const Scene& s) { return describe(*s.model); })
      .def("__repr__", [](const Scene& s) { return "<vipro.Scene '" + s.model->name + "': " + describe(*s.model) + ">"; });

  using Recorded = std::optional<std::vector<std::string>>;
  m.def("load_file",
        [](const std::string& path, const std::vector<std::string>& overrides, const Recorded& recorded) {
          std::error_code ec;  // a path that cannot be made absolute fails in load_file, with its message
          const std::filesystem::path absolute = std::filesystem::absolute(path, ec);
          return load_interruptibly([&] { return scene::load_file(path, overrides, no_files); }, overrides, recorded,
                                    ec ? path : absolute.string());
        },
        py::arg("path"), py::arg("overrides") = std::vector<std::string>{}, py::arg("recorded") = Recorded{});
  m.def("load_string",
        [](const std::string& text, const std::string& name, const std::vector<std::string>& overrides,
           const Recorded& recorded) {
          return load_interruptibly([&] { return scene::load_string(text, name, overrides, no_files); }, overrides,
                                    recorded);
        },
        py::arg("text"), py::arg("name"), py::arg("overrides") = std::vector<std::string>{},
        py::arg("recorded") = Recorded{});
  m.def("load_default",
        [](const std::vector<std::string>& overrides, const Recorded& recorded) {
          return load_interruptibly([&] { return scene::load_default(overrides, no_files); }, overrides, recorded);
        },
        py::arg("overrides") = std::vector<std::string>{}, py::arg("recorded") = Recorded{});
}

}  // namespace vipro::python
