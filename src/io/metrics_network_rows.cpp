// metrics.json's network object (metrics_rows.hpp): the settings the per-link network ran with,
// by their scene keys (docs/scenes.md), so that a run's file says what made its numbers, then what
// the messages did.
#include "metrics_rows.hpp"

namespace vipro::io::detail::metrics_rows {

namespace {

const metrics::NetworkSummary& net(const Run& r) { return *r.s.network; }
const core::NetworkDef& links(const Run& r) { return r.m.consensus.def().network; }
const core::RadioDef& radio(const Run& r) { return links(r).radio; }

const char* jitter_name(core::Jitter j) {
  return j == core::Jitter::none ? "none" : j == core::Jitter::uniform ? "uniform" : "geometric";
}
const char* loss_model_name(core::LossModel l) {
  return l == core::LossModel::none ? "none" : l == core::LossModel::bernoulli ? "bernoulli" : "gilbert-elliott";
}

constexpr std::string_view st = "step", per_link = "a per-link network", conn = "with a radio or link_timeout",
                           with_radio = "with a radio", jittered = "network.jitter ≠ none",
                           geometric = "network.jitter = geometric", ge = "network.loss_model = gilbert-elliott",
                           log_distance = "network.radio.model = log-distance";

}  // namespace

// clang-format off
const std::vector<Row>& network_rows() {
  static const std::vector<Row> table = {
    {{"network", T::object, "", "the per-link network: what it ran with (its scene keys) and what it did", per_link},
     [](const Run& r) -> json { return r.s.network ? json::object() : absent(); }},
    {{"network.link_seed", T::integer, "", "the seed of the per-link draws (delays, jitter, loss)", per_link},
     [](const Run& r) -> json { return links(r).seed; }},
    {{"network.jitter", T::text, "", "the extra delay per message: `none`, `uniform` or `geometric`", per_link},
     [](const Run& r) -> json { return jitter_name(links(r).jitter); }},
    {{"network.jitter_max", T::integer, "steps", "the most extra steps", jittered},
     [](const Run& r) -> json { return links(r).jitter == core::Jitter::none ? absent() : json(links(r).jitter_max); }},
    {{"network.jitter_p", T::number, "", "P(one more step)", geometric},
     [](const Run& r) -> json { return links(r).jitter == core::Jitter::geometric ? json(links(r).jitter_p) : absent(); }},
    {{"network.delivery", T::text, "", "`latest` (the freshest message is kept) or `fifo` (send order)", per_link},
     [](const Run& r) -> json { return links(r).delivery == core::Delivery::fifo ? "fifo" : "latest"; }},
    {{"network.loss_model", T::text, "", "`none`, `bernoulli` or `gilbert-elliott`", per_link},
     [](const Run& r) -> json { return loss_model_name(links(r).loss_model); }},
    {{"network.loss", T::number, "", "P(a message is lost), on every link without a [[network.link]] loss of its own",
      "network.loss_model = bernoulli"},
     [](const Run& r) -> json { return links(r).loss_model == core::LossModel::bernoulli ? json(links(r).loss) : absent(); }},
    {{"network.ge_good_to_bad", T::number, "", "P(good → bad) per message", ge},
     [](const Run& r) -> json { return links(r).loss_model == core::LossModel::gilbert_elliott ? json(links(r).ge_good_to_bad) : absent(); }},
    {{"network.ge_bad_to_good", T::number, "", "P(bad → good) per message", ge},
     [](const Run& r) -> json { return links(r).loss_model == core::LossModel::gilbert_elliott ? json(links(r).ge_bad_to_good) : absent(); }},
    {{"network.ge_loss_good", T::number, "", "the loss rate in the good state", ge},
     [](const Run& r) -> json { return links(r).loss_model == core::LossModel::gilbert_elliott ? json(links(r).ge_loss_good) : absent(); }},
    {{"network.ge_loss_bad", T::number, "", "the loss rate in the bad state", ge},
     [](const Run& r) -> json { return links(r).loss_model == core::LossModel::gilbert_elliott ? json(links(r).ge_loss_bad) : absent(); }},
    {{"network.link_timeout", T::integer, "steps", "a neighbour not heard from for this long leaves the sum; null: "
      "its last value is kept (a disk's default: the oldest a message can be, plus 1)", per_link},
     [](const Run& r) -> json { return links(r).link_timeout >= 0 ? json(links(r).link_timeout) : json(nullptr); }},
    {{"network.radio", T::object, "", "the radio ([network.radio])", with_radio},
     [](const Run& r) -> json { return radio(r).on ? json::object() : absent(); }},
    {{"network.radio.model", T::text, "", "`range` (distance and line of sight only) or `log-distance` (the path loss "
      "too, sensitivity_dbm given)", with_radio},
     [](const Run& r) -> json { return radio(r).path_loss ? "log-distance" : "range"; }},
    {{"network.radio.range", T::number, "m", "lost beyond it; null: no range", with_radio},
     [](const Run& r) -> json { return radio(r).range >= 1e300 ? json(nullptr) : json(radio(r).range); }},
    {{"network.radio.line_of_sight", T::boolean, "", "lost when the path crosses an obstacle", with_radio},
     [](const Run& r) -> json { return radio(r).line_of_sight; }},
    {{"network.radio.robots_block", T::boolean, "", "other robots' chassis block the path too", with_radio},
     [](const Run& r) -> json { return radio(r).robots_block; }},
    {{"network.radio.sensitivity_dbm", T::number, "dBm", "received iff Pr ≥ it", log_distance},
     [](const Run& r) -> json { return radio(r).path_loss ? json(radio(r).sensitivity_dbm) : absent(); }},
    {{"network.radio.tx_power_dbm", T::number, "dBm", "the sent power", log_distance},
     [](const Run& r) -> json { return radio(r).path_loss ? json(radio(r).tx_power_dbm) : absent(); }},
    {{"network.radio.path_loss_db_at_1m", T::number, "dB", "PL0", log_distance},
     [](const Run& r) -> json { return radio(r).path_loss ? json(radio(r).path_loss_db_at_1m) : absent(); }},
    {{"network.radio.path_loss_exponent", T::number, "", "n", log_distance},
     [](const Run& r) -> json { return radio(r).path_loss ? json(radio(r).path_loss_exponent) : absent(); }},
    {{"network.radio.shadowing_db", T::number, "dB", "σ of the shadowing X, drawn per message", log_distance},
     [](const Run& r) -> json { return radio(r).path_loss ? json(radio(r).shadowing_db) : absent(); }},
    {{"network.radio.wall_attenuation_db", T::number, "dB", "added per obstacle the path crosses", log_distance},
     [](const Run& r) -> json { return radio(r).path_loss ? json(radio(r).wall_attenuation_db) : absent(); }},
    {{"network.messages", T::integer, "", "messages sent", per_link},
     [](const Run& r) -> json { return net(r).messages; }},
    {{"network.lost", T::integer, "", "of them, lost", per_link},
     [](const Run& r) -> json { return net(r).lost; }},
    {{"network.loss_rate", T::number, "", "lost / messages", per_link},
     [](const Run& r) -> json { return net(r).loss_rate; }},
    {{"network.mean_age", T::number, "steps", "the age of the values the receivers used, over links and steps",
      per_link},
     [](const Run& r) -> json { return net(r).mean_age; }},
    {{"network.max_age", T::integer, "steps", "the largest such age", per_link},
     [](const Run& r) -> json { return net(r).max_age; }},
    {{"network.links", T::array, "", "per link, for up to 1000 fixed links; null otherwise", per_link},
     [](const Run& r) -> json { return net(r).links.empty() ? json(nullptr) : objects(net(r).links.size()); }},
    {{"network.links[].from", T::integer, "", "the sender", per_link},
     [](const Run& r) -> json { return net(r).links[r.item].from; }},
    {{"network.links[].to", T::integer, "", "the receiver", per_link},
     [](const Run& r) -> json { return net(r).links[r.item].to; }},
    {{"network.links[].mean_age", T::number, "steps", "the age of the value the receiver used, over the run", per_link},
     [](const Run& r) -> json { return net(r).links[r.item].mean_age; }},
    {{"network.links[].max_age", T::integer, "steps", "the largest such age", per_link},
     [](const Run& r) -> json { return net(r).links[r.item].max_age; }},
    {{"network.links[].loss_rate", T::number, "", "of the messages sent on it, those lost", per_link},
     [](const Run& r) -> json { return net(r).links[r.item].loss_rate; }},
    {{"network.radio_blocked", T::integer, "", "of the lost, those the radio did not carry", with_radio},
     [](const Run& r) -> json { return net(r).radio_blocked ? json(*net(r).radio_blocked) : absent(); }},
    {{"network.connectivity", T::object, "", "the graph of mutual working links over the run (network.csv)", conn},
     [](const Run& r) -> json { return net(r).connectivity ? json::object() : absent(); }},
    {{"network.connectivity.every", T::integer, "steps", "network.connectivity_every: measured at k = 0, K and every "
      "multiple of this", conn},
     [](const Run& r) -> json { return links(r).connectivity_every; }},
    {{"network.connectivity.min_lambda2", T::number, "", "the smallest λ₂ measured; null when none was", conn},
     [](const Run& r) -> json { return value_or_null(net(r).connectivity->min_lambda2); }},
    {{"network.connectivity.lambda2_unresolved", T::integer, "", "measurements of λ₂ that gave no certain value", conn},
     [](const Run& r) -> json { return net(r).connectivity->lambda2_unresolved; }},
    {{"network.connectivity.connected_fraction", T::number, "", "of the measured steps, those with one component", conn},
     [](const Run& r) -> json { return net(r).connectivity->connected_fraction; }},
    {{"network.connectivity.first_disconnection", T::step, st, "the first measured step with more than one component", conn},
     [](const Run& r) -> json { return value_or_null(net(r).connectivity->first_disconnection); }},
    {{"network.connectivity.max_components", T::integer, "", "the most components at any step", conn},
     [](const Run& r) -> json { return net(r).connectivity->max_components; }},
  };
  return table;
}
// clang-format on

}  // namespace vipro::io::detail::metrics_rows
