#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <optional>
#include <stdexcept>
#include <tuple>
#include <vector>

#include "vipro/core/consensus.hpp"
#include "vipro/core/counter_rng.hpp"
#include "vipro/core/rng.hpp"

using namespace vipro::core;

namespace {

ConsensusDef base(Graph g, std::int32_t d, UpdateRule rule = UpdateRule::neighbor) {
  ConsensusDef def;
  def.graph = std::move(g);
  def.delay = d;
  def.rule = rule;
  def.gain = GainDef{GainMode::adaptive, 0.1, 0.02, 0.12};
  def.initial.resize(static_cast<std::size_t>(def.graph.agents()));
  NumpyRandom(302).uniform(-5.0, 5.0, def.initial);
  return def;
}

std::vector<std::vector<double>> trajectory(const ConsensusDef& def, int steps) {
  const Consensus m(def);
  ConsensusState s(m);
  std::vector<std::vector<double>> out{{s.x(0).begin(), s.x(0).end()}};
  for (int k = 0; k < steps; ++k) {
    step(m, s);
    out.emplace_back(s.x(0).begin(), s.x(0).end());
  }
  return out;
}

bool same_bits(const std::vector<std::vector<double>>& a, const std::vector<std::vector<double>>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t k = 0; k < a.size(); ++k)
    if (a[k].size() != b[k].size() || std::memcmp(a[k].data(), b[k].data(), a[k].size() * sizeof(double)) != 0) return false;
  return true;
}

// What a run leaves in the state: the trajectory and every network counter.
struct NetworkRun {
  std::vector<std::vector<double>> x;
  std::int64_t sent = 0, lost = 0, blocked = 0;
  std::vector<std::int64_t> age_sum, age_max, link_sent, link_lost;
  bool windowed = false;
  bool operator==(const NetworkRun& o) const {
    return same_bits(x, o.x) && sent == o.sent && lost == o.lost && blocked == o.blocked && age_sum == o.age_sum &&
           age_max == o.age_max &&
           link_sent == o.link_sent && link_lost == o.link_lost;
  }
};

// a radio for the core's tests: it carries a message unless a draw of (step, link) falls below
// `blocks`, the same verdicts whichever exchange asks
struct DrawnGate final : LinkGate {
  double blocks = 0.3;
  void carry(std::int64_t k, const History&, std::span<std::uint8_t> carried) override {
    for (std::size_t e = 0; e < carried.size(); ++e)
      carried[e] = counter_uniform(77, e, static_cast<std::uint64_t>(k), Stream::radio) < blocks ? 0 : 1;
  }
  void reach(std::int64_t, const History&, std::vector<Reach>&) override { throw std::logic_error("no disk here"); }
};

NetworkRun network_run(const ConsensusDef& def, int steps, std::optional<ExchangeKind> exchange = std::nullopt,
                       LinkGate* gate = nullptr) {
  const Consensus m(def);
  ConsensusState s(m, {.exchange = exchange, .gate = gate});
  NetworkRun r;
  auto record = [&] {
    for (std::int32_t c = 0; c < m.dimensions(); ++c) r.x.emplace_back(s.x(c).begin(), s.x(c).end());
  };
  record();
  for (int k = 0; k < steps; ++k) {
    step(m, s);
    record();
  }
  const LinkState& l = *s.links();
  r.windowed = s.exchange_kind() == ExchangeKind::windowed;
  r.sent = s.messages_sent();
  r.lost = s.messages_lost();
  r.blocked = s.links()->messages_blocked;
  r.age_sum = l.age_sum;
  r.age_max = l.age_max;
  r.link_lost = l.lost;
  for (std::size_t e = 0; e < r.age_sum.size(); ++e) r.link_sent.push_back(l.link_sent(e));
  return r;
}

}  // namespace

