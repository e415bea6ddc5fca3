// [protocol] own_term: with event-triggered sending the neighbor law's own term is x_i(k) (state,
// the default) or x̂_i(k), the agent's last broadcast (broadcast). On an undirected graph the
// updates of the broadcast form sum to zero at d = 0, so the mean stays x(0)'s; the state form's
// drift by what the neighbours have not heard. The full law's own term is x̂_i(k - d) under the
// uniform delay either way, and its updates sum to zero at every d.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include "vipro/core/consensus.hpp"

using namespace vipro::core;

namespace {

// a star and a path joined: degrees 1 to 5, so a mean kept is not a regular graph's symmetry
Graph uneven() {
  const std::vector<Edge> edges = {{0, 1}, {0, 2}, {0, 3}, {0, 4}, {4, 5}, {5, 6}, {6, 7}, {2, 7}, {0, 6}};
  return Graph::from_edges(8, edges, false, Topology::custom);
}

ConsensusDef events(UpdateRule rule, std::int32_t d, OwnTerm own, double gain = 0.05) {
  ConsensusDef def;
  def.graph = uneven();
  def.delay = d;
  def.rule = rule;
  def.gain.mode = GainMode::constant;
  def.gain.value = gain;
  def.initial = {-5.0, 3.0, 1.5, 4.0, -2.0, 0.5, 2.5, -1.0};
  def.protocol.trigger = Trigger::event;
  def.protocol.threshold = 0.002;
  def.protocol.threshold_decay_start = 0.05;
  def.protocol.threshold_decay_rate = 0.03;
  def.protocol.own_term = own;
  return def;
}

double mean(std::span<const double> x) {
  double s = 0.0;
  for (double v : x) s += v;
  return s / static_cast<double>(x.size());
}

// the largest |mean x(k) - mean x(0)| over `steps` steps
double worst_drift(const ConsensusDef& def, int steps) {
  const Consensus model(def);
  ConsensusState s(model);
  const double m0 = mean(s.x(0));
  double worst = 0.0;
  for (int k = 0; k < steps; ++k) {
    step(model, s);
    REQUIRE(s.finite());
    worst = std::fmax(worst, std::fabs(mean(s.x(0)) - m0));
  }
  return worst;
}

}  // namespace

TEST_CASE("own_term = broadcast keeps the mean where the updates sum to zero, state drifts", "[core][protocol]") {
  // the neighbor law at d = 0
  CHECK(worst_drift(events(UpdateRule::neighbor, 0, OwnTerm::broadcast), 3000) <= 1e-12);
  CHECK(worst_drift(events(UpdateRule::neighbor, 0, OwnTerm::state), 3000) > 1e-4);  // the default's drift
  // the full law at every d, either own term
  for (std::int32_t d : {0, 1, 7})
    for (OwnTerm own : {OwnTerm::state, OwnTerm::broadcast}) {
      INFO("d = " << d << ", own_term " << (own == OwnTerm::state ? "state" : "broadcast"));
      CHECK(worst_drift(events(UpdateRule::full, d, own, 0.02), 3000) <= 1e-12);
    }
}

