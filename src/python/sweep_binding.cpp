// vipro.sweep's engine side: the `vipro sweep` machinery (plan, models parsed once and reseeded,
// the ordered pool, records, the summary), so Python gets the sweep CSV's rows and summary, byte
// for byte as the command line writes them, with the GIL released while the pool runs. The pool
// runs in the caller's thread, which checks for Ctrl-C while it waits for rows (and while the plan is
// made and its values validated, call_stop.hpp): whatever ends the
// sweep (rows, an error, Ctrl-C, the interpreter's exit), the pool's threads have been joined
// before Python sees the result. (A Python thread waiting in Thread.join would not do: Python
// 3.11's join can return on KeyboardInterrupt while the thread still runs.)
#include <functional>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "call_stop.hpp"
#include "engine_calls.hpp"
#include "interrupt.hpp"
#include "sweep/models.hpp"
#include "sweep/plan.hpp"
#include "sweep/pool.hpp"
#include "sweep/record.hpp"
#include "sweep/run_one.hpp"
#include "sweep/summary.hpp"

namespace vipro::python {

namespace {

struct SweepText {
  std::string csv;      // header and rows, as vipro sweep's FILE
  std::string summary;  // as FILE.summary.csv
};

// while_waiting: called in this thread every 50 ms while a row is not done
SweepText sweep_text(const std::string& source, const std::vector<std::string>& overrides,
                     const std::vector<std::string>& vary, int jobs, const StopToken& stop,
                     const std::function<void()>& while_waiting) {
  namespace sw = app::sweep;
  const sw::Plan plan = sw::make_plan(vary);
  sw::Models models(source == "<default>" ? std::string() : source, overrides, plan);
  models.validate_each_value();  // a bad value is named by the vary entry it came from
  const scene::Model first = models.first_accepted().second;  // none: the first run's InputError
  const bool physics = first.physics.enabled;
  const std::int32_t dimensions = first.consensus.dimensions();
  SweepText out;
  out.csv = sw::header(plan.keys, physics, dimensions);
  sw::OrderedPool pool(jobs, sw::Dealing{}, plan.runs, [&](std::int64_t run) {
    const WorkingFor job(stop);  // a load in this thread (a random graph) stops with the sweep
    return sw::run_one(models, plan, run, physics, dimensions, [&](const scene::Model& model) {
      StopCheck check(stop);
      sim::StepObserver* observers[] = {&check};
      return sim::run(model, observers);
    });
  }, [&] { return stop.stopped() || engines_stopping(); });
  std::vector<sw::Record> records;
  for (std::int64_t run = 0; run < plan.runs; ++run) {
    auto rec = pool.take(run, while_waiting);
    if (!rec) {
      if (stop.stopped()) throw Stopped();
      stop_if_exiting();
      throw std::runtime_error("sweep: " + pool.failure());
    }
    out.csv += rec->row;
    records.push_back(std::move(*rec));
  }
  out.summary = sw::summary_csv(plan, records);
  return out;
}

// a table's columns as [(name, type)], the type as the reference names it ("step", "number", ...)
py::list column_types(const io::OutputDoc& doc) {
  py::list out;
  for (const io::FieldDoc& f : doc.fields)
    out.append(py::make_tuple(std::string(f.name), std::string(io::to_string(f.type))));
  return out;
}

}  // namespace

void bind_sweep(py::module_& m) {
  m.def(
      "sweep_columns",
      [] { return py::make_tuple(column_types(app::sweep::csv_doc()), column_types(app::sweep::summary_doc())); },
      "the sweep CSV's and its summary's columns as [(name, type)] (src/app/sweep/record.cpp, summary.cpp; `KEY`: "
      "the varied keys), from which vipro.sweep types its arrays");
  m.def(
      "sweep_csv",
      [](const std::string& source, const std::vector<std::string>& overrides, const std::vector<std::string>& vary,
         int jobs, StopToken& stop) {
        if (jobs < 1 || jobs > 4096)  // as vipro sweep --jobs
          throw std::invalid_argument("sweep: jobs = " + std::to_string(jobs) + ": expected 1 to 4096 threads");
        // the planning, the validation of every value and the pool, Ctrl-C checked throughout
        const SweepText t = interruptible(stop, [&](CallStop& call) {
          return sweep_text(source, overrides, vary, jobs, stop, [&] { call.check_signals(); });
        });
        return py::make_tuple(t.csv, t.summary);
      },
      py::arg("source"), py::arg("overrides"), py::arg("vary"), py::arg("jobs"), py::arg("stop"),
      "vipro sweep's CSV and summary CSV, as text (vipro.sweep parses them); Ctrl-C raises KeyboardInterrupt "
      "once every run has stopped");
}

}  // namespace vipro::python
