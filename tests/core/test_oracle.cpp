// Oracle tests that cannot pass by accident.
//
// Alternating start on the ring of 6: x_i(0) = (-1)^i. Both neighbours of i carry the opposite sign,
// so the state stays x_i(k) = (-1)^i y(k) with the scalar recurrences (y(m) = 1 for m < 0: the
// initial-history rule)
//   neighbor rule:  y(k+1) = y(k) - 2 a(k) (y(k) + y(k-d))
//   full rule:      y(k+1) = y(k) - 4 a(k) y(k-d)
// and δ(k) = 2|y(k)|, δ(0) = 2, so the adaptive gain is a(k) = a_min + (a_max - a_min) min(1, |y(k)|).
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <vector>

#include "vipro/core/consensus.hpp"
#include "vipro/core/rng.hpp"

using namespace vipro::core;

namespace {

ConsensusDef ring_def(std::int32_t n, std::int32_t d, UpdateRule rule, GainDef gain, std::vector<double> x0) {
  ConsensusDef def;
  def.graph = Graph::ring(n);
  def.delay = d;
  def.rule = rule;
  def.gain = gain;
  def.initial = std::move(x0);
  return def;
}

std::vector<double> alternating(std::int32_t n) {
  std::vector<double> x(static_cast<std::size_t>(n));
  for (std::int32_t i = 0; i < n; ++i) x[static_cast<std::size_t>(i)] = i % 2 == 0 ? 1.0 : -1.0;
  return x;
}

void check_alternating(std::int32_t d, UpdateRule rule, GainDef gain, int steps) {
  const Consensus model(ring_def(6, d, rule, gain, alternating(6)));
  ConsensusState s(model);
  std::vector<double> y{1.0};  // y[k]
  auto y_at = [&](std::int64_t m) { return m < 0 ? 1.0 : y[static_cast<std::size_t>(m)]; };
  for (int k = 0; k < steps; ++k) {
    const double yk = y_at(k);
    const double a = gain.mode == GainMode::constant
                         ? gain.value
                         : gain.min + (gain.max - gain.min) * std::fmin(1.0, std::fabs(yk));
    REQUIRE(s.gain() == Approx(a).epsilon(1e-12));
    const double next = rule == UpdateRule::neighbor ? yk - 2.0 * a * (yk + y_at(k - d))
                                                     : yk - 4.0 * a * y_at(k - d);
    y.push_back(next);
    step(model, s);
    const double scale = std::fmax(1.0, std::fabs(next));
    for (std::int32_t i = 0; i < 6; ++i) {
      const double expected = (i % 2 == 0 ? 1.0 : -1.0) * next;
      INFO("d = " << d << ", step " << k + 1 << ", agent " << i);
      REQUIRE(std::fabs(s.x(0)[static_cast<std::size_t>(i)] - expected) <= 1e-12 * scale);
    }
    REQUIRE(std::fabs(s.disagreement() - 2.0 * std::fabs(next)) <= 1e-12 * scale);
  }
}

}  // namespace

TEST_CASE("alternating ring, neighbor rule, constant gain follows the scalar recurrence", "[oracle]") {
  for (std::int32_t d : {0, 1, 3, 10, 50, 70})
    check_alternating(d, UpdateRule::neighbor, GainDef{GainMode::constant, 0.12, 0.02, 0.12}, 2000);
}

TEST_CASE("alternating ring, neighbor rule, adaptive gain follows the scalar recurrence", "[oracle]") {
  for (std::int32_t d : {0, 2, 10, 20, 50, 70})
    check_alternating(d, UpdateRule::neighbor, GainDef{GainMode::adaptive, 0.12, 0.02, 0.12}, 2000);
}

TEST_CASE("alternating ring, full rule, constant and adaptive gain", "[oracle]") {
  for (std::int32_t d : {0, 1, 5, 20}) {
    check_alternating(d, UpdateRule::full, GainDef{GainMode::constant, 0.03, 0.02, 0.12}, 600);
    check_alternating(d, UpdateRule::full, GainDef{GainMode::adaptive, 0.12, 0.005, 0.03}, 600);
  }
}

