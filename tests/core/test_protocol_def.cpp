// [protocol]: saturation and a leader, each against a plain loop written here (the same summation
// order as the ring's kernel: (x_{i-1} - x_i) + (x_{i+1} - x_i)), so the bits must agree.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include "vipro/core/consensus.hpp"

using namespace vipro::core;

namespace {

ConsensusDef ring6(std::int32_t d, double gain, ProtocolDef protocol) {
  ConsensusDef def;
  def.graph = Graph::ring(6);
  def.delay = d;
  def.gain.mode = GainMode::constant;
  def.gain.value = gain;
  def.initial = {-5.0, 3.0, 1.5, 4.0, -2.0, 0.5};
  def.protocol = std::move(protocol);
  return def;
}

// the neighbor law on the ring of 6 with saturation and a leader, as a plain loop: rows[k][i]
std::vector<std::vector<double>> plain(const ConsensusDef& def, std::int64_t steps) {
  const ProtocolDef& p = def.protocol;
  std::vector<std::vector<double>> rows{def.initial};
  if (p.led()) rows[0][static_cast<std::size_t>(p.leader)] = p.reference.at(0, 0);
  for (std::int64_t k = 0; k < steps; ++k) {
    const std::vector<double>& x = rows.back();
    const std::vector<double>& old = rows[static_cast<std::size_t>(std::max<std::int64_t>(0, k - def.delay))];
    std::vector<double> next(6);
    for (int i = 0; i < 6; ++i) {
      const double c = x[static_cast<std::size_t>(i)];
      double v = c + def.gain.value * ((old[static_cast<std::size_t>((i + 5) % 6)] - c) + (old[static_cast<std::size_t>((i + 1) % 6)] - c));
      if (p.saturated() && v - c > p.max_step) v = c + p.max_step;
      if (p.saturated() && v - c < -p.max_step) v = c - p.max_step;
      next[static_cast<std::size_t>(i)] = v;
    }
    if (p.led()) next[static_cast<std::size_t>(p.leader)] = p.reference.at(k + 1, 0);
    rows.push_back(next);
  }
  return rows;
}

void same_bits(const ConsensusDef& def, std::int64_t steps) {
  const auto expected = plain(def, steps);
  const Consensus model(def);
  ConsensusState s(model);
  for (std::int64_t k = 0; k <= steps; ++k) {
    INFO("step " << k);
    const auto x = s.x(0);
    REQUIRE(std::memcmp(x.data(), expected[static_cast<std::size_t>(k)].data(), 6 * sizeof(double)) == 0);
    if (k < steps) step(model, s);
  }
}

}  // namespace

TEST_CASE("saturation: each change per step clamped to ±max_step, the law's bits elsewhere", "[core][protocol]") {
  ProtocolDef p;
  p.max_step = 0.05;
  same_bits(ring6(5, 0.12, p), 400);
  // a clamp that binds: early steps move by exactly max_step
  const Consensus model(ring6(0, 0.12, p));
  ConsensusState s(model);
  step(model, s);
  CHECK(s.x(0)[0] == -5.0 + 0.05);  // pulled up from -5 by far more than 0.05
  // a limit the law never reaches leaves every bit as without it
  p.max_step = 1e9;
  ProtocolDef none;
  const Consensus a(ring6(20, 0.1, p)), b(ring6(20, 0.1, none));
  ConsensusState sa(a), sb(b);
  for (int k = 0; k < 300; ++k) step(a, sa), step(b, sb);
  CHECK(std::memcmp(sa.x(0).data(), sb.x(0).data(), 6 * sizeof(double)) == 0);
}

TEST_CASE("a leader holds its reference at every step, the others follow it", "[core][protocol]") {
  ProtocolDef p;
  p.leader = 2;
  SECTION("constant") {
    p.reference.kind = ReferenceKind::constant;
    p.reference.value = {1.25};
    same_bits(ring6(5, 0.1, p), 500);
    const Consensus model(ring6(5, 0.1, p));
    ConsensusState s(model);
    for (int k = 0; k < 3000; ++k) step(model, s);
    for (double x : s.x(0)) CHECK(x == Approx(1.25).margin(1e-9));  // everyone on the leader's value
  }
  SECTION("ramp") {
    p.reference.kind = ReferenceKind::ramp;
    p.reference.start = {-1.0};
    p.reference.slope = {0.01};
    same_bits(ring6(5, 0.1, p), 500);
  }
  SECTION("sine") {
    p.reference.kind = ReferenceKind::sine;
    p.reference.offset = {0.5};
    p.reference.amplitude = {2.0};
    p.reference.period = 200.0;
    same_bits(ring6(5, 0.1, p), 500);
    CHECK(p.reference.at(50, 0) == 0.5 + 2.0 * std::sin(6.283185307179586 * 50.0 / 200.0));
  }
  SECTION("waypoints, with saturation too") {
    p.reference.kind = ReferenceKind::waypoints;
    p.reference.waypoints = {{0, {0.0}}, {100, {3.0}}, {250, {-1.0}}};
    p.max_step = 0.02;
    same_bits(ring6(3, 0.1, p), 400);
    CHECK(p.reference.at(99, 0) == 0.0);
    CHECK(p.reference.at(100, 0) == 3.0);
    CHECK(p.reference.at(1000, 0) == -1.0);
  }
}

