// The second-order law (protocol.law = "second-order") against a hand-derived case and against a
// plain loop written here in the same summation order as the kernels, so the bits must agree:
//   u_i = Σ_j [(x_j(k-d) - s_i) + γ (v_j(k-d) - w_i)],  x_i += T v_i,  v_i += (T a) u_i
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "../../src/core/kernels.hpp"
#include "../../src/core/second_order_ring.hpp"
#include "vipro/core/consensus.hpp"
#include "vipro/core/rng.hpp"

using namespace vipro::core;

namespace {

ProtocolDef second_order(double dt, double damping) {
  ProtocolDef p;
  p.law = Law::second_order;
  p.dt = dt;
  p.damping = damping;
  return p;
}

ConsensusDef ring6(std::int32_t d, UpdateRule rule) {
  ConsensusDef def;
  def.graph = Graph::ring(6);
  def.delay = d;
  def.rule = rule;
  def.gain.mode = GainMode::constant;
  def.gain.value = 0.1;
  def.initial = {-5.0, 3.0, 1.5, 4.0, -2.0, 0.5};
  def.initial_velocity = {0.25, -0.5, 0.0, 1.0, -0.125, 0.75};
  def.protocol = second_order(0.5, 1.5);
  return def;
}

struct Rows {
  std::vector<std::vector<double>> x, v;  // [k][i]
};

// The law on the ring of 6 (unit weights, i - 1 then i + 1) as a plain loop.
Rows plain_ring(const ConsensusDef& def, std::int64_t steps) {
  const ProtocolDef& p = def.protocol;
  const double g = def.gain.value, T = p.dt, damp = p.damping;
  Rows r{{def.initial}, {def.initial_velocity}};
  for (std::int64_t k = 0; k < steps; ++k) {
    const auto at = static_cast<std::size_t>(std::max<std::int64_t>(0, k - def.delay));
    const std::vector<double>&x = r.x.back(), &v = r.v.back(), &xd = r.x[at], &vd = r.v[at];
    std::vector<double> xn(6), vn(6);
    for (std::size_t i = 0; i < 6; ++i) {
      const bool full = def.rule == UpdateRule::full;
      const double sx = full ? xd[i] : x[i], sv = full ? vd[i] : v[i];
      double acc = 0.0;
      bool first = true;
      for (std::size_t j : {(i + 5) % 6, (i + 1) % 6}) {
        const double term = (xd[j] - sx) + damp * (vd[j] - sv);
        acc = first ? term : acc + term;
        first = false;
      }
      xn[i] = x[i] + T * v[i];
      vn[i] = v[i] + (T * g) * acc;
      if (p.saturated()) vn[i] = std::clamp(vn[i], v[i] - p.max_step, v[i] + p.max_step);
    }
    if (p.led()) {
      xn[static_cast<std::size_t>(p.leader)] = p.reference.at(k + 1, 0);
      vn[static_cast<std::size_t>(p.leader)] = p.reference_velocity(k + 1, 0);
    }
    r.x.push_back(xn);
    r.v.push_back(vn);
  }
  return r;
}

void same_bits(const ConsensusDef& def, const Rows& expected, std::int64_t steps,
               ConsensusState::Options options = {}) {
  const Consensus model(def);
  ConsensusState s(model, options);
  for (std::int64_t k = 0; k <= steps; ++k) {
    INFO("step " << k);
    const auto u = static_cast<std::size_t>(k);
    REQUIRE(std::memcmp(s.x(0).data(), expected.x[u].data(), 6 * sizeof(double)) == 0);
    REQUIRE(std::memcmp(s.velocity(0).data(), expected.v[u].data(), 6 * sizeof(double)) == 0);
    if (k < steps) step(model, s);
  }
}

}  // namespace

TEST_CASE("the second-order law by hand: two agents, no delay") {
  ConsensusDef def;
  def.graph = Graph::path(2);
  def.delay = 0;
  def.gain.mode = GainMode::constant;
  def.gain.value = 0.5;
  def.initial = {0.0, 1.0};
  def.protocol = second_order(1.0, 1.0);
  const Consensus model(def);
  ConsensusState s(model);
  REQUIRE(s.velocity(0)[0] == 0.0);  // v(0) = 0 when not given
  step(model, s);
  // u = (1 - 0) + (0 - 0) = 1 and -1: x stays (it moves with v(0) = 0), v = ±0.5
  CHECK(s.x(0)[0] == 0.0);
  CHECK(s.x(0)[1] == 1.0);
  CHECK(s.velocity(0)[0] == 0.5);
  CHECK(s.velocity(0)[1] == -0.5);
  CHECK(s.velocity_disagreement() == 1.0);
  step(model, s);
  // x = 0 + 0.5 and 1 - 0.5; u = (1 - 0) + (-0.5 - 0.5) = 0: v keeps ±0.5
  CHECK(s.x(0)[0] == 0.5);
  CHECK(s.x(0)[1] == 0.5);
  CHECK(s.velocity(0)[0] == 0.5);
  CHECK(s.velocity(0)[1] == -0.5);
  CHECK(s.disagreement() == 0.0);  // δ is the positions' spread
}

