#include "python_law.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace vipro::python {

namespace {

// n doubles in an array numpy owns, read-only
py::array read_only_copy(const double* values, py::ssize_t n) {
  py::array_t<double> a(n);
  std::copy(values, values + n, a.mutable_data());
  make_read_only(a);
  return a;
}

// numpy's spelling of a shape: (), (3,), (3, 2)
std::string shape_text(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t d = 0; d < a.ndim(); ++d) s += (d ? ", " : "") + std::to_string(a.shape(d));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

// what a law gave back, for the error: "None", "float of shape ()", "list of shape (3,)", "str"
std::string describe(const py::object& out, const py::array& as_array) {
  if (out.is_none()) return "None";
  const std::string type = py::str(py::type::handle_of(out).attr("__name__"));
  return as_array ? type + " of shape " + shape_text(as_array) : type + ", which is not an array of numbers";
}

class PythonLaw final : public core::Protocol {
 public:
  PythonLaw(py::object f, core::UpdateRule rule, std::int32_t dimensions)
      : Protocol(&kernel), f_(std::move(f)), rule_(rule), dimensions_(dimensions) {}
  ~PythonLaw() override {
    py::gil_scoped_acquire gil;  // the function is a Python object: released with the GIL held
    f_ = py::object();
  }
  core::UpdateRule rule() const override { return rule_; }
  bool writes_in_place() const override { return false; }  // f may read any x(k - d) after we write

 private:
  static core::RowRange kernel(const Protocol& self, const core::Graph& g, const core::Delivered& in, double* next) {
    const auto& law = static_cast<const PythonLaw&>(self);
    const std::int64_t k = law.calls_ / law.dimensions_;  // one call per coordinate and step
    ++law.calls_;
    const auto n = static_cast<py::ssize_t>(g.agents());
    py::gil_scoped_acquire gil;
    // copies, not views of the delay history: f may keep them past the step and past the run
    const py::array x = read_only_copy(in.current, n), held = read_only_copy(in.delayed, n);
    py::object out = law.f_(k, x, held, in.gain);
    refuse_unreal(out, k);
    const auto result = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(out);
    if (!result || result.ndim() != 1 || result.shape(0) != n)
      throw std::invalid_argument("the Python law returned " + describe(out, result) + " at step " + std::to_string(k) +
                                  "; expected one value per agent, an array of shape (" + std::to_string(n) + ",)");
    const double* r = result.data();
    core::RowRange range{r[0], r[0], true};
    for (py::ssize_t i = 0; i < n; ++i) {
      next[i] = r[i];
      range.lo = r[i] < range.lo ? r[i] : range.lo;
      range.hi = r[i] > range.hi ? r[i] : range.hi;
      range.finite = range.finite && std::isfinite(r[i]);
    }
    return range;
  }

  // complex values would lose their imaginary part in the cast, None or text in an object array
  // would fail inside it: each is said as what it is
  // (what is no array and would make one of objects, None or a dict, is described by the caller)
  static void refuse_unreal(const py::object& out, std::int64_t k) {
    const bool array = py::isinstance<py::array>(out);
    const py::array as_returned = py::array::ensure(out);
    if (!as_returned) return;
    const char kind = as_returned.dtype().kind();
    if (kind == 'b' || kind == 'i' || kind == 'u' || kind == 'f' || (!array && kind != 'c')) return;
    throw std::invalid_argument("the Python law returned an array of dtype " + py::str(as_returned.dtype()).cast<std::string>() +
                                " at step " + std::to_string(k) + "; expected real numbers (float or int), one per agent");
  }

  py::object f_;
  core::UpdateRule rule_;
  std::int32_t dimensions_;
  mutable std::int64_t calls_ = 0;  // a model's law serves one run (vipro.run builds a model per call)
};

}  // namespace

core::LawFactory python_law(py::object f, core::UpdateRule rule, std::int32_t dimensions) {
  // the factory lives in the model, which may be copied and freed where the GIL is not held
  std::shared_ptr<py::object> shared(new py::object(std::move(f)), [](py::object* o) {
    py::gil_scoped_acquire gil;
    delete o;
  });
  return [shared, rule, dimensions](const core::Graph&, const core::ProtocolInputs& in) -> std::unique_ptr<const core::Protocol> {
    if (in.per_link)
      throw std::invalid_argument("a Python law reads the uniform delay's x(k - d): not a per-link network (loss, "
                                  "jitter, per-link delays, radio, link_timeout)");
    if (in.per_agent_gain) throw std::invalid_argument("a Python law gets one gain a(k): not a local or age gain");
    py::gil_scoped_acquire gil;
    return std::make_unique<PythonLaw>(*shared, rule, dimensions);
  };
}

std::shared_ptr<const scene::Model> model_for(const Scene& scene, const py::object& law, bool adjustable_loss) {
  if (law.is_none() && !adjustable_loss) return scene.model;
  auto m = std::make_shared<scene::Model>(*scene.model);
  core::ConsensusDef def = m->consensus.def();
  if (!law.is_none()) {
    if (def.protocol.order() != 1) throw std::invalid_argument("a Python law is first order: not protocol.law = \"second-order\"");
    def.law = python_law(law, def.rule, def.dimensions);
  }
  if (adjustable_loss) {
    if (def.graph.topology() == core::Topology::disk)
      throw std::invalid_argument("adjustable_loss: a disk's links come and go; use a fixed topology");
    def.network.loss_adjustable = true;  // the per-link machinery, with the same bits as the uniform delay
  }
  m->consensus = core::Consensus(std::move(def));
  return m;
}

}  // namespace vipro::python
