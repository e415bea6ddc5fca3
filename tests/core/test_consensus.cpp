#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <utility>
#include <vector>

#include "vipro/core/consensus.hpp"
#include "vipro/core/rng.hpp"

using namespace vipro::core;

namespace {

std::vector<double> paper_initial() {
  std::vector<double> x(6);
  NumpyRandom(302).uniform(-5.0, 5.0, x);
  return x;
}

ConsensusDef paper(std::int32_t d, GainMode mode) {
  ConsensusDef def;
  def.graph = Graph::ring(6);
  def.delay = d;
  def.gain.mode = mode;
  def.initial = paper_initial();
  return def;
}

std::vector<double> run(const ConsensusDef& def, int steps) {
  const Consensus model(def);
  ConsensusState s(model);
  for (int k = 0; k < steps; ++k) step(model, s);
  std::vector<double> out;
  for (std::int32_t c = 0; c < model.dimensions(); ++c) out.insert(out.end(), s.x(c).begin(), s.x(c).end());
  return out;
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

}  // namespace

// x(2000) of the paper's runs, as numpy computes them (same equation, same summation order).
TEST_CASE("the paper's runs end where numpy's reference implementation ends, bit for bit", "[consensus]") {
  CHECK(run(paper(50, GainMode::adaptive), 2000) ==
        std::vector<double>{0.9242627822761692, 0.9242541043147854, 0.9242627794643938,
                            0.9242540970537111, 0.9242627750150882, 0.9242540998654456});
  CHECK(run(paper(70, GainMode::adaptive), 2000) ==
        std::vector<double>{0.9323369977650895, 0.9161800837304909, 0.9323369195684311,
                            0.9161798814738072, 0.9323367955473133, 0.9161799599044618});
  CHECK(run(paper(20, GainMode::constant), 2000) ==
        std::vector<double>{0.9240776720928915, 0.9244392072369733, 0.9240776720928915,
                            0.9244392072369733, 0.9240776720928915, 0.9244392072369733});
  ConsensusDef full = paper(10, GainMode::constant);
  full.rule = UpdateRule::full;
  full.gain.value = 0.1;
  CHECK(run(full, 500) == std::vector<double>{-122184664341589.19, 122233150022579.69,
                                              -122263987561413.78, 122246339419262.72,
                                              -122197853738272.06, 122167016199438.22});
}

TEST_CASE("the ring fast path and the generic CSR kernel agree bit for bit", "[consensus]") {
  std::vector<Edge> edges;
  for (std::int32_t i = 0; i < 37; ++i) edges.push_back({(i + 1) % 37, i, 1.0});
  for (UpdateRule rule : {UpdateRule::neighbor, UpdateRule::full})
    for (std::int32_t d : {0, 3, 17}) {
      ConsensusDef fast;
      fast.graph = Graph::ring(37);
      fast.delay = d;
      fast.rule = rule;
      fast.gain = GainDef{GainMode::adaptive, 0.1, 0.01, rule == UpdateRule::full ? 0.02 : 0.12};
      fast.initial.resize(37);
      NumpyRandom(3).uniform(-1.0, 1.0, fast.initial);
      ConsensusDef generic = fast;
      generic.graph = Graph::from_edges(37, edges, false, Topology::custom);
      REQUIRE(generic.graph.topology() == Topology::custom);
      CHECK(same_bits(run(fast, 700), run(generic, 700)));
    }
}

TEST_CASE("while k < d every agent hears x(0), afterwards x(k - d)", "[consensus]") {
  const Consensus model(paper(3, GainMode::constant));
  ConsensusState s(model);
  const std::vector<double> x0(s.x(0).begin(), s.x(0).end());
  std::vector<std::vector<double>> rows{x0};
  for (int k = 0; k < 10; ++k) {
    const std::vector<double> held(s.delayed(0).begin(), s.delayed(0).end());
    CHECK(held == (k < 3 ? x0 : rows[static_cast<std::size_t>(k - 3)]));
    step(model, s);
    rows.emplace_back(s.x(0).begin(), s.x(0).end());
  }
  CHECK(s.step() == 10);
  // d + 1 rows and x(0), each of N doubles rounded up to a 64-byte line plus 8 of padding (16 for
  // N = 6), whatever the step count
  CHECK(model.history_bytes() == (4 + 1) * 16 * 8);
}

TEST_CASE("two coordinates run the same protocol independently under a constant gain", "[consensus]") {
  std::vector<double> xs(8), ys(8);
  NumpyRandom(1).uniform(-2.0, 2.0, xs);
  NumpyRandom(2).uniform(0.0, 9.0, ys);
  ConsensusDef one;
  one.graph = Graph::grid(2, 4);
  one.delay = 6;
  one.gain = GainDef{GainMode::constant, 0.1, 0.02, 0.12};
  ConsensusDef two = one;
  two.dimensions = 2;
  for (std::size_t i = 0; i < 8; ++i) two.initial.insert(two.initial.end(), {xs[i], ys[i]});
  one.initial = xs;
  const auto rx = run(one, 300);
  one.initial = ys;
  const auto ry = run(one, 300);
  const auto both = run(two, 300);
  CHECK(same_bits({both.begin(), both.begin() + 8}, rx));
  CHECK(same_bits({both.begin() + 8, both.end()}, ry));
}

TEST_CASE("δ of a 2-D state is the largest per-coordinate spread", "[consensus]") {
  ConsensusDef def;
  def.graph = Graph::path(3);
  def.dimensions = 2;
  def.initial = {0.0, 10.0, 1.0, 10.5, 3.0, 11.0};  // x spread 3, y spread 1
  const Consensus model(def);
  CHECK(model.initial_disagreement() == 3.0);
}

TEST_CASE("a diverging run stops being finite and then stands still", "[consensus]") {
  ConsensusDef def = paper(10, GainMode::constant);
  def.rule = UpdateRule::full;
  def.gain.value = 0.5;
  const Consensus model(def);
  ConsensusState s(model);
  while (s.finite() && s.step() < 100000) step(model, s);
  REQUIRE_FALSE(s.finite());
  const std::int64_t at = s.step();
  CHECK(at < 100000);
  CHECK(std::isnan(s.disagreement()));
  step(model, s);
  CHECK(s.step() == at);
}

TEST_CASE("a NaN born from finite values in one step is caught", "[consensus]") {
  // Agent 1 (x = 0) hears +8e307 and -8e307 with weight 3: 3 * 8e307 overflows to +inf and -inf,
  // whose sum is NaN. Agents 0 and 2 only nudge each other, so the row's min and max stay finite:
  // the spread alone would miss the NaN.
  const std::vector<Edge> e{{1, 0, 3.0}, {1, 2, 3.0}, {0, 2, 1e-10}, {2, 0, 1e-10}};
  ConsensusDef def;
  def.graph = Graph::from_edges(3, e, true, Topology::custom);
  def.delay = 0;
  def.gain = GainDef{GainMode::constant, 0.1, 0.02, 0.12};
  def.initial = {8e307, 0.0, -8e307};
  const Consensus model(def);
  ConsensusState s(model);
  step(model, s);
  CHECK(std::isnan(s.x(0)[1]));
  CHECK(std::isfinite(s.x(0)[0]));
  CHECK(std::isfinite(s.x(0)[2]));
  CHECK_FALSE(s.finite());
}

TEST_CASE("gain: constant, adaptive, and the already-agreed start", "[consensus]") {
  GainDef g{GainMode::adaptive, 0.12, 0.02, 0.12};
  CHECK(g.at(2.0, 4.0) == Approx(0.07));
  CHECK(g.at(8.0, 4.0) == 0.12);  // E is capped at 1
  CHECK(g.at(0.0, 0.0) == 0.02);  // δ(0) = 0: already in agreement
  g.mode = GainMode::constant;
  CHECK(g.at(2.0, 4.0) == 0.12);
  CHECK_THROWS_WITH((GainDef{GainMode::adaptive, 0.1, 0.2, 0.1}.validate()), Catch::Contains("min"));
  CHECK_THROWS_WITH((GainDef{GainMode::constant, 0.0, 0.2, 0.1}.validate()), Catch::Contains("value"));
  CHECK_THROWS_WITH((GainDef{GainMode::constant, NAN, 0.2, 0.1}.validate()), Catch::Contains("finite"));
}

TEST_CASE("the model validates its definition once", "[consensus]") {
  ConsensusDef def = paper(5, GainMode::adaptive);
  def.initial.pop_back();
  CHECK_THROWS_WITH(Consensus(def), Catch::Contains("expected agents x dimensions = 6"));
  def = paper(5, GainMode::adaptive);
  def.initial[2] = INFINITY;
  CHECK_THROWS_WITH(Consensus(def), Catch::Contains("finite"));
  def = paper(-1, GainMode::adaptive);
  CHECK_THROWS_WITH(Consensus(def), Catch::Contains("delay"));
}

TEST_CASE("a large history's padding reads 0 in every row, on a fresh mapping as on a cleared block", "[consensus]") {
  // the kernels load past the last agent; a large history is a fresh mapping whose padding is
  // not cleared (its pages read 0), a small one is cleared. Twice each: the second may reuse
  // memory the first freed.
  for (const auto& [agents, huge] : {std::pair{300000, true}, std::pair{300000, false}, std::pair{300000, true}, std::pair{1000, true}}) {
    INFO(agents << (huge ? " agents, huge pages" : " agents"));
    std::vector<double> x0(static_cast<std::size_t>(2 * agents), -2.5);
    History h(agents, 2, 6, true, x0, huge);
    for (std::int64_t s = 0; s < h.slots(); ++s)
      for (std::int32_t c = 0; c < 2; ++c) {
        const double* block = h.slot_row(s) + c * h.stride();
        for (std::int64_t i = agents; i < h.stride(); ++i) REQUIRE(block[i] == 0.0);
      }
    CHECK(h.initial()[agents - 1] == -2.5);
    CHECK(h.initial()[h.stride() + agents - 1] == -2.5);
    CHECK(h.row(0)[0] == -2.5);
    // the storage written through, end to end: every page of it is there to use
    double* last = h.row(1);
    last[2 * h.stride() - 1] = 7.0;
    CHECK(h.row(1)[2 * h.stride() - 1] == 7.0);
  }
}