TEST_CASE("per-link delays all equal to d reproduce the uniform-delay run bit for bit", "[network]") {
  for (UpdateRule rule : {UpdateRule::neighbor, UpdateRule::full})
    for (std::int32_t d : {0, 1, 7, 50}) {
      for (int which = 0; which < 2; ++which) {
        ConsensusDef uniform = base(which == 0 ? Graph::ring(6) : Graph::grid(3, 4), d, rule);
        if (rule == UpdateRule::full) uniform.gain = GainDef{GainMode::constant, 0.01, 0.01, 0.01};
        ConsensusDef links = uniform;
        links.network.link_delay.assign(static_cast<std::size_t>(links.graph.edge_count()), d);
        INFO("d = " << d << ", graph " << which);
        CHECK(same_bits(trajectory(uniform, 600), trajectory(links, 600)));
      }
    }
}

// Two agents 0 - 1, base delay 0, uniform jitter up to 2 steps. We pick the link seed so that on the
// link 0 -> 1 the message sent at step 0 takes 2 steps and the one sent at step 1 takes 0 (it
// overtakes), while on 1 -> 0 both take 0. With constant a and x(0) = (p, q), by hand:
//   x0(1) = p + a (q - p)             agent 0 holds q (sent at 0, arrived at 0)
//   x1(1) = q + a (p - q)             agent 1 holds its initial view p (the step-0 message is late)
//   x0(2) = x0(1) + a (x1(1) - x0(1))
//   latest: x1(2) = x1(1) + a (x0(1) - x1(1))   the step-1 message arrives at 1 and is used
//   fifo:   x1(2) = x1(1) + a (p - x1(1))       it may not pass the step-0 one: both arrive at 2
TEST_CASE("a message that overtakes an older one: latest and fifo give the values derived by hand", "[network]") {
  // link indices: agent 0 hears 1 on link 0; agent 1 hears 0 on link 1
  auto jitter = [](std::uint64_t seed, std::uint64_t link, std::uint64_t step) {
    return static_cast<int>(counter_uniform(seed, link, step, Stream::message) * 3);  // the message draw, jitter_max 2
  };
  std::uint64_t seed = 0;
  while (!(jitter(seed, 1, 0) == 2 && jitter(seed, 1, 1) == 0 && jitter(seed, 0, 0) == 0 && jitter(seed, 0, 1) == 0)) ++seed;
  const double p = 1.0, q = 4.0, a = 0.25;
  for (Delivery rule : {Delivery::latest, Delivery::fifo}) {
    ConsensusDef def;
    def.graph = Graph::path(2);
    def.delay = 0;
    def.gain = GainDef{GainMode::constant, a, a, a};
    def.initial = {p, q};
    def.network.jitter = Jitter::uniform;
    def.network.jitter_max = 2;
    def.network.delivery = rule;
    def.network.seed = seed;
    const auto x = trajectory(def, 2);
    const double x01 = p + a * (q - p), x11 = q + a * (p - q);
    CHECK(x[1][0] == x01);
    CHECK(x[1][1] == x11);
    CHECK(x[2][0] == x01 + a * (x11 - x01));
    const double x12 = rule == Delivery::latest ? x11 + a * (x01 - x11) : x11 + a * (p - x11);
    INFO((rule == Delivery::latest ? "latest" : "fifo") << ", seed " << seed);
    CHECK(x[2][1] == x12);
  }
}

