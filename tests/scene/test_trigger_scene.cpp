// [protocol] own_term and the event threshold's load warnings (scene/trigger_warnings.cpp).
#include <catch2/catch.hpp>
#include <string>
#include <vector>

#include "scene_error.hpp"
#include "vipro/scene/scene.hpp"

using namespace vipro;
using vipro::test::error_of;

namespace {

// event-d20's ring (d = 20, gain 0.05, neighbor law: −ln ρ = 0.0147 per step, from the modes'
// polynomials z^21 − 0.9 z^20 − 0.05 μ with numpy) with the given [protocol] lines
std::string ring(const std::string& protocol) {
  return "[network]\nagents = 6\ndelay = 20\n[gain]\nmode = \"constant\"\nvalue = 0.05\n[protocol]\ntrigger = \"event\"\n" +
         protocol;
}

bool warns(const scene::Model& m, const std::string& what) {
  for (const std::string& w : m.warnings)
    if (w.find(what) != std::string::npos) return true;
  return false;
}

}  // namespace

TEST_CASE("own_term: state or broadcast, with events, under the uniform delay", "[scene]") {
  CHECK(scene::load_string(ring("own_term = \"broadcast\"\nthreshold = 0.01\n"), "s.toml", {}).consensus.def().protocol.own_term ==
        core::OwnTerm::broadcast);
  CHECK(scene::load_string(ring("threshold = 0.01\n"), "s.toml", {}).consensus.def().protocol.own_term == core::OwnTerm::state);
  CHECK_THAT(error_of(ring("own_term = \"mine\"\n")), Catch::StartsWith("9:12: protocol.own_term: expected one of state | broadcast"));
  CHECK_THAT(error_of("[protocol]\nown_term = \"broadcast\"\n"),
             Catch::StartsWith("2:12: protocol.own_term: only for trigger = \"event\""));
  CHECK_THAT(error_of("[network]\nloss = 0.1\n" + ring("own_term = \"broadcast\"\n").substr(10)),
             Catch::Contains("protocol.own_term = \"broadcast\": under the uniform delay only"));
}

TEST_CASE("warnings: an event threshold that decays faster than the states converge, or starts at rounding",
          "[scene]") {
  const scene::Model fine = scene::load_string(ring("threshold = 0.0002\nthreshold_decay_start = 0.02\nthreshold_decay_rate = 0.005\n"), "s.toml", {});
  CHECK(fine.warnings.empty());
  const scene::Model fast = scene::load_string(ring("threshold = 0.0002\nthreshold_decay_start = 0.02\nthreshold_decay_rate = 0.02\n"), "s.toml", {});
  CHECK(warns(fast, "faster than the states converge (−ln ρ = 0.0147"));
  const scene::Model zero = scene::load_string(ring(""), "s.toml", {});
  CHECK(warns(zero, "not above the states' rounding"));
  CHECK_FALSE(warns(zero, "faster"));  // no decay
}

// core/trigger_rules.cpp: the reader and core::Consensus refuse a broken rule in the same words, the
// reader with the file, line and column of the key
TEST_CASE("a rule of event-triggered sending is refused in the same words by the reader and by core", "[scene]") {
  const core::ConsensusDef fine = scene::load_string(ring("threshold = 0.01\n"), "s.toml", {}).consensus.def();
  auto core_error = [](const core::ConsensusDef& def) -> std::string {
    try {
      core::Consensus c(def);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "no error";
  };
  core::ConsensusDef local = fine;
  local.gain.mode = core::GainMode::local;
  const std::string local_words = core_error(local);
  CHECK_THAT(local_words, Catch::StartsWith("protocol.trigger = \"event\": a local or age gain reads what each link holds"));
  std::string text = ring("threshold = 0.01\n");
  text.replace(text.find("mode = \"constant\""), std::string("mode = \"constant\"").size(), "mode = \"local\"");
  CHECK(error_of(text) == "8:11: " + local_words);

  core::ConsensusDef lossy = fine;
  lossy.protocol.own_term = core::OwnTerm::broadcast;
  lossy.network.loss_model = core::LossModel::bernoulli;
  lossy.network.loss = 0.1;
  const std::string own_words = core_error(lossy);
  CHECK_THAT(own_words, Catch::StartsWith("protocol.own_term = \"broadcast\": under the uniform delay only"));
  CHECK(error_of("[network]\nloss = 0.1\n" + ring("threshold = 0.01\nown_term = \"broadcast\"\n").substr(10)) ==
        "11:12: " + own_words);

  core::ConsensusDef negative = fine;  // the reader's range stops it first; core names the same key
  negative.protocol.threshold_decay_start = -1.0;
  CHECK(core_error(negative) == "protocol.threshold_decay_start: the event threshold's terms must be >= 0");
  CHECK(core_error(fine) == "no error");
}
