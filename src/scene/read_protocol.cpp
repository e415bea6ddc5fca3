// [protocol] and [protocol.reference]: the law, its saturation, a leader on a reference and the
// trigger (core/protocol_def.hpp).
#include <cmath>
#include <limits>

#include "names.hpp"
#include "sections.hpp"

namespace vipro::scene::detail {

namespace {

constexpr std::array<Named<core::Law>, 2> laws{{{"first-order", core::Law::first_order}, {"second-order", core::Law::second_order}}};
constexpr std::array<Named<core::Trigger>, 2> triggers{{{"periodic", core::Trigger::periodic}, {"event", core::Trigger::event}}};
constexpr std::array<Named<core::OwnTerm>, 2> own_terms{{{"state", core::OwnTerm::state}, {"broadcast", core::OwnTerm::broadcast}}};
constexpr std::array<Named<core::ReferenceKind>, 4> reference_kinds{{{"constant", core::ReferenceKind::constant},
                                                                      {"ramp", core::ReferenceKind::ramp},
                                                                      {"sine", core::ReferenceKind::sine},
                                                                      {"waypoints", core::ReferenceKind::waypoints}}};

// a state-sized value: a number for 1-D states, [x, y] for 2-D
std::vector<double> coordinates(Section& s, const toml::node& node, std::int32_t dims, const std::string& what) {
  auto finite = [&](const toml::node& n) {
    if (!n.is_number() || !std::isfinite(*n.value<double>())) s.fail(n, what + ": expected a finite number");
    return *n.value<double>();
  };
  if (dims == 1 && !node.is_array()) return {finite(node)};
  const toml::array* a = node.as_array();
  if (!a || a->size() != static_cast<std::size_t>(dims))
    s.fail(node, what + (dims == 1 ? ": expected a number (the state is 1-D)" : ": expected [x, y] (the state is 2-D)"));
  std::vector<double> v;
  for (const toml::node& x : *a) v.push_back(finite(x));
  return v;
}

std::vector<double> coordinates(Section& s, std::string_view key, std::int32_t dims, double fallback) {
  const toml::node* node = s.find(key);
  if (!node) return std::vector<double>(static_cast<std::size_t>(dims), fallback);
  return coordinates(s, *node, dims, s.key_name(key));
}

core::Reference read_reference(Section& r, std::int32_t dims, std::int64_t steps) {
  core::Reference ref;
  ref.kind = choose(r, "kind", core::ReferenceKind::constant, reference_kinds);
  using K = core::ReferenceKind;
  const auto only = [&](std::initializer_list<std::string_view> keys, K kind, std::string_view name) {
    for (std::string_view k : keys)
      if (ref.kind != kind && r.has(k))
        r.fail(k, r.key_name(k) + ": only for kind = \"" + std::string(name) + "\"");
  };
  only({"value"}, K::constant, "constant");
  only({"start", "slope"}, K::ramp, "ramp");
  only({"offset", "amplitude", "period"}, K::sine, "sine");
  only({"points"}, K::waypoints, "waypoints");
  switch (ref.kind) {
    case K::constant: ref.value = coordinates(r, "value", dims, 0.0); break;
    case K::ramp:
      ref.start = coordinates(r, "start", dims, 0.0);
      ref.slope = coordinates(r, "slope", dims, 0.0);
      break;
    case K::sine:
      ref.offset = coordinates(r, "offset", dims, 0.0);
      ref.amplitude = coordinates(r, "amplitude", dims, 1.0);
      ref.period = r.number("period", 100.0, 0.0, 1e12, true);
      break;
    case K::waypoints: {
      const toml::node* node = r.find("points");
      const toml::array* points = node ? node->as_array() : nullptr;
      if (!points || points->empty())
        r.fail("points", r.key_name("points") + ": expected [[step, value], ...], the first at step 0");
      for (const toml::node& p : *points) {
        const toml::array* pair = p.as_array();
        if (!pair || pair->size() != 2 || !(*pair)[0].is_integer())
          r.fail(p, r.key_name("points") + ": each point is [step, value]");
        const std::int64_t step = *(*pair)[0].value<std::int64_t>();
        const std::int64_t last = ref.waypoints.empty() ? -1 : ref.waypoints.back().step;
        if (step <= last || step > steps || (ref.waypoints.empty() && step != 0))
          r.fail((*pair)[0], r.key_name("points") + ": steps start at 0 and increase, up to the run's steps");
        ref.waypoints.push_back({step, coordinates(r, (*pair)[1], dims, r.key_name("points"))});
      }
      break;
    }
  }
  return ref;
}

}  // namespace

core::ProtocolDef read_protocol(Section& p, std::int32_t agents, std::int32_t dims, std::int64_t steps) {
  core::ProtocolDef d;
  d.law = choose(p, "law", core::Law::first_order, laws);  // first order: the paper's laws (network.model)
  for (std::string_view k : {"dt", "damping"})
    if (d.law != core::Law::second_order && p.has(k)) p.fail(k, p.key_name(k) + ": only for law = \"second-order\"");
  d.dt = p.number("dt", 1.0, 0.0, 1e6, true);
  d.damping = p.number("damping", 1.0, 0.0, 1e6);
  d.max_step = p.number("max_step", 0.0, 0.0, 1e300, true);
  if (const auto leader = p.optional_integer("leader", 0, agents - 1)) d.leader = static_cast<std::int32_t>(*leader);
  d.trigger = choose(p, "trigger", core::Trigger::periodic, triggers);
  for (std::string_view k : {"threshold", "threshold_decay_start", "threshold_decay_rate", "own_term"})
    if (!d.event_triggered() && p.has(k)) p.fail(k, p.key_name(k) + ": only for trigger = \"event\"");
  d.threshold = p.number("threshold", 0.0, 0.0, 1e300);
  d.threshold_decay_start = p.number("threshold_decay_start", 0.0, 0.0, 1e300);
  d.threshold_decay_rate = p.number("threshold_decay_rate", 0.0, 0.0, 1e6);
  d.own_term = choose(p, "own_term", core::OwnTerm::state, own_terms);
  Section r = p.subsection("reference");
  if (r.present() && !d.led()) p.fail("reference", "protocol.reference: the reference is the leader's; set protocol.leader");
  if (d.led()) d.reference = read_reference(r, dims, steps);
  r.finish();
  return d;
}

}  // namespace vipro::scene::detail