TEST_CASE("the second-order law against a plain loop, neighbor and full, delays 0 to 7") {
  for (UpdateRule rule : {UpdateRule::neighbor, UpdateRule::full})
    for (std::int32_t d : {0, 1, 7}) {
      INFO("rule " << to_string(rule) << " d " << d);
      const ConsensusDef def = ring6(d, rule);
      same_bits(def, plain_ring(def, 300), 300);
    }
}

TEST_CASE("the second-order ring kernel equals the CSR kernel on the same ring") {
  const ConsensusDef ring = ring6(5, UpdateRule::neighbor);
  ConsensusDef custom = ring;
  std::vector<Edge> edges;
  for (std::int32_t i = 0; i < 6; ++i) edges.push_back({i, (i + 1) % 6, 1.0});
  custom.graph = Graph::from_edges(6, edges, false, Topology::custom);
  // the custom graph's CSR rows list i's neighbours in ascending order, so agent 0 adds 1 before
  // 5 where the ring adds 5 before 1: the two sums of two terms are the same double either way
  same_bits(custom, plain_ring(ring, 400), 400);
}

TEST_CASE("the second-order law over a per-link network equals the uniform delay when every link has it") {
  const ConsensusDef uniform = ring6(4, UpdateRule::full);
  ConsensusDef links = uniform;
  links.network.link_delay.assign(static_cast<std::size_t>(links.graph.edge_count()), 4);
  const Rows expected = plain_ring(uniform, 250);
  same_bits(links, expected, 250);
  ConsensusState::Options general;
  general.exchange = ExchangeKind::general;
  same_bits(links, expected, 250, general);
}

TEST_CASE("a second-order law saturates the velocity's change and a leader moves at its reference's speed") {
  ConsensusDef def = ring6(3, UpdateRule::neighbor);
  def.protocol.max_step = 0.05;
  def.protocol.leader = 2;
  def.protocol.reference.kind = ReferenceKind::ramp;
  def.protocol.reference.start = {1.0};
  def.protocol.reference.slope = {0.25};
  ConsensusDef expected_def = def;
  expected_def.initial[2] = 1.0;
  expected_def.initial_velocity[2] = 0.25 / 0.5;  // (r(1) - r(0)) / T
  same_bits(def, plain_ring(expected_def, 300), 300);
}

TEST_CASE("the second-order law agrees on positions and velocities with a short delay") {
  ConsensusDef def = ring6(2, UpdateRule::neighbor);
  def.gain.value = 0.2;
  def.protocol = second_order(0.5, 2.0);
  const Consensus model(def);
  ConsensusState s(model);
  for (int k = 0; k < 3000; ++k) step(model, s);
  CHECK(s.disagreement() < 1e-6);
  CHECK(s.velocity_disagreement() < 1e-6);
}

TEST_CASE("an event-triggered second-order law decides on positions and sends the velocities along") {
  ConsensusDef def = ring6(3, UpdateRule::neighbor);
  def.initial_velocity.assign(6, 0.0);
  def.protocol.trigger = Trigger::event;
  def.protocol.threshold = 0.05;
  const Consensus model(def);
  ConsensusState s(model);
  for (int k = 0; k < 400; ++k) step(model, s);
  const TriggerCounts counts = *s.trigger_counts();
  CHECK(counts.broadcasts > 6);
  CHECK(counts.broadcasts < 6 * 401);
  // what the neighbours hear of v is what was broadcast with x: never newer than the state
  const auto vd = s.delayed_velocity(0);
  CHECK(std::all_of(vd.begin(), vd.end(), [](double v) { return std::isfinite(v); }));
}

TEST_CASE("second-order definitions that do not fit are refused") {
  ConsensusDef def = ring6(1, UpdateRule::neighbor);
  def.initial_velocity.pop_back();
  CHECK_THROWS_WITH(Consensus(def), Catch::Contains("one per agent and coordinate"));
  def = ring6(1, UpdateRule::neighbor);
  def.protocol.law = Law::first_order;
  CHECK_THROWS_WITH(Consensus(def), Catch::Contains("second-order law"));
  def = ring6(1, UpdateRule::neighbor);
  def.protocol.dt = 0.0;
  CHECK_THROWS_WITH(Consensus(def), Catch::Contains("dt must be > 0"));
  def = ring6(1, UpdateRule::neighbor);
  def.law = [](const Graph& g, const ProtocolInputs& in) { return make_protocol(UpdateRule::neighbor, g, in); };
  CHECK_THROWS_WITH(Consensus(def), Catch::Contains("the law's order (1)"));
  def = ring6(1, UpdateRule::neighbor);
  def.protocol = {};
  def.initial_velocity.clear();
  const Consensus plain(def);
  ConsensusState s(plain);
  CHECK_THROWS(s.velocity(0));
  CHECK(s.velocity_disagreement() == 0.0);
}

