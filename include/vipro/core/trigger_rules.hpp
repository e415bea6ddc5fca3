#pragma once
// The rules event-triggered sending (protocol.trigger = "event") puts on a model, written once:
// core::Consensus refuses a model that breaks one (std::invalid_argument with the message), and
// the scene reader reports it at the key it names, with the file, line and column.

#include <optional>
#include <string>

#include "vipro/core/consensus.hpp"

namespace vipro::core {

struct BrokenRule {
  std::string key;      // the scene key at fault, e.g. "protocol.trigger"
  std::string message;  // what is wrong and what would do, beginning with that key
};

// the first rule of event-triggered sending that def breaks; nullopt for periodic sending
std::optional<BrokenRule> broken_trigger_rule(const ConsensusDef& def);

}  // namespace vipro::core