// A ring of 5 whose link 0 - 4 loses every message, both ways. Agents 0 and 4 keep what they last
// received, which is each other's initial state, forever. So the run is the path 0-1-2-3-4 plus a
// constant input at each end:
//   x_0(k+1) = x_0 + a ((x_4(0) - x_0) + (x_1(k-d) - x_0)),   x_4(k+1) = x_4 + a ((x_3(k-d) - x_4) + (x_0(0) - x_4))
// and path updates inside. (It is not the plain path-graph run: the ends still weigh two links.)
TEST_CASE("loss 1 on one ring link: a path whose ends still hear the other's initial state", "[network]") {
  const std::int32_t d = 3;
  const double a = 0.1;
  ConsensusDef def = base(Graph::ring(5), d);
  def.gain = GainDef{GainMode::constant, a, a, a};
  def.network.loss_model = LossModel::bernoulli;
  def.network.link_loss.assign(10, 0.0);
  // ring rows are [i-1, i+1]: agent 0 hears 4 on link 0; agent 4 hears 0 on link 9
  def.network.link_loss[0] = 1.0;
  def.network.link_loss[9] = 1.0;
  const auto got = trajectory(def, 400);
  // the derivation, computed directly
  std::vector<std::vector<double>> x{def.initial};
  auto at = [&](std::int64_t k) { return k < 0 ? x[0] : x[static_cast<std::size_t>(k)]; };
  for (int k = 0; k < 400; ++k) {
    const auto& c = x.back();
    const auto old = at(k - d);
    std::vector<double> n(5);
    n[0] = c[0] + a * ((x[0][4] - c[0]) + (old[1] - c[0]));
    for (int i = 1; i < 4; ++i) n[static_cast<std::size_t>(i)] = c[static_cast<std::size_t>(i)] + a * ((old[static_cast<std::size_t>(i - 1)] - c[static_cast<std::size_t>(i)]) + (old[static_cast<std::size_t>(i + 1)] - c[static_cast<std::size_t>(i)]));
    n[4] = c[4] + a * ((old[3] - c[4]) + (x[0][0] - c[4]));
    x.push_back(n);
  }
  for (std::size_t k = 0; k < x.size(); ++k)
    for (std::size_t i = 0; i < 5; ++i) REQUIRE(got[k][i] == Approx(x[k][i]).margin(1e-12));
}

TEST_CASE("Gilbert–Elliott loss over 10^6 messages is within 0.003 of its stationary rate", "[network]") {
  ConsensusDef def = base(Graph::ring(10), 2);
  def.network.loss_model = LossModel::gilbert_elliott;
  def.network.ge_good_to_bad = 0.01;
  def.network.ge_bad_to_good = 0.2;
  def.network.ge_loss_good = 0.0;
  def.network.ge_loss_bad = 0.5;
  def.network.seed = 9;
  const Consensus m(def);
  ConsensusState s(m);
  for (int k = 0; k < 49999; ++k) step(m, s);  // 20 links x 50000 rows (0 .. 49999) of sends
  REQUIRE(s.messages_sent() == 1'000'000);
  const double measured = static_cast<double>(s.messages_lost()) / 1e6;
  const double stationary = def.network.ge_stationary_loss();  // 0.5 x 0.01 / 0.21 = 0.0238
  CHECK(stationary == Approx(0.5 * 0.01 / 0.21));
  // bursts of mean length 1/0.2 make the standard error about 5e-4; the bound is 6 of them
  CHECK(std::fabs(measured - stationary) < 0.003);
}

namespace {

// every message's fate, with the step whose exchange told it
struct Collect final : MessageObserver {
  std::vector<std::pair<std::int64_t, MessageEvent>> events;
  std::int64_t now = 0;
  void on_message(const MessageEvent& e) override { events.emplace_back(now, e); }
};

ConsensusDef traced_ring() {
  ConsensusDef def = base(Graph::ring(8), 4);
  def.network.jitter = Jitter::geometric;
  def.network.jitter_max = 6;
  def.network.jitter_p = 0.5;
  def.network.loss_model = LossModel::bernoulli;
  def.network.loss = 0.1;
  return def;
}

Collect trace(const ConsensusDef& def, ExchangeKind kind, int steps, LinkGate* gate = nullptr) {
  const Consensus m(def);
  Collect c;
  ConsensusState s(m, {.exchange = kind, .trace = &c, .gate = gate});
  for (int k = 0; k < steps; ++k) {
    c.now = k + 1;
    step(m, s);
  }
  return c;
}

}  // namespace