TEST_CASE("own_term = broadcast, neighbor law, d > 0: the sums' delayed invariant holds", "[core][protocol]") {
  // Σ_i u_i(k) = Σ_j deg_j (x̂_j(k - d) - x̂_j(k)), which telescopes: N mean x(k) + a Σ_{m=k-d}^{k-1}
  // Σ_j deg_j x̂_j(m) stays N mean x(0) + a d Σ_j deg_j x_j(0). x̂ is replayed from who broadcast.
  const std::int32_t d = 7;
  const ConsensusDef def = events(UpdateRule::neighbor, d, OwnTerm::broadcast);
  const Consensus model(def);
  ConsensusState s(model);
  const std::int32_t n = model.agents();
  std::vector<double> degree(static_cast<std::size_t>(n));
  for (std::int32_t i = 0; i < n; ++i) degree[static_cast<std::size_t>(i)] = static_cast<double>(model.graph().neighbours(i).size());
  std::vector<double> hat(s.x(0).begin(), s.x(0).end());
  std::vector<double> weighted;  // Σ_j deg_j x̂_j(m) for m = 0, 1, ...
  auto note = [&] {
    double w = 0.0;
    for (std::int32_t j = 0; j < n; ++j) {
      const auto u = static_cast<std::size_t>(j);
      if (s.broadcast_now()[u]) hat[u] = s.x(0)[u];
      w += degree[u] * hat[u];
    }
    weighted.push_back(w);
  };
  note();
  const double a = def.gain.value;
  const double start = n * mean(s.x(0)) + a * d * weighted[0];
  double worst = 0.0;
  for (int k = 1; k <= 3000; ++k) {
    step(model, s);
    note();
    double window = 0.0;
    for (int m = k - d; m < k; ++m) window += weighted[static_cast<std::size_t>(m < 0 ? 0 : m)];
    worst = std::fmax(worst, std::fabs(n * mean(s.x(0)) + a * window - start));
  }
  CHECK(worst <= 1e-11);
}

TEST_CASE("own_term = broadcast: the neighbor law's bits against a plain loop on the ring", "[core][protocol]") {
  ConsensusDef def = events(UpdateRule::neighbor, 5, OwnTerm::broadcast, 0.1);
  def.graph = Graph::ring(6);
  def.initial = {-5.0, 3.0, 1.5, 4.0, -2.0, 0.5};
  const ProtocolDef& p = def.protocol;
  std::vector<std::vector<double>> x{def.initial}, hat{def.initial};
  const int steps = 500;
  for (int k = 0; k < steps; ++k) {
    const std::vector<double>& heard = hat[static_cast<std::size_t>(std::max(0, k - def.delay))];
    const std::vector<double>& own = hat.back();
    std::vector<double> next(6);
    for (std::size_t i = 0; i < 6; ++i) {
      const double o = own[i];
      next[i] = x.back()[i] + def.gain.value * ((heard[(i + 5) % 6] - o) + (heard[(i + 1) % 6] - o));
    }
    const double limit = p.threshold + p.threshold_decay_start * std::exp(-p.threshold_decay_rate * (k + 1));
    std::vector<double> last = hat.back();
    for (std::size_t i = 0; i < 6; ++i)
      if (std::fabs(next[i] - last[i]) > limit) last[i] = next[i];
    x.push_back(next);
    hat.push_back(last);
  }
  const Consensus model(def);
  ConsensusState s(model);
  for (int k = 0; k <= steps; ++k) {
    INFO("step " << k);
    REQUIRE(std::memcmp(s.x(0).data(), x[static_cast<std::size_t>(k)].data(), 6 * sizeof(double)) == 0);
    if (k < steps) step(model, s);
  }
}

TEST_CASE("own_term = broadcast, second order, d = 0: the mean velocity is kept", "[core][protocol]") {
  ConsensusDef def = events(UpdateRule::neighbor, 0, OwnTerm::broadcast, 0.05);
  def.protocol.law = Law::second_order;
  def.protocol.dt = 0.5;
  def.protocol.damping = 2.0;
  def.initial_velocity = {0.1, -0.2, 0.0, 0.3, 0.0, -0.1, 0.2, 0.05};
  const Consensus model(def);
  ConsensusState s(model);
  const double v0 = mean(s.velocity(0));
  double worst = 0.0;
  for (int k = 0; k < 2000; ++k) {
    step(model, s);
    REQUIRE(s.finite());
    worst = std::fmax(worst, std::fabs(mean(s.velocity(0)) - v0));
  }
  CHECK(worst <= 1e-12);
}

TEST_CASE("own_term = broadcast is refused on a per-link network", "[core][protocol]") {
  ConsensusDef def = events(UpdateRule::neighbor, 3, OwnTerm::broadcast);
  def.network.loss_model = LossModel::bernoulli;
  def.network.loss = 0.1;
  CHECK_THROWS_WITH(Consensus(def), Catch::Contains("uniform delay only"));
}
