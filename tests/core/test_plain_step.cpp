// The plain step (core::step_plain, what step() takes for a first-order law on the uniform delay
// with nothing else) against the general one (step_rows then prepare_next), bit for bit.
#include <catch2/catch.hpp>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "vipro/core/consensus.hpp"
#include "vipro/core/rng.hpp"

using namespace vipro::core;

namespace {

ConsensusDef def_of(Graph g, std::int32_t d, UpdateRule rule, GainMode mode, std::int32_t dims, double gain) {
  ConsensusDef def;
  const std::int32_t n = g.agents();
  def.graph = std::move(g);
  def.delay = d;
  def.rule = rule;
  def.gain.mode = mode;
  def.gain.value = gain;
  def.dimensions = dims;
  def.initial.resize(static_cast<std::size_t>(n) * static_cast<std::size_t>(dims));
  NumpyRandom(static_cast<std::uint32_t>(n * 131 + d)).uniform(-5.0, 5.0, def.initial);
  return def;
}

bool same_bits(std::span<const double> a, std::span<const double> b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}
bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// every row, δ, a(k) and the finite flag of `steps` steps, both ways
void check_both_ways(const ConsensusDef& def, int steps) {
  const Consensus model(def);
  ConsensusState plain(model), general(model);
  for (int k = 0; k < steps; ++k) {
    step_plain(model, plain);
    step_rows(model, general);
    general.prepare_next(model);
    CAPTURE(k);
    REQUIRE(plain.step() == general.step());
    REQUIRE(plain.finite() == general.finite());
    REQUIRE(same_bits(plain.disagreement(), general.disagreement()));
    REQUIRE(same_bits(plain.gain(), general.gain()));
    for (std::int32_t c = 0; c < model.dimensions(); ++c) {
      REQUIRE(same_bits(plain.x(c), general.x(c)));
      REQUIRE(same_bits(plain.delayed(c), general.delayed(c)));
    }
  }
}

}  // namespace

TEST_CASE("plain step: the ring's small and vector sizes, both laws, both gains, 1-D and 2-D, bit for bit", "[consensus]") {
  for (std::int32_t n : {3, 6, 9, 17, 40})
    for (std::int32_t d : {0, 1, 7, 50})
      for (UpdateRule rule : {UpdateRule::neighbor, UpdateRule::full})
        for (GainMode mode : {GainMode::constant, GainMode::adaptive})
          for (std::int32_t dims : {1, 2}) {
            CAPTURE(n, d, rule == UpdateRule::full, mode == GainMode::adaptive, dims);
            check_both_ways(def_of(Graph::ring(n), d, rule, mode, dims, 0.12), 120);
          }
}

TEST_CASE("plain step: CSR graphs (complete, star, path) bit for bit", "[consensus]") {
  for (Graph g : {Graph::complete(5), Graph::star(7), Graph::path(4)})
    for (std::int32_t d : {0, 3}) {
      CAPTURE(g.agents(), d);
      check_both_ways(def_of(g, d, UpdateRule::neighbor, GainMode::adaptive, 1, 0.1), 80);
    }
}

TEST_CASE("plain step: a diverging run stops at the same step, NaN δ and all", "[consensus]") {
  // the full law at d = 10 with a gain of 0.1 grows without bound (test_consensus's paper runs)
  ConsensusDef def = def_of(Graph::ring(6), 10, UpdateRule::full, GainMode::constant, 1, 0.9);
  const Consensus model(def);
  ConsensusState s(model);
  int steps = 0;
  while (s.finite() && steps < 20000) step_plain(model, s), ++steps;
  REQUIRE_FALSE(s.finite());
  check_both_ways(def, steps + 3);  // and past it: neither moves once it is not finite
}

TEST_CASE("plain step: a state with anything more than the law on the uniform delay is refused", "[consensus]") {
  ConsensusDef saturated = def_of(Graph::ring(6), 5, UpdateRule::neighbor, GainMode::constant, 1, 0.12);
  saturated.protocol.max_step = 0.01;
  ConsensusDef local = def_of(Graph::ring(6), 5, UpdateRule::neighbor, GainMode::local, 1, 0.12);
  ConsensusDef lossy = def_of(Graph::ring(6), 5, UpdateRule::neighbor, GainMode::constant, 1, 0.12);
  lossy.network.loss_model = LossModel::bernoulli;
  lossy.network.loss = 0.1;
  for (const ConsensusDef* def : {&saturated, &local, &lossy}) {
    const Consensus model(*def);
    ConsensusState s(model);
    CHECK_THROWS_AS(step_plain(model, s), std::logic_error);
    step(model, s);  // step() takes the general path for it
    CHECK(s.step() == 1);
  }
}