TEST_CASE("the trace's ages match its send and receive steps, within the delay bounds", "[network]") {
  for (ExchangeKind kind : {ExchangeKind::general, ExchangeKind::windowed}) {
    INFO("exchange " << (kind == ExchangeKind::general ? "general" : "windowed"));
    const Collect c = trace(traced_ring(), kind, 300);
    std::int64_t delivered = 0, dropped = 0, late = 0;
    for (const auto& [now, e] : c.events) {
      if (e.arrival < 0) {
        ++dropped;
        REQUIRE(e.sent == now);  // a loss is told when the message is sent
        continue;
      }
      ++delivered;
      REQUIRE(e.arrival - e.sent >= 4);
      REQUIRE(e.arrival - e.sent <= 10);
      // a used message is told when it arrives; a superseded one no later than its arrival
      REQUIRE((e.used ? e.arrival == now : e.arrival >= now));
      late += e.used ? 0 : 1;
    }
    CHECK(dropped > 0);
    CHECK(delivered > 1000);
    CHECK(late > 0);  // with jitter, some arrive after a fresher message
  }
}

TEST_CASE("both exchanges tell the trace the same messages", "[network]") {
  for (Delivery delivery : {Delivery::latest, Delivery::fifo})
    for (bool radio : {false, true}) {  // a radio: the blocked are told as lost, at their send
      ConsensusDef def = traced_ring();
      def.network.delivery = delivery;
      def.network.radio.on = radio;
      DrawnGate gate;
      INFO("delivery " << int(delivery) << ", radio " << radio);
      // messages sent before the last H = 10 steps: the two tell a superseded message at different
      // steps (general: when the newer one is sent; windowed: when it is queued), so only these are
      // told by both within the run
      auto sorted = [](Collect c) {
        std::vector<std::tuple<std::int64_t, std::int64_t, std::int32_t, std::int32_t, double, bool>> v;
        for (const auto& [now, e] : c.events)
          if (e.sent < 300 - 10) v.emplace_back(e.sent, e.arrival, e.from, e.to, e.value, e.used);
        std::sort(v.begin(), v.end());
        return v;
      };
      const auto general = sorted(trace(def, ExchangeKind::general, 300, radio ? &gate : nullptr));
      const auto windowed = sorted(trace(def, ExchangeKind::windowed, 300, radio ? &gate : nullptr));
      CHECK(general.size() > 2000);
      CHECK(general == windowed);
    }
}

TEST_CASE("a trace does not change which exchange runs", "[network]") {
  const Consensus m(traced_ring());
  Collect c;
  CHECK(ConsensusState(m, {.trace = &c}).exchange_kind() == ExchangeKind::windowed);
  CHECK(ConsensusState(m).exchange_kind() == ExchangeKind::windowed);
}

TEST_CASE("the local gain equals the global adaptive gain where every agent sees everything at once", "[network][gain]") {
  // complete graph, d = 0: each agent's view {x_i(k)} ∪ {x_j(k)} is the whole state, so s_i = δ
  ConsensusDef global = base(Graph::complete(6), 0);
  global.gain = GainDef{GainMode::adaptive, 0.1, 0.02, 0.15};
  ConsensusDef local = global;
  local.gain.mode = GainMode::local;
  CHECK(same_bits(trajectory(global, 300), trajectory(local, 300)));
}

TEST_CASE("the age gain follows min + (max - min) / (1 + age / age_scale)", "[network][gain]") {
  ConsensusDef def = base(Graph::ring(6), 12);
  def.gain = GainDef{GainMode::age, 0.1, 0.02, 0.12};
  def.gain.age_scale = 4.0;
  const Consensus m(def);
  ConsensusState s(m);
  for (int k = 0; k <= 40; ++k) {
    const double age = std::min(k, 12);  // x(0) is sent at step 0: its age grows until the delay
    for (double a : s.agent_gains()) REQUIRE(a == Approx(0.02 + 0.1 / (1.0 + age / 4.0)).epsilon(1e-14));
    step(m, s);
  }
  // under jitter each agent's gain follows the mean age of what it holds, agent by agent
  def.network.jitter = Jitter::uniform;
  def.network.jitter_max = 6;
  const Consensus mj(def);
  ConsensusState sj(mj);
  for (int k = 0; k < 50; ++k) step(mj, sj);
  const auto gains = sj.agent_gains();
  CHECK(*std::max_element(gains.begin(), gains.end()) > *std::min_element(gains.begin(), gains.end()));
  for (double a : gains) {
    CHECK(a >= 0.02);
    CHECK(a <= 0.02 + 0.1 / (1.0 + 12.0 / 4.0) + 1e-12);  // every value is at least 12 steps old
  }
}

