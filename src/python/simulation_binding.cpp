// vipro.Simulation: a run driven a step at a time (sim::Stepper), with zero-copy read-only views
// of the state. A view points into the delay history: it shows the row it was taken at until that
// row's slot is reused (d + 1 steps later), and it keeps the simulation alive, so it never dangles.
// One Simulation used from several threads is serialised: step() runs with the GIL released, so
// every method takes the simulation's mutex first (releasing the GIL while it waits for it, since
// a step in progress may need the GIL for the law or for Ctrl-C).
#include <atomic>
#include <functional>
#include <mutex>
#include <optional>
#include <thread>

#include "bindings.hpp"
#include "engine_calls.hpp"
#include "interrupt.hpp"
#include "python_law.hpp"
#include "vipro/io/writers.hpp"
#include "vipro/metrics/metrics.hpp"

namespace vipro::python {

namespace {

class Simulation {
 public:
  Simulation(const Scene& scene, py::object law, bool adjustable_loss) : checks_(py::none(), scene.model->steps) {
    model_ = model_for(scene, law, adjustable_loss);
    sim::StepObserver* observers[] = {&checks_};
    stepper_.emplace(*model_, observers);
  }

  // n steps, or fewer when the run ends; returns how many were taken
  std::int64_t step(std::int64_t n) {
    if (n < 0) throw std::invalid_argument("step(n): n must be >= 0");
    std::int64_t done = 0;
    refuse_from_own_step();
    EngineCall call;
    py::gil_scoped_release unlocked;
    const std::lock_guard lock(busy_);
    stepping_ = std::this_thread::get_id();
    struct Done {
      std::atomic<std::thread::id>& who;
      ~Done() { who = std::thread::id(); }
    } done_stepping{stepping_};
    while (done < n && stepper_->advance()) ++done;
    return done;
  }

  // the simulation to oneself, with the GIL held (taken again if it had to wait for a step)
  std::unique_lock<std::mutex> hold() const {
    refuse_from_own_step();
    std::unique_lock lock(busy_, std::try_to_lock);
    if (!lock) {
      py::gil_scoped_release unlocked;
      lock.lock();
    }
    return lock;
  }

  // a coordinate-major block of rows as (N,) or (N, D): strided over the history's blocks
  py::array view(const std::function<std::span<const double>(std::int32_t)>& row, py::handle owner) const {
    const std::int32_t d = model_->consensus.dimensions();
    const auto n = static_cast<py::ssize_t>(model_->consensus.agents());
    const double* first = row(0).data();
    py::array a = d == 1 ? py::array(py::dtype::of<double>(), {n}, {}, first, owner)
                         : py::array(py::dtype::of<double>(), {n, static_cast<py::ssize_t>(d)},
                                     {static_cast<py::ssize_t>(sizeof(double)),
                                      static_cast<py::ssize_t>((row(1).data() - first) * static_cast<std::ptrdiff_t>(sizeof(double)))},
                                     first, owner);
    make_read_only(a);
    return a;
  }

  const sim::Stepper& stepper() const { return *stepper_; }
  sim::Stepper& stepper() { return *stepper_; }
  const scene::Model& model() const { return *model_; }

 private:
  std::shared_ptr<const scene::Model> model_;
  PythonChecks checks_;
  std::optional<sim::Stepper> stepper_;
  // a law or progress callback of this simulation's own step would wait for itself forever
  void refuse_from_own_step() const {
    if (stepping_ == std::this_thread::get_id())
      throw std::runtime_error("Simulation: used from inside its own step (its law); read the law's arguments instead");
  }

