// metrics.json says what the run used: the --set overrides as given, and the settings of the
// network, the gain and the law that the numbers came from (each compared with the scene's value,
// not with a copy of the writer's table).
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "vipro/io/writers.hpp"
#include "vipro/sim/simulation.hpp"

using namespace vipro;
using nlohmann::json;

namespace {

json metrics_of(const std::string& text, const std::vector<std::string>& sets) {
  const scene::Model m = scene::load_string(text, "settings.toml", sets);
  return json::parse(io::metrics_json(m, sim::run(m), {}));
}

}  // namespace

TEST_CASE("metrics.json records the --set overrides as given, in order", "[sim][io]") {
  const std::string text = "steps = 5\n[network]\nagents = 3\ndelay = 1\n[physics]\nenabled = false\n";
  const json j = metrics_of(text, {"network.delay=2", "gain.mode = \"constant\"", "seed=7"});
  CHECK(j.at("overrides") == json({"network.delay=2", "gain.mode = \"constant\"", "seed=7"}));
  CHECK(j.at("seed") == 7);
  CHECK(metrics_of(text, {}).at("overrides") == json::array());
}

TEST_CASE("metrics.json's network object holds the jitter, delivery, loss, link timeout, radio and connectivity "
          "the run used", "[sim][io]") {
  const std::string text = R"(
steps = 12
[network]
agents = 4
topology = "ring"
delay = 2
jitter = "geometric"
jitter_max = 3
jitter_p = 0.25
delivery = "fifo"
link_timeout = 9
connectivity_every = 4
link_seed = 11
[network.radio]
range = 40.5
[gain]
mode = "age"
age_scale = 3.5
[physics]
enabled = false
)";
  const json n = metrics_of(text, {"network.loss=0.125"}).at("network");
  CHECK(n.at("link_seed") == 11);
  CHECK(n.at("jitter") == "geometric");
  CHECK(n.at("jitter_max") == 3);
  CHECK(n.at("jitter_p") == 0.25);
  CHECK(n.at("delivery") == "fifo");
  CHECK(n.at("loss_model") == "bernoulli");
  CHECK(n.at("loss") == 0.125);
  CHECK_FALSE(n.contains("ge_loss_bad"));
  CHECK(n.at("link_timeout") == 9);
  CHECK(n.at("radio") == json({{"model", "range"}, {"range", 40.5}, {"line_of_sight", false}, {"robots_block", false}}));
  CHECK(n.at("connectivity").at("every") == 4);
  CHECK(metrics_of(text, {}).at("gain").at("age_scale") == 3.5);

  // no jitter, latest, a log-distance radio without a range, Gilbert-Elliott: those settings instead
  const json g = metrics_of(text, {"network.jitter=\"none\"", "network.delivery=\"latest\"", "network.radio.range=1e300",
                                   "network.radio.sensitivity_dbm=-70", "network.radio.shadowing_db=2",
                                   "network.loss_model=\"gilbert-elliott\"",
                                   "network.ge_loss_bad=0.75"})
                     .at("network");
  CHECK(g.at("jitter") == "none");
  CHECK_FALSE(g.contains("jitter_max"));
  CHECK_FALSE(g.contains("jitter_p"));
  CHECK(g.at("delivery") == "latest");
  CHECK(g.at("loss_model") == "gilbert-elliott");
  CHECK_FALSE(g.contains("loss"));
  CHECK(g.at("ge_loss_bad") == 0.75);
  CHECK(g.at("ge_good_to_bad") == 0.01);
  const json& radio = g.at("radio");
  CHECK(radio.at("model") == "log-distance");
  CHECK(radio.at("range").is_null());
  CHECK(radio.at("sensitivity_dbm") == -70.0);
  CHECK(radio.at("shadowing_db") == 2.0);
  CHECK(radio.at("path_loss_exponent") == 2.5);
}

TEST_CASE("metrics.json's protocol object holds the law, the saturation and the second order's T and γ", "[sim][io]") {
  const std::string first = "steps = 5\n[network]\nagents = 3\ndelay = 1\n[physics]\nenabled = false\n";
  const json p = metrics_of(first, {}).at("protocol");
  CHECK(p == json({{"law", "first-order"}, {"max_step", nullptr}, {"trigger", "periodic"}}));
  const json s = metrics_of(first, {"protocol.law=\"second-order\"", "protocol.dt=0.5", "protocol.damping=2.25",
                                    "protocol.max_step=0.375", "gain.mode=\"constant\"", "gain.value=0.05"})
                     .at("protocol");
  CHECK(s.at("law") == "second-order");
  CHECK(s.at("dt") == 0.5);
  CHECK(s.at("damping") == 2.25);
  CHECK(s.at("max_step") == 0.375);
  const json e = metrics_of(first, {"protocol.trigger=\"event\"", "protocol.threshold=0.125",
                                    "protocol.threshold_decay_rate=0.5", "protocol.own_term=\"broadcast\""})
                     .at("protocol");
  CHECK(e.at("trigger") == "event");
  CHECK(e.at("threshold") == 0.125);
  CHECK(e.at("threshold_decay_start") == 0.0);
  CHECK(e.at("threshold_decay_rate") == 0.5);
  CHECK(e.at("own_term") == "broadcast");
}