TEST_CASE("local and age gains keep the neighbor rule convex: states stay in their initial range", "[network][gain]") {
  for (GainMode mode : {GainMode::local, GainMode::age}) {
    ConsensusDef def = base(Graph::grid(4, 5), 9);
    def.gain = GainDef{mode, 0.1, 0.02, 0.25};  // 0.25 x degree 4 = 1: the convexity bound
    def.network.loss_model = LossModel::bernoulli;
    def.network.loss = 0.2;
    const double lo = *std::min_element(def.initial.begin(), def.initial.end());
    const double hi = *std::max_element(def.initial.begin(), def.initial.end());
    for (const auto& x : trajectory(def, 1500))
      for (double v : x) {
        REQUIRE(v >= lo - 1e-12);
        REQUIRE(v <= hi + 1e-12);
      }
  }
}

namespace {
// a mask over a graph's links with the undirected link a - b down
std::vector<std::uint8_t> without(const Graph& g, std::int32_t a, std::int32_t b) {
  std::vector<std::uint8_t> up(static_cast<std::size_t>(g.edge_count()), 1);
  for (std::int32_t i = 0; i < g.agents(); ++i) {
    auto nb = g.neighbours(i);
    for (std::size_t k = 0; k < nb.size(); ++k)
      if ((i == a && nb[k] == b) || (i == b && nb[k] == a)) up[static_cast<std::size_t>(g.offsets()[static_cast<std::size_t>(i)]) + k] = 0;
  }
  return up;
}
}  // namespace

TEST_CASE("a ring whose link 0 - 5 is down from the start runs exactly as the path graph", "[network][schedule]") {
  for (std::int32_t d : {0, 4, 20}) {
    ConsensusDef ring = base(Graph::ring(6), d);
    ring.network.schedule.push_back({0, without(ring.graph, 0, 5)});
    ConsensusDef path = base(Graph::path(6), d);
    INFO("d = " << d);
    CHECK(same_bits(trajectory(ring, 800), trajectory(path, 800)));
  }
}

TEST_CASE("a link that breaks and comes back: the ring's run until the break, then agreement", "[network][schedule]") {
  ConsensusDef plain = base(Graph::ring(6), 10);
  ConsensusDef broken = plain;
  std::vector<std::uint8_t> all(static_cast<std::size_t>(plain.graph.edge_count()), 1);
  broken.network.schedule = {{0, all}, {100, without(plain.graph, 0, 5)}, {300, all}};
  const auto a = trajectory(plain, 1500), b = trajectory(broken, 1500);
  CHECK(same_bits({a.begin(), a.begin() + 101}, {b.begin(), b.begin() + 101}));  // x(0) .. x(100)
  CHECK_FALSE(same_bits({a.begin(), a.begin() + 102}, {b.begin(), b.begin() + 102}));
  const auto& last = b.back();
  CHECK(*std::max_element(last.begin(), last.end()) - *std::min_element(last.begin(), last.end()) < 1e-3);
  // a broken link sends nothing: exchanges at steps 0 .. 1500, the two directions of 0 - 5 down
  // for steps 100 .. 299
  const NetworkRun r = network_run(broken, 1500);
  std::int64_t sum = 0;
  for (std::size_t e = 0; e < r.link_sent.size(); ++e) {
    const bool cut = r.link_sent[e] != 1501;
    CHECK(r.link_sent[e] == (cut ? 1501 - 200 : 1501));
    sum += r.link_sent[e];
  }
  CHECK(r.sent == sum);
  CHECK(r.sent == 12 * 1501 - 2 * 200);
}

