// The disk's link limit: the radio's pairs are not known before the run, so memory_limit_gib
// bounds the links the receivers may hold (NetworkDef::max_links), checked on each step's new rows.
#include <string>

#include "link_exchanges.hpp"

namespace vipro::core::detail {

void check_link_limit(const LinkModel& m, std::int64_t k, std::size_t e_count) {
  if (static_cast<std::int64_t>(e_count) > m.network.max_links)
    throw LinkLimit("topology disk: at step " + std::to_string(k) + " the receivers would hold " + std::to_string(e_count) +
                    " links, more than memory_limit_gib allows (" + std::to_string(m.network.max_links) +
                    "): the agents gathered within range of one another. "
                    "Shorten network.radio.range, spread the robots' formation, or raise memory_limit_gib");
}

}  // namespace vipro::core::detail