TEST_CASE("the mean is preserved to 1e-12 on regular graphs, with delays", "[oracle]") {
  NumpyRandom rng(9);
  for (std::int32_t d : {0, 5, 30}) {
    for (GainMode mode : {GainMode::constant, GainMode::adaptive}) {
      for (int which = 0; which < 3; ++which) {
        ConsensusDef def;
        def.graph = which == 0 ? Graph::ring(12) : which == 1 ? Graph::complete(7) : Graph::ring(5);
        def.delay = d;
        def.gain = GainDef{mode, which == 1 ? 0.05 : 0.12, 0.02, which == 1 ? 0.05 : 0.12};
        def.initial.resize(static_cast<std::size_t>(def.graph.agents()));
        rng.uniform(-5.0, 5.0, def.initial);
        double m0 = 0.0;
        for (double v : def.initial) m0 += v;
        m0 /= static_cast<double>(def.initial.size());
        const Consensus model(def);
        ConsensusState s(model);
        for (int k = 0; k < 1500; ++k) {
          step(model, s);
          double m = 0.0;
          for (double v : s.x(0)) m += v;
          m /= static_cast<double>(s.x(0).size());
          INFO("graph " << which << ", d = " << d << ", step " << k + 1);
          REQUIRE(std::fabs(m - m0) <= 1e-12);
        }
      }
    }
  }
}

TEST_CASE("the full rule preserves the mean on irregular symmetric graphs", "[oracle]") {
  ConsensusDef def;
  def.graph = Graph::star(6);
  def.delay = 3;
  def.rule = UpdateRule::full;
  def.gain = GainDef{GainMode::constant, 0.05, 0.02, 0.12};
  def.initial = {4.0, -1.0, 2.5, 0.0, 3.0, -2.0};
  const double m0 = 6.5 / 6.0;
  const Consensus model(def);
  ConsensusState s(model);
  for (int k = 0; k < 800; ++k) {
    step(model, s);
    double m = 0.0;
    for (double v : s.x(0)) m += v;
    REQUIRE(std::fabs(m / 6.0 - m0) <= 1e-12);
  }
}

// On an irregular graph the neighbor rule with delay d does not preserve the mean. From
// 1ᵀx(k+1) - 1ᵀx(k) = -a dᵀ(x(k) - x(k-d)) (d_i the degrees), summing over k telescopes; with
// x(m) = x(0) for m < 0 and x(k) -> c 1, the limit is
//   c = (1ᵀx(0) + a d dᵀx(0)) / (N + a d Σ_i d_i).
TEST_CASE("a path graph with delay agrees on the value the telescoped sum predicts", "[oracle]") {
  const std::int32_t d = 4;
  const double a = 0.1;
  ConsensusDef def;
  def.graph = Graph::path(5);
  def.delay = d;
  def.gain = GainDef{GainMode::constant, a, 0.02, 0.12};
  def.initial = {5.0, -3.0, 1.0, 0.5, 2.0};
  double sum = 0.0, weighted = 0.0, degrees = 0.0;
  for (std::int32_t i = 0; i < 5; ++i) {
    sum += def.initial[static_cast<std::size_t>(i)];
    weighted += def.graph.degree(i) * def.initial[static_cast<std::size_t>(i)];
    degrees += def.graph.degree(i);
  }
  const double c = (sum + a * d * weighted) / (5.0 + a * d * degrees);
  const double mean = sum / 5.0;
  REQUIRE(std::fabs(c - mean) > 0.05);  // the case is only interesting if the two differ
  const Consensus model(def);
  ConsensusState s(model);
  for (int k = 0; k < 20000; ++k) step(model, s);
  for (double v : s.x(0)) CHECK(v == Approx(c).margin(1e-10));
}

TEST_CASE("gains at the convexity bound 1/deg keep every state in the initial range", "[oracle][limits]") {
  for (int which = 0; which < 2; ++which)
    for (std::int32_t d : {0, 3, 40}) {
      ConsensusDef def;
      def.graph = which == 0 ? Graph::ring(9) : Graph::grid(3, 5);
      def.delay = d;
      def.gain = GainDef{GainMode::constant, 1.0 / def.graph.max_degree(), 0.02, 0.12};
      def.initial.resize(static_cast<std::size_t>(def.graph.agents()));
      NumpyRandom(21).uniform(-1e300, 1e300, def.initial);  // and states at the documented extreme
      const double lo = *std::min_element(def.initial.begin(), def.initial.end());
      const double hi = *std::max_element(def.initial.begin(), def.initial.end());
      const Consensus model(def);
      ConsensusState s(model);
      for (int k = 0; k < 3000; ++k) {
        step(model, s);
        REQUIRE(s.finite());
        for (double v : s.x(0)) {
          REQUIRE(v >= lo);
          REQUIRE(v <= hi);
        }
      }
    }
}