TEST_CASE("a protocol that does not fit the model is refused", "[core][protocol]") {
  ProtocolDef p;
  p.leader = 6;  // the ring has agents 0..5
  p.reference.value = {0.0};
  CHECK_THROWS_WITH(Consensus(ring6(1, 0.1, p)), Catch::Contains("no such agent"));
  p.leader = 0;
  p.reference.value = {0.0, 1.0};  // two values for a 1-D state
  CHECK_THROWS_WITH(Consensus(ring6(1, 0.1, p)), Catch::Contains("one value per state coordinate"));
  p.reference.kind = ReferenceKind::waypoints;
  p.reference.waypoints = {{5, {1.0}}};
  CHECK_THROWS_WITH(Consensus(ring6(1, 0.1, p)), Catch::Contains("start at step 0"));
  p = ProtocolDef{};
  p.max_step = -1.0;
  CHECK_THROWS_WITH(Consensus(ring6(1, 0.1, p)), Catch::Contains("max_step"));
}

TEST_CASE("event-triggered sending: the neighbours hear x̂(k - d), the last broadcast, and it is counted", "[core][protocol]") {
  ProtocolDef p;
  p.trigger = Trigger::event;
  p.threshold = 0.01;
  p.threshold_decay_start = 0.5;
  p.threshold_decay_rate = 0.01;
  const ConsensusDef def = ring6(7, 0.1, p);
  // the plain loop: hat[k] is what each agent last broadcast as of step k
  std::vector<std::vector<double>> x{def.initial}, hat{def.initial};
  std::int64_t broadcasts = 6;  // all at step 0
  std::vector<double> last = def.initial;
  const int steps = 600;
  for (int k = 0; k < steps; ++k) {
    const std::vector<double>& heard = hat[static_cast<std::size_t>(std::max(0, k - def.delay))];
    std::vector<double> next(6);
    for (int i = 0; i < 6; ++i) {
      const double c = x.back()[static_cast<std::size_t>(i)];
      next[static_cast<std::size_t>(i)] =
          c + def.gain.value * ((heard[static_cast<std::size_t>((i + 5) % 6)] - c) + (heard[static_cast<std::size_t>((i + 1) % 6)] - c));
    }
    const double limit = p.threshold + p.threshold_decay_start * std::exp(-p.threshold_decay_rate * (k + 1));
    for (int i = 0; i < 6; ++i)
      if (std::fabs(next[static_cast<std::size_t>(i)] - last[static_cast<std::size_t>(i)]) > limit)
        last[static_cast<std::size_t>(i)] = next[static_cast<std::size_t>(i)], ++broadcasts;
    x.push_back(next);
    hat.push_back(last);
  }
  const Consensus model(def);
  ConsensusState s(model);
  for (int k = 0; k <= steps; ++k) {
    INFO("step " << k);
    REQUIRE(std::memcmp(s.x(0).data(), x[static_cast<std::size_t>(k)].data(), 6 * sizeof(double)) == 0);
    REQUIRE(std::memcmp(s.delayed(0).data(), hat[static_cast<std::size_t>(std::max(0, k - def.delay))].data(), 6 * sizeof(double)) == 0);
    if (k < steps) step(model, s);
  }
  REQUIRE(s.trigger_counts());
  CHECK(s.trigger_counts()->broadcasts == broadcasts);
  CHECK(s.trigger_counts()->messages == 2 * broadcasts);  // a ring: each broadcast goes on two links
  CHECK(broadcasts < 6 * (steps + 1) / 2);                 // it saved more than half
  // a threshold of 0 and no decay: every agent that moves broadcasts, the paper's law exactly
  ProtocolDef always;
  always.trigger = Trigger::event;
  const Consensus a(ring6(7, 0.1, always)), b(ring6(7, 0.1, ProtocolDef{}));
  ConsensusState sa(a), sb(b);
  for (int k = 0; k < 300; ++k) step(a, sa), step(b, sb);
  CHECK(std::memcmp(sa.x(0).data(), sb.x(0).data(), 6 * sizeof(double)) == 0);
}

