// vipro.run's engine side: one run of a scene, the GIL released while it runs, its rows recorded
// into buffers that numpy adopts without a copy, and, when an output folder is given, the same
// files `vipro run` writes (one transaction: an error or Ctrl-C leaves the folder as it was).
#include <optional>

#include "abandonable.hpp"
#include "bindings.hpp"
#include "call_stop.hpp"
#include "commands.hpp"
#include "engine_calls.hpp"
#include "interrupt.hpp"
#include "python_law.hpp"
#include "recorder.hpp"
#include "vipro/io/writers.hpp"
#include "vipro/metrics/metrics.hpp"

namespace vipro::python {

namespace {

// the links as columns, receiver-major (the CSR order the engine uses); the Python side makes
// them one structured array
py::dict graph_columns(const scene::Model& m) {
  std::vector<std::int32_t> from, to, delay;
  std::vector<double> weight;
  for (const io::GraphLink& l : io::graph_links(m))
    from.push_back(l.from), to.push_back(l.to), weight.push_back(l.weight), delay.push_back(l.delay);
  const auto e = static_cast<py::ssize_t>(weight.size());
  py::dict out;
  out["from"] = adopt(std::move(from), {e});
  out["to"] = adopt(std::move(to), {e});
  out["weight"] = adopt(std::move(weight), {e});
  out["delay"] = adopt(std::move(delay), {e});
  return out;
}

py::dict arrays(Recorder& r, const scene::Model& m) {
  const py::ssize_t rows = r.rows(), n = m.consensus.agents(), d = m.consensus.dimensions();
  const std::vector<py::ssize_t> row = d == 1 ? std::vector<py::ssize_t>{n} : std::vector<py::ssize_t>{n, d};
  const auto used = static_cast<std::size_t>(rows);
  py::dict out;
  out["steps"] = adopt(std::move(r.steps), {rows});
  out["states"] = r.states.release(used, row);
  out["velocities"] = m.consensus.order() == 2 ? py::object(r.velocities.release(used, row)) : py::object(py::none());
  out["gain"] = adopt(std::move(r.gain), {rows});
  out["disagreement"] = adopt(std::move(r.disagreement), {rows});
  if (m.physics.enabled) {
    static constexpr const char* names[Recorder::robot_fields] = {"x", "y", "theta", "v", "omega", "target_x", "target_y"};
    py::dict robots;
    for (int f = 0; f < Recorder::robot_fields; ++f) robots[names[f]] = r.robots[f].release(used, {n});
    out["robots"] = robots;
  } else {
    out["robots"] = py::none();
  }
  return out;
}

py::object messages_array(Recorder& r, bool traced) {
  if (!traced) return py::none();
  return adopt(std::move(r.messages_seen), {static_cast<py::ssize_t>(r.messages_seen.size())});
}

}  // namespace

void bind_run(py::module_& m) {
  PYBIND11_NUMPY_DTYPE(MessageRow, sent, arrival, from, to, value, used);
  m.def(
      "run",
      [](const Scene& scene, std::optional<std::string> out, bool render, py::object law, bool trace,
         py::object progress, bool record) {
        const std::shared_ptr<const scene::Model> model = model_for(scene, law);
        if (trace && !model->consensus.def().network.active())
          throw std::invalid_argument("trace=True: messages are traced on a per-link network only (loss, jitter, "
                                      "per-link delays, a radio or link_timeout); under one delay every link carries "
                                      "every step's value");
        if (trace && out && model->output.messages)
          throw std::invalid_argument("trace=True with out=: the run writes messages.csv (output.messages); read it, or "
                                      "set output.messages = false");
        // vipro.load asked no output_limit_gib: the files this run writes (out=, frames with render=) are refused here
        if (const auto& refused = model->outputs_refused.of(render); out && refused) throw *refused;
        Recorder recorder(*model, trace, record);
        PythonChecks checks(progress, model->steps);
        sim::StepObserver* observers[] = {&checks, &recorder};
        py::dict result;
        metrics::Summary summary;
        int exit_code = 0;
        StopToken stop;  // the steps check Ctrl-C themselves (PythonChecks); the frames' video, the
                         // figures and the last moment before the folder is swapped, through this
        interruptible(stop, [&](CallStop&) {
          if (out) {
            app::RunOutcome o = app::write_run(*model, {.dir = *out, .render = render, .quiet = true}, observers);
            summary = std::move(o.summary);
            exit_code = o.exit_code;
          } else {
            summary = sim::run(*model, observers);
          }
        });
        const metrics::Judgement judgement = metrics::judge(model->expect, summary);
        result = arrays(recorder, *model);
        result["messages"] = messages_array(recorder, trace);
        result["graph"] = graph_columns(*model);
        result["metrics_json"] = io::metrics_json(*model, summary, judgement.checks);
        result["passed"] = judgement.pass;
        result["exit_code"] = exit_code;
        return result;
      },
      py::arg("scene"), py::arg("out") = py::none(), py::arg("render") = false, py::arg("law") = py::none(),
      py::arg("trace") = false, py::arg("progress") = py::none(), py::arg("record") = true);
  m.def("analyze_json",
        [](const std::string& source, const std::vector<std::string>& overrides) {
          app::AnalyzeOptions o;
          o.scene = source == "<default>" ? std::string() : source;
          o.overrides = overrides;
          o.json = true;
          // its eigen-solves cannot stop mid-way: Ctrl-C answers at once and leaves them to end
          return abandonable<std::string>([o]() mutable {
            std::string json;
            o.json_out = &json;
            app::analyze_command(o);
            return json;
          });
        },
        py::arg("source"), py::arg("overrides") = std::vector<std::string>{},
        "`vipro analyze --json`'s report of the scene file at `source`");
  py::class_<StopToken>(m, "StopToken", "stops the runs given it (vipro.sweep on Ctrl-C)")
      .def(py::init<>())
      .def("stop", &StopToken::stop)
      .def_property_readonly("stopped", &StopToken::stopped);
  py::register_exception<Stopped>(m, "Stopped", PyExc_RuntimeError);
  m.def("run_summary",
        [](const Scene& scene, const StopToken* token) {
          metrics::Summary summary;
          {
            EngineCall call;
            py::gil_scoped_release unlocked;
            const StopToken never;  // without a token the check still stops the run at exit
            StopCheck check(token ? *token : never);
            sim::StepObserver* observers[] = {&check};
            summary = sim::run(*scene.model, observers);
          }
          return io::metrics_json(*scene.model, summary, metrics::judge(scene.model->expect, summary).checks);
        },
        py::arg("scene"), py::arg("stop") = nullptr,
        "metrics.json's text of one run, nothing recorded (tools/bench/bench_python.py's C++ yardstick); raises Stopped once stop is");
}

}  // namespace vipro::python