TEST_CASE("the second-order ring kernel gives the same bits at every vector width") {
  // 1003 agents: the ends that wrap, whole blocks of every width and a scalar tail
  const std::int64_t n = 1003;
  std::vector<double> x(n), v(n), xd(n), vd(n);
  NumpyRandom rng(7);
  rng.uniform(-5.0, 5.0, x);
  rng.uniform(-1.0, 1.0, v);
  rng.uniform(-5.0, 5.0, xd);
  rng.uniform(-1.0, 1.0, vd);
  // the rows' padding, as the history has it: the kernel loads one block ahead, past the last agent
  for (auto* row : {&x, &v, &xd, &vd}) row->resize(n + 8, 0.0);
  auto run = [&](detail::Isa isa, std::vector<double>& xn, std::vector<double>& vn) {
    xn.assign(n + 8, 0.0), vn.assign(n + 8, 0.0);
    return detail::second_order_ring_kernel(isa)({x.data(), v.data(), xd.data(), vd.data(), xn.data(), vn.data(), n,
                                                    0.5 * 0.1, 0.5, 1.5});
  };
  std::vector<double> x2, v2;
  const RowRange r2 = run(detail::Isa::portable, x2, v2);
  // the scalar formula, agent by agent
  for (std::int64_t i = 0; i < n; ++i) {
    const std::int64_t l = (i + n - 1) % n, u = (i + 1) % n;
    const double acc = ((xd[l] - x[i]) + 1.5 * (vd[l] - v[i])) + ((xd[u] - x[i]) + 1.5 * (vd[u] - v[i]));
    REQUIRE(v2[i] == v[i] + (0.5 * 0.1) * acc);
    REQUIRE(x2[i] == x[i] + 0.5 * v[i]);
  }
  CHECK(r2.lo == *std::min_element(x2.begin(), x2.end()));
  CHECK(r2.hi == *std::max_element(x2.begin(), x2.end()));
  for (detail::Isa isa : {detail::Isa::avx2, detail::Isa::avx512}) {
    if (!detail::isa_supported(isa)) continue;
    INFO(detail::isa_name(isa));
    std::vector<double> xw, vw;
    const RowRange rw = run(isa, xw, vw);
    CHECK(std::memcmp(xw.data(), x2.data(), n * sizeof(double)) == 0);
    CHECK(std::memcmp(vw.data(), v2.data(), n * sizeof(double)) == 0);
    CHECK((rw.lo == r2.lo && rw.hi == r2.hi && rw.finite == r2.finite));
  }
  // in place: x(k+1), v(k+1) over x(k - d), v(k - d); and for d = 0 over x(k), v(k) too
  for (detail::Isa isa : detail::all_isas) {
    if (!detail::isa_supported(isa)) continue;
    INFO("in place, " << detail::isa_name(isa));
    std::vector<double> xa = xd, va = vd;
    detail::second_order_ring_kernel(isa)({x.data(), v.data(), xa.data(), va.data(), xa.data(), va.data(), n, 0.05, 0.5, 1.5});
    CHECK(std::memcmp(xa.data(), x2.data(), n * sizeof(double)) == 0);
    CHECK(std::memcmp(va.data(), v2.data(), n * sizeof(double)) == 0);
    std::vector<double> xs(n + 8), vs(n + 8), xb = x, vb = v;
    detail::second_order_ring_kernel(detail::Isa::portable)({x.data(), v.data(), x.data(), v.data(), xs.data(), vs.data(), n, 0.05, 0.5, 1.5});
    detail::second_order_ring_kernel(isa)({xb.data(), vb.data(), xb.data(), vb.data(), xb.data(), vb.data(), n, 0.05, 0.5, 1.5});
    CHECK(std::memcmp(xb.data(), xs.data(), n * sizeof(double)) == 0);
    CHECK(std::memcmp(vb.data(), vs.data(), n * sizeof(double)) == 0);
  }
  v[500] = std::numeric_limits<double>::infinity();  // a velocity gone bad is caught in the step that made it
  std::vector<double> xb, vb;
  CHECK_FALSE(run(detail::best_isa(), xb, vb).finite);
}