TEST_CASE("events over a per-link network with every link at the uniform delay are the uniform delay's run",
          "[core][protocol]") {
  ProtocolDef p;
  p.trigger = Trigger::event;
  p.threshold = 0.02;
  const ConsensusDef uniform = ring6(7, 0.1, p);
  ConsensusDef links = uniform;
  links.network.link_delay.assign(12, 7);
  const Consensus a(uniform), b(links);
  ConsensusState sa(a), sb(b);
  REQUIRE(sb.exchange_kind() == ExchangeKind::general);
  for (int k = 0; k < 500; ++k) {
    step(a, sa), step(b, sb);
    REQUIRE(std::memcmp(sa.x(0).data(), sb.x(0).data(), 6 * sizeof(double)) == 0);
  }
  CHECK(sa.trigger_counts()->broadcasts == sb.trigger_counts()->broadcasts);
  CHECK(sb.messages_sent() == sb.trigger_counts()->messages);  // a silent sender sends nothing
  CHECK(sb.messages_lost() == 0);
  CHECK(sb.messages_sent() < 12 * 501 / 2);
}

TEST_CASE("events over a lossy, jittery network: a link holds only what its sender broadcast", "[core][protocol]") {
  ProtocolDef p;
  p.trigger = Trigger::event;
  p.threshold = 0.05;
  ConsensusDef def = ring6(4, 0.1, p);
  def.network.loss_model = LossModel::bernoulli;
  def.network.loss = 0.3;
  def.network.jitter = Jitter::uniform;
  def.network.jitter_max = 3;
  const Consensus model(def);
  ConsensusState s(model);
  std::vector<std::vector<double>> broadcast(6);  // every value each agent broadcast
  auto note = [&] {
    for (int i = 0; i < 6; ++i)
      if (s.broadcast_now()[static_cast<std::size_t>(i)]) broadcast[static_cast<std::size_t>(i)].push_back(s.x(0)[static_cast<std::size_t>(i)]);
  };
  note();
  const Graph& g = model.graph();
  for (int k = 0; k < 400; ++k) {
    step(model, s);
    note();
    const auto held = s.links()->held_values(0);
    for (std::size_t e = 0; e < held.size(); ++e) {
      const auto& sent = broadcast[static_cast<std::size_t>(g.neighbours()[e])];
      REQUIRE(std::find(sent.begin(), sent.end(), held[e]) != sent.end());
    }
  }
  const std::int64_t sent = s.messages_sent(), lost = s.messages_lost();
  CHECK(sent == s.trigger_counts()->messages);
  CHECK(lost > sent / 5);
  CHECK(lost < sent * 2 / 5);  // 0.3 of what was sent, not of every link and step
}

TEST_CASE("events with a local gain need a per-link network", "[core][protocol]") {
  ProtocolDef p;
  p.trigger = Trigger::event;
  ConsensusDef def = ring6(3, 0.1, p);
  def.gain.mode = GainMode::local;
  CHECK_THROWS_WITH(Consensus(def), Catch::Contains("needs a per-link network"));
  def.network.loss_model = LossModel::bernoulli;
  def.network.loss = 0.1;
  CHECK_NOTHROW(Consensus(def));
}

// Saturation reads x(k) after the law wrote x(k+1); when the law writes in place with H = 0 that
// takes a row of its own. Under a per-link network the windowed exchange reads the rows by slot
// from one block, so that row must not move: the history keeps one slot more instead.
TEST_CASE("saturation over a lossy network: the windowed exchange equals the general one", "[core][protocol]") {
  for (std::int32_t d : {0, 6}) {
    INFO("d " << d);
    ProtocolDef p;
    p.max_step = 0.01;
    ConsensusDef def = ring6(d, 0.3, p);
    def.network.loss_model = LossModel::bernoulli;
    def.network.loss = 0.2;
    const Consensus model(def);
    ConsensusState windowed(model);
    REQUIRE(windowed.exchange_kind() == ExchangeKind::windowed);
    ConsensusState general(model, {.exchange = ExchangeKind::general});
    for (int k = 0; k < 300; ++k) {
      step(model, windowed);
      step(model, general);
      REQUIRE(std::memcmp(windowed.x(0).data(), general.x(0).data(), 6 * sizeof(double)) == 0);
    }
  }
}