  mutable std::mutex busy_;  // held by step() and by every method that reads or changes the stepper
  std::atomic<std::thread::id> stepping_{};  // the thread inside step(), if any
};

}  // namespace

void bind_simulation(py::module_& m) {
  py::class_<Simulation>(m, "Simulation")
      .def(py::init<const Scene&, py::object, bool>(), py::arg("scene"), py::arg("law") = py::none(),
           py::arg("adjustable_loss") = false)
      .def("step", &Simulation::step, py::arg("n") = 1)
      .def_property_readonly("k", [](const Simulation& s) {
        const auto lock = s.hold();
        return s.stepper().step();
      })
      .def_property_readonly("finished", [](const Simulation& s) {
        const auto lock = s.hold();
        return s.stepper().finished();
      })
      .def_property_readonly("state", [](py::object self) {
        const auto& s = self.cast<const Simulation&>();
        const auto lock = s.hold();
        return s.view([&](std::int32_t c) { return s.stepper().state().x(c); }, self);
      })
      .def_property_readonly("velocity", [](py::object self) -> py::object {
        const auto& s = self.cast<const Simulation&>();
        const auto lock = s.hold();
        if (s.model().consensus.order() != 2) return py::none();
        return s.view([&](std::int32_t c) { return s.stepper().state().velocity(c); }, self);
      })
      .def_property_readonly("delayed", [](py::object self) -> py::object {
        const auto& s = self.cast<const Simulation&>();
        const auto lock = s.hold();
        if (s.model().consensus.def().network.active()) return py::none();  // each link holds its own
        return s.view([&](std::int32_t c) { return s.stepper().state().delayed(c); }, self);
      })
      .def_property_readonly("gain", [](const Simulation& s) {
        const auto lock = s.hold();
        return s.stepper().state().gain();
      })
      .def_property_readonly("disagreement", [](const Simulation& s) {
        const auto lock = s.hold();
        return s.stepper().state().disagreement();
      })
      .def_property_readonly("robots", [](const Simulation& s) -> py::object {
        const auto lock = s.hold();
        const auto robots = s.stepper().robots();
        if (robots.empty()) return py::none();
        std::vector<double> x, y, theta, v, omega, tx, ty;
        for (const physics::RobotSample& r : robots) {
          x.push_back(r.pose.x), y.push_back(r.pose.y), theta.push_back(r.pose.theta);
          v.push_back(r.v), omega.push_back(r.omega), tx.push_back(r.target.x), ty.push_back(r.target.y);
        }
        const auto n = static_cast<py::ssize_t>(robots.size());
        py::dict d;  // the fields and order of Result.robots, one value per robot
        d["x"] = adopt(std::move(x), {n});
        d["y"] = adopt(std::move(y), {n});
        d["theta"] = adopt(std::move(theta), {n});
        d["v"] = adopt(std::move(v), {n});
        d["omega"] = adopt(std::move(omega), {n});
        d["target_x"] = adopt(std::move(tx), {n});
        d["target_y"] = adopt(std::move(ty), {n});
        return d;
      })
      .def("set_state",
           [](Simulation& s, py::array_t<double, py::array::c_style | py::array::forcecast> values) {
             const auto lock = s.hold();
             const std::int32_t n = s.model().consensus.agents(), d = s.model().consensus.dimensions();
             if (values.size() != static_cast<py::ssize_t>(n) * d)
               throw std::invalid_argument("set_state: expected " + std::to_string(n) + (d == 1 ? "" : " x 2") +
                                           " values, like Simulation.state");
             std::vector<double> by_coordinate(values.size());
             const double* v = values.data();
             for (std::int32_t i = 0; i < n; ++i)
               for (std::int32_t c = 0; c < d; ++c)
                 by_coordinate[static_cast<std::size_t>(c) * n + i] = v[static_cast<std::size_t>(i) * d + c];
             s.stepper().set_state(by_coordinate);
           },
           py::arg("values"))
      .def("place_robot",
           [](Simulation& s, std::int32_t i, double x, double y, double theta) {
             const auto lock = s.hold();
             s.stepper().place_robot(i, physics::Pose{x, y, theta});
           },
           py::arg("i"), py::arg("x"), py::arg("y"), py::arg("theta") = 0.0)
      .def("hold_target",
           [](Simulation& s, std::int32_t i, std::optional<std::pair<double, double>> target) {
             const auto lock = s.hold();
             s.stepper().hold_target(i, target ? std::optional<physics::Vec2>(physics::Vec2{target->first, target->second})
                                               : std::nullopt);
           },
           py::arg("i"), py::arg("target"))
      .def("set_link_loss",
           [](Simulation& s, std::int32_t from, std::int32_t to, double rate) {
             const auto lock = s.hold();
             if (!s.model().consensus.def().network.loss_adjustable)
               throw std::logic_error("set_link_loss: make the Simulation with adjustable_loss=True");
             s.stepper().set_link_loss(from, to, rate);
           },
           py::arg("from_"), py::arg("to"), py::arg("rate"))
      .def("metrics_json", [](const Simulation& s) {
        const auto lock = s.hold();
        const metrics::Summary summary = s.stepper().summary();
        return io::metrics_json(s.model(), summary, metrics::judge(s.model().expect, summary).checks);
      });
}

}  // namespace vipro::python