TEST_CASE("the windowed exchange and the general one give the same run and counters, bit for bit", "[network]") {
  // tracing forces the general loop and changes nothing else
  for (Delivery delivery : {Delivery::latest, Delivery::fifo})
    for (UpdateRule rule : {UpdateRule::neighbor, UpdateRule::full})
      for (std::int32_t dims : {1, 2})
        for (std::int32_t jitter_max : {0, 1, 4, 7, 9})  // 9: beyond the window, the general loop
          for (int variant = 0; variant < 9; ++variant) {
            // uniform; per-link delays; per-link loss; geometric jitter; Gilbert–Elliott loss;
            // Gilbert–Elliott with a delay above 63 (the general loop both times); a radio that
            // blocks 30% of the messages, with per-link delays up to 63, above 63 (the general loop
            // both times), and with Gilbert–Elliott loss
            ConsensusDef fast = base(Graph::ring(50), 6, rule);
            if (rule == UpdateRule::full) fast.gain = GainDef{GainMode::constant, 0.01, 0.01, 0.01};
            fast.dimensions = dims;
            if (dims == 2) {
              fast.initial.resize(100);
              NumpyRandom(7).uniform(-5.0, 5.0, fast.initial);
            }
            fast.network.seed = 11 + static_cast<std::uint64_t>(variant);
            fast.network.jitter = jitter_max > 0 ? Jitter::uniform : Jitter::none;
            fast.network.jitter_max = jitter_max;
            fast.network.loss_model = LossModel::bernoulli;
            fast.network.loss = 0.15;
            fast.network.delivery = delivery;
            if (variant == 1) {
              fast.network.link_delay.assign(100, 6);
              fast.network.link_delay[7] = 2;
              fast.network.link_delay[8] = 0;
              fast.network.link_delay[99] = 9;
            }
            if (variant == 2)
              for (int e = 0; e < 100; ++e) fast.network.link_loss.push_back(e % 3 == 0 ? 0.0 : 0.05 * (e % 7));
            if (variant == 3 && jitter_max > 0) {
              fast.network.jitter = Jitter::geometric;
              fast.network.jitter_p = 0.7;
            }
            const bool radio = variant >= 6;
            if (radio) {
              fast.network.radio.on = true;
              fast.network.link_delay.assign(100, 6);
              fast.network.link_delay[5] = variant == 7 ? 64 : 63;
              fast.network.link_delay[6] = 0;
            }
            if (variant == 4 || variant == 5 || variant == 8) {
              fast.network.loss_model = LossModel::gilbert_elliott;
              fast.network.loss = 0.0;
              fast.network.ge_good_to_bad = 0.1;
              fast.network.ge_bad_to_good = 0.2;
              fast.network.ge_loss_good = 0.02;
              fast.network.ge_loss_bad = 0.7;
              if (!radio) fast.network.link_delay.assign(100, 6);
              fast.network.link_delay[3] = variant == 5 ? 70 : 63;
            }
            INFO("delivery " << int(delivery) << ", rule " << int(rule) << ", D " << dims << ", jitter_max "
                              << jitter_max << ", variant " << variant);
            DrawnGate gate;
            const NetworkRun a = network_run(fast, 300, std::nullopt, radio ? &gate : nullptr),
                             b = network_run(fast, 300, ExchangeKind::general, radio ? &gate : nullptr);
            CHECK(a.windowed == (variant != 5 && variant != 7 && jitter_max <= 7));
            CHECK_FALSE(b.windowed);
            CHECK(a == b);
            CHECK(a.lost > 0);
            CHECK((a.blocked > 0) == radio);
          }
}
