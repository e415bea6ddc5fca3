// A law defined here, in the test file alone (docs/extending.md shows it step by step): the
// neighbor law relaxed by a factor ρ,
//   x_i(k+1) = x_i(k) + ρ a(k) Σ_j a_ij (x_j(k-d) - x_i(k)),
// run through a whole scene. With ρ = 1/2 (exact in binary) it must give the bits of the built-in
// law at half the gain, and it must be refused where it does not apply (a per-link network).
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <memory>
#include <vector>

#include "vipro/core/consensus.hpp"
#include "vipro/sim/simulation.hpp"

using namespace vipro;

namespace {

class RelaxedNeighbor final : public core::Protocol {
 public:
  explicit RelaxedNeighbor(double rho) : Protocol(&kernel), rho_(rho) {}
  core::UpdateRule rule() const override { return core::UpdateRule::neighbor; }
  bool writes_in_place() const override { return false; }  // it reads x(k - d) after writing x(k+1)

 private:
  static core::RowRange kernel(const Protocol& self, const core::Graph& g, const core::Delivered& in, double* next) {
    const double rho = static_cast<const RelaxedNeighbor&>(self).rho_;
    core::RowRange r{in.current[0], in.current[0], true};
    for (std::int32_t i = 0; i < g.agents(); ++i) {
      const auto nb = g.neighbours(i);
      const auto w = g.weights(i);
      const double c = in.current[i];
      double v = c;
      if (!nb.empty()) {
        double acc = w[0] * (in.delayed[nb[0]] - c);
        for (std::size_t k = 1; k < nb.size(); ++k) acc += w[k] * (in.delayed[nb[k]] - c);
        v = c + (rho * in.gain) * acc;
      }
      next[i] = v;
      r.lo = std::fmin(r.lo, v), r.hi = std::fmax(r.hi, v);
      r.finite = r.finite && std::isfinite(v);
    }
    return r;
  }
  double rho_;
};

core::LawFactory relaxed(double rho) {
  return [rho](const core::Graph&, const core::ProtocolInputs& in) -> std::unique_ptr<const core::Protocol> {
    if (in.per_link || in.per_agent_gain) throw std::invalid_argument("the relaxed law reads the uniform delay and one gain");
    return std::make_unique<RelaxedNeighbor>(rho);
  };
}

struct Bits final : sim::StepObserver {
  std::vector<std::uint64_t> bits;
  void on_step(const sim::StepView& v) override {
    for (double x : v.consensus.x(0)) {
      std::uint64_t b;
      std::memcpy(&b, &x, sizeof b);
      bits.push_back(b);
    }
  }
};

std::vector<std::uint64_t> run_bits(const scene::Model& m) {
  Bits b;
  sim::StepObserver* o[] = {&b};
  sim::run(m, o);
  return b.bits;
}

// the scene with its consensus rebuilt around a law of one's own
scene::Model with_law(scene::Model m, core::LawFactory law) {
  core::ConsensusDef def = m.consensus.def();
  def.law = std::move(law);
  m.consensus = core::Consensus(std::move(def));
  return m;
}

}  // namespace

TEST_CASE("a law defined in a test runs a whole scene: half the gain, the built-in law's bits", "[sim][protocol]") {
  const std::vector<std::string> sets = {"render.enabled=false", "gain.mode=\"constant\""};
  scene::Model base = scene::load_file(VIPRO_SOURCE_DIR "/scenes/paper/02-constant-d10.toml", sets);
  std::vector<std::string> half = sets;
  half.push_back("gain.value=0.06");
  const scene::Model builtin = scene::load_file(VIPRO_SOURCE_DIR "/scenes/paper/02-constant-d10.toml", half);
  const auto mine = run_bits(with_law(base, relaxed(0.5)));
  CHECK(mine == run_bits(builtin));
  CHECK(mine != run_bits(base));  // and not the full gain's
  // its factory refuses what it does not read
  core::ConsensusDef lossy = base.consensus.def();
  lossy.network.loss_model = core::LossModel::bernoulli;
  lossy.network.loss = 0.1;
  lossy.law = relaxed(0.5);
  CHECK_THROWS_WITH(core::Consensus(lossy), Catch::Contains("uniform delay"));
}
